// Checks through adccd: verdicts as in process, streaming, concurrency, deadlines, cancels,
// fairness between clients, admission.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

TEST_F(ServiceTest, RemoteVerdictsEqualInProcessForEveryMethod) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2"});
  Client client(daemon->client_options());
  const RemoteScene remote = client.UploadScene("builtin:demo");
  const auto scene = Builtin("demo");
  ASSERT_EQ(remote.id, scene->id()) << "the server compiles the same blob as this process";
  EXPECT_EQ(remote.dof(), scene->dof());
  EXPECT_EQ(remote.object_names.size(), scene->objects().size());

  auto segs = Segments(scene, 30, 3, SegmentKind::kAny);
  auto colliding = Segments(scene, 10, 4, SegmentKind::kColliding);
  segs.insert(segs.end(), colliding.begin(), colliding.end());
  CheckerPool pool({.threads = 1});
  for (CheckMethod m : {CheckMethod::kAdaptive, CheckMethod::kRefined, CheckMethod::kFixed}) {
    CheckOptions o;
    o.method = m;
    o.use_cache = false;
    CheckRequest request = SegmentRequest(segs, o, scene->id());
    // Two paths of several waypoints too.
    request.paths.push_back({segs[0].first, segs[0].second, segs[1].second, segs[2].second});
    request.paths.push_back({segs[31].first, segs[31].second, segs[32].first});
    const BatchResult r = client.Check(request);
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
    SCOPED_TRACE(CheckMethodName(m));
    ExpectSameResults(r.paths, pool.Check(scene, request));
    size_t coll = 0;
    for (const auto& p : r.paths) coll += p.verdict == Verdict::kColliding ? 1 : 0;
    EXPECT_GE(coll, 10u);
  }
}

// With shared segments on (every segment sent alone to a 2-worker daemon, split at once), the
// daemon's verdicts are still the in-process ones; a colliding answer may name another witness.
TEST_F(ServiceTest, SharedSegmentsKeepTheVerdicts) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--split-after-us", "0"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11a");
  const RemoteScene remote = client.UploadScene("builtin:fig11a");
  ASSERT_EQ(remote.id, scene->id());
  auto segs = Segments(scene, 12, 5, SegmentKind::kAny);
  const auto colliding = Segments(scene, 6, 6, SegmentKind::kColliding);
  segs.insert(segs.end(), colliding.begin(), colliding.end());
  CheckerPool pool({.threads = 1});
  size_t n_colliding = 0;
  for (CheckMethod m : {CheckMethod::kAdaptive, CheckMethod::kRefined}) {
    CheckOptions o;
    o.method = m;
    o.use_cache = false;
    for (const auto& seg : segs) {
      const CheckRequest request = SegmentRequest({seg}, o, scene->id());
      const BatchResult r = client.Check(request);
      ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
      const CheckResult local = pool.Check(scene, request).at(0);
      ASSERT_EQ(r.paths.at(0).verdict, local.verdict) << CheckMethodName(m);
      n_colliding += local.verdict == Verdict::kColliding;
    }
  }
  EXPECT_GE(n_colliding, 12u);
}

TEST_F(ServiceTest, StreamsEachPathThenOneFinalMessage) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");
  CheckOptions o;
  o.use_cache = false;
  const CheckRequest request = SegmentRequest(Segments(scene, 40, 5), o, scene->id());
  std::mutex m;
  std::vector<int> seen(40, 0);
  CallOptions call;
  call.on_path = [&](size_t i, const CheckResult&) {
    std::lock_guard<std::mutex> lock(m);
    if (i < seen.size()) ++seen[i];
  };
  const BatchResult r = client.Check(request, call);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), 40u);
  // Streamed messages precede the final one on one reliable writer: all are in by now.
  std::lock_guard<std::mutex> lock(m);
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "path " << i;
}

