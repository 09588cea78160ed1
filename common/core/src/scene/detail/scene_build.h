// The scene compiler's stages (scene/scene_compiler.cc runs them in order):
//   1. kinematics  (scene/compile_kinematics.cc): robots -> parents-first frames and dofs;
//   2. objects     (scene/compile_objects.cc): one object per link with geometry or obstacle,
//                  its vertices, RSS/OBB hierarchies and motion terms (motion/compute_sphere.h);
//   3. pairs       (scene/compile_pairs.cc): exclusions (rigid, adjacent, SRDF) and culling;
//   4. the blob    (scene/compiled_scene_writer.cc).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "adcc/motion/compute_sphere.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_description.h"
#include "scene/detail/compiled_scene_writer.h"

namespace adcc::internal {

/// Everything the compiler accumulates before laying out the blob.
struct SceneBuild {
  SceneSections out;
  std::vector<const LinkDescription*> frame_link;  ///< nullptr: world or link without geometry
  std::vector<std::string> frame_object_name;      ///< object name the link would get
  std::vector<int32_t> object_of_frame;            ///< object on each frame or -1 (after stage 2)
  /// Pairs culled by their swept spheres (stage 3), with the gap between the spheres: never
  /// closer than that. Stage 5 keeps them as pruned pairs (or candidates, when the gap is
  /// below the pruning threshold), so a request asking for more clearance still tests them.
  std::vector<std::pair<flat::PairRecord, double>> culled;

  KinematicTree tree() const { return {out.frames, out.dofs}; }
};

/// Link name -> frame index, per robot.
using FrameIndex = std::unordered_map<std::string, int32_t>;

// Stage 1.
void AddWorldFrame(SceneBuild& b);
/// Adds robot `robot_index`'s links as frames (depth-first from the root, children in file
/// order) and its active joints as dofs. Throws RobotModelError for inconsistent kinematics.
FrameIndex AddRobot(SceneBuild& b, const RobotInstance& inst, int32_t robot_index, const std::string& prefix);

// Stage 2.
/// Adds an object with `mesh` (in frame `frame`), its hierarchies and its motion terms.
void AddObject(SceneBuild& b, const std::string& name, int32_t frame, flat::ObjectKind kind, int32_t robot,
               const TriangleMesh& mesh, const std::string& source);
/// Adds a fixed obstacle (world frame) as CompileScene and CompileWorld do: its shapes kept exact
/// (an object of shapes), or its mesh; an obstacle with both has its shapes tessellated into the
/// mesh (an object holds triangles or shapes, not both). InputError naming `source` and the
/// obstacle for one without geometry or with an invalid shape.
void AddFixedObstacle(SceneBuild& b, const ObstacleDescription& obstacle, const std::string& source);
/// InputError naming `source`, the obstacle and shapes[k] for the first shape ValidateShape refuses.
void ValidateObstacleShapes(const ObstacleDescription& obstacle, const std::string& source);

// Stage 3.
/// Does a joint move frame `f` relative to its ancestor `ancestor` (both in `frames`)?
bool MovesBelow(const std::vector<flat::FrameRecord>& frames, int32_t f, int32_t ancestor);
/// Adds the object-index pairs (lower index first) of `pairs`, given by object name, to `out`;
/// InputError naming `source` and "disabled_pairs" for a name no object has.
void DisablePairsByName(const SceneSections& sections, const std::vector<std::pair<std::string, std::string>>& pairs,
                        const std::string& source, std::set<std::pair<uint32_t, uint32_t>>& out);
/// Fills out.pairs and out.pair_counts.
void SelectPairs(SceneBuild& b, const SceneDescription& scene, const std::vector<FrameIndex>& frame_of,
                 const CompileOptions& options);

}  // namespace adcc::internal
