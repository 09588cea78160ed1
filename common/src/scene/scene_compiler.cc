// CompileScene: runs the compiler's stages in order (internal/scene_build.h).
#include "adcc/scene/scene_compiler.h"

#include <set>
#include <string>
#include <vector>

#include "adcc/core/errors.h"
#include "internal/scene_build.h"

namespace adcc {

CompiledScene CompileScene(const SceneDescription& scene, const CompileOptions& options) {
  internal::SceneBuild b;

  // Stage 1: kinematics. Robot names prefix their links when there is more than one robot.
  internal::AddWorldFrame(b);
  const bool prefixed = scene.robots.size() > 1;
  std::set<std::string> robot_names;
  std::vector<internal::FrameIndex> frame_of(scene.robots.size());
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const auto& inst = scene.robots[r];
    std::string name = inst.robot.name.empty() ? "robot" + std::to_string(r) : inst.robot.name;
    if (prefixed && !robot_names.insert(name).second)
      throw InputError(scene.source, "robot '" + name + "'", "duplicate robot name");
    frame_of[r] = internal::AddRobot(b, inst, static_cast<int32_t>(r), prefixed ? name + "/" : "");
  }

  // Stage 2: objects. Links with geometry first (frame order), then the fixed obstacles.
  b.object_of_frame.assign(b.out.frames.size(), -1);
  std::set<std::string> object_names;
  for (size_t f = 1; f < b.out.frames.size(); ++f) {
    const LinkDescription* link = b.frame_link[f];
    if (link == nullptr || link->collision.empty()) continue;
    const int32_t robot = b.out.frames[f].robot;
    const auto kind =
        scene.robots[robot].moving_obstacle ? flat::ObjectKind::kMovingObstacle : flat::ObjectKind::kRobotLink;
    b.object_of_frame[f] = static_cast<int32_t>(b.out.objects.size());
    object_names.insert(b.frame_object_name[f]);
    internal::AddObject(b, b.frame_object_name[f], static_cast<int32_t>(f), kind, robot, link->collision,
                        scene.robots[robot].robot.source);
  }
  for (const auto& ob : scene.obstacles) {
    const std::string el = "obstacle '" + ob.name + "'";
    if (ob.mesh.empty()) throw InputError(scene.source, el, "obstacle has no triangles");
    if (!object_names.insert(ob.name).second) throw InputError(scene.source, el, "duplicate object name");
    TriangleMesh world_mesh = ob.mesh;
    world_mesh.Transform(ob.X_WO);
    internal::AddObject(b, ob.name, 0, flat::ObjectKind::kFixedObstacle, -1, world_mesh, scene.source);
  }
  if (b.out.objects.empty()) throw InputError(scene.source, "", "the scene has no collision geometry");

  // Stage 3: candidate pairs.
  internal::SelectPairs(b, scene, frame_of, options);

  // Stage 4: the blob.
  return internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length,
                                      static_cast<uint32_t>(scene.robots.size()));
}

}  // namespace adcc
