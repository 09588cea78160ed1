#include "adcc/motion/motion_bounds.h"

#include <algorithm>
#include <cmath>

#include "adcc/scene/joint_type.h"

namespace adcc {
namespace {
// Mutation check of the tests (issue 19, tests/oracle/mutation_check.cmake): a build configured
// with -DADCC_MUTATION=lambda_half defines ADCC_MUTATION_LAMBDA_HALF for this file only and
// halves every motion bound, which the independent oracle must catch. 1.0 in every other build;
// there is no run-time switch.
#ifdef ADCC_MUTATION_LAMBDA_HALF
constexpr double kMutationScale = 0.5;
#else
constexpr double kMutationScale = 1.0;
#endif
}  // namespace

double Lambda(const CompiledScene& scene, uint32_t object, int32_t measured_in, const double* travel) noexcept {
  const flat::ObjectRecord& o = scene.objects()[object];
  const int32_t depth = scene.frames()[measured_in].depth;
  double lambda = 0.0;
  // Terms run from the object's own frame towards the base, depths decreasing: stop at the
  // frame motion is measured in (Lemma 2's same-chain form, generalised to common ancestors).
  for (const flat::MotionTerm& t : scene.motion_terms(o)) {
    if (t.depth <= depth) break;
    lambda += t.alpha * travel[t.dof];
  }
  return kMutationScale * lambda;
}

double NodeLambda(const CompiledScene& scene, uint32_t object, uint32_t node, int32_t measured_in,
                  const double* travel) noexcept {
  const flat::ObjectRecord& o = scene.objects()[object];
  const int32_t depth = scene.frames()[measured_in].depth;
  const auto terms = scene.motion_terms(o);
  const auto alphas = scene.node_alphas(o, node);
  double lambda = 0.0;
  for (size_t m = 0; m < terms.size(); ++m) {
    if (terms[m].depth <= depth) break;
    lambda += alphas[m] * travel[terms[m].dof];
  }
  return kMutationScale * lambda;
}

void AxisDistances(const CompiledScene& scene, uint32_t object, std::span<const Pose> X_WF, double* out) noexcept {
  const flat::ObjectRecord& o = scene.objects()[object];
  const Vec3 c = X_WF[o.frame] * AsVec3(o.sphere_center);
  size_t m = 0;
  for (const flat::MotionTerm& t : scene.motion_terms(o)) {
    double r = 0.0;
    const auto type = static_cast<JointType>(t.joint_type);
    if (type == JointType::kRevolute || type == JointType::kContinuous) {
      const Pose& X = X_WF[t.frame];
      const Vec3 a = X.linear() * AsVec3(scene.frames()[t.frame].axis);
      const Vec3 d = c - X.translation();
      // Rounded up by far more than the few ulps of error in the poses and this arithmetic.
      r = ((d - a * a.dot(d)).norm() + o.sphere_radius) * (1.0 + 1e-9) + 1e-12;
    }
    out[m++] = r;
  }
}

double LocalLambda(const CompiledScene& scene, uint32_t object, int32_t measured_in, const double* axis_distance,
                   const double* travel, double scale, double slack) noexcept {
  const flat::ObjectRecord& o = scene.objects()[object];
  const int32_t depth = scene.frames()[measured_in].depth;
  const auto terms = scene.motion_terms(o);
  double lambda = 0.0;  // motion relative to the current term's frame: the deeper terms' sum
  for (size_t m = 0; m < terms.size(); ++m) {
    const flat::MotionTerm& t = terms[m];
    if (t.depth <= depth) break;
    double alpha = t.alpha;  // prismatic: |multiplier|, exact
    if (axis_distance[m] > 0.0) {
      const double r = (axis_distance[m] + lambda + slack) * (1.0 + 1e-12);
      alpha = std::min(alpha, r * std::abs(scene.frames()[t.frame].multiplier));
    }
    lambda += alpha * travel[t.dof] * scale;
  }
  return kMutationScale * lambda;
}

}  // namespace adcc
