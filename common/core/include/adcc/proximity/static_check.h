// Static collision check at one configuration: OBB-tree traversal over the candidate pairs,
// FCL's triangle-triangle test at the leaves (the COLL-CHECKER of Table I, and the midpoint
// test of FIXED-RES-BISECTION).
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "adcc/base/check_stats.h"
#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

/// Do objects a and b overlap, given X_AB (pose of b's frame in a's)? Counts BV and triangle
/// tests. Allocation-free after the stack has grown once.
bool ObbCollide(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB,
                CheckStats& counters, std::vector<std::pair<int32_t, int32_t>>& stack) noexcept;

struct StaticCheckResult {
  bool collides = false;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;  ///< colliding object pairs
  CheckStats stats;
};

/// Tests every candidate pair at q (validated; throws ConfigurationError). With
/// `all_pairs = false` it stops at the first colliding pair.
StaticCheckResult StaticCheck(const CompiledScene& scene, const Config& q, bool all_pairs = true);

/// The first contact of q(t) = q_a + t (q_b - q_a) by static checks alone (no bound is used, so
/// tests and benchmarks can judge the checkers by it): the first of `samples` uniform samples of
/// t in (0, 1] that collides, then bisection against the free sample before it. Returns
/// [lo, hi] with q(lo) free, q(hi) colliding and hi - lo <= tol, or nullopt when no sample
/// collides (a contact thinner than the sampling is missed: this is a sampler, not a certificate).
std::optional<std::pair<double, double>> BracketFirstContact(const CompiledScene& scene, const Config& q_a,
                                                             const Config& q_b, int samples, double tol);

}  // namespace adcc
