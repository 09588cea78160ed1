#include "adcc/motion/motion_bounds.h"

namespace adcc {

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
  return lambda;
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
  return lambda;
}

}  // namespace adcc
