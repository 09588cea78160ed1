// The proof both certified pair pruning (motion/pair_pruning.h) and cell certificates
// (motion/cell_certificate.h) rest on: pair p is separated by more than T over a box of the
// joints between its objects when, at the box centre, GREEDY-DIST's descent certifies every BV
// pair against T plus its Lemma 2 lambda over the half-box (every q of the box is reached from
// the centre by a straight segment of travel <= the half-widths; Section VI's per-BV factors),
// compared by CertifiedSeparated's rounding-safe form of inequality (1). The joints above the pair's common frame move both
// objects alike, so they are held anywhere (at their midpoints).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/proximity/detail/pair_view.h"

namespace adcc::internal {

class PairBoxProof {
 public:
  /// The dofs of pair p's box: those of the motion terms below the common frame (Lemma 2's
  /// chain), in the order boxes list their bounds.
  static std::vector<int32_t> Dims(const CompiledScene& scene, uint32_t p) {
    const flat::PairRecord& pr = scene.pairs()[p];
    const int32_t depth = scene.frames()[pr.common_frame].depth;
    std::vector<int32_t> dims;
    for (uint32_t obj : {pr.a, pr.b})
      for (const flat::MotionTerm& t : scene.motion_terms(scene.objects()[obj])) {
        if (t.depth <= depth) break;
        if (std::find(dims.begin(), dims.end(), t.dof) == dims.end()) dims.push_back(t.dof);
      }
    return dims;
  }

  PairBoxProof(const CompiledScene& scene, uint32_t p) : scene_(scene), pr_(scene.pairs()[p]), dims_(Dims(scene, p)) {
    const auto dofs = scene.dofs();
    q_.resize(static_cast<Eigen::Index>(dofs.size()));
    for (size_t k = 0; k < dofs.size(); ++k) q_[k] = 0.5 * (dofs[k].lower + dofs[k].upper);
    travel_.assign(dofs.size(), 0.0);
    // A point of each object (a vertex, or a solid shape's centre): their distance is an upper
    // bound on the objects'.
    auto point_of = [&](uint32_t o) {
      const flat::ObjectRecord& rec = scene.objects()[o];
      if (rec.shape_count > 0) return ShapeCenter(scene.shapes(rec)[0]);
      const auto& v = scene.vertices(rec)[0].p;
      return Vec3(v[0], v[1], v[2]);
    };
    va_ = point_of(pr_.a);
    vb_ = point_of(pr_.b);
    lambda_a_.Size(scene.rss_nodes(scene.objects()[pr_.a]).size());
    lambda_b_.Size(scene.rss_nodes(scene.objects()[pr_.b]).size());
  }

  /// The dofs of the box, in the order boxes list their bounds.
  const std::vector<int32_t>& dims() const { return dims_; }

  /// The largest i with the pair separated by more than thresholds[i] over the box [lo, hi]
  /// grown by `margin` per joint, or -1. `thresholds` ascending. With `centre`, sets
  /// centre_within when the pair is within thresholds[0] at the box centre (no box around it
  /// can be certified; one more distance query).
  int Prove(std::span<const double> lo, std::span<const double> hi, std::span<const double> thresholds,
            double margin, bool centre = true) {
    centre_within = false;
    std::fill(travel_.begin(), travel_.end(), 0.0);
    for (size_t i = 0; i < dims_.size(); ++i) {
      const double c = 0.5 * (lo[i] + hi[i]);
      q_[dims_[i]] = c;
      // Rounded up so that |q_k - c_k| <= h_k over the whole grown box.
      travel_[dims_[i]] = (std::max(hi[i] - c, c - lo[i]) + margin) * (1.0 + 1e-12);
    }
    ++travel_stamp_;  // the nodes' lambdas are recomputed for this box's travel
    ForwardKinematics(scene_, q_.data(), X_);
    const Pose X_AB = X_[scene_.objects()[pr_.a].frame].inverse() * X_[scene_.objects()[pr_.b].frame];
    // A vertex pair's distance is an upper bound on the objects' distance: within T at the
    // centre, no bound can certify the box at T.
    const double upper = (va_ - X_AB * vb_).norm();
    // The smallest threshold first: a box failing it (about half of those a bisection
    // evaluates) costs one descent; only a certified box is tried at the larger ones.
    int passed = -1;
    for (size_t i = 0; i < thresholds.size() && upper > thresholds[i] && ProveNodes(X_AB, thresholds[i]); ++i)
      passed = static_cast<int>(i);
    if (passed >= 0) return passed;
    if (centre) centre_within = GreedyDistance(scene_, pr_.a, pr_.b, X_AB, thresholds[0], stats_, ws_) == 0.0;
    return -1;
  }

