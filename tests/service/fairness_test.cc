// The service under unkind peers (issue 17): a client whose reader stalls delays nobody
// else's answers, a flooding client is refused while another is served, a hostile raw DDS
// writer cannot grow the daemon's bookkeeping, and no injected fault ends a thread. Each test
// starts its own daemon on loopback with a private DDS domain id (daemon_fixture.h).
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/fault_hook.h"
#include "service/daemon_fixture.h"
#include "test_util.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::shared_ptr<const CompiledScene> Builtin(const std::string& name) {
  return std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name)));
}

CheckRequest Random(const std::shared_ptr<const CompiledScene>& scene, size_t n, uint64_t seed) {
  SegmentSamplerOptions so;
  so.seed = seed;
  return SegmentRequest(SampleSegments(DynamicChecker(scene), n, so), {}, scene->id());
}

/// The daemon's resident memory (kB), from /proc.
long RssKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return -1;
}

struct FairnessTest : ::testing::Test {
  void TearDown() override {
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  std::unique_ptr<test::Daemon> daemon;
};

// The scenario, sharpened: another client's reader stops (SIGSTOP: no acks) while its
// large final is being written, and its lease (30 s) keeps it matched. Before answers had
// writers per client, every other client's finals waited behind it for the lease.
TEST_F(FairnessTest, AStalledClientDelaysNoOtherClientsAnswers) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "2", "--preload", "builtin:fig11c", "--log-level", "debug"});
  const auto scene = Builtin("fig11c");
  Client prober(daemon->client_options());
  const std::vector<std::string> args = {ADCC_CLI_PATH, "submit", "--scene", "builtin:fig11c", "--random", "6000",
                                         "--seed", "5", "--domain", std::to_string(daemon->domain()), "--lease", "30"};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t stalled = -1;
  ASSERT_EQ(posix_spawn(&stalled, ADCC_CLI_PATH, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  struct Reap {
    pid_t pid;
    ~Reap() {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reap{stalled};
  // Its 6,000-path request is in: stop the process (its reader will acknowledge nothing).
  ASSERT_TRUE(daemon->WaitForLog("\"paths\":6000", 30s)) << daemon->log();
  kill(stalled, SIGSTOP);
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, Random(scene, 10, 9));
  // Its batch finishes and its final waits for a reader that does not answer; meanwhile the
  // prober's answers keep coming, each well within the stalled client's lease.
  int calls = 0;
  const auto until = SteadyClock::now() + 6s;
  bool stalled_done = false;
  while (SteadyClock::now() < until || !stalled_done) {
    const auto t0 = SteadyClock::now();
    const BatchResult r = prober.Check(Random(scene, 10, 9));
    const double s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
    for (size_t i = 0; i < 10; ++i) EXPECT_EQ(r.paths[i].verdict, local[i].verdict);
    EXPECT_LT(s, 5.0) << "call " << calls << " waited behind the stalled client";
    ++calls;
    // request_done of the 6,000-path batch: its final is now pending on the stalled reader.
    stalled_done = stalled_done || daemon->log().find("\"paths\":6000,\"free\"") != std::string::npos;
    ASSERT_LT(SteadyClock::now() - until, 30s) << "the stalled client's batch never finished";
  }
  EXPECT_GE(calls, 5);
}

// A client flooding the daemon (open loop, far past its capacity) is refused with `busy`
// while a second client is never refused and gets the same verdicts as in process.
TEST_F(FairnessTest, AFloodingClientIsRefusedWhileAnotherIsServed) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{
      "--threads", "1", "--preload", "builtin:fig11c", "--max-queued-paths", "600"});
  const auto scene = Builtin("fig11c");
  ClientOptions fo = daemon->client_options();
  fo.client_id = "flooder";
  ClientOptions po = daemon->client_options();
  po.client_id = "prober";
  Client flooder(fo), prober(po);
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, Random(scene, 5, 3));
  std::atomic<bool> done{false};
  std::atomic<int> flood_busy{0}, flood_ok{0};
  std::thread flood([&] {
    std::vector<Client::Pending> pending;
    uint64_t seed = 100;
    while (!done.load()) {
      pending.push_back(flooder.CheckAsync(Random(scene, 200, seed++)));
      std::this_thread::sleep_for(20ms);
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->result.wait_for(0s) != std::future_status::ready) {
          ++it;
          continue;
        }
        (it->result.get().error == ErrorCode::kBusy ? flood_busy : flood_ok)++;
        it = pending.erase(it);
      }
    }
    for (auto& p : pending) (p.result.get().error == ErrorCode::kBusy ? flood_busy : flood_ok)++;
  });
  std::this_thread::sleep_for(500ms);  // the flood fills its share first
  int probes = 0, probe_busy = 0;
  const auto until = SteadyClock::now() + 4s;
  while (SteadyClock::now() < until) {
    const BatchResult r = prober.Check(Random(scene, 5, 3));
    ++probes;
    if (r.error == ErrorCode::kBusy) {
      ++probe_busy;
      continue;
    }
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
    for (size_t i = 0; i < 5; ++i) EXPECT_EQ(r.paths[i].verdict, local[i].verdict);
  }
  done.store(true);
  flood.join();
  EXPECT_EQ(probe_busy, 0) << "of " << probes << " probes";
  EXPECT_GT(flood_busy.load(), 0) << "the flood was never refused (ok: " << flood_ok.load() << ")";
  EXPECT_GT(flood_ok.load(), 0);
  EXPECT_GE(probes, 3);
}

