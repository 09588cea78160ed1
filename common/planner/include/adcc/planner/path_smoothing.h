// Shortcut smoothing and the random walk of collision-free steps (METHOD.md 6, "Random walk
// and smoothing (V-E)", Table VII), over the planner seam.
//
// Smoothing, N times: pick a point p at random along the path (by length); let a and b be the
// midpoints along the path between its first configuration and p, and between p and its last;
// if the straight segment a -> b passes the checker, it replaces the path between them;
// otherwise a and b move to the midpoints between themselves and p, and the attempt recurses.
// A shortcut is never longer than the section it replaces (triangle inequality), so the path
// never gets longer, and every shortcut is checked together with the pieces of the two cut
// segments that stay (the cut points are rounded points of certified segments, and with a
// clearance threshold a piece can fail where its segment passed): with a certifying method
// every segment of the smoothed path is certified as it stands (and the whole is checked once
// more at the end).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/planner/path_checker.h"
#include "adcc/planner/plan_types.h"

namespace adcc {

struct SmoothingOptions {
  CheckOptions check;
  uint64_t seed = 1;
  int iterations = 100;  ///< N of Table VII
  /// An attempt gives up once a and b are closer together along the path than this fraction
  /// of the path's length.
  double min_span_fraction = 1e-3;
  bool certify_result = true;  ///< check the whole smoothed path once more at the end
};

struct SmoothingResult {
  PlanStatus status = PlanStatus::kSolved;  ///< kSolved: all N iterations ran
  std::string message;
  std::vector<Config> path;  ///< the smoothed path (the input, if nothing could be shortened)
  double initial_length = 0, final_length = 0;
  uint64_t shortcuts = 0;  ///< shortcuts accepted
  PlanProgress progress;   ///< iterations, candidates (= shortcut segments checked), seconds
  CheckStats check_stats;
};

/// Smooths `path` (>= 2 waypoints, all within the checker's space). A time limit or cancel
/// stops early with the path smoothed so far (status says which).
SmoothingResult ShortcutSmoothing(PathChecker& checker, const std::vector<Config>& path,
                                  const SmoothingOptions& options, const PlanControl& control = {});

struct RandomWalkOptions {
  CheckOptions check;
  uint64_t seed = 1;
  /// A step moves each of its joints by up to this fraction of the joint's range (uniform).
  double step = 0.02;
  /// Which joints a step may move: a step picks one group uniformly at random (e.g. one robot
  /// of a multi-robot scene: Table VII's nine linkages, one at a time). Empty: one group of
  /// every joint. Indices are configuration entries; a group must be non-empty.
  std::vector<std::vector<size_t>> joint_groups;
  /// How many joints of the picked group a step moves, chosen uniformly without replacement;
  /// the others keep their values. 0 (or more than the group has): all of them. A step that
  /// moves 180 joints at once is almost never free in a lattice; one that moves a few is.
  size_t joints_per_step = 0;
  uint64_t max_steps = 100000;  ///< attempted steps
  /// Optional potential: a step that raises it by dU is tried only with probability
  /// exp(-dU / temperature) (it is not checked otherwise), which steers the walk down.
  std::function<double(const Config&)> potential;
  double temperature = 1e-3;
  /// Optional goal: the walk ends (kSolved) at the first accepted configuration it holds for.
  std::function<bool(const Config&)> done;
};

struct RandomWalkResult {
  PlanStatus status = PlanStatus::kIterationLimit;
  std::string message;
  std::vector<Config> path;   ///< the accepted configurations, from the start
  uint64_t segments_tested = 0;  ///< Table VII's "#segments": attempted steps sent to the checker
  PlanProgress progress;
  CheckStats check_stats;
};

/// A random walk of collision-free steps from `start` (which must be free).
RandomWalkResult RandomWalk(PathChecker& checker, const Config& start, const RandomWalkOptions& options,
                            const PlanControl& control = {});

}  // namespace adcc
