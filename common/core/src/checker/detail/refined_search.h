// REFINED-ADAPTIVE-BISECTION (Section VI, Fig. 15, 16) on one straight segment: queue entries
// are BV pairs, not object pairs, so a test resumes below the roots where the last one
// stopped, and only the BV pairs that fail inequality (1) are bisected.
//
// Every GREEDY-DIST2 tree of the segment is copied into the state's append-only node arena
// (SegmentState::nodes) and entries refer to nodes by index: no per-tree allocation or
// reference counting in the inner loop, and the whole queue is plain data that the
// partial-queue cache can keep, copy and reverse like the adaptive one.
#pragma once

#include <algorithm>
#include <limits>
#include <span>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_state.h"
#include "adcc/base/errors.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"
#include "checker/detail/path_queue.h"
#include "checker/detail/segment_bounds.h"

namespace adcc::internal {

class RefinedSearch : SegmentSearch {
 public:
  /// Per waypoint: the GREEDY-DIST2 tree of every candidate pair from its roots, or an empty
  /// tree where the pair is in contact (closer than epsilon + clearance) there; a one-node tree
  /// where a cell certificate holds the waypoint.
  using Seed = std::vector<GreedyTree>;
  static Seed SeedAt(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& /*ws*/, const Config& q,
                     CheckStats& stats) {
    std::vector<Pose> X;
    ForwardKinematics(scene, q.data(), X);
    ++stats.fk_configs;
    Seed trees(scene.pairs_for(o.epsilon + o.clearance).size());
    for (uint32_t p = 0; p < trees.size(); ++p) {
      // A cell certificate holding q stands for the tree: one root node whose bound is the
      // certified level (a lower bound on the distance there). Entries on it cannot descend
      // below the root, so they are certified by the cells or inequality (1), or bisected in
      // time, the halves getting real trees at their midpoints.
      const double level = SeedLevel(scene, o, q, p);
      if (level > 0.0) {
        trees[p].nodes.assign(1, GreedyTree::Node{0, 0, -1, 0, level});
        continue;
      }
      if (!TreeAt(scene, o, X, p, 0, 0, stats, trees[p])) trees[p].nodes.clear();
    }
    return trees;
  }

  RefinedSearch(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, SegmentState& st, uint32_t id)
      : SegmentSearch(scene, o, ws, st, id) {}

  // Section VI's lambda_c + lambda_c' on [t1, t2] for the BV pair of arena node n (of pair
  // p): the nodes' own Lemma 2 factors (never looser than the objects'), plus the
  // rounded-configuration allowance.
  double BvLambda(uint32_t p, int32_t n, double t1, double t2) const {
    return (t2 - t1) * st_.node_along[n] + st_.pair_rounding[p];
  }

  double Eta(int32_t n) const { return ClearanceEta(st_.nodes[n].bound, o_.clearance); }

  bool Start(const Seed& at_a, const Seed& at_b) {
    StartSegment(scene_, pairs_.size(), st_);
    st_.refined_heap.clear();
    st_.nodes.clear();
    st_.node_along.clear();
    // Seed every pair first, a contact as a single zero-bound node (never certified, always
    // bisected), so that with a colliding q_b the free prefix still comes from this queue.
    for (uint32_t p = 0; p < pairs_.size(); ++p) {
      const int32_t na = at_a[p].nodes.empty() ? ZeroNode(p, 0, 0) : Append(at_a[p], p);
      const int32_t nb = at_b[p].nodes.empty() ? ZeroNode(p, 0, 0) : Append(at_b[p], p);
      Push(0.0, 1.0, p, na, nb);
    }
    for (uint32_t p = 0; p < pairs_.size(); ++p) {
      if (at_a[p].nodes.empty() || at_b[p].nodes.empty()) {
        Collide(at_a[p].nodes.empty() ? 0.0 : 1.0, p);
        return false;
      }
    }
    return true;
  }

  double TopPriority() const {
    return st_.refined_heap.empty() ? -std::numeric_limits<double>::infinity() : st_.refined_heap[0].priority;
  }

