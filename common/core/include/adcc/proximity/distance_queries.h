// Distance lower bounds between two placed objects over their flat RSS hierarchies
// (METHOD.md section 4, Table I): GREEDY-DIST (Fig. 4), exact distance (priority-directed
// search with triangle caching), approximate distance (bounded relative error). All count
// the BV pairs and triangle pairs they test. Inner loops allocate only while the workspace
// grows and never throw.
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

/// Scratch memory for distance queries; one per thread.
struct DistanceWorkspace {
  std::vector<std::pair<int32_t, int32_t>> stack;
  struct HeapEntry {
    double d;
    int32_t i, j;
    bool operator<(const HeapEntry& o) const { return d > o.d; }  // min-heap
  };
  std::vector<HeapEntry> heap;
  /// GREEDY-DIST's stopped pairs: a lower bound and how far it has been tightened (level 0:
  /// enclosing spheres, 1: separating axes, 2: exact RSS distance, 3: triangle distance).
  struct Stop {
    double d;
    int32_t i, j;
    int32_t level;
    bool operator<(const Stop& o) const { return d > o.d; }  // min-heap
  };
  std::vector<Stop> stops;
};

/// GREEDY-DIST's default look-ahead: BV pair descents spent tightening its smallest bound.
inline constexpr int kGreedyLookahead = 0;

/// The closest triangle pair found by a previous exact query of the same object pair
/// (the paper's triangle caching): it initialises the upper bound of the next query.
struct TrianglePairCache {
  int32_t tri_a = -1, tri_b = -1;
};

/// Soundness slack (workspace units) subtracted from every computed lower bound so that
/// rounding in the BV and triangle distance arithmetic can only lower it: about 1e4 times the
/// worst rounding error of distances between coordinates of magnitude `scale`.
inline double DistanceSlack(double scale) { return 1e-12 * (1.0 + scale); }

/// GREEDY-DIST (Fig. 4) with clearance threshold epsilon (II-F): follows the search paths of
/// a collision query, stopping each at the first BV pair farther apart than epsilon. Returns
/// 0 when the objects are closer than epsilon (or overlap), otherwise a lower bound > epsilon
/// on their distance. X_AB is the pose of b's frame in a's.
///
/// lookahead 0 returns Fig. 4's minimum over the exact RSS distances of the stopped pairs.
/// With lookahead k > 0 the smallest stopped bound is then tightened k more times by
/// descending that pair one level (its children's bounds, sphere bound first, never below the
/// parent's): never looser than lookahead 0.
double GreedyDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                      CheckStats& counters, DistanceWorkspace& ws, int lookahead = kGreedyLookahead) noexcept;

/// GREEDY-DIST's verdict without its value, for a state check: whether a and b are farther
/// apart than epsilon (GreedyDistance's threshold test: the same answer but where a bound lies
/// within rounding of the threshold, and never claiming more than it can prove). Every BV pair is
/// first tested by its enclosing spheres, which decide most separated pairs for a fraction of
/// an RSS distance (bench/results/table1_bv.md: 6 ns against 40-250 ns); a value would be
/// looser for it (which is why GreedyDistance does not), a verdict is not.
bool SeparatedBeyond(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                     CheckStats& counters, DistanceWorkspace& ws) noexcept;

/// Exact distance (0 on overlap) by best-first search over BV pairs, pruning pairs no closer
/// than the best triangle pair so far; `cache` (optional) seeds and receives that pair. Against
/// an object of exact shapes the leaf values are the shape bounds (shape_distance.h): the result
/// is then a lower bound within 1e-7 + 1e-4 of the distance, not the distance itself.
double ExactDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, CheckStats& counters,
                     DistanceWorkspace& ws, TrianglePairCache* cache = nullptr) noexcept;

/// Approximate distance with relative error `rel_err`: stops once no pair can improve the best
/// by more than that factor, and returns a *lower bound* d with d <= distance <= (1+rel_err) d
/// (the minimum of the best triangle distance and the smallest unexplored BV distance).
double ApproxDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double rel_err,
                      CheckStats& counters, DistanceWorkspace& ws) noexcept;

/// The tree of BV pairs that GREEDY-DIST2 compared (Section VI). Node 0 is the pair it started
/// from; an internal node was descended (its BVs were within epsilon) and has children at
/// `child` and `child + 1`; a leaf is a separated BV pair or a triangle pair. `bound` is a
/// lower bound on the distance between the triangles below the node (the GREEDY-DIST value
/// of its subtree), slack already subtracted.
struct GreedyTree {
  struct Node {
    int32_t i, j;   ///< RSS node indices in objects a and b
    int32_t child;  ///< -1 for a leaf
    int32_t reserved;
    double bound;
  };
  std::vector<Node> nodes;
};

/// GREEDY-DIST2: GREEDY-DIST from BV pair (i0, j0) that also records its search tree in `out`.
/// Returns 0 when triangles below the pair are closer than epsilon (the tree is then partial),
/// else the lower bound of the root.
double GreedyDistanceTree(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                          int32_t i0, int32_t j0, CheckStats& counters, GreedyTree& out) noexcept;

enum class DistanceMethod { kGreedy, kExact, kApprox, kCollide };

/// The instruction set the BV bound's lane kernel runs with on this CPU ("avx2", "sse2" or
/// "scalar"; docs/checker.md, "The single-precision BV bound"), for logs and reports.
const char* BvKernelName() noexcept;

}  // namespace adcc
