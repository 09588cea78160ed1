// Grazing contacts, the soundness half of bench/checker/grazing.cc: on seeded colliding segments
// with free endpoints, the first contact t* is bracketed by static checks to 1e-12 in t, and the
// segment q_a -> q(t* + d) that ends just past it must never be called free, by the adaptive or
// the refined checker, at epsilon 0 and for d down to 1e-7. Undecided (a budget ran out) is not
// free, so it passes; only a wrong "free" fails.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

// The checkers' interpolation (dynamic_checker.cc): linear in c-space.
Config At(const Config& q_a, const Config& q_b, double t) { return q_a + t * (q_b - q_a); }

class Grazing : public ::testing::TestWithParam<std::string> {};

TEST_P(Grazing, PastContactNeverFree) {
  auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(GetParam(), test::SharedModelsOptions())));
  const DynamicChecker checker(scene);
  SegmentSamplerOptions so;
  so.seed = 11;
  so.kind = SegmentKind::kColliding;
  so.max_attempts = 4000;
  const auto segments = SampleSegments(checker, size_t(3 * test::SampleScale()), so);
  ASSERT_FALSE(segments.empty()) << "no colliding segment sampled in " << GetParam();
  size_t checked = 0;
  for (const auto& [q_a, q_b] : segments) {
    const auto contact = BracketFirstContact(*scene, q_a, q_b, 2000, 1e-12);
    if (!contact) continue;  // a contact between samples
    const auto [lo, hi] = *contact;
    for (const double d : {1e-3, 1e-5, 1e-7}) {
      const Config q_past = At(q_a, q_b, std::min(1.0, hi + d));
      for (const CheckMethod method : {CheckMethod::kAdaptive, CheckMethod::kRefined}) {
        CheckOptions o;
        o.method = method;
        o.epsilon = 0;
        o.use_cache = false;
        o.free_prefix = false;
        o.max_seconds = 2;
        o.max_bv_tests = 0;
        CheckerWorkspace ws;
        const CheckResult r = checker.CheckSegment(q_a, q_past, o, ws);
        EXPECT_NE(r.verdict, Verdict::kFree)
            << GetParam() << ": a segment ending " << d << " past its first contact (t* in [" << lo << ", " << hi
            << "]) called free by " << CheckMethodName(method);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0u) << "no first contact found in " << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Builtins, Grazing, ::testing::Values("fig1a", "fig11a"));

}  // namespace
}  // namespace adcc
