// One robot, many worlds: a compiled robot (a CompiledScene without fixed obstacles, its BVHs,
// motion terms, pair pruning and cell certificates computed once) put into a world of fixed
// obstacles at the cost of those obstacles, not of a robot compile. MoveIt planners change
// their world between requests (objects added, moved, removed); the robot stays.
//
//   auto [robot_only, world] = SplitWorld(LoadSceneArgument("cell.yaml"));
//   const CompiledScene robot = CompileScene(robot_only);            // once: ~1 s for a Panda
//   const CompiledScene scene = CompileWorld(robot, world);          // per world: milliseconds
//
// The pairs between the robot and the world are selected as CompileScene selects them
// (rigid pairs, disabled pairs, swept-sphere culling) but are neither pruned nor given cell
// certificates: both are proofs over the whole joint box, which a world change would void, and
// they cost what a robot compile costs. Checking a pair that a proof could have skipped is
// slower, never unsound. The result is a new blob with a new id (scene_id.h), so no cached
// partial queue or certificate of another world is ever used for it. The id reuses the
// digests of the robot's chunks that the blob repeats byte for byte (compared, not assumed).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

/// The fixed obstacles of a scene and the pairs with them that are never checked.
struct WorldDescription {
  std::string name;    ///< of the scene CompileWorld makes ("" = the robot's)
  std::string source;  ///< for messages and the blob ("" = the robot's)
  std::vector<ObstacleDescription> obstacles;
  /// Object-name pairs (a robot link or moving obstacle and an obstacle, or two obstacles).
  std::vector<std::pair<std::string, std::string>> disabled_pairs;
};

struct WorldCompileOptions {
  /// Drop robot-world pairs whose swept spheres are disjoint (as CompileOptions does).
  bool cull_by_swept_spheres = true;
};

/// The scene of `robot` in `world`. `robot` must have no fixed obstacles (InputError
/// otherwise); obstacle names must be new (InputError naming the obstacle). Verdicts are those
/// of CompileScene on the whole description: the same objects, bounds and candidate pairs,
/// less only what the robot-world proofs would have skipped.
CompiledScene CompileWorld(const CompiledScene& robot, const WorldDescription& world,
                           const WorldCompileOptions& options = {});

/// A description split into its robot part (robots and moving obstacles, their disabled pairs)
/// and its world (fixed obstacles, and the disabled pairs that name one).
std::pair<SceneDescription, WorldDescription> SplitWorld(SceneDescription scene);

}  // namespace adcc
