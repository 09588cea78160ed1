#include "adcc/scene/editable_scene.h"

#include <algorithm>

#include "adcc/base/errors.h"
#include "scene/detail/scene_build.h"

namespace adcc {

EditableScene::EditableScene(std::shared_ptr<const CompiledScene> robot, WorldCompileOptions options)
    : robot_(std::move(robot)), options_(options) {
  if (!robot_ || !robot_->valid()) throw InputError("EditableScene", "robot", "no compiled robot");
  world_.name = std::string(robot_->name());
  world_.source = std::string(robot_->source());
  scene(); // a robot with fixed obstacles is refused here, not at the first check
}

size_t EditableScene::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < world_.obstacles.size(); ++i)
    if (world_.obstacles[i].name == name) return i;
  throw InputError(world_.source, "obstacle '" + name + "'", "no such obstacle in the world");
}

void EditableScene::Add(ObstacleDescription obstacle) {
  if (obstacle.mesh.empty() && obstacle.shapes.empty())
    throw InputError(world_.source, "obstacle '" + obstacle.name + "'", "obstacle has no triangles or shapes");
  internal::ValidateObstacleShapes(obstacle, world_.source);
  for (const ObstacleDescription& o : world_.obstacles)
    if (o.name == obstacle.name) throw InputError(world_.source, "obstacle '" + obstacle.name + "'", "duplicate object name");
  if (robot_->find_object(obstacle.name) >= 0)
    throw InputError(world_.source, "obstacle '" + obstacle.name + "'", "the name of a robot object");
  world_.obstacles.push_back(std::move(obstacle));
  scene_.reset();
}

void EditableScene::Move(const std::string& name, const Pose& X_WO) {
  world_.obstacles[IndexOf(name)].X_WO = X_WO;
  scene_.reset();
}

void EditableScene::Remove(const std::string& name) {
  world_.obstacles.erase(world_.obstacles.begin() + long(IndexOf(name)));
  auto& d = world_.disabled_pairs;
  d.erase(std::remove_if(d.begin(), d.end(), [&](const auto& p) { return p.first == name || p.second == name; }),
          d.end());
  scene_.reset();
}

void EditableScene::Replace(WorldDescription world) {
  if (world.name.empty()) world.name = world_.name;
  if (world.source.empty()) world.source = world_.source;
  world_ = std::move(world);
  scene_.reset();
}

void EditableScene::Disable(const std::string& a, const std::string& b) {
  world_.disabled_pairs.emplace_back(a, b);
  scene_.reset();
}

std::shared_ptr<const CompiledScene> EditableScene::scene() {
  if (!scene_) scene_ = std::make_shared<const CompiledScene>(CompileWorld(*robot_, world_, options_));
  return scene_;
}

}  // namespace adcc
