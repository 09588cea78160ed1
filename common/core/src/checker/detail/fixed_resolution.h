// FIXED-RES-BISECTION, the baseline of Section V (from the SBL paper): bisect breadth-first
// (longest sub-segments first) until a midpoint collides or every sub-segment is shorter than
// delta in c-space, testing all candidate pairs with the OBB collision query. Can miss
// collisions between samples.
#pragma once

#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/checker/dynamic_checker.h"

namespace adcc::internal {

CheckResult FixedResolutionPath(const CompiledScene& scene, const std::vector<Config>& waypoints,
                                const CheckOptions& options, const CheckControl& control, CheckerWorkspace& ws);

}  // namespace adcc::internal