  // One COLLISION-TEST (Fig. 16) on the top entry: depth-first over the intersection of its
  // two trees, pruning every BV pair that passes inequality (1), bisecting at the leaves.
  StepStatus Step() {
    auto& heap = st_.refined_heap;
    if (heap.empty()) return StepStatus::kFree;
    std::pop_heap(heap.begin(), heap.end());
    const RefinedEntry e = heap.back();
    heap.pop_back();
    ++work.queue_pops;
    CountPop(e.pair);
    // The cell certificates prove the whole object pair separated here: no BV pair below it
    // needs a test.
    if (CellCertified(e.pair, e.t1, e.t2)) return heap.empty() ? StepStatus::kFree : StepStatus::kOpen;
    StepStatus status = StepStatus::kOpen;
    Descend(e, [&](int32_t x1, int32_t x2, int32_t i, int32_t j) {
      const double tm = 0.5 * (e.t1 + e.t2);
      if (!(e.t1 < tm && tm < e.t2)) {
        status = StepStatus::kStuck;
        return false;
      }
      const int32_t mid = MidTree(tm, e.pair, i, j);
      if (mid < 0) {
        st_.Collide(tm, pairs_[e.pair].a, pairs_[e.pair].b);
        status = StepStatus::kColliding;
        return false;
      }
      Push(e.t1, tm, e.pair, x1, mid);
      Push(tm, e.t2, e.pair, mid, x2);
      return true;
    });
    if (status != StepStatus::kOpen) {  // back into the queue, uncertified: the free prefix must see it
      heap.push_back(e);
      std::push_heap(heap.begin(), heap.end());
      return status;
    }
    return heap.empty() ? StepStatus::kFree : StepStatus::kOpen;
  }

  // The certified-free prefix, as the adaptive search does it: entries worked in order of t1
  // (on a copy of the queue; trees it makes are appended to the arena and dropped after) for
  // at most `budget` pops or until `stop()`, a contact capping it.
  template <typename Stop>
  double FreePrefix(double cap, uint64_t budget, Stop stop, bool* proved_free) {
    const size_t arena = st_.nodes.size();
    std::vector<RefinedEntry> q = st_.refined_heap;
    auto later = [](const RefinedEntry& a, const RefinedEntry& b) { return a.t1 > b.t1; };
    auto push = [&](double t1, double t2, uint32_t p, int32_t n1, int32_t n2) {
      q.push_back({t1, t2, 0.0, p, n1, n2, 0});
      std::push_heap(q.begin(), q.end(), later);
    };
    std::make_heap(q.begin(), q.end(), later);
    bool stuck = false;
    for (uint64_t n = 0; n < budget && !stuck && !q.empty() && q.front().t1 < cap && !stop(); ++n) {
      std::pop_heap(q.begin(), q.end(), later);
      const RefinedEntry e = q.back();
      q.pop_back();
      ++work.queue_pops;
      if (CellCertified(e.pair, e.t1, e.t2)) continue;
      Descend(e, [&](int32_t x1, int32_t x2, int32_t i, int32_t j) {
        const double tm = 0.5 * (e.t1 + e.t2);
        if (!(e.t1 < tm && tm < e.t2)) {
          cap = std::min(cap, e.t1);
          stuck = true;
          return false;
        }
        const int32_t mid = MidTree(tm, e.pair, i, j);
        if (mid < 0) {
          cap = std::min(cap, tm);
          push(e.t1, tm, e.pair, x1, ZeroNode(e.pair, i, j));  // the half after the contact cannot extend it
        } else {
          push(e.t1, tm, e.pair, x1, mid);
          push(tm, e.t2, e.pair, mid, x2);
        }
        return true;
      });
    }
    double prefix = cap;
    for (const RefinedEntry& e : q) prefix = std::min(prefix, e.t1);
    if (proved_free != nullptr) *proved_free = !stuck && q.empty() && cap >= 1.0;
    st_.nodes.resize(arena);
    st_.node_along.resize(arena);
    return prefix;
  }

  void Collide(double t, uint32_t p) { st_.Collide(t, pairs_[p].a, pairs_[p].b); }

  CheckStats work;  // spent in this query on this segment

