// The resumable state of one straight segment's bisection: its priority queue, with the
// endpoint distance bounds carried in each entry, so that a query stopped early (another
// segment of its path collided, the budget ran out, the caller cancelled) can be resumed
// later exactly where it stopped (II-D). ADAPTIVE-BISECTION keeps (sub-segment, object pair)
// entries; REFINED-ADAPTIVE-BISECTION keeps (sub-segment, BV pair) entries whose GREEDY-DIST2
// trees live in one append-only node arena, so the whole state is plain data: cacheable,
// copyable and measurable in bytes.
#pragma once

#include <cstdint>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/proximity/distance_queries.h"

namespace adcc {

/// One queue entry of Fig. 2: pair `pair` on sub-segment [t1, t2] of the segment.
struct QueueEntry {
  double t1, t2;
  double eta1, eta2;  ///< distance lower bounds at q(t1), q(t2) (Lemma 1)
  double priority;    ///< II-C: lambda - eta1 - eta2; larger is popped first
  uint32_t pair;
  uint32_t reserved;
  bool operator<(const QueueEntry& o) const { return priority < o.priority; }  // max-heap
};

/// One queue entry of Fig. 15: the BV pair that node n1 of the tree at q(t1) and node n2 of
/// the tree at q(t2) both stand for (the same pair of RSS nodes), of object pair `pair`.
/// n1, n2 index SegmentState::nodes.
struct RefinedEntry {
  double t1, t2;
  double priority;  ///< II-C with the BV pair's own lambda and etas
  uint32_t pair;
  int32_t n1, n2;
  uint32_t reserved;
  bool operator<(const RefinedEntry& o) const { return priority < o.priority; }  // max-heap
};

struct SegmentState {
  Config q_a, q_b;
  bool started = false;                   ///< endpoints checked, queue seeded
  Verdict verdict = Verdict::kUndecided;  ///< kUndecided while the queue is open
  Witness witness;
  /// Colliding segments: the certified-free stretch from q_a, or -1 when it was not computed
  /// (CheckOptions::free_prefix off, or cut short by the query's budgets).
  double free_prefix = 0.0;
  /// Colliding segments: the certified-free stretch measured from q_b (the free prefix of the
  /// segment traversed the other way), or -1 when not known.
  double free_suffix = -1.0;
  std::vector<QueueEntry> heap;  ///< adaptive: std::push_heap order
  /// Refined: the queue, and every GREEDY-DIST2 tree its entries point into, concatenated
  /// (child indices absolute). Append-only while the segment is worked.
  std::vector<RefinedEntry> refined_heap;
  std::vector<GreedyTree::Node> nodes;
  /// Per node of `nodes`: lambda_c + lambda_c' of its BV pair over the whole segment
  /// (Section VI; a sub-segment scales it by t2 - t1), computed once when the node is added.
  std::vector<double> node_along;
  /// Per candidate pair: lambda_a + lambda_b over the whole segment (Lemma 2; a sub-segment
  /// scales it by t2 - t1), and the unscaled allowance for rounded configurations.
  std::vector<double> pair_lambda;
  std::vector<double> pair_rounding;
  CheckStats work;  ///< all work ever spent on this segment (across resumptions)

  bool finished() const { return verdict != Verdict::kUndecided; }
  bool queue_empty() const { return heap.empty() && refined_heap.empty(); }
  size_t queue_size() const { return heap.size() + refined_heap.size(); }
  /// Records the verdict: objects a and b collide (or come closer than allowed) at q(t).
  void Collide(double t, uint32_t a, uint32_t b);
  /// Drops the queue (a decided segment needs it no more).
  void ReleaseQueue();
  /// The same state for the segment traversed the other way (q_b -> q_a): t -> 1 - t, the
  /// ends of every entry swapped. Bisection times are dyadic, so 1 - t is exact down to
  /// t = 2^-53; below, it rounds by <= 2^-53 of the segment, far inside the rounding allowance
  /// of inequality (1), and an entry rounded to zero width stays unsplittable (undecided,
  /// never free). The allowance covers configurations computed from either end. A colliding
  /// state's witness is flipped and its free prefix and suffix swap.
  void Reverse();
  size_t bytes() const;
};

}  // namespace adcc
