// A robot whose world is edited between checks, as a MoveIt planning scene is: objects added,
// moved and removed by name, or the whole world replaced. The robot is compiled once; each
// scene() after an edit is CompileWorld's (world_compiler.h): a new blob with a new id, so a
// checker's cached partial queues of the old world are never consulted for the new one.
//
//   adcc::EditableScene cell(std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(robot_only)));
//   cell.Add({.name = "box", .mesh = adcc::MakeBox({0.2, 0.2, 0.2}), .X_WO = pose});
//   adcc::DynamicChecker checker(cell.scene());
//   cell.Move("box", other_pose);          // the next scene() is compiled anew
//
// Not thread-safe: one thread edits; the scenes it hands out are immutable and may be shared.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/world_compiler.h"

namespace adcc {

class EditableScene {
 public:
  /// `robot`: a compiled scene without fixed obstacles (CompileWorld's requirement).
  explicit EditableScene(std::shared_ptr<const CompiledScene> robot, WorldCompileOptions options = {});

  /// Adds an obstacle; InputError when its name is taken (by an obstacle or a robot object) or it
  /// has no triangles.
  void Add(ObstacleDescription obstacle);
  /// Moves obstacle `name` to pose X_WO; InputError naming it when there is none.
  void Move(const std::string& name, const Pose& X_WO);
  /// Removes obstacle `name`; InputError naming it when there is none.
  void Remove(const std::string& name);
  /// Replaces the whole world (obstacles and their disabled pairs).
  void Replace(WorldDescription world);
  /// Never check the pair (object names; ACM "allowed" entries).
  void Disable(const std::string& a, const std::string& b);

  const WorldDescription& world() const { return world_; }
  const std::shared_ptr<const CompiledScene>& robot() const { return robot_; }
  /// The scene of the robot in the current world, compiled at the first call after an edit.
  std::shared_ptr<const CompiledScene> scene();

 private:
  size_t IndexOf(const std::string& name) const;

  std::shared_ptr<const CompiledScene> robot_;
  WorldCompileOptions options_;
  WorldDescription world_;
  std::shared_ptr<const CompiledScene> scene_;  ///< null after an edit
};

}  // namespace adcc