// Hostile requests from a raw DDS writer: distinct ids with no paths, wrong versions, a
// path of absurd dof, under many client ids. The daemon's bookkeeping stays bounded (its
// memory, its requests in flight) and a well-formed client is answered throughout.
TEST_F(FairnessTest, HostileRawRequestsCannotGrowTheDaemonOrStarveOthers) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{
      "--threads", "1", "--preload", "builtin:demo", "--max-client-partitions", "16"});
  const auto scene = Builtin("demo");
  Client good(daemon->client_options());
  ASSERT_EQ(good.Check(Random(scene, 4, 1)).error, ErrorCode::kOk);
  const pid_t pid = [&] {
    for (const ServerInfo& s : good.Servers()) return static_cast<pid_t>(s.pid);
    return pid_t{-1};
  }();
  ASSERT_GT(pid, 0);
  wire::Entity pp = wire::CreateParticipant(daemon->client_options().dds);
  wire::Entity topic = wire::CreateTopic(pp, &adcc_wire_CheckRequest_desc, wire::topics::kCheckRequest);
  const wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
  wire::Entity w(wire::Check(dds_create_writer(pp.get(), topic.get(), q.get(), nullptr), "writer"));
  ASSERT_TRUE(wire::WaitMatched(w.get(), true, 1, 10s));
  const long rss0 = RssKb(pid);
  const size_t kHostile = 30'000 * static_cast<size_t>(test::SampleScale());
  const auto expected = CheckerPool(CheckerPoolOptions{1}).Check(scene, Random(scene, 4, 2));
  size_t written = 0;
  for (size_t i = 0; i < kHostile; ++i) {
    const std::string client = "hostile-" + std::to_string(i % 64);  // past the partition limit
    CheckRequest empty;
    empty.scene = scene->id();
    if (i % 5 == 4) empty.paths.push_back(std::vector<Config>(2, Config::Zero(500)));  // absurd dof
    wire::RequestMessage m(client, 1'000'000 + i, "", empty, 0, false);
    if (i % 7 == 3) m.get()->protocol_version = 99;
    if (dds_write(w.get(), m.get()) >= 0) ++written;
    if (i % 5000 == 0) {
      const BatchResult r = good.Check(Random(scene, 4, 2), {.deadline = std::chrono::seconds(20)});
      ASSERT_EQ(r.error, ErrorCode::kOk) << "after " << i << " hostile requests: " << r.message;
      for (size_t k = 0; k < 4; ++k) EXPECT_EQ(r.paths[k].verdict, expected[k].verdict);
    }
  }
  EXPECT_GT(written, kHostile / 4);
  const BatchResult r = good.Check(Random(scene, 4, 2));
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  const long rss1 = RssKb(pid);
  EXPECT_LT(rss1 - rss0, 96 * 1024) << "daemon RSS grew from " << rss0 << " kB to " << rss1 << " kB";
  // Its in-flight bookkeeping drains: nothing of the hostile requests stays.
  bool drained = false;
  for (int k = 0; k < 100 && !drained; ++k) {
    for (const ServerInfo& s : good.Servers()) drained = s.requests_in_flight == 0;
    if (!drained) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(drained);
  EXPECT_TRUE(daemon->running());
  std::printf("hostile requests: %zu written; daemon RSS %ld -> %ld kB\n", written, rss0, rss1);
}

