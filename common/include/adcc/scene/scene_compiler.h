// Scene description -> CompiledScene: kinematic frames in one parents-first array, one object
// per link with geometry, RSS and OBB hierarchies (built by FCL, then flattened), tight and
// swept spheres, the motion terms of Lemma 2 (COMPUTE-SPHERE, Fig. 7-8), and the candidate
// pairs after exclusions and culling.
#pragma once

#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

struct CompileOptions {
  /// Drop pairs whose swept spheres are disjoint (METHOD.md section 5, "Pair culling").
  bool cull_by_swept_spheres = true;
};

/// Throws RobotModelError for inconsistent kinematics (unknown links, cycles, two roots,
/// duplicate names, a mimic of a missing or mimic joint, inverted limits).
CompiledScene CompileScene(const SceneDescription& scene, const CompileOptions& options = {});

}  // namespace adcc
