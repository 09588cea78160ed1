// Per-segment motion bounds shared by the adaptive and refined checkers.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::internal {

/// Lemma 2 for every candidate pair over the straight segment q_a -> q_b, plus twice the
/// motion that the rounding of computed configurations can hide: each computed q(t) is
/// within 4 ulps of |q_a| + |q_b| per joint of the exact one, and the covered path detours
/// through both, so (t2 - t1) * lambda stays an upper bound for the exact sub-segment.
inline std::vector<double> SegmentPairLambdas(const CompiledScene& scene, const Config& q_a, const Config& q_b) {
  const size_t n = scene.dof();
  std::vector<double> travel(n), rounding(n);
  StraightTravel(q_a, q_b, travel.data());
  for (size_t k = 0; k < n; ++k)
    rounding[k] = 4 * std::numeric_limits<double>::epsilon() * (std::abs(q_a[k]) + std::abs(q_b[k]));
  std::vector<double> out(scene.pairs().size());
  for (size_t p = 0; p < out.size(); ++p)
    out[p] = PairLambda(scene, scene.pairs()[p], travel.data()) + 2 * PairLambda(scene, scene.pairs()[p], rounding.data());
  return out;
}

/// The clearance guarantee (METHOD.md 8): objects grown by mu / 2 each, i.e. a distance bound
/// computed with threshold epsilon + mu, minus mu. 0 means "collides, or closer than allowed".
inline double ClearanceEta(double d, double mu) { return d > mu ? d - mu : 0.0; }

/// eta of candidate pair `p` at the frame poses X (GREEDY-DIST with threshold epsilon +
/// clearance, then ClearanceEta), counting the work into `stats`.
inline double PairEta(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
                      DistanceWorkspace& ws, CheckStats& stats) {
  const flat::PairRecord& pr = scene.pairs()[p];
  const Pose X_AB = X[scene.objects()[pr.a].frame].inverse() * X[scene.objects()[pr.b].frame];
  QueryCounters c;
  const double d = GreedyDistance(scene, pr.a, pr.b, X_AB, o.epsilon + o.clearance, c, ws);
  stats.bv_tests += c.bv_tests;
  stats.tri_tests += c.tri_tests;
  ++stats.distance_queries;
  return ClearanceEta(d, o.clearance);
}

}  // namespace adcc::internal
