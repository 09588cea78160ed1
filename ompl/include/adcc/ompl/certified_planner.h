// Certified planning for any OMPL planner (the laziness of SBL / A-SBL, METHOD.md 6, "lazy
// edges, whole candidate path checked at once", applied to any planner): an ompl::base::Planner
// that wraps another. The wrapped planner plans with a cheap sampled motion validator
// (DiscreteMotionValidator at `fraction`, over the state validity checker of the space
// information given); adcc then certifies only the path it returns, as one request through the
// planner seam (PathChecker::CheckPath: in process, or one streamed request to adccd). Each
// segment the certificate rejects is re-planned between its waypoints, at a finer fraction
// each time the same stretch is rejected again, and spliced in; the repaired path is certified
// again, its surviving segments answered from the partial-queue cache. Only a path adcc
// certified free is ever added to the problem definition (exact, never approximate).
//
//   auto planner = std::make_shared<adcc::ompl::CertifiedPlanner>(ss.getSpaceInformation(),
//       [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); },
//       adcc::ompl::LocalCheckers(scene));
//   ss.setPlanner(planner);
//
// The state space must be a RealVectorStateSpace in the PathChecker's configuration order
// (MakeStateSpace). Statistics are planner progress properties (OMPL's Benchmark records them)
// and properties of getPlannerData().
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <ompl/base/Planner.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/ompl/state_space.h"  // MakeStateSpace, ToConfig, CopyToState
#include "adcc/ompl/thread_checkers.h"

namespace adcc::ompl {

/// Makes the wrapped planner on a space information (called for the candidate and per repair).
using PlannerFactory = std::function<::ompl::base::PlannerPtr(const ::ompl::base::SpaceInformationPtr&)>;

struct CertifiedPlannerOptions {
  /// The certificate's options (the partial-queue cache on: repaired paths resume it).
  CheckOptions check;
  /// The sampled validator's longest-valid-segment fraction; a stretch rejected d times is
  /// re-planned at fraction * repair_factor^d (d <= max_repair_depth) ...
  double fraction = 0.01;
  double repair_factor = 0.1;
  int max_repair_depth = 5;
  /// ... and from depth certified_repair_depth on with adcc's MotionValidator (this planner's
  /// checker, options `check`) instead of a sampled one: a stretch the sampler got wrong is
  /// re-planned with certified edges, whose queues the next certification finds in the cache.
  /// Finer and finer sampling alone can take the whole time on a thin obstacle (measured on
  /// ur10_thin: repairs at fractions 1e-4 and 1e-5 ran out the 2 s). Measured on the 700
  /// MotionBenchMaker problems (bench/results/mbm_tuning.md): the first repair with certified
  /// edges (1) took a repaired problem's median from 39 to 15 ms on bookshelf_small and from
  /// 149 to 42 ms on bookshelf_tall against a first repair at fraction 0.001 (2): a rejected
  /// stretch is short, its goal often in a pocket, where a sampled tree at 10x the resolution
  /// pays for every state it grows and a certified edge mostly for the close ones.
  int certified_repair_depth = 1;
  /// A certified repair first runs the wrapped planner with its range (if it has one) scaled by
  /// this, for a repair's time (below), then with its own range until the planner's end.
  /// A rejected stretch is short and often ends in a pocket (a goal between shelf boards) that
  /// only short motions leave; RRTConnect's default range (a fifth of the space's extent)
  /// mostly proposes motions that collide. Measured on MotionBenchMaker (mbm_tuning.md): 0.1
  /// took bookshelf_tall's repaired median from 42 to 25 ms, and bookshelf_small 93, which the
  /// full range did not solve in 10 s, in 3.7 s.
  double certified_repair_range = 0.1;
  /// A sampled repair (depth below certified_repair_depth) gets max(min_repair_seconds,
  /// repair_time_factor x the first candidate's planning time). Two waypoints of a candidate
  /// can be hard to join (one in a pocket reachable from elsewhere: measured on MotionBenchMaker's
  /// cage and bookshelves, repairs ran out the 10 s that a new candidate needed 1-3 s of), so a
  /// repair that takes longer gives up: the stretch is re-planned from its first waypoint to the
  /// goal instead, and when that fails too, a new candidate is planned from the start. Both
  /// keep the stretch's depth, so repeated rejections still refine. A certified repair's short
  /// motions get the same time; then it is not capped (it is the way through where sampling
  /// keeps failing).
  double min_repair_seconds = 0.5;
  /// (With certified_repair_depth > 1 only.) A new candidate from the start that failed at its
  /// depth for twice a repair's time is
  /// planned again with certified edges, the wrapped planner's range (if it has one) scaled by
  /// this: a goal in a pocket is left by short motions only.
  double escalation_range = 0.1;
  double repair_time_factor = 1.0;
  /// Thin the sampled path with OMPL's reduceVertices before certifying (fewer, shorter
  /// segments; measured: certification 26 instead of 66 ms per query on ur10_thin).
  bool simplify = true;
  /// Seconds the wrapped planner plans the first candidate: 0 stops it at its first exact
  /// solution (what a feasibility planner does anyway); an optimizing planner (RRT*, BIT*)
  /// gets this long to improve it, the rest of the time goes to certification and repairs.
  double plan_time = 0;
};

class CertifiedPlanner : public ::ompl::base::Planner {
 public:
  struct Statistics {
    std::atomic<uint64_t> candidates{0};      ///< sampled plans (the first candidate and repairs)
    std::atomic<uint64_t> certifications{0};  ///< CheckPath requests
    std::atomic<uint64_t> repairs{0};         ///< stretches re-planned after a rejection
    // The next three happen only to sampled repairs (certified_repair_depth > 1).
    std::atomic<uint64_t> widened{0};         ///< repairs given up and re-planned to the goal
    std::atomic<uint64_t> restarts{0};        ///< ... and given up again: a new candidate
    std::atomic<uint64_t> escalations{0};     ///< ... which failed too: certified edges from then on
    std::atomic<uint64_t> certify_ns{0};      ///< wall time inside the PathChecker
    std::atomic<uint64_t> bv_tests{0};        ///< adcc's BV tests over all certifications
    std::atomic<bool> certified{false};       ///< the last solve returned a certified path
  };

