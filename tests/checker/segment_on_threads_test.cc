// One segment's queue split over threads (DynamicChecker::CheckSegmentOnThreads): the same
// verdicts as the single-threaded checker, witnesses that really collide, clean fallbacks.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_sampler.h"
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
            EXPECT_EQ(rn.free_prefix, 0.0);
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
  const auto scene = Compile(MakeBuiltinScene("fig12c"));
  DynamicChecker checker(scene);
  std::vector<CheckerWorkspace> two(2);
  SegmentSamplerOptions so;
  so.seed = 5;
  so.kind = SegmentKind::kFree;
  const auto segs = SampleSegments(checker, 1, so);
  ASSERT_EQ(segs.size(), 1u);
  std::atomic<bool> cancel{true};
  CheckControl control;
  control.cancel = &cancel;
  const CheckResult r = checker.CheckSegmentOnThreads(segs[0].first, segs[0].second, CheckOptions{}, two, 0, control);
  // Cancelled before it could finish (or finished in the first 64 steps): never a wrong verdict.
  if (r.verdict != Verdict::kFree) {
    EXPECT_EQ(r.verdict, Verdict::kUndecided);
    EXPECT_EQ(r.error, ErrorCode::kCancelled);
  }
}

}  // namespace
}  // namespace adcc
