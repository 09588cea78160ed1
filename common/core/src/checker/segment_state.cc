#include "adcc/checker/segment_state.h"

#include <algorithm>
#include <utility>

#include "adcc/checker/dynamic_checker.h"

namespace adcc {

void SegmentState::Collide(double t, uint32_t a, uint32_t b) {
  verdict = Verdict::kColliding;
  witness.t = t;
  witness.a = a;
  witness.b = b;
  CheckerWorkspace::Interpolate(q_a, q_b, t, witness.q);  // q(t) exactly as the checkers compute it
}

void SegmentState::ReleaseQueue() {
  heap.clear();
  heap.shrink_to_fit();
  refined_heap.clear();
  refined_heap.shrink_to_fit();
  nodes.clear();
  nodes.shrink_to_fit();
  node_along.clear();
  node_along.shrink_to_fit();
}

void SegmentState::Reverse() {
  std::swap(q_a, q_b);
  // Bisection times are dyadic rationals in [0, 1], so 1 - t is computed exactly, and
  // every entry keeps standing for the same stretch of c-space. The priorities do not
  // depend on the direction (lambda of a sub-segment, etas at its ends), so heap order holds.
  for (QueueEntry& e : heap) {
    e = {1.0 - e.t2, 1.0 - e.t1, e.eta2, e.eta1, e.priority, e.pair, e.reserved};
  }
  for (RefinedEntry& e : refined_heap) {
    e = {1.0 - e.t2, 1.0 - e.t1, e.priority, e.pair, e.n2, e.n1, e.reserved};
  }
  if (verdict == Verdict::kColliding) {
    witness.t = 1.0 - witness.t;
    std::swap(free_prefix, free_suffix);
  } else if (verdict == Verdict::kFree) {
    free_prefix = 1.0;
  }
}

size_t SegmentState::bytes() const {
  return sizeof(*this) + heap.capacity() * sizeof(QueueEntry) + refined_heap.capacity() * sizeof(RefinedEntry) +
         nodes.capacity() * sizeof(GreedyTree::Node) + node_along.capacity() * sizeof(double) +
         (pair_lambda.capacity() + pair_rounding.capacity()) * sizeof(double) +
         static_cast<size_t>(q_a.size() + q_b.size() + witness.q.size()) * sizeof(double);
}

}  // namespace adcc