  /// The box dimension whose joint contributes most to lambda over [lo, hi] (alpha_k * width_k
  /// summed over both objects): the one to split.
  size_t WidestDim(std::span<const double> lo, std::span<const double> hi) {
    size_t best = 0;
    double best_w = -1.0;
    for (size_t i = 0; i < dims_.size(); ++i) {
      std::fill(travel_.begin(), travel_.end(), 0.0);
      travel_[dims_[i]] = hi[i] - lo[i];
      const double w = PairLambda(scene_, pr_, travel_.data());
      if (w > best_w) {
        best_w = w;
        best = i;
      }
    }
    return best;
  }

  bool centre_within = false;

 private:
  // Section VI's refinement of the proof: the descent of GREEDY-DIST over the two RSS trees at
  // the box centre, each BV pair (i, j) held to its own motion bound lambda_i + lambda_j over
  // the half-box (NodeLambda: never above the objects' factors). A BV pair is certified when
  // its lower bound passes inequality (1) against T + its lambda; a pair of leaves that does
  // not fails the box. Every triangle pair lies below a certified BV pair or is a certified
  // leaf pair, so over the whole box the objects stay farther apart than T. Bounded work: a
  // box needing more BV tests than kMaxBvTests is not certified.
  bool ProveNodes(const Pose& X_AB, double T) {
    static constexpr uint64_t kMaxBvTests = 1000;
    const PairView v(scene_, pr_.a, pr_.b, X_AB);
    const double slack_T = DistanceSlack(T);
    auto passes = [&](double d, double lambda) {
      const double lower = v.Lower(d);
      return lower > T && CertifiedSeparated(lambda, lower - T - slack_T, 0.0);
    };
    stack_.clear();
    stack_.emplace_back(0, 0);
    uint64_t tests = 0;
    // The pairs on top of the stack are bounded together, as in GreedyDistance.
    std::pair<int32_t, int32_t> batch[RssLanes::kMax];
    double bound[RssLanes::kMax];
    while (!stack_.empty()) {
      const int count = v.BoundTop(stack_, batch, bound);
      if ((tests += count) > kMaxBvTests) return false;
      for (int k = 0; k < count; ++k) {
        const int32_t i = batch[k].first, j = batch[k].second;  // not a structured binding: lambdas capture them (clang < 16 cannot)
        const double lambda = lambda_a_.Get(i, travel_stamp_, [&] { return NodeLambdaOf(pr_.a, i); }) +
                              lambda_b_.Get(j, travel_stamp_, [&] { return NodeLambdaOf(pr_.b, j); });
        if (passes(bound[k], lambda)) continue;
        if (const double dt = v.LeafDistance(i, j, stats_); dt >= 0.0) {
          if (passes(dt, lambda)) continue;
          return false;
        }
        const auto below = v.Split(i, j);
        stack_.insert(stack_.end(), below.begin(), below.end());
      }
    }
    return true;
  }

  double NodeLambdaOf(uint32_t object, int32_t node) const {
    return NodeLambda(scene_, object, static_cast<uint32_t>(node), pr_.common_frame, travel_.data());
  }

  // A node's Lemma 2 lambda over the current box, computed once per box: a descent pairs each
  // node with many of the other object's (measured: NodeLambda was as costly as the BV bounds).
  struct NodeLambdas {
    std::vector<double> value;
    std::vector<uint64_t> stamp;  // the box (travel_stamp_) value[i] was computed for
    void Size(size_t nodes) {
      value.assign(nodes, 0.0);
      stamp.assign(nodes, 0);
    }
    template <typename Fn>
    double Get(int32_t i, uint64_t now, Fn compute) {
      const auto k = static_cast<size_t>(i);
      if (stamp[k] != now) {
        value[k] = compute();
        stamp[k] = now;
      }
      return value[k];
    }
  };
  NodeLambdas lambda_a_, lambda_b_;
  uint64_t travel_stamp_ = 0;

  std::vector<std::pair<int32_t, int32_t>> stack_;
  const CompiledScene& scene_;
  const flat::PairRecord& pr_;
  std::vector<int32_t> dims_;
  Config q_;
  std::vector<double> travel_;
  std::vector<Pose> X_;
  DistanceWorkspace ws_;
  CheckStats stats_;
  Vec3 va_, vb_;
};

}  // namespace adcc::internal
