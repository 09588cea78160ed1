// Certified pair pruning (issue 9): prove at compile time that a candidate pair can never come
// within a threshold anywhere in the joint-limit box, so that queries asking for no more than
// that threshold (epsilon + clearance) may skip it.
//
// The proof subdivides the box of the joints between the two objects (the chain from each up
// to their common frame; nothing else moves one relative to the other) with the checker's own
// bounds: a sub-box with centre q_c and half-widths h is certified when GREEDY-DIST's lower
// bound at q_c exceeds threshold + lambda(h), where lambda is Lemma 2's PairLambda with travel
// h (every q in the box is reached from q_c by a straight segment of travel <= h), compared by
// CertifiedSeparated's rounding-safe form of inequality (1). No sampling is involved.
#pragma once

#include <cstdint>

#include "adcc/scene/compiled_scene.h"

namespace adcc {

struct PairPruningOptions {
  double threshold = 0.0;    ///< the epsilon + clearance the proof is for, workspace units
  uint32_t max_boxes = 256;  ///< sub-boxes tried per pair before giving up (not pruned)
  uint32_t max_dims = 7;     ///< pairs with more joints between them are not tried (bisection
                             ///< of a high-dimensional box cannot finish within the budget)
};

struct PairCertificate {
  bool certified = false;  ///< the pair is never within `threshold` over the whole box
  uint32_t boxes = 0;      ///< sub-boxes evaluated
  uint32_t dims = 0;       ///< joints in the box
};

/// Tries to certify candidate pair `p` of `scene` (its pairs() index). Continuous joints span
/// [-pi, pi] (their DofRecord range), which covers every pose they can take.
PairCertificate CertifyPairFar(const CompiledScene& scene, uint32_t p, const PairPruningOptions& options);

}  // namespace adcc
