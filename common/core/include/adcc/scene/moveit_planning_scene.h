// MoveIt's planning scenes read as MoveIt and MotionBenchMaker write them: a
// moveit_msgs/PlanningScene in YAML (docs/moveit.md lists every field and what adcc does with
// it). Together with the robot's URDF + SRDF and a planning group it becomes a
// SceneDescription: the group's joints are the configuration, the other joints stay at the
// robot state's values, attached objects move with their link, the world's collision objects
// are fixed obstacles and the allowed collision matrix removes pairs.
//
// What adcc cannot honour is an error naming the file and field, never skipped: an octomap, a
// plane, link padding or scaling, a diff scene, an object placed relative to a robot link.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/geometry/triangle_mesh.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/planning_group.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

/// A moveit_msgs/CollisionObject: its boxes, spheres and cylinders as exact shapes, its meshes
/// and cones merged into one mesh (cones tessellated circumscribed, geometry/shapes.h), both in
/// the object's frame, and the object's pose in the frame it was given in (header.frame_id).
struct MoveItCollisionObject {
  std::string id;
  std::string frame_id;  ///< "" = the planning frame
  TriangleMesh mesh;                   ///< meshes and cones (tessellated), in the object frame O
  std::vector<PrimitiveShape> shapes;  ///< boxes, spheres and cylinders, exact, in O
  Pose X_FO = Pose::Identity();
};

/// A moveit_msgs/AttachedCollisionObject: an object carried by a robot link.
struct MoveItAttachedObject {
  std::string link_name;
  std::vector<std::string> touch_links;  ///< links it may touch (its own link always may)
  MoveItCollisionObject object;          ///< X_FO: in the link's frame when frame_id is the link or ""
};

/// A moveit_msgs/RobotState.
struct MoveItRobotState {
  std::vector<std::pair<std::string, double>> joint_positions;  ///< joint_state, in file order
  std::optional<Pose> root_pose;  ///< multi_dof_joint_state's one transform (the virtual joint)
  std::vector<MoveItAttachedObject> attached;
};

struct MoveItPlanningScene {
  std::string source;  ///< the file, for messages
  std::string name;
  MoveItRobotState robot_state;
  std::vector<MoveItCollisionObject> world;  ///< world.collision_objects
  std::vector<std::string> planning_frames;   ///< fixed_frame_transforms' child frames (all at the origin)
  /// allowed_collision_matrix: every pair of entry names and whether it may collide (true: the
  /// pair is not checked); default_entry_names / values as (name, allowed).
  std::vector<std::tuple<std::string, std::string, bool>> allowed_pairs;
  std::vector<std::pair<std::string, bool>> allowed_default;
};

/// Reads a PlanningScene YAML file. Throws SceneFileError naming the file and the field
/// (`world.collision_objects[3].primitives[0].dimensions`) for malformed or unsupported input.
MoveItPlanningScene LoadMoveItPlanningScene(const std::string& path, const LoadOptions& options = {});

/// A robot as MoveIt loads it: URDF, SRDF (disabled pairs and groups).
struct MoveItRobot {
  RobotDescription robot;  ///< with the SRDF's disabled pairs
  std::vector<PlanningGroup> groups;
  std::string urdf, srdf;  ///< the files, for messages and uploads
};
MoveItRobot LoadMoveItRobot(const std::string& urdf, const std::string& srdf, const LoadOptions& options = {});

/// The scene adcc checks for `group` of `robot` in `scene`: joints outside the group fixed at
/// their values (`start` overrides the scene's robot state, as a request's start_state does
/// in MoveIt), attached objects as links of their own on a fixed joint (so touch_links can be
/// excluded by name), collision objects as fixed obstacles named by id, allowed pairs
/// excluded. Throws InputError naming `scene.source` (or `start_source`) and the field for a
/// joint the URDF lacks, an unknown frame or link, a value outside its limits.
SceneDescription MakeMoveItScene(const MoveItRobot& robot, const std::string& group, const MoveItPlanningScene& scene,
                                 const MoveItRobotState* start = nullptr, const std::string& start_source = "",
                                 const LoadOptions& options = {});

/// The obstacles of a planning scene's world in the world frame (one per collision object,
/// named by id): what a world update replaces (scene/world_update.h).
std::vector<ObstacleDescription> MoveItWorldObstacles(const MoveItPlanningScene& scene, const RobotDescription& robot,
                                                      bool exact_primitives = true);

}  // namespace adcc
