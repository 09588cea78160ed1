// ADAPTIVE-BISECTION (Fig. 2) on one straight segment: a queue of (sub-segment, object pair)
// entries ordered by II-C's priority; an entry passing inequality (1) is certified, any other
// is bisected at its midpoint with a fresh GREEDY-DIST lower bound there.
#pragma once

#include <algorithm>
#include <limits>
#include <span>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_state.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "checker/detail/path_queue.h"
#include "checker/detail/segment_bounds.h"

namespace adcc::internal {

class AdaptiveSearch : SegmentSearch {
 public:
  /// What the path driver computes once per waypoint and hands to the two segments that meet
  /// there: eta of every candidate pair (0 = contact or closer than epsilon + clearance).
  /// Pairs whose cell certificate holds the waypoint take the certified level as their bound.
  using Seed = std::vector<double>;
  static Seed SeedAt(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, const Config& q,
                     CheckStats& stats) {
    std::vector<Pose> X;
    ForwardKinematics(scene, q.data(), X);
    ++stats.fk_configs;
    Seed eta(scene.pairs_for(o.epsilon + o.clearance).size());
    for (uint32_t p = 0; p < eta.size(); ++p) {
      // A cell certificate holding q is a distance bound already (no query).
      const double level = SeedLevel(scene, o, q, p);
      eta[p] = level > 0.0 ? ClearanceEta(level, o.clearance) : PairEta(scene, o, X, p, ws.distance, stats);
    }
    return eta;
  }

  AdaptiveSearch(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, SegmentState& st, uint32_t id)
      : SegmentSearch(scene, o, ws, st, id) {}

  // Lemma 2 on [t1, t2], rounded configurations included (segment_bounds.h).
  double SubLambda(uint32_t p, double t1, double t2) const {
    return (t2 - t1) * st_.pair_lambda[p] + st_.pair_rounding[p];
  }

  // Inequality (1) on entry e: the global bound first, then (only where it fails) the tighter
  // one with the factors taken at the entry's ends.
  bool Certified(const QueueEntry& e) {
    const double lambda = SubLambda(e.pair, e.t1, e.t2);
    if (CertifiedSeparated(lambda, e.eta1, e.eta2)) return true;
    if (CellCertified(e.pair, e.t1, e.t2)) return true;  // proven at compile time
    return lambda < kLocalBoundReach * (e.eta1 + e.eta2) &&
           CertifiedSeparated(LocalSubLambda(e.pair, e.t1, e.t2, work), e.eta1,
                              e.eta2);
  }

  // eta_ij(q(t)) by GREEDY-DIST with threshold epsilon + clearance; the clearance is then
  // taken off (objects grown by mu / 2 each, METHOD.md 8). 0 means "collides or too close".
  double Eta(double t, uint32_t p) {
    return PairEta(scene_, o_, ws_.Poses(scene_, id_, t, st_.q_a, st_.q_b, work), p, ws_.distance, work);
  }

  void Push(double t1, double t2, uint32_t p, double e1, double e2) {
    const double lambda = SubLambda(p, t1, t2);
    st_.heap.push_back({t1, t2, e1, e2, lambda - e1 - e2, p, 0});  // II-C ordering
    std::push_heap(st_.heap.begin(), st_.heap.end());
  }

  // Seeds the queue from the endpoint etas (all pairs); false if an endpoint collides.
  bool Start(const Seed& eta_a, const Seed& eta_b) {
    StartSegment(scene_, pairs_.size(), st_);
    // Seed first: with a colliding q_b the free prefix still comes from this queue.
    st_.heap.clear();
    for (uint32_t p = 0; p < pairs_.size(); ++p) Push(0.0, 1.0, p, eta_a[p], eta_b[p]);
    for (uint32_t p = 0; p < pairs_.size(); ++p) {
      if (eta_a[p] == 0.0 || eta_b[p] == 0.0) {
        Collide(eta_a[p] == 0.0 ? 0.0 : 1.0, p);
        return false;
      }
    }
    return true;
  }

  double TopPriority() const {
    return st_.heap.empty() ? -std::numeric_limits<double>::infinity() : st_.heap[0].priority;
  }

  // One iteration of Fig. 2's loop.
  StepStatus Step() {
    if (st_.heap.empty()) return StepStatus::kFree;
    std::pop_heap(st_.heap.begin(), st_.heap.end());
    const QueueEntry e = st_.heap.back();
    st_.heap.pop_back();
    ++work.queue_pops;
    CountPop(e.pair);
    if (Certified(e))  // inequality (1)
      return st_.heap.empty() ? StepStatus::kFree : StepStatus::kOpen;
    const double tm = 0.5 * (e.t1 + e.t2);
    if (!(e.t1 < tm && tm < e.t2)) {  // floating-point resolution reached: keep the entry
      st_.heap.push_back(e);
      std::push_heap(st_.heap.begin(), st_.heap.end());
      return StepStatus::kStuck;
    }
    const double em = Eta(tm, e.pair);
    if (em == 0.0) {
      st_.heap.push_back(e);  // still uncertified: the free prefix must see it
      std::push_heap(st_.heap.begin(), st_.heap.end());
      Collide(tm, e.pair);
      return StepStatus::kColliding;
    }
    Push(e.t1, tm, e.pair, e.eta1, em);
    Push(tm, e.t2, e.pair, em, e.eta2);
    return StepStatus::kOpen;
  }

  // The certified-free prefix (METHOD.md 8): every sub-segment not in the queue is certified
  // for every pair, so the prefix is the smallest t1 left in the queue. To extend it, the
  // entries are worked in order of t1 for at most `budget` pops or until `stop()` (the query's
  // budgets; it is called before each pop, with the queue not empty); a collision caps it.
  // Works on a copy of the queue: the cached state keeps the priority order.
  template <typename Stop>
  double FreePrefix(double cap, uint64_t budget, Stop stop, bool* proved_free) {
    std::vector<QueueEntry> q = st_.heap;
    auto later = [](const QueueEntry& a, const QueueEntry& b) { return a.t1 > b.t1; };
    std::make_heap(q.begin(), q.end(), later);
    for (uint64_t n = 0; n < budget && !q.empty() && q.front().t1 < cap && !stop(); ++n) {
      std::pop_heap(q.begin(), q.end(), later);
      const QueueEntry e = q.back();
      q.pop_back();
      ++work.queue_pops;
      if (Certified(e)) continue;
      const double tm = 0.5 * (e.t1 + e.t2);
      if (!(e.t1 < tm && tm < e.t2)) {
        cap = std::min(cap, e.t1);
        break;
      }
      const double em = Eta(tm, e.pair);
      for (const QueueEntry& half :
           {QueueEntry{e.t1, tm, e.eta1, em, 0, e.pair, 0}, QueueEntry{tm, e.t2, em, e.eta2, 0, e.pair, 0}}) {
        if (half.t1 == tm && em == 0.0) continue;  // starts at a collision: cannot extend
        q.push_back(half);
        std::push_heap(q.begin(), q.end(), later);
      }
      if (em == 0.0) cap = std::min(cap, tm);
    }
    double prefix = cap;
    for (const QueueEntry& e : q) prefix = std::min(prefix, e.t1);
    if (proved_free != nullptr) *proved_free = q.empty() && cap >= 1.0;
    return prefix;
  }

  void Collide(double t, uint32_t p) { st_.Collide(t, pairs_[p].a, pairs_[p].b); }

  CheckStats work;  // spent in this query on this segment

 private:
};

}  // namespace adcc::internal
