// What every planner of planner/ takes and returns: a time budget, cancel, a progress
// callback, and a result that says why there is no path when there is none.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "adcc/base/check_stats.h"
#include "adcc/base/types.h"

namespace adcc {

enum class PlanStatus : int32_t {
  kSolved = 0,         ///< `path` joins start and goal and every segment passed the checker
  kTimeLimit = 1,      ///< the time budget ran out first
  kCancelled = 2,      ///< the caller's cancel flag was raised
  kIterationLimit = 3, ///< the iteration / milestone budget ran out first
  kInvalidQuery = 4,   ///< start or goal malformed, out of the limits, or in collision (message says which)
  kCheckerFailed = 5,  ///< the path checker could not answer (e.g. no server); message has its reason
};
const char* PlanStatusName(PlanStatus s);

/// Counters of a run, reported live (progress callback) and in the result.
struct PlanProgress {
  uint64_t iterations = 0;         ///< expansions (SBL), attempted steps (random walk), shortcuts tried (smoothing)
  uint64_t milestones = 0;         ///< configurations in the roadmap (both trees)
  uint64_t configs_checked = 0;    ///< milestone candidates checked
  uint64_t candidates = 0;         ///< candidate paths (or shortcuts) sent to the checker
  uint64_t segments_checked = 0;   ///< segments in those candidates that were not yet known free
  uint64_t segments_rejected = 0;  ///< segments found colliding (or left undecided by a budget) and removed
  double seconds = 0;
};

/// Run-time controls shared by the planners.
struct PlanControl {
  double max_seconds = 60.0;  ///< wall-clock budget of the run; 0 = none
  const std::atomic<bool>* cancel = nullptr;
  /// Called on the planner's thread about every `progress_period_s` (and once at the end).
  std::function<void(const PlanProgress&)> on_progress;
  double progress_period_s = 1.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeLimit;
  std::string message;       ///< why not solved, in words
  std::vector<Config> path;  ///< waypoints from start to goal (kSolved only)
  /// True when the checker's method certifies (adaptive / refined): every segment of `path`
  /// is then collision-free at clearance epsilon + clearance; false for FIXED-RES (sampled).
  bool certified = false;
  PlanProgress progress;
  CheckStats check_stats;  ///< summed over every check the run asked for
};

/// Length of a path in c-space (sum of the Euclidean norms of its segments).
double PathLength(const std::vector<Config>& path);

}  // namespace adcc
