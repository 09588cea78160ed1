// Per-segment motion bounds shared by the adaptive and refined checkers.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_state.h"
#include "adcc/motion/cell_certificate.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::internal {

/// Motion bounds of one straight segment for every candidate pair (Lemma 2), split so that a
/// sub-segment's bound is `(t2 - t1) * along[p] + rounding[p]`.
///
/// `rounding` covers the computed configurations: each computed q(t) lies within 4 ulps of
/// |q_a| + |q_b| per joint of the exact point q*(t). Lemma 1 with etas at the computed q'(t1),
/// q'(t2) certifies the path q'(t1) -> q*(t1) -> q*(t2) -> q'(t2), whose bound is the scaled
/// part plus both detours. The detours do not shrink with the sub-segment, so they are not
/// scaled by t2 - t1.
struct SegmentBounds {
  std::vector<double> along;
  std::vector<double> rounding;
  double Sub(uint32_t p, double t1, double t2) const { return (t2 - t1) * along[p] + rounding[p]; }
};

/// For the first `npairs` candidate pairs: scene.pairs_for(epsilon + clearance).size().
inline SegmentBounds ComputeSegmentBounds(const CompiledScene& scene, size_t npairs, const Config& q_a,
                                          const Config& q_b) {
  const size_t n = scene.dof();
  std::vector<double> travel(n), detour(n);
  StraightTravel(q_a, q_b, travel.data());
  for (size_t k = 0; k < n; ++k)
    detour[k] = 4 * std::numeric_limits<double>::epsilon() * (std::abs(q_a[k]) + std::abs(q_b[k]));
  SegmentBounds b;
  b.along.resize(npairs);
  b.rounding.resize(npairs);
  for (size_t p = 0; p < b.along.size(); ++p) {
    b.along[p] = PairLambda(scene, scene.pairs()[p], travel.data());
    b.rounding[p] = 2 * PairLambda(scene, scene.pairs()[p], detour.data());
  }
  return b;
}

/// Marks a segment's state started with its motion bounds for the first `npairs` pairs; the
/// searches then seed its queue.
inline void StartSegment(const CompiledScene& scene, size_t npairs, SegmentState& st) {
  SegmentBounds b = ComputeSegmentBounds(scene, npairs, st.q_a, st.q_b);
  st.pair_lambda = std::move(b.along);
  st.pair_rounding = std::move(b.rounding);
  st.started = true;
}

/// What both searches (adaptive_search.h, refined_search.h) hold for one segment of one query.
struct SegmentSearch {
  SegmentSearch(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, SegmentState& st,
                uint32_t id)
      : scene_(scene),
        o_(o),
        ws_(ws),
        st_(st),
        id_(id),
        pairs_(scene.pairs_for(o.epsilon + o.clearance)),
        travel_(scene.dof()),
        use_cells_(o.use_cells && o.epsilon + o.clearance <= scene.cell_threshold()) {
    StraightTravel(st.q_a, st.q_b, travel_.data());
  }

  /// Cell certificates (motion/cell_certificate.h): pair p proven separated by more than
  /// epsilon + clearance over the whole sub-segment [t1, t2], no distance query needed.
  bool CellCertified(uint32_t p, double t1, double t2) const {
    return use_cells_ && CellsCertifySegment(scene_, p, st_.q_a.data(), st_.q_b.data(), t1, t2, o_.epsilon + o_.clearance);
  }

  /// Observation for benchmarks (CheckerWorkspace::pops_per_pair).
  void CountPop(uint32_t p) const {
    if (ws_.pops_per_pair != nullptr && p < ws_.pops_per_pair->size()) ++(*ws_.pops_per_pair)[p];
  }

