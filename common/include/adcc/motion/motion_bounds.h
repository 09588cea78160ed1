// Motion bounds (Section IV): lambda, an upper bound on the length of the curve traced by any
// point of an object while the configuration moves along a segment (Lemma 2), from the alpha
// factors that the scene compiler stored as motion terms (COMPUTE-SPHERE, Fig. 7-8).
#pragma once

#include <cstdint>

#include "adcc/core/types.h"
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
