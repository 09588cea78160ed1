// What every scene loader takes besides the path: where files come from, where diagnostics go,
// where shared robot models and ROS packages are. No loader reads environment variables or
// writes to stderr; an application fills these in once (see ModelsDirFromEnvironment).
#pragma once

#include <string>
#include <vector>

namespace adcc {

class FileSource;  // adcc/scene/file_source.h
class Logger;      // adcc/base/logger.h

struct LoadOptions {
  /// Where every file is read; nullptr = the disk (a DiskFileSource). Must outlive the call.
  const FileSource* files = nullptr;
  /// Warnings (an SRDF naming unknown links, urdfdom's warnings); nullptr = silent.
  const Logger* logger = nullptr;
  /// Folder of the shared robot models the builtin scenes use when present (e.g.
  /// `abb_irb2400/robot.urdf` for builtin:fig11a); "" = the procedural fallbacks.
  std::string models_dir;
  /// `package://NAME/rest` roots, searched first (as P/NAME/rest, then P/rest).
  std::vector<std::string> package_paths;
  /// Roots searched last, after the URDF's own ancestors (the CLI puts ROS_PACKAGE_PATH here).
  std::vector<std::string> fallback_package_paths;
  /// Obstacles' boxes, spheres, cylinders and capsules stay exact shapes in the compiled scene
  /// (issue 32); false tessellates them, circumscribed (geometry/shapes.h), as adcc did before.
  /// Robot links and attached objects are triangles either way.
  bool exact_primitives = true;
};

/// For applications: the ADCC_SHARED_MODELS environment variable when set and non-empty, else
/// `fallback`; "" when that folder does not exist. The library never calls it itself.
std::string ModelsDirFromEnvironment(const std::string& fallback);

/// For applications: the entries of the ROS_PACKAGE_PATH environment variable (':'-separated),
/// meant for LoadOptions::fallback_package_paths.
std::vector<std::string> PackagePathsFromEnvironment();

}  // namespace adcc
