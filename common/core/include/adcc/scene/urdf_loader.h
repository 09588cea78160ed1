// Robots from URDF (urdfdom) and collision exclusions from SRDF.
#pragma once

#include <string>
#include <vector>

#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

/// Where `package://NAME/rest` and relative mesh paths are looked up. Relative paths are
/// tried against the URDF's own folder first, then against each package path;
/// `package://NAME/...` against each `package_paths` entry P as P/NAME/... and P/..., then the
/// URDF folder and its parents (a package whose folder is the URDF's ancestor), then each
/// LoadOptions::fallback_package_paths entry. The library does not read ROS_PACKAGE_PATH; an
/// application passes PackagePathsFromEnvironment() as fallback_package_paths. (The
/// MeshSearchPath overloads are LoadOptions with only package_paths set.)
struct MeshSearchPath {
  std::vector<std::string> package_paths;
};

/// Loads a URDF file: revolute, continuous, prismatic and fixed joints, limits, axes,
/// origins, every collision element of a link merged into one mesh in the link frame
/// (primitives tessellated circumscribed, meshes with their scale). Mimic joints are
/// followed. Planar and floating joints, a missing mesh or a malformed file throw
/// RobotModelError / MeshError naming the file and element.
/// Names (robot, links, joints) are made valid UTF-8 (invalid bytes become U+FFFD).
RobotDescription LoadUrdfFile(const std::string& path, const MeshSearchPath& search = {});
/// Same, reading the URDF and its meshes through options.files (the disk when null) and
/// sending urdfdom's warnings to options.logger.
RobotDescription LoadUrdfFile(const std::string& path, const LoadOptions& options);
/// Same, from a string; `source` names it in messages and `base_dir` resolves relative paths.
RobotDescription LoadUrdfString(const std::string& xml, const std::string& source,
                                const std::string& base_dir, const MeshSearchPath& search = {});
RobotDescription LoadUrdfString(const std::string& xml, const std::string& source, const std::string& base_dir,
                                const LoadOptions& options);

/// Reads SRDF `<disable_collisions link1= link2=/>` into robot.disabled_pairs. Pairs naming
/// links the robot lacks are skipped with one warning to options.logger (reduced models); a
/// malformed file throws RobotModelError.
void ApplySrdfFile(const std::string& path, RobotDescription& robot, const LoadOptions& options = {});

}  // namespace adcc
