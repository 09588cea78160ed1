// Requests and uploads larger than a server's DDS sample limit (Cyclone MaxSampleSize,
// advertised in ServerStatus): Cyclone would drop them on the way in and the caller would
// wait until its deadline. The client splits a batch into shares that fit, answers a path
// that alone is too large with kTooLarge at once, and refuses a too-large upload up front.
#include <gtest/gtest.h>

#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;

constexpr uint64_t kLimit = 1 << 20;  // adccd --max-sample-mb 1

struct SampleLimitTest : ::testing::Test {
  void SetUp() override {
    daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--max-sample-mb", "1"});
  }
  void TearDown() override {
    daemon->Stop();
    daemon->RemoveSegments();
  }
  std::unique_ptr<test::Daemon> daemon;
};

TEST_F(SampleLimitTest, ServerAdvertisesItsLimit) {
  Client client(daemon->client_options());
  const auto servers = client.Servers();
  ASSERT_EQ(servers.size(), 1u);
  EXPECT_EQ(servers[0].max_sample_bytes, kLimit);
}

TEST_F(SampleLimitTest, OversizedBatchIsSplitAndAnOversizedPathAnsweredAtOnce) {
  Client client(daemon->client_options());
  const RemoteScene remote = client.UploadScene("builtin:demo");
  const CompiledScene scene = CompileScene(MakeBuiltinScene("demo"));
  ASSERT_EQ(remote.id, scene.id());
  // A resting configuration repeated: many waypoints, little checking work.
  const Config q = Config::Zero(static_cast<Eigen::Index>(scene.dof()));
  auto path = [&](size_t waypoints) { return std::vector<Config>(waypoints, q); };
  CheckRequest request;
  request.scene = remote.id;
  request.options.use_cache = false;
  request.paths.push_back(path(2));
  request.paths.push_back(path(kLimit / (8 * scene.dof()) + 10));  // alone over the limit
  const size_t medium = 600 * scene.dof() * 8;                    // ~29 KB a path
  const size_t n_medium = 2 * kLimit / medium;                    // ~2 MiB together: 3 shares
  for (size_t i = 0; i < n_medium; ++i) request.paths.push_back(path(600));
  CallOptions call;
  call.deadline = 60s;  // without the split, every share is dropped and nothing is decided
  const BatchResult r = client.Check(request, call);
  ASSERT_EQ(r.paths.size(), request.paths.size());
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_EQ(r.paths[1].verdict, Verdict::kInvalid);
  EXPECT_EQ(r.paths[1].error, ErrorCode::kTooLarge);
  EXPECT_NE(r.paths[1].message.find(std::to_string(kLimit)), std::string::npos) << r.paths[1].message;
  EXPECT_NE(r.paths[1].message.find("path 1"), std::string::npos) << r.paths[1].message;
  for (size_t i = 0; i < r.paths.size(); ++i) {
    if (i == 1) continue;
    EXPECT_EQ(r.paths[i].error, ErrorCode::kOk) << "path " << i << ": " << r.paths[i].message;
    EXPECT_TRUE(r.paths[i].verdict == Verdict::kFree || r.paths[i].verdict == Verdict::kColliding)
        << "path " << i << ": " << r.paths[i].message;
  }
  // Only the oversized path alone: answered here, nothing sent.
  CheckRequest alone;
  alone.scene = remote.id;
  alone.paths.push_back(request.paths[1]);
  const BatchResult a = client.Check(alone, call);
  ASSERT_EQ(a.paths.size(), 1u);
  EXPECT_EQ(a.paths[0].error, ErrorCode::kTooLarge);
}

TEST_F(SampleLimitTest, OversizedUploadIsRefusedUpFront) {
  Client client(daemon->client_options());
  SceneBundle b;
  b.entry = "big/robot.urdf";
  b.files.push_back({b.entry, std::string(2 * kLimit, 'x')});
  try {
    client.UploadBundle(b);
    FAIL() << "the upload should be refused";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTooLarge) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(kLimit)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("big/robot.urdf"), std::string::npos) << e.what();
  }
  // A small one still goes through.
  EXPECT_NO_THROW(client.UploadScene("builtin:demo"));
}

}  // namespace
}  // namespace adcc
