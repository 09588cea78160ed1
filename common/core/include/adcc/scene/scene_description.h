// The description layer: what a scene is made of, before compilation. Owning, convenient
// containers; loaders (URDF, scene files, builtin generators) produce it, the scene compiler
// turns it into the flat CompiledScene the checkers query.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/geometry/primitive_shape.h"
#include "adcc/geometry/triangle_mesh.h"
#include "adcc/scene/joint_type.h"

namespace adcc {

/// A joint that copies another: value = multiplier * value(joint) + offset (URDF <mimic>).
struct MimicDescription {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct JointDescription {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link;
  std::string child_link;
  Pose X_PJ = Pose::Identity();  ///< joint frame in the parent link frame (URDF <origin>)
  Vec3 axis = Vec3::UnitZ();     ///< unit axis in the joint frame
  double lower = 0.0;            ///< limits; radians or length units
  double upper = 0.0;
  std::optional<MimicDescription> mimic;
};

struct LinkDescription {
  std::string name;
  TriangleMesh collision;  ///< all collision elements of the link, merged, in the link frame
};

/// A kinematic tree: a robot, or a moving obstacle driven by its own joints.
struct RobotDescription {
  std::string name;
  std::string source;  ///< file it came from (for messages), or "builtin:..."
  std::string root_link;
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;  ///< in file order; configuration order follows it
  /// Link pairs never tested (SRDF <disable_collisions>), by link name.
  std::vector<std::pair<std::string, std::string>> disabled_pairs;
};

struct RobotInstance {
  RobotDescription robot;
  Pose X_WB = Pose::Identity();  ///< pose of the root link in the world
  bool moving_obstacle = false;  ///< a driven obstacle rather than a robot (same mechanics)
};

/// A fixed obstacle: triangles, or solid primitives kept exact (or both, and then the compiler
/// tessellates the primitives into the mesh: a compiled object holds one kind).
struct ObstacleDescription {
  std::string name;
  TriangleMesh mesh;  ///< in the obstacle frame O
  Pose X_WO = Pose::Identity();
  std::vector<PrimitiveShape> shapes;  ///< in the obstacle frame O
};

struct SceneDescription {
  std::string name;
  std::string source;  ///< scene file, URDF file or "builtin:NAME"
  std::vector<RobotInstance> robots;
  std::vector<ObstacleDescription> obstacles;
  /// Exclude pairs of links joined directly by a joint (MoveIt's "Adjacent"), default on.
  bool exclude_adjacent = true;
  /// Extra excluded pairs by *object* name (after prefixing), e.g. from a scene file.
  std::vector<std::pair<std::string, std::string>> disabled_pairs;
  /// Reference length (Table II's L_ref) used to scale default epsilon and delta; 0 = unknown.
  double reference_length = 0.0;
};

}  // namespace adcc