  /// Lemma 2 over sub-segment [t1, t2] of pair p with the factors taken at its start
  /// (LocalLambda, METHOD.md 8), plus the rounding allowance. Never above SegmentBounds::Sub;
  /// it pays where the global alphas (over every configuration) are loose, as for an arm
  /// folded in while its base joint turns. The distances come from the workspace, once per
  /// configuration and object. From the start only: the end's rarely tighten it enough to
  /// pay (measured).
  double LocalSubLambda(uint32_t p, double t1, double t2, CheckStats& work) {
    const flat::PairRecord& pr = scene_.pairs()[p];
    const double slack = st_.pair_rounding[p];
    const auto [da, db] = ws_.AxisDistances(scene_, id_, t1, st_.q_a, st_.q_b, pr.a, pr.b, work);
    return LocalLambda(scene_, pr.a, pr.common_frame, da, travel_.data(), t2 - t1, slack) +
           LocalLambda(scene_, pr.b, pr.common_frame, db, travel_.data(), t2 - t1, slack) + slack;
  }

  const CompiledScene& scene_;
  const CheckOptions& o_;
  CheckerWorkspace& ws_;
  SegmentState& st_;
  uint32_t id_;
  std::span<const flat::PairRecord> pairs_;
  std::vector<double> travel_;  ///< |q_b - q_a| per dof
  bool use_cells_;
};

/// LocalSubLambda is tried only where the global bound fails inequality (1) by less than this
/// factor (lambda < kLocalBoundReach * (eta1 + eta2)); measured best among 1.5, 2, 4 and always.
inline constexpr double kLocalBoundReach = 2.0;

/// The clearance guarantee (METHOD.md 8): objects grown by mu / 2 each, i.e. a distance bound
/// computed with threshold epsilon + mu, minus mu. 0 means "collides, or closer than allowed".
inline double ClearanceEta(double d, double mu) { return d > mu ? d - mu : 0.0; }

/// The level pair p's cell certificate proves at configuration q when it can stand for the
/// pair's distance bound there (certified, at or above epsilon + clearance, and above the
/// clearance so that the eta left is positive), else -1. A lower bound on the distance: the
/// leaf's box holds q.
inline double SeedLevel(const CompiledScene& scene, const CheckOptions& o, const Config& q, uint32_t p) {
  if (!o.use_cells || o.epsilon + o.clearance > scene.cell_threshold()) return -1.0;
  const double level = CellLevelAt(scene, p, q.data());
  return level >= o.epsilon + o.clearance && level > o.clearance ? level : -1.0;
}

/// `query(pair, X_AB, epsilon + clearance, counters)` for candidate pair `p` at the frame
/// poses X, its work counted into `stats` as one distance query.
template <typename Query>
auto OnPair(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
            CheckStats& stats, Query&& query) {
  const flat::PairRecord& pr = scene.pairs()[p];
  const Pose X_AB = X[scene.objects()[pr.a].frame].inverse() * X[scene.objects()[pr.b].frame];
  CheckStats c;
  const auto answer = query(pr, X_AB, o.epsilon + o.clearance, c);
  stats.bv_tests += c.bv_tests;
  stats.tri_tests += c.tri_tests;
  ++stats.distance_queries;
  return answer;
}

/// eta of candidate pair `p` at the frame poses X (GREEDY-DIST with threshold epsilon +
/// clearance, then ClearanceEta), counting the work into `stats`.
inline double PairEta(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
                      DistanceWorkspace& ws, CheckStats& stats) {
  const double d = OnPair(scene, o, X, p, stats, [&](const flat::PairRecord& pr, const Pose& X_AB, double th, CheckStats& c) {
    return GreedyDistance(scene, pr.a, pr.b, X_AB, th, c, ws);
  });
  return ClearanceEta(d, o.clearance);
}

/// Whether candidate pair `p` is farther apart than epsilon + clearance at the frame poses X:
/// PairEta(...) > 0 without the bound's value (SeparatedBeyond), for a state check. (PairEta > 0
/// iff GREEDY-DIST > clearance iff it is > 0, as it is 0 or above epsilon + clearance; up to
/// rounding at the threshold, where this answer rests on a bound above epsilon + mu + slack.)
inline bool PairSeparated(const CompiledScene& scene, const CheckOptions& o, const std::vector<Pose>& X, uint32_t p,
                          DistanceWorkspace& ws, CheckStats& stats) {
  return OnPair(scene, o, X, p, stats, [&](const flat::PairRecord& pr, const Pose& X_AB, double th, CheckStats& c) {
    return SeparatedBeyond(scene, pr.a, pr.b, X_AB, th, c, ws);
  });
}

}  // namespace adcc::internal
