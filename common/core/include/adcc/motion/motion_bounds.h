// Motion bounds (Section IV): lambda, an upper bound on the length of the curve traced by any
// point of an object while the configuration moves along a segment (Lemma 2), from the alpha
// factors that the scene compiler stored as motion terms (COMPUTE-SPHERE, Fig. 7-8).
#pragma once

#include <cstdint>
#include <span>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

/// Lemma 2: lambda = sum_k alpha_k * travel_k over the joints between `object` and the frame
/// `measured_in` (only joints strictly below it count: motion relative to that frame, the
/// same-chain / common-ancestor form). `travel[k]` bounds the integral of |dq_k/dt| over the
/// segment: |q_b,k - q_a,k| for a straight segment, anything larger for a curved one (the
/// hook for non-linear segments). Returns 0 for objects that do not move in that frame.
double Lambda(const CompiledScene& scene, uint32_t object, int32_t measured_in, const double* travel) noexcept;

/// Lemma 2 for the part of `object` inside its RSS node `node` (Section VI's lambda_c):
/// the same terms with the node's own factors, never looser than Lambda().
double NodeLambda(const CompiledScene& scene, uint32_t object, uint32_t node, int32_t measured_in,
                  const double* travel) noexcept;

/// The distance of `object`'s enclosing sphere (its farthest point) to the axis of each of its
/// motion terms at the frame poses `X_WF`, rounded up; 0 for prismatic terms. LocalLambda's
/// per-configuration input, `out[m]` for motion term m of the object.
void AxisDistances(const CompiledScene& scene, uint32_t object, std::span<const Pose> X_WF, double* out) noexcept;

/// Lemma 2 with factors taken at a configuration instead of over every configuration
/// (METHOD.md 8, "tighter motion bounds"), for a sub-segment that starts or ends there;
/// `axis_distance` is AxisDistances() at that end and the sub-segment's travel is
/// `scale * travel[k]`.
///
/// Each factor bounds the distance of the object's points to joint k's axis anywhere on the
/// sub-segment: that distance changes only by the motion relative to frame k (the axis is
/// fixed there), i.e. by the terms below k, so it is at most the distance at this end plus the
/// lambda accumulated over the deeper terms. Every factor is the smaller of that and the global
/// alpha, so the result is never above Lambda(). `slack` covers the gap between the
/// configuration the poses were computed at and the exact one (the rounding allowance of
/// segment_bounds.h).
double LocalLambda(const CompiledScene& scene, uint32_t object, int32_t measured_in, const double* axis_distance,
                   const double* travel, double scale, double slack) noexcept;

/// lambda_a + lambda_b for a candidate pair, measured in the pair's common frame.
inline double PairLambda(const CompiledScene& scene, const flat::PairRecord& pair, const double* travel) noexcept {
  return Lambda(scene, pair.a, pair.common_frame, travel) + Lambda(scene, pair.b, pair.common_frame, travel);
}

/// |q_b - q_a| per dof: the travel of a straight segment.
inline void StraightTravel(const Config& q_a, const Config& q_b, double* travel) noexcept {
  for (Eigen::Index k = 0; k < q_a.size(); ++k) travel[k] = std::abs(q_b[k] - q_a[k]);
}

/// Inequality (1), evaluated so that rounding can only make it fail (more conservative):
/// lambda is rounded up and the eta sum rounded down by a relative 1e-12, far more than the
/// few ulps of error in either sum. True means "the pair cannot collide on this segment".
inline bool CertifiedSeparated(double lambda_sum, double eta_1, double eta_2) noexcept {
  return lambda_sum * (1.0 + 1e-12) < (eta_1 + eta_2) * (1.0 - 1e-12);
}

}  // namespace adcc
