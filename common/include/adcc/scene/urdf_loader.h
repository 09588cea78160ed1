// Robots from URDF (urdfdom) and collision exclusions from SRDF.
#pragma once

#include <string>
#include <vector>

#include "adcc/scene/scene_description.h"

namespace adcc {

/// Where `package://NAME/rest` and relative mesh paths are looked up. Relative paths are
/// tried against the URDF's own folder first; `package://NAME/...` against each
/// `package_paths` entry P as P/NAME/... and P/..., then the URDF folder and its parents
/// (a package whose folder is the URDF's ancestor). ROS_PACKAGE_PATH entries are appended.
struct MeshSearchPath {
  std::vector<std::string> package_paths;
};

/// Loads a URDF file: revolute, continuous, prismatic and fixed joints, limits, axes,
/// origins, every collision element of a link merged into one mesh in the link frame
/// (primitives tessellated circumscribed, meshes with their scale). Mimic joints are
/// followed. Planar and floating joints, a missing mesh or a malformed file throw
/// RobotModelError / MeshError naming the file and element.
RobotDescription LoadUrdfFile(const std::string& path, const MeshSearchPath& search = {});
/// Same, from a string; `source` names it in messages and `base_dir` resolves relative paths.
RobotDescription LoadUrdfString(const std::string& xml, const std::string& source,
                                const std::string& base_dir, const MeshSearchPath& search = {});

/// Reads SRDF `<disable_collisions link1= link2=/>` into robot.disabled_pairs. Pairs naming
/// links the robot lacks are skipped with a warning on stderr (reduced models); a malformed
/// file throws RobotModelError.
void ApplySrdfFile(const std::string& path, RobotDescription& robot);

}  // namespace adcc
