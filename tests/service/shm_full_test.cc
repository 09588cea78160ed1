// A scene that does not fit in /dev/shm (a container's --shm-size) is refused with a clear
// error, and the daemon goes on serving: tmpfs takes ftruncate without reserving pages, so
// writing such a segment used to end the daemon with SIGBUS. The daemon runs in a mount
// namespace of its own with an 8 MiB /dev/shm (root and unshare(1) needed; skipped otherwise).
#include <gtest/gtest.h>

#include <cstdlib>

#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;

TEST(ShmFull, AScenePastTheRoomInDevShmIsRefusedAndTheDaemonServesOn) {
  if (geteuid() != 0 || std::system("unshare -m --propagation private true > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs root and unshare(1) for a private /dev/shm";
  // demo's blob is about 1.2 MB and fits; fig12a's, about 21 MB, does not.
  const std::vector<std::string> small_shm = {"unshare",
                                              "-m",
                                              "--propagation",
                                              "private",
                                              "sh",
                                              "-c",
                                              "mount -t tmpfs -o size=8m tmpfs /dev/shm && exec \"$@\"",
                                              "adccd-in-a-small-shm"};
  test::Daemon daemon({"--threads", "1", "--preload", "builtin:demo"}, test::PrivateDomain(), test::PrivatePrefix(),
                      small_shm);
  Client client(daemon.client_options());
  try {
    client.UploadScene("builtin:fig12a");
    ADD_FAILURE() << "a 21 MB scene was stored in an 8 MiB /dev/shm";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTooLarge) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dev/shm is full"), std::string::npos) << e.what();
  }
  // Still serving: a batch on the preloaded scene is answered in full.
  const auto demo = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo")));
  SegmentSamplerOptions so;
  so.seed = 3;
  const BatchResult got = client.Check(SegmentRequest(SampleSegments(DynamicChecker(demo), 10, so), {}, demo->id()));
  EXPECT_EQ(got.error, ErrorCode::kOk) << got.message;
  ASSERT_EQ(got.paths.size(), 10u);
  for (const CheckResult& r : got.paths) EXPECT_TRUE(r.verdict == Verdict::kFree || r.verdict == Verdict::kColliding);
  daemon.Stop();
  EXPECT_EQ(daemon.log().find("SIGBUS"), std::string::npos) << daemon.log();
}

}  // namespace
}  // namespace adcc
