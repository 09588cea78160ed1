// Seeded random configurations and segments within a scene's joint limits.
#pragma once

#include <random>

#include "adcc/scene/compiled_scene.h"

namespace adcc::test {

inline Config RandomConfig(const CompiledScene& s, std::mt19937& rng) {
  Config q(s.dof());
  for (size_t i = 0; i < s.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(s.dofs()[i].lower, s.dofs()[i].upper)(rng);
  return q;
}

/// A config at most `step` (per joint, uniform) away from q, clamped to the limits.
inline Config NearbyConfig(const CompiledScene& s, const Config& q, double step, std::mt19937& rng) {
  Config r = q;
  for (size_t i = 0; i < s.dof(); ++i)
    r[i] = std::clamp(q[i] + std::uniform_real_distribution<double>(-step, step)(rng), s.dofs()[i].lower,
                      s.dofs()[i].upper);
  return r;
}

}  // namespace adcc::test
