// Faults between hosts (issue 17), small scale: two daemons and a client on three "hosts"
// (network namespaces on a bridge, netns_lab.h), one daemon's link cut mid-batch for longer
// than the lease and then restored. The batch must come back with the in-process verdicts, and
// the healed daemon must serve again. The long runs (pause, restarts, a client's link cut,
// recovery times) are bench/service/load/fault_runs.py (bench/results/faults.md). Skips when network
// namespaces cannot be made (not root, no iproute2).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "service/daemon_fixture.h"
#include "service/netns_lab.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

bool Live(const Client& client, const std::string& id) {
  for (const ServerInfo& s : client.Servers())
    if (s.id == id && s.alive) return true;
  return false;
}

TEST(PartitionTest, ADaemonCutOffMidBatchIsFailedOverAndServesAgainWhenHealed) {
  if (const std::string why = test::NetnsLab::Unavailable(); !why.empty())
    GTEST_SKIP() << "network namespaces unavailable: " << why;
  test::NetnsLab lab("adcct" + std::to_string(getpid()), {"c", "a", "b"});
  const uint32_t domain = test::PrivateDomain();
  const std::string prefix = test::PrivatePrefix();
  std::vector<std::unique_ptr<test::Daemon>> daemons;
  for (const std::string h : {"a", "b"})
    daemons.push_back(std::make_unique<test::Daemon>(
        std::vector<std::string>{"--interface", lab.Address(h), "--peer", lab.Address("c"), "--server-id", h,
                                 "--threads", "1", "--preload", "builtin:fig11c"},
        domain, prefix, lab.Launcher(h)));
  struct Cleanup {
    std::vector<std::unique_ptr<test::Daemon>>& d;
    ~Cleanup() {
      for (auto& x : d) x->Stop();
      if (!d.empty()) d[0]->RemoveSegments();
    }
  } cleanup{daemons};
  for (auto& d : daemons) ASSERT_TRUE(d->WaitForLog("server_started", 20s)) << d->log();

  ClientOptions o = daemons[0]->client_options();
  o.dds.interface = lab.Address("c");
  o.dds.peers = {lab.Address("a"), lab.Address("b")};
  auto client = lab.OnHost("c", [&] { return std::make_unique<Client>(o); });
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("fig11c")));
  auto until = SteadyClock::now() + 20s;
  while (!(Live(*client, "a") && Live(*client, "b")) && SteadyClock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(Live(*client, "a") && Live(*client, "b")) << "the client on host c does not see both daemons";

  SegmentSamplerOptions so;
  so.seed = 23;
  const CheckRequest request = SegmentRequest(SampleSegments(DynamicChecker(scene), 3000, so), {}, scene->id());
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, request);
  std::vector<std::atomic<int>> streamed(request.paths.size());
  CallOptions call;
  call.deadline = 120s;
  call.on_path = [&](size_t i, const CheckResult&) { streamed[i].fetch_add(1); };
  auto pending = client->CheckAsync(request, call);
  std::this_thread::sleep_for(300ms);  // both shares under way (each ~1.5 s of one worker)
  lab.Cut("a");
  const auto cut = SteadyClock::now();
  std::this_thread::sleep_for(3500ms);  // past the 2 s leases on both sides
  lab.Heal("a");
  const auto healed = SteadyClock::now();
  ASSERT_EQ(pending.result.wait_for(90s), std::future_status::ready);
  const auto answered = SteadyClock::now();
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), local.size());
  size_t wrong = 0, undecided = 0, never_streamed = 0, streamed_twice = 0;
  for (size_t i = 0; i < local.size(); ++i) {
    wrong += r.paths[i].verdict != local[i].verdict;
    undecided += r.paths[i].verdict == Verdict::kUndecided;
    never_streamed += streamed[i].load() == 0;
    streamed_twice += streamed[i].load() > 1;
  }
  EXPECT_EQ(streamed_twice, 0u) << "a re-sent share's paths reach on_path again";
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(undecided, 0u);
  EXPECT_EQ(never_streamed, 0u) << "every path reaches on_path before the final";

  // The healed daemon is seen again and answers (its scene and shm segment intact).
  until = SteadyClock::now() + 60s;
  while (!Live(*client, "a") && SteadyClock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(Live(*client, "a")) << "daemon a not seen again 60 s after the heal\n" << daemons[0]->log();
  const auto seen = SteadyClock::now();
  CallOptions to_a;
  to_a.server_id = "a";
  so.seed = 24;
  const CheckRequest small = SegmentRequest(SampleSegments(DynamicChecker(scene), 50, so), {}, scene->id());
  const BatchResult again = client->Check(small, to_a);
  ASSERT_EQ(again.error, ErrorCode::kOk) << again.message;
  EXPECT_EQ(again.server_id, "a");
  const auto local_small = CheckerPool(CheckerPoolOptions{1}).Check(scene, small);
  for (size_t i = 0; i < local_small.size(); ++i) EXPECT_EQ(again.paths[i].verdict, local_small[i].verdict) << i;
  std::printf("partition: final %.2f s after the cut (answered by %s); a seen again %.2f s after the heal\n",
              std::chrono::duration<double>(answered - cut).count(), r.server_id.c_str(),
              std::chrono::duration<double>(seen - healed).count());
}

}  // namespace
}  // namespace adcc
