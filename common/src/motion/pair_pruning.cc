#include "adcc/motion/pair_pruning.h"

#include <algorithm>
#include <deque>
#include <vector>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"

namespace adcc {
namespace {

struct Box {
  std::vector<double> lo, hi;  // per box dimension
};

}  // namespace

PairCertificate CertifyPairFar(const CompiledScene& scene, uint32_t p, const PairPruningOptions& options) {
  PairCertificate cert;
  const flat::PairRecord& pr = scene.pairs()[p];
  const auto frames = scene.frames();
  const auto dofs = scene.dofs();
  const int32_t depth = frames[pr.common_frame].depth;

  // The box's joints: dofs of the motion terms below the common frame (Lemma 2's chain); the
  // other dofs move both objects alike and are held at their midpoints.
  std::vector<int32_t> dims;
  for (uint32_t obj : {pr.a, pr.b})
    for (const flat::MotionTerm& t : scene.motion_terms(scene.objects()[obj])) {
      if (t.depth <= depth) break;
      if (std::find(dims.begin(), dims.end(), t.dof) == dims.end()) dims.push_back(t.dof);
    }
  cert.dims = static_cast<uint32_t>(dims.size());
  if (cert.dims > options.max_dims) return cert;
  Config q(static_cast<Eigen::Index>(dofs.size()));
  for (size_t k = 0; k < dofs.size(); ++k) q[k] = 0.5 * (dofs[k].lower + dofs[k].upper);

  const double T = options.threshold;
  std::vector<double> travel(dofs.size(), 0.0);
  std::vector<Pose> X;
  DistanceWorkspace ws;
  CheckStats stats;
  std::deque<Box> queue;  // breadth first: a pair that comes close is found near the top
  Box whole;
  for (int32_t k : dims) {
    whole.lo.push_back(dofs[k].lower);
    whole.hi.push_back(dofs[k].upper);
  }
  queue.push_back(std::move(whole));
  const auto& v0a = scene.vertices(scene.objects()[pr.a])[0].p;
  const auto& v0b = scene.vertices(scene.objects()[pr.b])[0].p;
  const Vec3 va(v0a[0], v0a[1], v0a[2]), vb(v0b[0], v0b[1], v0b[2]);
  while (!queue.empty()) {
    if (cert.boxes >= options.max_boxes) return cert;  // gave up: not pruned
    ++cert.boxes;
    Box box = std::move(queue.front());
    queue.pop_front();
    // Centre and half-widths; h is rounded up so that |q_k - c_k| <= h_k over the whole box.
    std::fill(travel.begin(), travel.end(), 0.0);
    for (size_t i = 0; i < dims.size(); ++i) {
      const double c = 0.5 * (box.lo[i] + box.hi[i]);
      q[dims[i]] = c;
      travel[dims[i]] = std::max(box.hi[i] - c, c - box.lo[i]) * (1.0 + 1e-12);
    }
    ForwardKinematics(scene, q.data(), X);
    const Pose X_AB = X[scene.objects()[pr.a].frame].inverse() * X[scene.objects()[pr.b].frame];
    const double lambda = PairLambda(scene, pr, travel.data());
    // Cheap first: a vertex pair's distance is an upper bound on the objects' distance, so
    // when it is within T + lambda no lower bound can certify this box; split it without the
    // GREEDY-DIST query (whose cost grows with its threshold).
    const double upper = (va - X_AB * vb).norm();
    double d = 0.0;
    if (upper > T + lambda) {
      // GREEDY-DIST with threshold T + lambda: 0 when closer, else a lower bound above it.
      d = GreedyDistance(scene, pr.a, pr.b, X_AB, T + lambda, stats, ws);
    }
    // Inequality (1) with eta = d - T (rounding-safe; the extra slack covers the subtraction).
    if (d > 0.0 && CertifiedSeparated(lambda, d - T - DistanceSlack(T), 0.0)) continue;
    // Within T at the centre: the pair really comes that close, no subdivision can help.
    if (GreedyDistance(scene, pr.a, pr.b, X_AB, T, stats, ws) == 0.0) return cert;
    if (dims.empty()) return cert;  // cannot happen for a candidate pair; be safe
    // Split the dimension contributing most to lambda (alpha_k * h_k summed over both objects).
    size_t best = 0;
    double best_w = -1.0;
    for (size_t i = 0; i < dims.size(); ++i) {
      std::fill(travel.begin(), travel.end(), 0.0);
      travel[dims[i]] = box.hi[i] - box.lo[i];
      const double w = PairLambda(scene, pr, travel.data());
      if (w > best_w) {
        best_w = w;
        best = i;
      }
    }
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
