#include "internal/refined_checker.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>

#include "adcc/core/errors.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"
#include "internal/path_queue.h"
#include "internal/segment_bounds.h"

namespace adcc::internal {
namespace {

using TreePtr = std::shared_ptr<const GreedyTree>;

// Queue entry of Fig. 15: BV pair (node n1 of tree1 = node n2 of tree2, the same BV pair)
// of object pair `pair`, on [t1, t2]. tree1 / tree2 are the GREEDY-DIST2 trees below that
// BV pair at q(t1) / q(t2), shared between the entries that meet at a configuration.
struct RefinedEntry {
  double t1, t2;
  double priority;
  uint32_t pair;
  int32_t n1, n2;
  TreePtr tree1, tree2;
  bool operator<(const RefinedEntry& o) const { return priority < o.priority; }
};

class RefinedSearch {
 public:
  RefinedSearch(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, const Config& q_a,
                const Config& q_b, uint32_t id)
      : scene_(scene),
        o_(o),
        ws_(ws),
        q_a_(q_a),
        q_b_(q_b),
        id_(id),
        bounds_(ComputeSegmentBounds(scene, scene.pairs_for(o.epsilon + o.clearance).size(), q_a, q_b)),
        travel_(scene.dof()) {
    StraightTravel(q_a, q_b, travel_.data());
  }

  // Section VI's lambda_c + lambda_c' on [t1, t2] for BV pair (i, j) of pair p: the nodes' own
  // Lemma 2 factors (never looser than the objects'), plus the rounded-configuration allowance.
  double BvLambda(uint32_t p, int32_t i, int32_t j, double t1, double t2) const {
    const flat::PairRecord& pr = scene_.pairs()[p];
    const double along = NodeLambda(scene_, pr.a, i, pr.common_frame, travel_.data()) +
                         NodeLambda(scene_, pr.b, j, pr.common_frame, travel_.data());
    return (t2 - t1) * along + bounds_.rounding[p];
  }

  // GREEDY-DIST2 below BV pair (i, j) of pair p at q(t); nullptr on contact (or closer than
  // epsilon + clearance).
  TreePtr Tree(double t, uint32_t p, int32_t i, int32_t j) {
    const auto& X = ws_.Poses(scene_, id_, t, q_a_, q_b_, work);
    return TreeAt(scene_, o_, X, p, i, j, work);
  }

  static TreePtr TreeAt(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
                        int32_t i, int32_t j, CheckStats& stats) {
    const flat::PairRecord& pr = scene.pairs()[p];
    const Pose X_AB = X[scene.objects()[pr.a].frame].inverse() * X[scene.objects()[pr.b].frame];
    auto tree = std::make_shared<GreedyTree>();
    CheckStats c;
    const double d = GreedyDistanceTree(scene, pr.a, pr.b, X_AB, o.epsilon + o.clearance, i, j, c, *tree);
    stats.bv_tests += c.bv_tests;
    stats.tri_tests += c.tri_tests;
    ++stats.distance_queries;
    return ClearanceEta(d, o.clearance) > 0.0 ? tree : nullptr;
  }

  double Eta(const GreedyTree& t, int32_t n) const { return ClearanceEta(t.nodes[n].bound, o_.clearance); }

  void Push(double t1, double t2, uint32_t p, TreePtr tree1, int32_t n1, TreePtr tree2, int32_t n2) {
    const GreedyTree::Node& bv = tree1->nodes[n1];
    const double priority = BvLambda(p, bv.i, bv.j, t1, t2) - Eta(*tree1, n1) - Eta(*tree2, n2);  // II-C
    heap_.push_back({t1, t2, priority, p, n1, n2, std::move(tree1), std::move(tree2)});
    std::push_heap(heap_.begin(), heap_.end());
  }

  void Start(const std::vector<TreePtr>& at_a, const std::vector<TreePtr>& at_b) {
    started = true;
    for (uint32_t p = 0; p < bounds_.along.size(); ++p) Push(0.0, 1.0, p, at_a[p], 0, at_b[p], 0);
  }

  double TopPriority() const { return heap_.empty() ? -std::numeric_limits<double>::infinity() : heap_[0].priority; }

