// The shared worker pool: one on_done per job whatever happens, fairness across lanes,
// cancel and deadlines, scene mismatches, throwing callbacks.
#include "adcc/checker/checker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <future>
#include <mutex>
#include <vector>

#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/scene_compiler.h"
#include "fcl_reference.h"
#include "test_util.h"

namespace adcc {
namespace {

std::shared_ptr<const CompiledScene> DemoScene() {
  static const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo")));
  return scene;
}

// Epsilon 0 and no work or time budget: a grazing segment runs until it is stopped.
CheckOptions EndlessOptions() {
  CheckOptions o;
  o.epsilon = 0.0;
  o.max_bv_tests = 0;
  o.max_seconds = 0;
  o.use_cache = false;
  return o;
}

CheckRequest RandomRequest(size_t n, uint64_t seed, CheckOptions o = {}) {
  SegmentSamplerOptions so;
  so.seed = seed;
  o.use_cache = false;
  return SegmentRequest(SampleSegments(DynamicChecker(DemoScene()), n, so), o, DemoScene()->id());
}

TEST(CheckerPool, MatchesTheSingleThreadedChecker) {
  const CheckRequest request = RandomRequest(24, 5);
  // No splits: a shared segment pops other entries (the same verdict, other work counts).
  CheckerPool pool({.threads = 2, .split_after = std::chrono::nanoseconds(-1)});
  const auto results = pool.Check(DemoScene(), request);
  ASSERT_EQ(results.size(), request.paths.size());
  DynamicChecker checker(DemoScene());
  CheckerWorkspace ws;
  for (size_t i = 0; i < results.size(); ++i) {
    const CheckResult ref = checker.CheckPath(request.paths[i], request.options, ws);
    EXPECT_EQ(results[i].verdict, ref.verdict) << i;
    EXPECT_EQ(results[i].stats.bv_tests, ref.stats.bv_tests) << i;
  }
}

TEST(CheckerPool, OneSegmentIsNotStuckBehindAnotherLanesBatch) {
  CheckerPool pool({.threads = 1});
  const CheckRequest big = RandomRequest(150, 11);
  const CheckRequest small = RandomRequest(1, 12);
  std::mutex m;
  std::vector<int> order;  // lane of every finished path, in completion order
  std::promise<void> big_done, small_done, probe_queued;
  std::shared_future<void> queued = probe_queued.get_future().share();
  pool.Submit(
      DemoScene(), big, {.lane = 1},
      [&](size_t, const CheckResult&) {
        size_t n;
        {
          std::lock_guard<std::mutex> lock(m);
          order.push_back(1);
          n = order.size();
        }
        // The worker holds here (outside the pool's lock) until the probe is queued, so the
        // test does not depend on how fast the batch runs or how busy the machine is.
        if (n == 3) queued.wait();
      },
      [&](std::vector<CheckResult>) { big_done.set_value(); });
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (order.size() >= 3) break;
    }
    std::this_thread::yield();
  }
  pool.Submit(
      DemoScene(), small, {.lane = 2},
      [&](size_t, const CheckResult&) {
        std::lock_guard<std::mutex> lock(m);
        order.push_back(2);
      },
      [&](std::vector<CheckResult>) { small_done.set_value(); });
  probe_queued.set_value();
  small_done.get_future().wait();
  big_done.get_future().wait();
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(order.size(), 151u);
  size_t probe_at = 0;
  for (size_t i = 0; i < order.size(); ++i)
    if (order[i] == 2) probe_at = i;
  // Round-robin: lane 1 was back in the ring before the probe's lane joined it, so exactly one
  // more of its items runs first: 3 finished, 1 more, then the probe.
  EXPECT_EQ(probe_at, 4u) << "probe finished after " << probe_at << " of " << order.size();
}

TEST(CheckerPool, CancelAnswersTheRestOnce) {
  CheckerPool pool({.threads = 1});
  const CheckRequest request = RandomRequest(60, 21);
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  std::atomic<int> done_calls{0}, path_calls{0};
  std::promise<std::vector<CheckResult>> done;
  pool.Submit(
      DemoScene(), request, {.lane = 0, .cancel = cancel},
      [&](size_t, const CheckResult&) {
        if (++path_calls == 2) cancel->store(true);
      },
      [&](std::vector<CheckResult> r) {
        ++done_calls;
        done.set_value(std::move(r));
      });
  const auto results = done.get_future().get();
  ASSERT_EQ(results.size(), 60u);
  EXPECT_EQ(done_calls.load(), 1);
  EXPECT_EQ(path_calls.load(), 60);
  size_t cancelled = 0;
  for (const auto& r : results)
    if (r.error == ErrorCode::kCancelled) {
      ++cancelled;
      EXPECT_EQ(r.verdict, Verdict::kUndecided);
    }
  EXPECT_GE(cancelled, 50u);
}

