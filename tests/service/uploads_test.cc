// Scene uploads and daemon options: a scene file uploaded with every file it reads, options from a
// config file.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

TEST_F(ServiceTest, UploadsASceneFileWithEveryFileItReads) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  // Three URDFs, an SRDF, meshes and a package:// reference: none of it is on the server's
  // search path, all of it travels in the bundle.
  const std::string file = test::DataPath("scenes/two_arms.yaml");
  const RemoteScene remote = client.UploadScene(file);
  const auto local = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(file)));
  EXPECT_EQ(remote.id, local->id()) << "the server compiled exactly the blob this process compiles";
  ASSERT_EQ(remote.joint_names.size(), local->dof());
  for (size_t i = 0; i < local->dof(); ++i) EXPECT_EQ(remote.joint_names[i], local->dof_name(i));
  CheckOptions o;
  o.use_cache = false;
  // Random segments within the joint limits (endpoints may collide: the answers must agree).
  std::mt19937 rng(18);
  std::vector<std::pair<Config, Config>> segs;
  auto random_q = [&] {
    Config q(local->dof());
    for (size_t i = 0; i < local->dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(local->dofs()[i].lower, local->dofs()[i].upper)(rng);
    return q;
  };
  for (int k = 0; k < 20; ++k) segs.emplace_back(random_q(), random_q());
  const CheckRequest request = SegmentRequest(segs, o, local->id());
  const auto r = client.Check(request);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  CheckerPool pool({.threads = 1});
  ExpectSameResults(r.paths, pool.Check(local, request));
  // The same bundle again compiles nothing.
  EXPECT_EQ(client.UploadScene(file).id, remote.id);
  EXPECT_TRUE(daemon->WaitForLog("upload_known", 2s));
}

TEST_F(ServiceTest, ReadsItsOptionsFromAConfigFile) {
  const std::string cfg = std::filesystem::temp_directory_path() / ("adccd-" + std::to_string(getpid()) + ".toml");
  {
    std::ofstream f(cfg);
    f << "# adccd configuration\nthreads = 1\npreload = [\"builtin:demo\"]\nserver-id = \"from-config\"\n"
      << "log-level = \"debug\"\n";
  }
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--config", cfg});
  Client client(daemon->client_options());
  ASSERT_EQ(client.Servers().size(), 1u);
  EXPECT_EQ(client.Servers()[0].id, "from-config");
  EXPECT_EQ(client.Servers()[0].workers, 1u);
  const auto scene = Builtin("demo");
  EXPECT_EQ(client.Check(SegmentRequest(Segments(scene, 2, 20), {}, scene->id())).error, ErrorCode::kOk);
  EXPECT_TRUE(daemon->WaitForLog("request_accepted", 2s)) << "debug events are logged";
  std::filesystem::remove(cfg);
}

}  // namespace
}  // namespace adcc
