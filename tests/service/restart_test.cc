// A daemon restarted at once under the same --server-id (what a supervisor does), well within
// the old process's lease (issue 17, bench/results/faults.md "restart_fast"): the status
// instance of that server id never goes NOT_ALIVE, since the new process writes it too, so the
// client must tell the processes apart (pid, host) and re-send what the old one never answered.
// Before, such a request waited for its deadline and ended deadline_exceeded.
#include <gtest/gtest.h>

#include <signal.h>

#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;

TEST(RestartTest, ADaemonKilledAndRestartedUnderItsServerIdAnswersTheRequestsTheOldOneHad) {
  test::Daemon daemon({"--threads", "1", "--preload", "builtin:fig11c", "--server-id", "supervised"});
  struct Cleanup {
    test::Daemon& d;
    ~Cleanup() {
      d.Stop();
      d.RemoveSegments();
    }
  } cleanup{daemon};
  ASSERT_TRUE(daemon.WaitForLog("server_started", 20s)) << daemon.log();
  Client client(daemon.client_options());
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("fig11c")));
  SegmentSamplerOptions so;
  so.seed = 31;
  const CheckRequest request = SegmentRequest(SampleSegments(DynamicChecker(scene), 2000, so), {}, scene->id());
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, request);
  CallOptions call;
  call.deadline = 120s;  // far beyond the wait below: a request left waiting shows as a timeout
  auto pending = client.CheckAsync(request, call);
  std::this_thread::sleep_for(300ms);  // under way (~2 s of one worker)
  daemon.Stop(SIGKILL);
  daemon.Restart();  // same arguments: same server id, same shm prefix (the scene re-attached)
  ASSERT_EQ(pending.result.wait_for(60s), std::future_status::ready)
      << "the request sent to the killed process was never re-sent to the restarted one";
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), local.size());
  size_t wrong = 0;
  for (size_t i = 0; i < local.size(); ++i) wrong += r.paths[i].verdict != local[i].verdict;
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace adcc
