#include "adcc/motion/pair_pruning.h"

#include <algorithm>
#include <deque>
#include <vector>

#include "motion/detail/pair_box_proof.h"

namespace adcc {
namespace {

struct Box {
  std::vector<double> lo, hi;  // per box dimension
};

}  // namespace

PairCertificate CertifyPairFar(const CompiledScene& scene, uint32_t p, const PairPruningOptions& options) {
  PairCertificate cert;
  internal::PairBoxProof proof(scene, p);
  const auto& dims = proof.dims();
  const auto dofs = scene.dofs();
  cert.dims = static_cast<uint32_t>(dims.size());
  if (cert.dims > options.max_dims || dims.empty()) return cert;
  const double thresholds[1] = {options.threshold};
  std::deque<Box> queue;  // breadth first: a pair that comes close is found near the top
  Box whole;
  for (int32_t k : dims) {
    whole.lo.push_back(dofs[k].lower);
    whole.hi.push_back(dofs[k].upper);
  }
  queue.push_back(std::move(whole));
  while (!queue.empty()) {
    if (cert.boxes >= options.max_boxes) return cert;  // gave up: not pruned
    ++cert.boxes;
    Box box = std::move(queue.front());
    queue.pop_front();
    if (proof.Prove(box.lo, box.hi, thresholds, 0.0) == 0) continue;
    // Within T at the centre: the pair really comes that close, no subdivision can help.
    if (proof.centre_within) return cert;
    const size_t best = proof.WidestDim(box.lo, box.hi);
    Box left = box, right = std::move(box);
    const double mid = 0.5 * (left.lo[best] + left.hi[best]);
    left.hi[best] = mid;
    right.lo[best] = mid;
    queue.push_back(std::move(left));
    queue.push_back(std::move(right));
  }
  cert.certified = true;
  return cert;
}

}  // namespace adcc