// A share that nothing streams (here: refused, the scene unknown to the server; under load: paths
// the daemon shed) still reaches on_path once per path, from its final, before the result.
TEST_F(ServiceTest, OnPathSeesEveryPathOnceEvenWhenNothingWasStreamed) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");  // compiled here only: the daemon does not hold it
  const CheckRequest request = SegmentRequest(Segments(scene, 12, 7), {}, scene->id());
  std::mutex m;
  std::vector<int> seen(12, 0);
  std::vector<Verdict> verdicts(12, Verdict::kFree);
  CallOptions call;
  call.on_path = [&](size_t i, const CheckResult& r) {
    std::lock_guard<std::mutex> lock(m);
    if (i >= seen.size()) return;
    ++seen[i];
    verdicts[i] = r.verdict;
  };
  const BatchResult r = client.Check(request, call);
  EXPECT_EQ(r.error, ErrorCode::kUnknownScene) << r.message;
  std::lock_guard<std::mutex> lock(m);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i], 1) << "path " << i;
    EXPECT_EQ(verdicts[i], Verdict::kUndecided) << "path " << i;
  }
}

TEST_F(ServiceTest, ConcurrentClientsGetOnlyTheirOwnResults) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  CheckerPool pool({.threads = 1});
  constexpr int kClients = 3, kRequests = 4;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c)
    threads.emplace_back([&, c] {
      Client client(daemon->client_options());
      for (int k = 0; k < kRequests; ++k) {
        CheckOptions o;
        o.use_cache = false;
        // Distinct sizes per client and request, so a foreign result could not pass.
        const CheckRequest req = SegmentRequest(Segments(scene, 5 + 3 * c + k, 100 * c + k), o, scene->id());
        failures += Mismatches(client.Check(req), pool.Check(scene, req));
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
}

TEST_F(ServiceTest, OneClientServesManyThreads) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  CheckerPool pool({.threads = 1});
  std::atomic<int> failures{0}, streamed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) {
        CheckOptions o;
        o.use_cache = false;
        const CheckRequest req =
            SegmentRequest(Segments(scene, 1 + (t * 7 + k) % 9, 1000 + 10 * t + k), o, scene->id());
        CallOptions call;
        if (k % 2 == 0) call.on_path = [&](size_t, const CheckResult&) { ++streamed; };
        failures += Mismatches(client.Check(req, call), pool.Check(scene, req));
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GT(streamed.load(), 0);
}

TEST_F(ServiceTest, DeadlineReturnsWhatIsDecided) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  CallOptions call;
  call.deadline = std::chrono::duration<double>(0.3);
  const auto t0 = std::chrono::steady_clock::now();
  const BatchResult r = client.Check(HeavyRequest(scene, 3000), call);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), 3000u);
  size_t decided = 0, late = 0;
  for (const auto& p : r.paths) {
    if (p.verdict == Verdict::kFree || p.verdict == Verdict::kColliding) ++decided;
    if (p.error == ErrorCode::kDeadlineExceeded) {
      ++late;
      EXPECT_EQ(p.verdict, Verdict::kUndecided);
    }
  }
  EXPECT_GT(decided, 0u);
  EXPECT_GT(late, 0u);
  EXPECT_EQ(decided + late, r.paths.size());
  EXPECT_LT(took, 10.0) << "the final message comes soon after the deadline";
}

TEST_F(ServiceTest, CancelStopsTheRestOfARequest) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  auto pending = client.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(300ms);
  client.Cancel(pending.request_id);
  ASSERT_EQ(pending.result.wait_for(10s), std::future_status::ready);
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  size_t cancelled = 0;
  for (const auto& p : r.paths) cancelled += p.error == ErrorCode::kCancelled ? 1 : 0;
  EXPECT_GT(cancelled, 0u);
  EXPECT_TRUE(daemon->WaitForLog("request_cancelled", 2s));
}

TEST_F(ServiceTest, OneSegmentIsNotQueuedBehindAnotherClientsBatch) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  Client big(daemon->client_options()), small(daemon->client_options());
  auto batch = big.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(200ms);
  CheckOptions o;
  o.use_cache = false;
  const auto t0 = std::chrono::steady_clock::now();
  const BatchResult probe = small.Check(SegmentRequest(Segments(scene, 1, 15), o, scene->id()));
  const double probe_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(probe.error, ErrorCode::kOk);
  const bool batch_still_running = batch.result.wait_for(0s) != std::future_status::ready;
  EXPECT_TRUE(batch_still_running) << "the probe must not wait for the batch (answered in " << probe_s << " s)";
  big.Cancel(batch.request_id);
  batch.result.wait_for(10s);
}

