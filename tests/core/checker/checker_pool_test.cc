// The shared worker pool: one on_done per job whatever happens, fairness across lanes,
// cancel and deadlines, scene mismatches, throwing callbacks.
#include "adcc/checker/checker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <future>
#include <mutex>
#include <vector>

#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

std::shared_ptr<const CompiledScene> DemoScene() {
  static const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo")));
  return scene;
}

CheckRequest RandomRequest(size_t n, uint64_t seed, CheckOptions o = {}) {
  SegmentSamplerOptions so;
  so.seed = seed;
  o.use_cache = false;
  return SegmentRequest(SampleSegments(DynamicChecker(DemoScene()), n, so), o, DemoScene()->id());
}

TEST(CheckerPool, MatchesTheSingleThreadedChecker) {
  const CheckRequest request = RandomRequest(24, 5);
  CheckerPool pool({.threads = 2});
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

TEST(CheckerPool, CancelAndDeadlineStopALongQueryInsideTheChecker) {
  // A near-grazing contact (gap 1e-9) at epsilon 0 with no work or time budget runs until
  // stopped: cancel and deadline must reach inside the path queue, not only between items.
  SceneDescription d;
  d.robots.push_back({test::MakePlanarArm(1, 1.0, 0.1), Pose::Identity(), false});
  const double R = std::hypot(1.0, 0.05);
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(1.0 / 3.0 + std::atan2(0.05, 1.0), Vec3::UnitZ()).toRotationMatrix();
  X.translation() = X.linear() * Vec3(R + 1e-9 + 0.5, 0, 0);
  d.obstacles.push_back({"slab", MakeBox(Vec3(1.0, 2.0, 0.5)), X});
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(d));
  CheckOptions o;
  o.epsilon = 0.0;
  o.max_bv_tests = 0;
  o.max_seconds = 0;
  o.use_cache = false;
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
