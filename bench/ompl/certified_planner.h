// Lazy certified planning over OMPL (issue 9, planner level): the laziness of SBL / A-SBL
// (METHOD.md 6, "lazy edges, whole candidate path checked at once") applied to RRTConnect.
// The planner grows its trees with a cheap sampled motion validator; adcc then certifies only
// the path it returns, and every segment the certificate rejects is re-planned between its
// two (valid) waypoints at a finer sampling resolution and spliced in, until the whole path is
// certified or the time is up. Every path it returns is certified free by adcc; the sampled
// validator only decides how much certification work is wasted on bad candidates.
//
// The sampled path is thinned with OMPL's reduceVertices before it is certified.
// Certification goes through one DynamicChecker with a partial-queue cache, so the segments
// that survive a repair are answered from the cache when the repaired path is checked again.
// Header-only and OMPL-dependent, like adcc_motion_validator.h; benchmarks only for now.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/queue_cache.h"

namespace adcc::ompl_bridge {

struct CertifiedPlan {
  bool solved = false;  ///< a path whose every segment adcc certified free
  std::vector<Config> path;
  int repairs = 0;          ///< segments re-planned after the certificate rejected them
  int certifications = 0;   ///< CheckPath calls
  CheckStats certify_work;  ///< adcc's work over all of them
};

class CertifiedPlanner {
 public:
  /// `state_valid` is the sampled planner's state validity check (q in the scene's dof order).
  /// `fraction` is its longest-valid-segment fraction; repairs use `fraction * repair_factor`.
  CertifiedPlanner(std::shared_ptr<const CompiledScene> scene, std::function<bool(const double*)> state_valid,
                   CheckOptions options = {}, double fraction = 0.01, double repair_factor = 0.1)
      : checker_(scene, std::make_shared<QueueCache>()),
        valid_(std::move(state_valid)),
        options_(options),
        fraction_(fraction),
        repair_factor_(repair_factor) {
    const size_t n = scene->dof();
    space_ = std::make_shared<ompl::base::RealVectorStateSpace>(n);
    ompl::base::RealVectorBounds bounds(n);
    for (size_t i = 0; i < n; ++i) {
      bounds.setLow(i, scene->dofs()[i].lower);
      bounds.setHigh(i, scene->dofs()[i].upper);
    }
    space_->setBounds(bounds);
    options_.use_cache = true;
  }

  CertifiedPlan Plan(const Config& start, const Config& goal, double seconds) {
    using Clock = std::chrono::steady_clock;
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    auto left = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
    checker_.cache()->Clear();  // per query, so that queries are measured independently
    CertifiedPlan out;
    out.path = Sampled(start, goal, fraction_, left());
    std::vector<int> depth(out.path.empty() ? 0 : out.path.size() - 1, 0);  // repairs behind each segment
    while (!out.path.empty() && left() > 0) {
      CheckControl control;
      control.deadline = deadline;
      const CheckResult r = checker_.CheckPath(out.path, options_, ws_, control);
      ++out.certifications;
      out.certify_work += r.stats;
      if (r.verdict == Verdict::kFree) {
        out.solved = true;
        return out;
      }
      if (r.verdict != Verdict::kColliding) break;  // undecided (out of time) or invalid
      // Re-plan the rejected segment between its waypoints, finer each time the same stretch
      // is rejected again (a detour that is the segment itself is then sampled more densely,
      // until the sampling sees what the certificate saw), and splice the detour in.
      const auto k = static_cast<size_t>(r.witness->segment);
      const int d = std::min(depth[k] + 1, kMaxDepth);
      double f = fraction_;
      for (int i = 0; i < d; ++i) f *= repair_factor_;
      std::vector<Config> detour = Sampled(out.path[k], out.path[k + 1], f, left());
      if (detour.size() < 2) break;
      ++out.repairs;
      const auto at = static_cast<long>(k);
      out.path.erase(out.path.begin() + at, out.path.begin() + at + 2);
      out.path.insert(out.path.begin() + at, detour.begin(), detour.end());
      depth.erase(depth.begin() + at);
      depth.insert(depth.begin() + at, detour.size() - 1, d);
    }
    out.path.clear();
    return out;
  }

 private:
  // RRTConnect with OMPL's DiscreteMotionValidator at `fraction`: the raw path's waypoints
  // (start and goal included), or empty when it finds none in time.
  std::vector<Config> Sampled(const Config& a, const Config& b, double fraction, double seconds) {
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    if (seconds <= 0) return {};
    og::SimpleSetup ss(space_);
    ss.setStateValidityChecker(
        [this](const ob::State* s) { return valid_(s->as<ob::RealVectorStateSpace::StateType>()->values); });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(fraction);
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    const size_t n = space_->getDimension();
    ob::ScopedState<> s(space_), g(space_);
    for (size_t i = 0; i < n; ++i) {
      s[i] = a[static_cast<Eigen::Index>(i)];
      g[i] = b[static_cast<Eigen::Index>(i)];
    }
    ss.setStartAndGoalStates(s, g);
    if (ss.solve(seconds) != ob::PlannerStatus::EXACT_SOLUTION) return {};
    // Fewer, shorter segments to certify: drop the waypoints the sampled validator can skip
    // (PathSimplifier::reduceVertices; measured: certification 26 instead of 66 ms per query
    // on ur10_thin, median planning time 7.5 instead of 34 ms).
    og::PathGeometric& raw = ss.getSolutionPath();
    og::PathSimplifier(ss.getSpaceInformation()).reduceVertices(raw);
    std::vector<Config> path;
    for (const ob::State* st : raw.getStates())
      path.push_back(Eigen::Map<const Config>(st->as<ob::RealVectorStateSpace::StateType>()->values,
                                              static_cast<Eigen::Index>(n)));
    path.front() = a;  // exactly the waypoints asked for
    path.back() = b;
    return path;
  }

  static constexpr int kMaxDepth = 5;  // fraction * repair_factor^5: 1e-7 of the extent by default
  DynamicChecker checker_;
  std::function<bool(const double*)> valid_;
  CheckOptions options_;
  double fraction_, repair_factor_;
  std::shared_ptr<ompl::base::RealVectorStateSpace> space_;
  CheckerWorkspace ws_;
};

}  // namespace adcc::ompl_bridge