TEST(CheckerPool, PastDeadlineIsUndecidedNeverFree) {
  CheckerPool pool({.threads = 2});
  JobControl c;
  c.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const auto results = pool.Check(DemoScene(), RandomRequest(10, 31), c);
  ASSERT_EQ(results.size(), 10u);
  for (const auto& r : results) {
    EXPECT_EQ(r.verdict, Verdict::kUndecided);
    EXPECT_EQ(r.error, ErrorCode::kDeadlineExceeded);
  }
}

// A result nobody filled in reads undecided, never free; every checker that decides a path
// says so in both fields (verdict and kOk), on every method and on one thread or several.
TEST(CheckerPool, OnlyACheckerMakesAResultFree) {
  const CheckResult blank;
  EXPECT_EQ(blank.verdict, Verdict::kUndecided);
  EXPECT_EQ(blank.error, ErrorCode::kInternal);
  EXPECT_EQ(blank.free_prefix, 0.0);
  DynamicChecker checker(DemoScene());
  CheckerWorkspace ws;
  std::vector<CheckerWorkspace> four(4);
  size_t verdicts[4] = {0, 0, 0, 0};
  for (CheckMethod method : {CheckMethod::kAdaptive, CheckMethod::kRefined, CheckMethod::kFixed}) {
    CheckOptions o;
    o.method = method;
    o.use_cache = false;
    const CheckRequest request = RandomRequest(40, 77, o);
    std::vector<CheckResult> all = CheckerPool({.threads = 2}).Check(DemoScene(), request);
    ASSERT_EQ(all.size(), request.paths.size());
    for (const auto& path : request.paths) all.push_back(checker.CheckPath(path, o, ws));
    for (const auto& path : request.paths) all.push_back(checker.CheckSegmentOnThreads(path[0], path[1], o, four, 8));
    // A path of several segments (the path driver), and one invalid path.
    all.push_back(checker.CheckPath({request.paths[0][0], request.paths[1][1], request.paths[2][1]}, o, ws));
    all.push_back(checker.CheckPath({request.paths[0][0]}, o, ws));
    for (const CheckResult& r : all) {
      ++verdicts[static_cast<int>(r.verdict)];
      const bool decided = r.verdict == Verdict::kFree || r.verdict == Verdict::kColliding;
      EXPECT_EQ(r.error == ErrorCode::kOk, decided) << VerdictName(r.verdict) << " " << ErrorCodeName(r.error);
      EXPECT_EQ(r.witness.has_value(), r.verdict == Verdict::kColliding);
    }
  }
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kFree)], 0u);
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kColliding)], 0u);
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kInvalid)], 0u);
}

// Long segments shared with idle workers (issue 32): every segment is sent alone, so the other
// workers are idle and each segment splits as soon as it may (split_after 0). The verdicts are
// the one-worker pool's; a colliding answer found on a shared segment names a real contact, and
// its free prefix is free where an independent check (FCL) samples it.
TEST(CheckerPool, SameVerdictsWhateverTheWorkerCount) {
  int free = 0, colliding = 0;
  uint64_t lent = 0;
  for (const char* name : {"demo", "fig11a", "fig12c"}) {
    SCOPED_TRACE(name);
    const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name)));
    const DynamicChecker checker(scene);
    test::FclReference ref(*scene);
    auto collides_at = [&](const Config& q) {
      ref.SetConfig(q);
      for (const auto& pr : scene->pairs())
        if (ref.Collide(pr.a, pr.b)) return true;
      return false;
    };
    SegmentSamplerOptions so;
    so.seed = 404;
    so.reach = 0.6;
    const auto segments = SampleSegments(checker, 10 * test::SampleScale(), so);
    for (CheckMethod method : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
      CheckOptions o;
      o.method = method;
      o.use_cache = false;
      std::vector<CheckResult> one;
      {
        CheckerPool pool({.threads = 1});
        for (const auto& [q_a, q_b] : segments) one.push_back(pool.Check(scene, SegmentRequest({{q_a, q_b}}, o))[0]);
      }
      for (int threads : {2, 3}) {
        CheckerPool pool({.threads = threads, .split_after = std::chrono::nanoseconds(0), .split_parts = 256});
        for (size_t i = 0; i < segments.size(); ++i) {
          const auto& [q_a, q_b] = segments[i];
          const CheckResult r = pool.Check(scene, SegmentRequest({{q_a, q_b}}, o))[0];
          ASSERT_EQ(r.verdict, one[i].verdict) << CheckMethodName(method) << " segment " << i << " " << threads;
          if (r.verdict == Verdict::kFree) {
            EXPECT_EQ(r.free_prefix, 1.0);
            continue;
          }
          ASSERT_TRUE(r.witness.has_value());
          ref.SetConfig(r.witness->q);
          const bool contact = ref.Collide(r.witness->a, r.witness->b);
          EXPECT_LE(contact ? 0.0 : ref.Distance(r.witness->a, r.witness->b), o.epsilon + 1e-9);
          EXPECT_LE(r.free_prefix, r.witness->t);
          Config q;
          for (int k = 0; k <= 16; ++k) {
            CheckerWorkspace::Interpolate(q_a, q_b, r.free_prefix * k / 16.0, q);
            EXPECT_FALSE(collides_at(q)) << "free prefix " << r.free_prefix << " collides at " << k << "/16";
          }
        }
        lent += pool.stats().tasks_lent;
      }
      for (const CheckResult& r : one) {
        free += r.verdict == Verdict::kFree;
        colliding += r.verdict == Verdict::kColliding;
      }
    }
  }
  EXPECT_GT(free, 10);
  EXPECT_GT(colliding, 5);
  EXPECT_GT(lent, 20u);  // the segments were shared, not merely run alone
}

