// The resumable state of ADAPTIVE-BISECTION on one straight segment: its priority queue of
// (sub-segment, object pair) entries, with the endpoint etas carried in each entry, so that
// a query stopped early (another segment of its path collided, or the budget ran out) can
// be resumed later exactly where it stopped (II-D).
#pragma once

#include <cstdint>
#include <vector>

#include "adcc/checker/check_types.h"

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

struct SegmentState {
  Config q_a, q_b;
  bool started = false;  ///< endpoints checked, queue seeded
  Verdict verdict = Verdict::kUndecided;  ///< kUndecided while the queue is open
  Witness witness;
  double free_prefix = 0.0;
  std::vector<QueueEntry> heap;  ///< std::push_heap order
  /// Per candidate pair: lambda_a + lambda_b over the whole segment (Lemma 2; a sub-segment
  /// scales it by t2 - t1), and the unscaled allowance for rounded configurations.
  std::vector<double> pair_lambda;
  std::vector<double> pair_rounding;
  CheckStats work;  ///< all work ever spent on this segment (across resumptions)

  bool finished() const { return verdict != Verdict::kUndecided; }
  size_t bytes() const {
    return sizeof(*this) + heap.capacity() * sizeof(QueueEntry) + (pair_lambda.capacity() + pair_rounding.capacity()) * sizeof(double) +
           static_cast<size_t>(q_a.size() + q_b.size() + witness.q.size()) * sizeof(double);
  }
};

}  // namespace adcc
