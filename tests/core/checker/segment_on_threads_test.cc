// One segment's queue split over threads (DynamicChecker::CheckSegmentOnThreads): the same
// verdicts as the single-threaded checker, witnesses that really collide, clean fallbacks.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "fcl_reference.h"
#include "test_util.h"

namespace adcc {
namespace {

std::shared_ptr<const CompiledScene> Compile(const SceneDescription& d) {
  return std::make_shared<const CompiledScene>(CompileScene(d));
}

TEST(SegmentOnThreads, SameVerdictsAsOneThread) {
  int free = 0, colliding = 0;
  for (const char* name : {"demo", "fig11a", "fig12c", "fig11c"}) {
    SCOPED_TRACE(name);
    const auto scene = Compile(MakeBuiltinScene(name));
    DynamicChecker checker(scene);
    test::FclReference ref(*scene);
    CheckerWorkspace one;
    std::vector<CheckerWorkspace> two(2), three(3);
    SegmentSamplerOptions so;
    so.seed = 91;
    so.reach = 0.5;
    for (CheckMethod method : {CheckMethod::kRefined, CheckMethod::kAdaptive}) {
      CheckOptions o;
      o.method = method;
      o.use_cache = false;
      o.max_seconds = 20;
      for (const auto& [q_a, q_b] : SampleSegments(checker, 12 * test::SampleScale(), so)) {
        const CheckResult r1 = checker.CheckSegment(q_a, q_b, o, one);
        for (auto* ws : {&two, &three}) {
          const int parts = ws->size() == 2 ? 0 : 4;  // default (8), and fewer parts than 4 x threads
          const CheckResult rn = checker.CheckSegmentOnThreads(q_a, q_b, o, *ws, parts);
          ASSERT_NE(rn.verdict, Verdict::kInvalid) << rn.message;
          if (r1.verdict == Verdict::kUndecided || rn.verdict == Verdict::kUndecided) continue;
          ASSERT_EQ(rn.verdict, r1.verdict) << CheckMethodName(method);
          if (rn.verdict == Verdict::kColliding) {
            // The witness is a real contact (or closer than epsilon), wherever it was found.
            ASSERT_TRUE(rn.witness.has_value());
            ref.SetConfig(rn.witness->q);
            const bool contact = ref.Collide(rn.witness->a, rn.witness->b);
            EXPECT_LE(contact ? 0.0 : ref.Distance(rn.witness->a, rn.witness->b), o.epsilon + 1e-9);
            EXPECT_LE(rn.free_prefix, rn.witness->t);  // CheckSegment's free prefix, of the merged queue
          } else {
            EXPECT_EQ(rn.free_prefix, 1.0);
          }
        }
        free += r1.verdict == Verdict::kFree;
        colliding += r1.verdict == Verdict::kColliding;
      }
    }
  }
  EXPECT_GT(free, 10);
  EXPECT_GT(colliding, 5);
}

TEST(SegmentOnThreads, FallsBackAndRejectsBadInput) {
  const auto scene = Compile(MakeBuiltinScene("demo"));
  DynamicChecker checker(scene);
  std::vector<CheckerWorkspace> two(2);
  const Config q = Config::Zero(static_cast<Eigen::Index>(scene->dof()));
  Config bad = q;
  bad[0] = std::nan("");
  const CheckResult r = checker.CheckSegmentOnThreads(q, bad, CheckOptions{}, two);
  EXPECT_EQ(r.verdict, Verdict::kInvalid);
  EXPECT_NE(r.message.find("q_b"), std::string::npos) << r.message;
  CheckOptions fixed;
  fixed.method = CheckMethod::kFixed;
  Config q_b = q;
  q_b[0] = 0.1;
  EXPECT_EQ(checker.CheckSegmentOnThreads(q, q_b, fixed, two).verdict,
            checker.CheckSegment(q, q_b, fixed, two[0]).verdict);
  // One workspace: the single-threaded checker.
  EXPECT_EQ(checker.CheckSegmentOnThreads(q, q_b, CheckOptions{}, std::span(two).first(1)).verdict,
            checker.CheckSegment(q, q_b, CheckOptions{}, two[0]).verdict);
}

TEST(SegmentOnThreads, CancelStopsEveryPart) {
  // A segment that cannot finish: a tangential graze 1e-9 from contact at epsilon 0 with no
  // work or time budget (the queue never empties). Only the cancel can end it; a deadline
  // 20 s away is the backstop, so a checker that ignores cancel fails (kDeadlineExceeded)
  // instead of hanging.
  const auto scene = Compile(test::MakeGrazingSlabs({1.0 / 3.0}, 1e-9));
  DynamicChecker checker(scene);
  std::vector<CheckerWorkspace> two(2);
  Config q_a(1), q_b(1);
  q_a << 0.0;
  q_b << 1.0;
  CheckOptions o;
  o.epsilon = 0.0;
  o.max_bv_tests = 0;
  o.max_seconds = 0;
  o.use_cache = false;
  std::atomic<bool> cancel{true};
  CheckControl control;
  control.cancel = &cancel;
  control.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  const CheckResult r = checker.CheckSegmentOnThreads(q_a, q_b, o, two, 0, control);
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.error, ErrorCode::kCancelled) << r.message;
}

}  // namespace
}  // namespace adcc
