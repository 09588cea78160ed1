// A path's clearance profile: at evenly spaced configurations along it, a certified lower
// bound on the smallest distance between any candidate pair (APPROX-DIST's lower bound,
// within 20 % of the exact distance, METHOD.md 4), for plots and reports.
#pragma once

#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

struct ClearanceSample {
  double s = 0;         ///< arc length along the path (c-space) at the sample
  double segment = 0;   ///< the same place in segment units (2.5 = half way along segment 2)
  double lower_bound = 0;  ///< certified: no pair is closer at this configuration
  int a = -1, b = -1;   ///< the pair that attains it (object indices)
};

/// `samples` configurations (>= 2) spread over the path by length. Throws ConfigurationError
/// naming the waypoint for a malformed one.
std::vector<ClearanceSample> ClearanceProfile(const CompiledScene& scene, const std::vector<Config>& path,
                                              int samples = 400);

}  // namespace adcc