// A shared segment stopped by its budget is merged back into one queue (pieces' entries and
// tree arenas) and cached; the next query resumes it to the verdict a fresh check gives.
TEST(CheckerPool, SharedSegmentResumesFromTheCache) {
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("fig11c")));
  const DynamicChecker checker(scene);
  // Colliding segments that take a while to decide: a resumed queue that lost entries of a
  // piece would call some of them free.
  SegmentSamplerOptions so;
  so.seed = 808;
  so.reach = 1.0;
  so.kind = SegmentKind::kColliding;
  auto segments = SampleSegments(checker, 16, so);
  so.kind = SegmentKind::kFree;
  for (const auto& s : SampleSegments(checker, 4, so)) segments.push_back(s);
  int resumed = 0, resumed_colliding = 0;
  for (CheckMethod method : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
    auto cache = std::make_shared<QueueCache>();
    CheckerPool pool(
        {.threads = 2, .cache = cache, .split_after = std::chrono::nanoseconds(0), .split_parts = 256});
    CheckOptions o;
    o.method = method;
    CheckerWorkspace ws;
    for (const auto& [q_a, q_b] : segments) {
      CheckOptions fresh = o;
      fresh.use_cache = false;
      const CheckResult ref = checker.CheckSegment(q_a, q_b, fresh, ws);
      if (ref.verdict == Verdict::kUndecided || ref.stats.queue_pops < 150) continue;  // splits after 64 pops
      CheckOptions cut = o;
      cut.max_bv_tests = std::max<uint64_t>(50, ref.stats.bv_tests / 4);
      const CheckResult first = pool.Check(scene, SegmentRequest({{q_a, q_b}}, cut))[0];
      const CheckResult again = pool.Check(scene, SegmentRequest({{q_a, q_b}}, o))[0];
      EXPECT_EQ(again.verdict, ref.verdict) << CheckMethodName(method);
      if (first.verdict == Verdict::kUndecided) {
        EXPECT_EQ(again.stats.cache_hits, 1u);
        ++resumed;
        resumed_colliding += ref.verdict == Verdict::kColliding;
      }
    }
    EXPECT_GT(pool.stats().tasks_lent, 0u);
  }
  EXPECT_GT(resumed, 6);
  EXPECT_GT(resumed_colliding, 3);
}

// Help never keeps a queued item waiting: while both workers share a segment that does not
// end (two grazes 1e-11 from contact at epsilon 0, one in each part once it is cut, and no
// budget), a one-segment job of another lane is still served, by the helper handing its piece
// back. Without that, the job would wait for the 30 s deadline of the shared segment (and fail
// the 20 s wait below).
TEST(CheckerPool, AQueuedItemGoesBeforeHelp) {
  const auto scene =
      std::make_shared<const CompiledScene>(CompileScene(test::MakeGrazingSlabs({1.0 / 4.0, 3.0 / 4.0}, 1e-11)));
  const CheckOptions o = EndlessOptions();
  Config q_a(1), q_b(1);
  q_a << 0.0;
  q_b << 1.0;
  CheckerPool pool({.threads = 2, .split_after = std::chrono::nanoseconds(0)});
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  std::promise<CheckResult> long_done;
  pool.Submit(scene, CheckRequest{scene->id(), {{q_a, q_b}}, o},
              {.lane = 1, .cancel = cancel, .deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30)},
              nullptr, [&](std::vector<CheckResult> v) { long_done.set_value(v.at(0)); });
  for (int i = 0; i < 1000 && pool.stats().tasks_lent == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(pool.stats().tasks_lent, 0u) << "the endless segment was never shared";
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // both workers on it
  std::promise<CheckResult> short_done;
  pool.Submit(DemoScene(), RandomRequest(1, 12), {.lane = 2}, nullptr,
              [&](std::vector<CheckResult> v) { short_done.set_value(v.at(0)); });
  auto short_future = short_done.get_future();
  const bool served = short_future.wait_for(std::chrono::seconds(20)) == std::future_status::ready;
  cancel->store(true);
  const CheckResult r = long_done.get_future().get();
  ASSERT_TRUE(served) << "a queued item waited behind a shared segment";
  EXPECT_NE(short_future.get().verdict, Verdict::kUndecided);
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.error, ErrorCode::kCancelled) << r.message;
}