TEST_F(ServiceTest, KilledClientsWorkIsDroppedOthersAreServed) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c", "--log-level", "debug"});
  // The victim is another process: `adcc submit` of a long batch, killed mid-request.
  const std::string segfile = std::filesystem::temp_directory_path() / ("victim-" + std::to_string(getpid()) + ".txt");
  {
    const auto scene = Builtin("fig11c");
    std::ofstream f(segfile);
    for (const auto& [a, b] : Segments(scene, 6000, 16)) {
      for (int i = 0; i < a.size(); ++i) f << a[i] << ' ';
      for (int i = 0; i < b.size(); ++i) f << b[i] << ' ';
      f << '\n';
    }
  }
  const std::string cmd = std::string(ADCC_CLI_PATH) + " submit --scene builtin:fig11c --epsilon 0 --segments " +
                          segfile + " --domain " + std::to_string(daemon->domain()) +
                          " --lease 1 > /dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  int victim = 0;
  ASSERT_EQ(fscanf(p, "%d", &victim), 1);
  pclose(p);
  // Killed once its request is in (on a loaded machine that may be well after its upload).
  ASSERT_TRUE(daemon->WaitForLog("\"event\":\"request_accepted\"", 30s)) << daemon->log();
  std::this_thread::sleep_for(200ms);
  kill(victim, SIGKILL);
  // Its requests are cancelled once its lease (1 s, its own --lease) runs out.
  EXPECT_TRUE(daemon->WaitForLog("client_requests_cancelled", 8s)) << daemon->log();
  Client other(daemon->client_options());
  const auto scene = Builtin("fig11c");
  const auto r = other.Check(SegmentRequest(Segments(scene, 3, 17), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  std::filesystem::remove(segfile);
}

TEST_F(ServiceTest, FullAdmissionQueueAnswersBusyWithARetryHint) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c", "--max-queued-paths", "3100"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  // Both built before either is sent, so the first has barely started when the second comes.
  const CheckRequest heavy = HeavyRequest(scene, 3000), more = HeavyRequest(scene, 1000);
  auto first = client.CheckAsync(heavy);
  std::this_thread::sleep_for(50ms);
  const BatchResult busy = client.Check(more);
  EXPECT_EQ(busy.error, ErrorCode::kBusy) << busy.message;
  EXPECT_GT(busy.retry_after_s, 0.0);
  EXPECT_NE(busy.message.find("limit 3100"), std::string::npos) << busy.message;
  client.Cancel(first.request_id);
  ASSERT_EQ(first.result.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(first.result.get().error, ErrorCode::kOk);
}

TEST_F(ServiceTest, AThrowingOrSlowCallbackHarmsOnlyItsCaller) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  CallOptions throwing;
  throwing.on_path = [](size_t, const CheckResult&) { throw std::runtime_error("the caller's bug"); };
  const auto r = client.Check(SegmentRequest(Segments(scene, 5, 22), {}, scene->id()), throwing);
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_EQ(r.paths.size(), 5u);
  // A slow callback on one call does not hold back another call of the same client.
  CallOptions slow;
  slow.on_path = [](size_t, const CheckResult&) { std::this_thread::sleep_for(100ms); };
  auto slow_call = client.CheckAsync(SegmentRequest(Segments(scene, 20, 23), {}, scene->id()), slow);
  const auto t0 = std::chrono::steady_clock::now();
  const auto quick = client.Check(SegmentRequest(Segments(scene, 2, 24), {}, scene->id()));
  EXPECT_EQ(quick.error, ErrorCode::kOk);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  EXPECT_EQ(slow_call.result.get().paths.size(), 20u);
}

TEST(ClientTest, NoServerIsAClearError) {
  ClientOptions o;
  o.dds.domain = test::PrivateDomain();
  o.connect_timeout = std::chrono::milliseconds(500);
  try {
    Client client(o);
    ADD_FAILURE() << "connected to nothing";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnavailable);
    EXPECT_NE(std::string(e.what()).find("no adccd server"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adcc