// Faults injected through the test hook (wire/fault_hook.h): a throwing result write, a
// throwing compile-thread step and a failing final build each become a log line or an error
// answer; every thread goes on serving.
TEST_F(FairnessTest, InjectedFaultsBecomeErrorAnswersAndEndNoThread) {
  setenv("ADCC_TEST_FAULTS", "result_write:1,upload_hash:1,final_build:1", 1);
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  unsetenv("ADCC_TEST_FAULTS");
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  // The compile thread: the first upload's hashing throws; the answer is an error, then the
  // thread compiles the next upload.
  try {
    client.UploadScene("builtin:demo");
    ADD_FAILURE() << "the injected upload fault was not reported";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInternal);
    EXPECT_NE(std::string(e.what()).find("injected fault at upload_hash"), std::string::npos) << e.what();
  }
  EXPECT_EQ(client.UploadScene("builtin:demo").id, scene->id());
  // A worker: building the first final throws; the request gets an error final. (The first
  // write of all, the failed upload's reply, threw too and was written on its second try.)
  const BatchResult bad = client.Check(Random(scene, 3, 4));
  EXPECT_EQ(bad.error, ErrorCode::kInternal);
  EXPECT_NE(bad.message.find("injected fault at final_build"), std::string::npos) << bad.message;
  for (const CheckResult& p : bad.paths) EXPECT_NE(p.verdict, Verdict::kFree) << "an error is never free";
  // And the next request is answered as in process.
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, Random(scene, 8, 5));
  const BatchResult ok = client.Check(Random(scene, 8, 5));
  ASSERT_EQ(ok.error, ErrorCode::kOk) << ok.message;
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(ok.paths[i].verdict, local[i].verdict);
  const std::string log = daemon->log();
  EXPECT_NE(log.find("faults_armed"), std::string::npos);
  EXPECT_NE(log.find("result_writer_error"), std::string::npos) << log;
  EXPECT_NE(log.find("compile_thread_error"), std::string::npos) << log;
  EXPECT_TRUE(daemon->running());
}

// Edge cases answered remotely as in process: an empty batch; a callback that calls the
// client again (a blocking streamed Check from on_path would wait for itself: refused).
TEST_F(FairnessTest, EmptyBatchAndReentrantCallbacksAnswerAsInProcess) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  CheckRequest empty;
  empty.scene = scene->id();
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, empty);
  const BatchResult remote = client.Check(empty);
  EXPECT_EQ(remote.error, ErrorCode::kOk) << remote.message;
  EXPECT_EQ(remote.paths.size(), local.size());
  EXPECT_EQ(remote.stats.bv_tests, 0u);

  const auto inner_local = CheckerPool(CheckerPoolOptions{1}).Check(scene, Random(scene, 2, 8));
  std::atomic<int> inner_ok{0}, refused{0}, async_ok{0};
  std::promise<void> inner_done;
  CallOptions o;
  o.on_path = [&](size_t i, const CheckResult&) {
    if (i != 0) return;
    const BatchResult r = client.Check(Random(scene, 2, 8));  // no on_path: answered by the receive thread
    if (r.error == ErrorCode::kOk && r.paths[0].verdict == inner_local[0].verdict) ++inner_ok;
    try {
      client.Check(Random(scene, 2, 8), {.on_path = [](size_t, const CheckResult&) {}});
    } catch (const ClientError& e) {
      if (e.code() == ErrorCode::kInvalidArgument) ++refused;
    }
    auto p = std::make_shared<Client::Pending>(
        client.CheckAsync(Random(scene, 2, 8), {.on_path = [](size_t, const CheckResult&) {}}));
    std::thread([p, &async_ok, &inner_done] {
      if (p->result.get().error == ErrorCode::kOk) ++async_ok;
      inner_done.set_value();
    }).detach();
  };
  const BatchResult outer = client.Check(Random(scene, 4, 7), o);
  EXPECT_EQ(outer.error, ErrorCode::kOk);
  ASSERT_EQ(inner_done.get_future().wait_for(20s), std::future_status::ready);
  EXPECT_EQ(inner_ok.load(), 1);
  EXPECT_EQ(refused.load(), 1);
  EXPECT_EQ(async_ok.load(), 1);
}

// The pause run: the daemon is stopped (SIGSTOP) mid-batch past both leases, then
// resumed. It takes the client for gone and cancels the request; that run is no answer: the
// client re-sends and gets the real verdicts (before: every path `undecided`, reported ok).
TEST_F(FairnessTest, APausedDaemonDeliversRealVerdictsNotTheCancelledRun) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  Client client(daemon->client_options());
  const auto servers = client.Servers();
  ASSERT_EQ(servers.size(), 1u);
  const pid_t pid = servers[0].pid;
  const CheckRequest request = Random(scene, 3000, 21);
  const auto local = CheckerPool(CheckerPoolOptions{1}).Check(scene, request);
  auto pending = client.CheckAsync(request, {.deadline = std::chrono::seconds(120)});
  std::this_thread::sleep_for(600ms);
  kill(pid, SIGSTOP);
  std::this_thread::sleep_for(4s);  // past the 2 s leases on both sides
  kill(pid, SIGCONT);
  ASSERT_EQ(pending.result.wait_for(90s), std::future_status::ready);
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), local.size());
  size_t wrong = 0, undecided = 0;
  for (size_t i = 0; i < local.size(); ++i) {
    wrong += r.paths[i].verdict != local[i].verdict;
    undecided += r.paths[i].verdict == Verdict::kUndecided;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(undecided, 0u);
  std::printf("pause run: daemon log has client_requests_cancelled: %d, request_resumed: %d\n",
              daemon->log().find("client_requests_cancelled") != std::string::npos,
              daemon->log().find("request_resumed") != std::string::npos);
}

}  // namespace
}  // namespace adcc
