// adcc.EditableScene's C++ side (world.cc binds it; remote.cc sends its world to a daemon).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

#include "adcc/scene/editable_scene.h"
#include "scene_handle.h"

namespace adcc::python {

struct PyEditableScene {
  std::unique_ptr<EditableScene> editable;

  /// The robot in the current world (compiled without the GIL).
  std::shared_ptr<SceneHandle> Scene();
  void Add(const std::string& name, TriangleMesh mesh, const std::optional<Eigen::Matrix4d>& pose);
  void AddShape(const std::string& name, const PrimitiveShape& shape, const std::optional<Eigen::Matrix4d>& pose);
};

}  // namespace adcc::python