TEST(CheckerPool, CancelAndDeadlineStopALongQueryInsideTheChecker) {
  // A near-grazing contact (gap 1e-9) at epsilon 0 with no work or time budget runs until
  // stopped: cancel and deadline must reach inside the path queue, not only between items.
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(test::MakeGrazingSlabs({1.0 / 3.0}, 1e-9)));
  const CheckOptions o = EndlessOptions();
  Config q_a(1), q_b(1);
  q_a << 0.0;
  q_b << 1.0;
  CheckRequest request{scene->id(), {{q_a, q_b}}, o};
  CheckerPool pool({.threads = 1});
  JobControl deadline;
  deadline.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  const auto r = pool.Check(scene, request, deadline).at(0);
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.error, ErrorCode::kDeadlineExceeded) << r.message;
  EXPECT_LT(r.stats.time_ns, 5'000'000'000u);

  auto cancel = std::make_shared<std::atomic<bool>>(false);
  std::promise<CheckResult> done;
  pool.Submit(scene, request, {.cancel = cancel}, nullptr,
              [&](std::vector<CheckResult> v) { done.set_value(v.at(0)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  cancel->store(true);
  const CheckResult c = done.get_future().get();
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(c.error, ErrorCode::kCancelled) << c.message;
}

TEST(CheckerPool, WrongSceneAndNullSceneAreErrors) {
  CheckerPool pool({.threads = 1});
  CheckRequest request = RandomRequest(3, 51);
  request.scene.bytes[0] ^= 1;
  const auto wrong = pool.Check(DemoScene(), request);
  ASSERT_EQ(wrong.size(), 3u);
  for (const auto& r : wrong) {
    EXPECT_EQ(r.verdict, Verdict::kInvalid);
    EXPECT_EQ(r.error, ErrorCode::kUnknownScene);
  }
  const auto unknown = pool.Check(nullptr, RandomRequest(2, 52));
  ASSERT_EQ(unknown.size(), 2u);
  for (const auto& r : unknown) EXPECT_EQ(r.error, ErrorCode::kUnknownScene);
  EXPECT_TRUE(pool.Check(DemoScene(), CheckRequest{}).empty());
}

TEST(CheckerPool, ThrowingCallbackDoesNotKillAWorker) {
  CheckerPool pool({.threads = 1});
  std::promise<void> done;
  pool.Submit(
      DemoScene(), RandomRequest(4, 61), {}, [](size_t, const CheckResult&) { throw std::runtime_error("x"); },
      [&](std::vector<CheckResult>) { done.set_value(); });
  done.get_future().wait();
  EXPECT_EQ(pool.Check(DemoScene(), RandomRequest(4, 62)).size(), 4u);
}

TEST(CheckerPool, ShutdownAnswersQueuedJobs) {
  std::atomic<int> done_calls{0};
  std::atomic<size_t> cancelled{0};
  // The first job's callback holds the only worker for 300 ms, so the pool is destroyed with the
  // other four still queued however fast the checks are and however the threads are scheduled
  // (it used to race: on a loaded machine the worker could finish every job first).
  std::atomic<bool> release{false};
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    release = true;
  });
  {
    CheckerPool pool({.threads = 1});
    for (int k = 0; k < 5; ++k)
      pool.Submit(DemoScene(), RandomRequest(30, 70 + k), {.lane = uint64_t(k)}, nullptr,
                  [&, k](std::vector<CheckResult> r) {
                    while (k == 0 && !release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
                    ++done_calls;
                    for (const auto& x : r) cancelled += x.error == ErrorCode::kCancelled ? 1 : 0;
                  });
  }
  releaser.join();
  EXPECT_EQ(done_calls.load(), 5);
  EXPECT_GT(cancelled.load(), 0u);
}

}  // namespace
}  // namespace adcc
