// CompileScene: runs the compiler's stages in order (internal/scene_build.h).
#include "adcc/scene/scene_compiler.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "adcc/core/errors.h"
#include "adcc/motion/pair_pruning.h"
#include "internal/scene_build.h"

namespace adcc {

double PruneThreshold(const SceneDescription& scene, const CompileOptions& options) {
  if (options.prune_threshold >= 0.0) return options.prune_threshold;
  return scene.reference_length > 0.0 ? 0.01 * scene.reference_length : 0.01;
}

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
  const auto num_robots = static_cast<uint32_t>(scene.robots.size());
  CompiledScene compiled =
      internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);

  // Stage 5: certified pair pruning, on the compiled scene (it needs the checker's distance
  // and motion bounds); certified pairs move to the end, in their order, and the blob is
  // rewritten. Deterministic: the same description gives the same bytes.
  if (options.prune_pairs && !b.out.pairs.empty()) {
    PairPruningOptions po;
    po.threshold = PruneThreshold(scene, options);
    po.max_boxes = options.prune_max_boxes;
    po.max_dims = options.prune_max_dims;
    uint64_t spent = 0;
    std::vector<flat::PairRecord> kept, pruned;
    for (uint32_t p = 0; p < b.out.pairs.size(); ++p) {
      flat::PairRecord r = b.out.pairs[p];
      if (spent < options.prune_max_total_boxes) {
        po.max_boxes =
            static_cast<uint32_t>(std::min<uint64_t>(options.prune_max_boxes, options.prune_max_total_boxes - spent));
        const PairCertificate c = CertifyPairFar(compiled, p, po);
        spent += c.boxes;
        r.pruned = c.certified ? 1 : 0;
      }
      (r.pruned ? pruned : kept).push_back(r);
    }
    if (!pruned.empty()) {
      b.out.pairs = std::move(kept);
      b.out.pairs.insert(b.out.pairs.end(), pruned.begin(), pruned.end());
      b.out.pair_counts.pruned = pruned.size();
      b.out.prune_threshold = po.threshold;
      compiled = internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);
    }
  }
  return compiled;
}

}  // namespace adcc
