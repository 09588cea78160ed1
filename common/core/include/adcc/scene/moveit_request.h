// MoveIt's motion plan requests read as written: a moveit_msgs/MotionPlanRequest in YAML with a
// group, a start state and goal joint constraints (docs/moveit.md). Position, orientation and
// visibility constraints, path and trajectory constraints are errors naming the field: adcc
// plans in joint space to one joint goal.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/moveit_planning_scene.h"

namespace adcc {

struct MoveItRequest {
  std::string source;  ///< the file, for messages
  std::string group_name;
  std::string planner_id;  ///< as written (adcc plans with its own planners)
  MoveItRobotState start_state;
  /// goal_constraints[0].joint_constraints: (joint, position), in file order. MoveIt accepts
  /// any goal within the tolerances; adcc plans to the position itself, which lies within them.
  std::vector<std::pair<std::string, double>> goal;
  double allowed_planning_time = 0.0;  ///< seconds; 0 when absent
};

/// Reads a MotionPlanRequest YAML file; SceneFileError names the file and field.
MoveItRequest LoadMoveItRequest(const std::string& path, const LoadOptions& options = {});

/// The configuration of `scene` (compiled from MakeMoveItScene for the request's group) that
/// `positions` name: every dof of the scene must be named (ConfigurationError naming `source`
/// and `field` otherwise, or for a value outside its limits); names that are not dofs of the
/// scene (joints outside the group) are left to MakeMoveItScene, which checked them.
Config MoveItConfig(const CompiledScene& scene, const std::vector<std::pair<std::string, double>>& positions,
                    const std::string& source, const std::string& field);

/// The start configuration of a request: the request's start_state where it names the group's
/// joints, else the scene's robot state, else MoveIt's default position.
Config MoveItStart(const CompiledScene& scene, const MoveItRobot& robot, const MoveItPlanningScene& planning_scene,
                   const MoveItRequest& request);

}  // namespace adcc
