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
  /// Certified pair pruning (motion/pair_pruning.h): drop, for queries with epsilon + clearance
  /// <= prune_threshold, the pairs proven never to come that close over the joint-limit box.
  bool prune_pairs = true;
  /// The threshold the proof is for; < 0: 0.01 * reference_length, or 0.01 when that is unknown.
  double prune_threshold = -1.0;
  /// Sub-boxes tried per pair before giving up (the pair then stays).
  uint32_t prune_max_boxes = 256;
  /// Pairs with more joints between them than this are not tried.
  uint32_t prune_max_dims = 7;
  /// Sub-boxes over all pairs (in pair order) before pruning stops trying: bounds compile time
  /// on scenes with many pairs; deterministic, so scene ids stay reproducible.
  uint64_t prune_max_total_boxes = 50'000;

  /// Cell certificates (motion/cell_certificate.h): per active pair with at most
  /// cell_max_dims joints between its objects, a tree of joint boxes certified separated, so
  /// that checks skip the pair where a sub-segment stays inside certified boxes.
  bool cell_certificates = true;
  /// The levels leaves are certified at; < 0: the default epsilon (CheckOptions, 1e-3) and the
  /// pruning threshold.
  double cell_fine_threshold = -1.0;
  double cell_coarse_threshold = -1.0;
  uint32_t cell_max_boxes_per_pair = 2048;
  uint32_t cell_max_dims = 3;
  /// Sub-boxes over all pairs (fewest joints first, then pair order): bounds compile time.
  uint64_t cell_max_boxes = 16'000;
};

/// The threshold CompileScene proves pruned pairs for, given the options (resolves "auto").
double PruneThreshold(const SceneDescription& scene, const CompileOptions& options);

/// Throws RobotModelError for inconsistent kinematics (unknown links, cycles, two roots,
/// duplicate names, a mimic of a missing or mimic joint, inverted limits).
CompiledScene CompileScene(const SceneDescription& scene, const CompileOptions& options = {});

}  // namespace adcc
