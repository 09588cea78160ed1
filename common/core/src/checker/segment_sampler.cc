#include "adcc/checker/segment_sampler.h"

#include <random>

#include "adcc/base/errors.h"
#include "adcc/proximity/static_check.h"

namespace adcc {

std::vector<std::pair<Config, Config>> SampleSegments(const DynamicChecker& checker, size_t n,
                                                      const SegmentSamplerOptions& o, SegmentSamplerStats* stats) {
  SegmentSamplerStats local;
  SegmentSamplerStats& st = stats != nullptr ? *stats : local;
  st = {};
  const CompiledScene& s = checker.scene();
  std::mt19937_64 rng(o.seed);
  auto uniform = [&] {
    Config q(s.dof());
    for (size_t i = 0; i < s.dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(s.dofs()[i].lower, s.dofs()[i].upper)(rng);
    return q;
  };
  CheckerWorkspace ws;
  CheckOptions classify;
  classify.epsilon = 0.0;
  classify.use_cache = false;
  classify.free_prefix = false;
  // Near-grazing candidates can take long to classify; they are rejected as undecided.
  classify.max_seconds = 1.0;
  classify.max_bv_tests = 2'000'000;
  std::vector<std::pair<Config, Config>> out;
  const size_t attempts = o.max_attempts ? o.max_attempts : 1000 * std::max<size_t>(1, n);
  for (size_t k = 0; k < attempts && out.size() < n; ++k) {
    ++st.attempts;
    const Config q_a = uniform();
    const double f = std::uniform_real_distribution<double>(0.0, o.reach)(rng);
    const Config q_b = q_a + f * (uniform() - q_a);
    if (o.free_endpoints && (StaticCheck(s, q_a, false).collides || StaticCheck(s, q_b, false).collides)) {
      ++st.rejected_endpoints;
      continue;
    }
    if (o.kind != SegmentKind::kAny) {
      const Verdict v = checker.CheckSegment(q_a, q_b, classify, ws).verdict;
      if (v == Verdict::kUndecided) {
        ++st.rejected_undecided;
        continue;
      }
      if (v != (o.kind == SegmentKind::kFree ? Verdict::kFree : Verdict::kColliding)) {
        ++st.rejected_kind;
        continue;
      }
    }
    out.emplace_back(q_a, q_b);
  }
  if (out.size() < n)
    throw InputError(std::string(s.name()), "--random",
                     "found only " + std::to_string(out.size()) + " of " + std::to_string(n) +
                         " segments of the requested kind in " + std::to_string(attempts) + " attempts");
  return out;
}

}  // namespace adcc
