// REFINED-ADAPTIVE-BISECTION (Section VI, Fig. 15, 16): queue entries are BV pairs, not
// object pairs, so a test resumes below the roots where the last one stopped, and only the
// BV pairs that fail inequality (1) are bisected.
#pragma once

#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/checker/dynamic_checker.h"

namespace adcc::internal {

CheckResult RefinedPath(const CompiledScene& scene, const std::vector<Config>& waypoints, const CheckOptions& options,
                        const CheckControl& control, CheckerWorkspace& ws);

}  // namespace adcc::internal
