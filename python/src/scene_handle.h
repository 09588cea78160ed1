// adcc.Scene's C++ side: the compiled scene and what Python asks of it often (names, limits),
// plus the argument it was loaded from, so that Client.upload_scene(scene) uploads the same.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adcc/base/logger.h"
#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/load_options.h"

#ifndef ADCC_SHARED_DIR
#define ADCC_SHARED_DIR ""
#endif

namespace adcc::python {

/// The CLI's defaults: warnings to stderr, $ADCC_SHARED_MODELS else the build's shared models
/// folder, ROS_PACKAGE_PATH searched last. `models_dir` given (even "") overrides the folder.
inline LoadOptions DefaultLoadOptions(const std::optional<std::string>& models_dir,
                                      const std::vector<std::string>& package_paths) {
  static const StderrLogger logger(LogLevel::kWarn);
  LoadOptions o;
  o.logger = &logger;
  o.models_dir = models_dir ? *models_dir : ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
  o.package_paths = package_paths;
  o.fallback_package_paths = PackagePathsFromEnvironment();
  return o;
}

struct SceneHandle {
  std::shared_ptr<const CompiledScene> scene;
  std::string arg, srdf;  ///< what it was loaded from ("" for a blob)
  LoadOptions load;
  std::vector<std::string> joint_names, object_names;
  VecX lower, upper;
  std::vector<bool> continuous;

  void Index() {
    joint_names.clear();
    object_names.clear();
    continuous.clear();
    const size_t dof = scene->dof();
    lower.resize(static_cast<Eigen::Index>(dof));
    upper.resize(static_cast<Eigen::Index>(dof));
    for (size_t i = 0; i < dof; ++i) {
      const auto& d = scene->dofs()[i];
      joint_names.emplace_back(scene->dof_name(i));
      lower[static_cast<Eigen::Index>(i)] = d.lower;
      upper[static_cast<Eigen::Index>(i)] = d.upper;
      continuous.push_back(d.continuous != 0);
    }
    for (size_t i = 0; i < scene->objects().size(); ++i) object_names.emplace_back(scene->object_name(i));
  }
};

}  // namespace adcc::python
