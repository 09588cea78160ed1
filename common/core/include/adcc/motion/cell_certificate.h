// Cell certificates (issue 20): certified pair pruning made spatial. For a candidate pair, the
// box of the joints between its two objects (for self pairs often 1-3 joints) is bisected as
// pair pruning does, and the result is kept: a small tree of boxes, each leaf certified
// separated by more than a threshold over the whole box, or not certified. The proof is pair
// pruning's (internal/pair_box_proof.h: GREEDY-DIST's descent at the centre, each BV pair
// against the threshold plus its Lemma 2 / Section VI lambda over the half-box); no sampling.
//
// At check time a pair needs no test on a sub-segment whose joint values (the pair's joints
// only) stay inside certified leaves: a box is convex and the sub-segment is straight in those
// joints, so the piece of it inside each box it crosses is inside that box, and the pieces
// cover it. Only when epsilon + clearance is at or below the leaves' level.
//
// Rounding: every certified box is proven for the box grown by `margin` per joint, and the
// check-time walk computes joint values within a few ulps of the exact ones, far below the
// margin as long as joint values are below kMaxCellCoordinate in magnitude (larger ones are
// never certified), so the exact sub-segment lies in the grown boxes.
#pragma once

#include <cstdint>
#include <vector>

#include "adcc/scene/compiled_scene.h"

namespace adcc {

struct CellCertificateOptions {
  /// Levels a leaf can be certified at, ascending (> 0); a leaf gets the largest it passes. A
  /// box certified at thresholds[0] is not split further.
  double thresholds[2] = {1e-3, 1e-2};
  uint32_t max_boxes = 4096;  ///< sub-boxes evaluated for this pair at most
  uint32_t max_dims = 3;      ///< pairs with more joints between them get no tree
  double margin = 1e-9;       ///< each certified box holds for the box grown by this, per joint
};

/// A built tree, in the blob's records (flat::CellDim and flat::CellNode; node 0 is the root).
struct CellTree {
  std::vector<flat::CellDim> dims;
  std::vector<flat::CellNode> nodes;
  uint32_t boxes = 0;                      ///< sub-boxes evaluated
  double certified_volume[2] = {0.0, 0.0};  ///< share of the root box certified at thresholds[i]
};

/// Builds pair p's tree, breadth first (the largest uncertified boxes are split first) until
/// every leaf is certified at thresholds[0] or the budget is spent. Empty (no nodes) when the
/// pair has more than max_dims joints between its objects. Continuous joints span [-pi, pi],
/// their DofRecord range: joint values outside it are never certified.
CellTree BuildCellTree(const CompiledScene& scene, uint32_t p, const CellCertificateOptions& options);

/// Joint values of larger magnitude are never certified (see the rounding note above).
inline constexpr double kMaxCellCoordinate = 1e4;

/// True when the scene's cell tree of pair p certifies it separated by more than `threshold`
/// (epsilon + clearance) over the whole sub-segment [t1, t2] of the straight segment q_a -> q_b
/// (q(t) = q_a + t (q_b - q_a)). Walks the leaves the sub-segment crosses, at most `max_leaves`
/// of them (then false: the caller bisects, and the halves cross fewer).
bool CellsCertifySegment(const CompiledScene& scene, uint32_t p, const double* q_a, const double* q_b, double t1,
                         double t2, double threshold, uint32_t max_leaves = 64);

/// The level of the leaf holding configuration q for pair p (-1: none, not certified, or q
/// outside the tree's root box).
double CellLevelAt(const CompiledScene& scene, uint32_t p, const double* q);

/// What a scene's certificates cover, per active pair (for reports: `adcc scene info`).
struct PairCellReport {
  uint32_t pair = 0;
  uint32_t dims = 0;
  uint32_t nodes = 0;
  uint32_t boxes = 0;
  double certified_volume[2] = {0.0, 0.0};
};
std::vector<PairCellReport> ReportCells(const CompiledScene& scene);

}  // namespace adcc