 private:
  // COLLISION-TEST's walk (Fig. 16) over the intersection of entry e's two trees: BV pairs that
  // pass inequality (1) are pruned, internal pairs descended, and at every surviving leaf pair
  // `bisect(x1, x2, i, j)` is called (nodes x1, x2 of BV pair (i, j)); false ends the walk.
  template <typename Bisect>
  void Descend(const RefinedEntry& e, Bisect bisect) {
    stack_.clear();
    stack_.emplace_back(e.n1, e.n2);
    double local = -1.0;
    while (!stack_.empty()) {
      const auto [x1, x2] = stack_.back();
      stack_.pop_back();
      // Copies: `bisect` may grow (and move) the arena.
      const GreedyTree::Node a = st_.nodes[x1];
      const GreedyTree::Node b = st_.nodes[x2];
      ADCC_ASSERT(a.i == b.i && a.j == b.j);  // both trees split the same BV pair the same way
      const double lambda = BvLambda(e.pair, x1, e.t1, e.t2);
      const double eta1 = Eta(x1), eta2 = Eta(x2);
      if (CertifiedSeparated(lambda, eta1, eta2)) continue;
      // The object pair's bound with factors taken at the entry's start (both are sound: the
      // smaller counts), computed once per entry, and only for a BV pair that fails by less
      // than kLocalBoundReach: further off, the tighter bound rarely certifies and costs more
      // than it saves (bench/results/breakdown.md).
      if (lambda < kLocalBoundReach * (eta1 + eta2)) {
        if (local < 0) local = LocalSubLambda(e.pair, e.t1, e.t2, work);
        if (local < lambda && CertifiedSeparated(local, eta1, eta2)) continue;
      }
      if (a.child >= 0 && b.child >= 0) {
        stack_.emplace_back(a.child, b.child);
        stack_.emplace_back(a.child + 1, b.child + 1);
        continue;
      }
      if (!bisect(x1, x2, a.i, a.j)) return;
    }
  }

  // GREEDY-DIST2 below BV pair (i, j) of pair p at poses X into `out`; false on contact (or
  // closer than epsilon + clearance), the tree then partial.
  static bool TreeAt(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
                     int32_t i, int32_t j, CheckStats& stats, GreedyTree& out) {
    const flat::PairRecord& pr = scene.pairs()[p];
    const Pose X_AB = X[scene.objects()[pr.a].frame].inverse() * X[scene.objects()[pr.b].frame];
    CheckStats c;
    const double d = GreedyDistanceTree(scene, pr.a, pr.b, X_AB, o.epsilon + o.clearance, i, j, c, out);
    stats.bv_tests += c.bv_tests;
    stats.tri_tests += c.tri_tests;
    ++stats.distance_queries;
    return ClearanceEta(d, o.clearance) > 0.0;
  }

  // The tree below BV pair (i, j) at q(tm), appended to the arena: its root's index, or -1 on
  // contact.
  int32_t MidTree(double tm, uint32_t p, int32_t i, int32_t j) {
    const auto& X = ws_.Poses(scene_, id_, tm, st_.q_a, st_.q_b, work);
    if (!TreeAt(scene_, o_, X, p, i, j, work, scratch_)) return -1;
    return Append(scratch_, p);
  }

  int32_t Append(const GreedyTree& t, uint32_t p) {
    const auto base = static_cast<int32_t>(st_.nodes.size());
    for (GreedyTree::Node n : t.nodes) {
      if (n.child >= 0) n.child += base;
      st_.nodes.push_back(n);
      st_.node_along.push_back(Along(p, n.i, n.j));
    }
    return base;
  }

  // A contact (or an unknown bound): never certified, always bisected.
  int32_t ZeroNode(uint32_t p, int32_t i, int32_t j) {
    st_.nodes.push_back({i, j, -1, 0, 0.0});
    st_.node_along.push_back(Along(p, i, j));
    return static_cast<int32_t>(st_.nodes.size() - 1);
  }

  double Along(uint32_t p, int32_t i, int32_t j) const {
    const flat::PairRecord& pr = pairs_[p];
    return NodeLambda(scene_, pr.a, i, pr.common_frame, travel_.data()) +
           NodeLambda(scene_, pr.b, j, pr.common_frame, travel_.data());
  }

  void Push(double t1, double t2, uint32_t p, int32_t n1, int32_t n2) {
    const double priority = BvLambda(p, n1, t1, t2) - Eta(n1) - Eta(n2);  // II-C
    st_.refined_heap.push_back({t1, t2, priority, p, n1, n2, 0});
    std::push_heap(st_.refined_heap.begin(), st_.refined_heap.end());
  }

  std::vector<std::pair<int32_t, int32_t>> stack_;
  GreedyTree scratch_;
};

}  // namespace adcc::internal