  // One COLLISION-TEST (Fig. 16) on the top entry: depth-first over the intersection of its
  // two trees, pruning every BV pair that passes inequality (1), bisecting at the leaves.
  StepStatus Step() {
    if (heap_.empty()) return StepStatus::kFree;
    std::pop_heap(heap_.begin(), heap_.end());
    RefinedEntry e = std::move(heap_.back());
    heap_.pop_back();
    ++work.queue_pops;
    stack_.clear();
    stack_.emplace_back(e.n1, e.n2);
    while (!stack_.empty()) {
      const auto [x1, x2] = stack_.back();
      stack_.pop_back();
      const GreedyTree::Node& a = e.tree1->nodes[x1];
      const GreedyTree::Node& b = e.tree2->nodes[x2];
      ADCC_ASSERT(a.i == b.i && a.j == b.j);  // both trees split the same BV pair the same way
      if (CertifiedSeparated(BvLambda(e.pair, a.i, a.j, e.t1, e.t2), Eta(*e.tree1, x1), Eta(*e.tree2, x2))) continue;
      if (a.child >= 0 && b.child >= 0) {
        stack_.emplace_back(a.child, b.child);
        stack_.emplace_back(a.child + 1, b.child + 1);
        continue;
      }
      const double tm = 0.5 * (e.t1 + e.t2);
      if (!(e.t1 < tm && tm < e.t2)) {
        heap_.push_back(std::move(e));
        std::push_heap(heap_.begin(), heap_.end());
        return StepStatus::kStuck;
      }
      TreePtr mid = Tree(tm, e.pair, a.i, a.j);
      if (mid == nullptr) {
        witness.t = tm;
        witness.a = scene_.pairs()[e.pair].a;
        witness.b = scene_.pairs()[e.pair].b;
        CheckerWorkspace::Interpolate(q_a_, q_b_, tm, witness.q);
        colliding = true;
        heap_.push_back(std::move(e));  // uncertified: the free prefix must see it
        std::push_heap(heap_.begin(), heap_.end());
        return StepStatus::kColliding;
      }
      Push(e.t1, tm, e.pair, e.tree1, x1, mid, 0);
      Push(tm, e.t2, e.pair, mid, 0, e.tree2, x2);
    }
    return heap_.empty() ? StepStatus::kFree : StepStatus::kOpen;
  }

  // Everything not in the queue is certified, so the prefix is the smallest t1 left in it.
  double FreePrefix() const {
    double prefix = colliding ? witness.t : 1.0;
    for (const RefinedEntry& e : heap_) prefix = std::min(prefix, e.t1);
    return started ? prefix : 0.0;
  }

  CheckStats work;
  Witness witness;
  bool started = false, colliding = false, free = false;

 private:
  const CompiledScene& scene_;
  const CheckOptions& o_;
  CheckerWorkspace& ws_;
  const Config& q_a_;
  const Config& q_b_;
  uint32_t id_;
  SegmentBounds bounds_;
  std::vector<double> travel_;
  std::vector<RefinedEntry> heap_;
  std::vector<std::pair<int32_t, int32_t>> stack_;
};

}  // namespace

CheckResult RefinedPath(const CompiledScene& scene, const std::vector<Config>& waypoints, const CheckOptions& o,
                        const CheckControl& control, CheckerWorkspace& ws) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckResult result;
  const size_t nseg = waypoints.size() - 1;
  const size_t npairs = scene.pairs_for(o.epsilon + o.clearance).size();
  ws.ClearPoses();
  std::vector<RefinedSearch> search;
  search.reserve(nseg);
  for (size_t s = 0; s < nseg; ++s)
    search.emplace_back(scene, o, ws, waypoints[s], waypoints[s + 1], static_cast<uint32_t>(s));

  // Endpoints first: GREEDY-DIST2 trees of every pair at every waypoint, from the roots.
  std::vector<std::vector<TreePtr>> trees(waypoints.size(), std::vector<TreePtr>(npairs));
  std::vector<Pose> X;
  int colliding = -1;
  for (size_t w = 0; w < waypoints.size() && colliding < 0; ++w) {
    ForwardKinematics(scene, waypoints[w].data(), X);
    ++result.stats.fk_configs;
    for (uint32_t p = 0; p < npairs; ++p) {
      trees[w][p] = RefinedSearch::TreeAt(scene, o, X, p, 0, 0, result.stats);
      if (trees[w][p] == nullptr) {
        colliding = w == 0 ? 0 : static_cast<int>(w) - 1;
        Witness& wit = result.witness.emplace();
        wit.segment = colliding;
        wit.t = w == 0 ? 0.0 : 1.0;
        wit.q = waypoints[w];
        wit.a = scene.pairs()[p].a;
        wit.b = scene.pairs()[p].b;
        break;
      }
    }
  }
  internal::PathRun run;
  if (colliding < 0) {
    for (size_t s = 0; s < nseg; ++s) search[s].Start(trees[s], trees[s + 1]);
    trees.clear();  // the entries hold what they need
    std::vector<char> open(nseg, 1);
    auto spent_bv = [&] {
      uint64_t b = result.stats.bv_tests;
      for (const auto& s : search) b += s.work.bv_tests;
      return b;
    };
    run = RunPathQueue(search, open, o, control, t0, spent_bv, [&](uint32_t s) { search[s].free = true; });
    colliding = run.colliding;
    if (colliding >= 0) {
      result.witness = search[colliding].witness;
      result.witness->segment = colliding;
    }
  }
  for (const auto& s : search) result.stats += s.work;
  if (colliding >= 0) {
    result.verdict = Verdict::kColliding;
    double prefix = 0.0;  // in segment units: finished-free segments, then the first open one
    for (int s = 0; s <= colliding && s < static_cast<int>(nseg); ++s) {
      if (s < colliding && search[s].free) {
        prefix += 1.0;
        continue;
      }
      prefix += search[s].FreePrefix();
      break;
    }
    result.free_prefix = o.free_prefix ? prefix : 0.0;
  } else if (!run.decided()) {
    SetUndecided(run, control, result);
  } else {
    result.verdict = Verdict::kFree;
    result.free_prefix = nseg == 1 ? 1.0 : static_cast<double>(nseg);
  }
  return result;
}

}  // namespace adcc::internal
