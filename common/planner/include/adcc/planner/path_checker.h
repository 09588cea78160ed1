// The one seam between planners and checking (PLANNING.md): a planner asks a PathChecker
// whether paths are certified free, and never owns a checker of its own. Two implementations
// answer alike: LocalPathChecker (this library, in process) and RemotePathChecker (adcc::client,
// against adccd over DDS). The core never includes DDS, so planners in common/ run either way.
//
//   LocalPathChecker checker(scene);                       // or RemotePathChecker(client, remote)
//   std::vector<CheckResult> r = checker.Check({{q_a, q_b, q_c}}, options);   // one path
//   bool free = checker.IsFree(q, options);                                    // a milestone
//
// A PathChecker is used by one planner thread at a time (it may own a workspace); make one per
// planner thread. Results come back in request order, one per path, exactly as CheckResult
// says: kFree is a certificate for kAdaptive / kRefined, never for kFixed (a sampler).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/base/types.h"
#include "adcc/scene/scene_id.h"

namespace adcc {

class CompiledScene;

/// What a planner knows of the scene it plans in: the configuration layout and its box.
/// Several robots share one composite configuration (all robots' joints in scene order).
struct PlanningSpace {
  SceneId scene;
  std::string name;
  std::vector<std::string> joint_names;  ///< configuration order
  VecX lower, upper;                     ///< sampling box (continuous joints: one turn, -pi..pi)
  std::vector<bool> continuous;          ///< per dof: no limits (the box above is for sampling only)
  std::vector<std::string> object_names; ///< witnesses name objects by index into these
  size_t dof() const { return joint_names.size(); }

  /// From a compiled scene (dof records in configuration order).
  static PlanningSpace FromScene(const CompiledScene& scene);
  /// Throws InputError naming `what` and the index when q has the wrong length, a non-finite
  /// value, or a value outside the limits of a bounded joint.
  void Validate(const Config& q, const std::string& what) const;
};

/// How one call runs. Paths left undecided by a stop come back kUndecided with the reason.
struct PathCheckControl {
  const std::atomic<bool>* cancel = nullptr;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// The first path found colliding stops the paths not yet decided (kCancelled): a roadmap's
  /// batch of lazy edges needs only one rejection to re-plan.
  bool stop_at_first_collision = false;
  /// Each path's result as soon as it is decided (on the calling thread or a worker; must
  /// not call back into the checker).
  std::function<void(size_t path, const CheckResult& result)> on_path;
};

class PathChecker {
 public:
  virtual ~PathChecker() = default;

  virtual const PlanningSpace& space() const = 0;

  /// Checks each path (>= 2 waypoints; a segment is a path of two) under `options`; one
  /// result per path, in order. Bad input is a kInvalid result naming the path and waypoint,
  /// never a throw; a lost server is kUndecided / kUnavailable.
  virtual std::vector<CheckResult> Check(const std::vector<std::vector<Config>>& paths, const CheckOptions& options,
                                         const PathCheckControl& control = {}) = 0;

  /// Milestone validity: each configuration is certified at clearance epsilon + clearance
  /// under `options` (a zero-length segment, so it means what an edge's endpoint means).
  /// The default sends degenerate segments through Check without the cache.
  virtual std::vector<CheckResult> CheckConfigs(const std::vector<Config>& configs, const CheckOptions& options,
                                                const PathCheckControl& control = {});

  /// Convenience forms.
  CheckResult CheckPath(const std::vector<Config>& waypoints, const CheckOptions& options,
                        const PathCheckControl& control = {});
  bool IsFree(const Config& q, const CheckOptions& options);
};

}  // namespace adcc