  CertifiedPlanner(const ::ompl::base::SpaceInformationPtr& si, PlannerFactory planner, PathCheckerFactory checkers,
                   CertifiedPlannerOptions options = {});
  ~CertifiedPlanner() override;

  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  /// Also drops the PathCheckers (and their caches): each query is certified afresh.
  void clear() override;
  void setup() override;
  /// The last certified path (or rejected candidate) as a chain, with the statistics as
  /// properties ("certifications INTEGER", ...).
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  const Statistics& statistics() const { return stats_; }
  const CertifiedPlannerOptions& options() const { return options_; }

 private:
  struct Inner;    // a sampled space information at one fraction
  class Forward;   // a PathChecker forwarding to another
  Inner& InnerAt(int depth);
  /// The wrapped planner's path from `from` to `to` (or to the problem's goal when null) at
  /// repair depth `depth`, as configurations; empty when it finds none before ptc. A planner
  /// with a "range" parameter has it scaled by `range_scale`; with range_scale != 1 and no
  /// range to scale, nothing is planned (empty).
  std::vector<Config> Sampled(int depth, const Config& from, const Config* to,
                              const ::ompl::base::PlannerTerminationCondition& ptc, bool first_candidate,
                              double range_scale = 1.0);

  PlannerFactory make_planner_;
  PathCheckerFactory factory_;
  ThreadCheckers checkers_;
  CertifiedPlannerOptions options_;
  std::vector<std::unique_ptr<Inner>> inner_;
  /// Remembers `path` as the last candidate (getPlannerData, the solution path).
  void Keep(const std::vector<Config>& path);

  std::shared_ptr<::ompl::geometric::PathGeometric> last_path_;
  Statistics stats_;
};

}  // namespace adcc::ompl
