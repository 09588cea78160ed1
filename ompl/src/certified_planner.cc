#include "adcc/ompl/certified_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <thread>

#include "adcc/base/errors.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_space.h"

namespace adcc::ompl {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

// A copy of the state space per fraction: the fraction lives in the state space
// (setLongestValidSegmentFraction), so fractions cannot share one. States of equal-dimension
// RealVectorStateSpaces have one layout; they cross between the copies as configurations.
struct CertifiedPlanner::Inner {
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
};

namespace {

uint64_t Ns(std::chrono::steady_clock::duration d) {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
}

// Sets `cancel` once ptc says stop, so that a certification in flight (local or remote)
// stops with it: PathCheckControl polls a flag, OMPL's condition is a function.
class PtcWatch {
 public:
  explicit PtcWatch(const ob::PlannerTerminationCondition& ptc)
      : thread_([this, &ptc] {
          while (!done_.load()) {
            if (ptc()) {
              cancel_.store(true);
              return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
        }) {}
  ~PtcWatch() {
    done_.store(true);
    thread_.join();
  }
  const std::atomic<bool>* cancel() const { return &cancel_; }

 private:
  std::atomic<bool> done_{false}, cancel_{false};
  std::thread thread_;
};

}  // namespace

// Another PathChecker's answers (the solving thread's checker, for certified repairs).
class CertifiedPlanner::Forward final : public PathChecker {
 public:
  explicit Forward(PathChecker& to) : to_(to) {}
  const PlanningSpace& space() const override { return to_.space(); }
  std::vector<CheckResult> Check(const std::vector<std::vector<Config>>& paths, const CheckOptions& options,
                                 const PathCheckControl& control) override {
    return to_.Check(paths, options, control);
  }
  std::vector<CheckResult> CheckConfigs(const std::vector<Config>& configs, const CheckOptions& options,
                                        const PathCheckControl& control) override {
    return to_.CheckConfigs(configs, options, control);
  }

 private:
  PathChecker& to_;
};

CertifiedPlanner::CertifiedPlanner(const ob::SpaceInformationPtr& si, PlannerFactory planner,
                                   PathCheckerFactory checkers, CertifiedPlannerOptions options)
    : ob::Planner(si, "adccCertified"),
      make_planner_(std::move(planner)),
      factory_(checkers),
      checkers_(std::move(checkers)),
      options_(options) {
  if (!make_planner_) throw InputError("<ompl>", "planner", "CertifiedPlanner needs a planner factory");
  if (si->getStateSpace()->getType() != ob::STATE_SPACE_REAL_VECTOR)
    throw InputError("<ompl>", "state space", "CertifiedPlanner needs a RealVectorStateSpace (MakeStateSpace)");
  if (!(options_.fraction > 0 && options_.fraction <= 1) || !(options_.repair_factor > 0 && options_.repair_factor < 1))
    throw InputError("<ompl>", "fraction", "fraction must be in (0, 1] and repair_factor in (0, 1)");
  if (!(options_.certified_repair_range > 0) || !(options_.escalation_range > 0))
    throw InputError("<ompl>", options_.certified_repair_range > 0 ? "escalation_range" : "certified_repair_range",
                     "certified_repair_range and escalation_range must be > 0");
  if (!(options_.min_repair_seconds >= 0) || !(options_.repair_time_factor >= 0))
    throw InputError("<ompl>", "min_repair_seconds",
                     "min_repair_seconds and repair_time_factor must be numbers >= 0");
  options_.check.use_cache = true;
  options_.max_repair_depth = std::clamp(options_.max_repair_depth, 0, 12);
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  auto add = [this](const char* name, const std::atomic<uint64_t>& v) {
    addPlannerProgressProperty(name, [&v] { return std::to_string(v.load()); });
  };
  add("candidates INTEGER", stats_.candidates);
  add("certifications INTEGER", stats_.certifications);
  add("repairs INTEGER", stats_.repairs);
  add("widened repairs INTEGER", stats_.widened);
  add("restarts INTEGER", stats_.restarts);
  add("escalations INTEGER", stats_.escalations);
  add("certify ns INTEGER", stats_.certify_ns);
  add("certify bv tests INTEGER", stats_.bv_tests);
}

CertifiedPlanner::~CertifiedPlanner() = default;

void CertifiedPlanner::setup() {
  ob::Planner::setup();
  if (checkers_.space().dof() != si_->getStateDimension())
    throw InputError("<ompl>", "state space",
                     "the state space has " + std::to_string(si_->getStateDimension()) +
                         " dimensions, the PathChecker's configuration " + std::to_string(checkers_.space().dof()));
}

void CertifiedPlanner::clear() {
  ob::Planner::clear();
  inner_.clear();  // its certified repairs forward to the checkers dropped next
  checkers_.Reset();
  last_path_.reset();
}

CertifiedPlanner::Inner& CertifiedPlanner::InnerAt(int depth) {
  while (static_cast<int>(inner_.size()) <= depth) {
    auto in = std::make_unique<Inner>();
    const unsigned n = si_->getStateDimension();
    in->space = std::make_shared<ob::RealVectorStateSpace>(n);
    in->space->setBounds(si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds());
    // The wrapped planner samples with the problem space's sampler (a caller's allocator and
    // seeding included); it samples states of the same layout.
    in->space->setStateSamplerAllocator(
        [outer = si_->getStateSpace()](const ob::StateSpace*) { return outer->allocStateSampler(); });
    in->si = std::make_shared<ob::SpaceInformation>(in->space);
    in->si->setStateValidityChecker(si_->getStateValidityChecker());
    const int d = static_cast<int>(inner_.size());
    in->si->setStateValidityCheckingResolution(options_.fraction * std::pow(options_.repair_factor, static_cast<double>(d)));
    if (d >= options_.certified_repair_depth) {
      // Certified edges through this planner's own checker on the solving thread (its cache:
      // the next certification resumes these queues), a checker of their own on any other
      // thread a wrapped planner may run.
      const std::thread::id solver = std::this_thread::get_id();
      PathCheckerFactory borrow = [this, solver]() -> std::unique_ptr<PathChecker> {
        if (std::this_thread::get_id() == solver) return std::make_unique<Forward>(checkers_.Get());
        return factory_();
      };
      in->si->setMotionValidator(std::make_shared<MotionValidator>(in->si, std::move(borrow), options_.check));
    }
    in->si->setup();
    inner_.push_back(std::move(in));
  }
  return *inner_[static_cast<size_t>(depth)];
}

std::vector<Config> CertifiedPlanner::Sampled(int depth, const Config& from, const Config* to,
                                              const ob::PlannerTerminationCondition& ptc, bool first_candidate,
                                              double range_scale) {
  if (ptc()) return {};
  Inner& in = InnerAt(depth);
  auto pdef = std::make_shared<ob::ProblemDefinition>(in.si);
  ob::ScopedState<> s(in.space);
  CopyToState(from, s.get());
  pdef->addStartState(s);
  if (to != nullptr) {
    ob::ScopedState<> g(in.space);
    CopyToState(*to, g.get());
    pdef->setGoalState(g);
  } else {
    // The problem's own goal (any goal type): its states are read through the outer space,
    // whose states have the inner ones' layout.
    pdef->setGoal(pdef_->getGoal());
    if (pdef_->hasOptimizationObjective()) pdef->setOptimizationObjective(pdef_->getOptimizationObjective());
  }
  ob::PlannerPtr planner = make_planner_(in.si);
  if (!planner) throw InputError("<ompl>", "planner", "the planner factory returned null");
  planner->setProblemDefinition(pdef);
  planner->setup();
  if (range_scale != 1.0) {
    // Nothing to scale (a planner without a range, or an unset one): asked for shorter motions
    // only, the caller plans with the planner as it is instead of running it twice.
    const double range = planner->params().hasParam("range")
                             ? std::stod(planner->params().getParams().at("range")->getValue())
                             : 0.0;
    if (!(range > 0)) return {};
    planner->params().setParam("range", std::to_string(range * range_scale));
  }
  ++stats_.candidates;
  // Repairs (and feasibility candidates) stop at the first exact solution; an optimizing
  // planner's candidate may improve for plan_time seconds.
  const ob::PlannerTerminationCondition stop =
      first_candidate && options_.plan_time > 0
          ? ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(options_.plan_time))
          : ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef));
  planner->solve(stop);
  if (!pdef->hasExactSolution()) return {};
  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  if (options_.simplify) og::PathSimplifier(in.si).reduceVertices(path);
  std::vector<Config> out;
  const size_t n = si_->getStateDimension();
  for (const ob::State* st : path.getStates()) out.push_back(ToConfig(st, n));
  if (out.size() < 2) return {};
  out.front() = from;  // exactly the waypoints asked for
  if (to != nullptr) out.back() = *to;
  return out;
}

ob::PlannerStatus CertifiedPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  stats_.certified = false;
  last_path_.reset();
  if (pdef_->getStartStateCount() == 0) return ob::PlannerStatus::INVALID_START;
  if (!pdef_->getGoal()) return ob::PlannerStatus::INVALID_GOAL;
  PathChecker& checker = checkers_.Get();
  const PlanningSpace& space = checker.space();
  const size_t n = space.dof();
  PtcWatch watch(ptc);
  PathCheckControl control;
  control.cancel = watch.cancel();

  // The first start state adcc certifies free (a candidate from any other could never be).
  Config start;
  for (unsigned i = 0; i < pdef_->getStartStateCount() && start.size() == 0; ++i) {
    Config q = ToConfig(pdef_->getStartState(i), n);
    if (StateProblem(space, q).empty() && checker.IsFree(q, options_.check)) start = std::move(q);
  }
  if (start.size() == 0) {
    // (OMPL_WARN names ompl::msg unqualified, which adcc::ompl shadows here.)
    ::ompl::msg::log(__FILE__, __LINE__, ::ompl::msg::LOG_WARN, "%s: no start state is certified free", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }

  const auto t_candidate = std::chrono::steady_clock::now();
  std::vector<Config> path = Sampled(0, start, nullptr, ptc, true);
  const double candidate_s = 1e-9 * double(Ns(std::chrono::steady_clock::now() - t_candidate));
  ::ompl::msg::log(__FILE__, __LINE__, ::ompl::msg::LOG_DEBUG, "%s: first candidate of %zu waypoints after %.0f ms",
                   getName().c_str(), path.size(), 1e3 * candidate_s);
  const double repair_cap = std::max(options_.min_repair_seconds, options_.repair_time_factor * candidate_s);
  std::vector<int> depth(path.empty() ? 0 : path.size() - 1, 0);  // repairs behind each segment
  while (!path.empty() && !ptc()) {
    const auto t0 = std::chrono::steady_clock::now();
    const CheckResult r = checker.CheckPath(path, options_.check, control);
    stats_.certify_ns += Ns(std::chrono::steady_clock::now() - t0);
    ++stats_.certifications;
    stats_.bv_tests += r.stats.bv_tests;
    Keep(path);
    if (r.verdict == Verdict::kFree) {
      pdef_->addSolutionPath(std::make_shared<og::PathGeometric>(*last_path_), false, 0.0, getName());
      stats_.certified = true;
      return ob::PlannerStatus::EXACT_SOLUTION;
    }
    if (r.verdict != Verdict::kColliding || !r.witness) break;  // undecided (time) or invalid
    // The stretch to re-plan: the rejected segment, widened past any inner waypoint that is
    // itself not certified (closer than epsilon + mu: no detour through it can be certified).
    size_t lo = static_cast<size_t>(std::clamp<int32_t>(r.witness->segment, 0, static_cast<int32_t>(path.size()) - 2));
    size_t hi = lo + 1;
    while (hi + 1 < path.size() && !checker.IsFree(path[hi], options_.check)) ++hi;
    while (lo > 0 && !checker.IsFree(path[lo], options_.check)) --lo;
    // A goal state the sampled planner reached but adcc does not certify: re-plan this
    // stretch to the problem's goal instead (it may offer other states).
    const bool to_goal = hi + 1 == path.size() && !checker.IsFree(path[hi], options_.check);
    int d = 0;
    for (size_t k = lo; k < hi; ++k) d = std::max(d, depth[k]);
    d = std::min(d + 1, options_.max_repair_depth);
    ::ompl::msg::log(__FILE__, __LINE__, ::ompl::msg::LOG_DEBUG,
                     "%s: a path of %zu waypoints collides in segment %d at t = %.3f; re-planning waypoints %zu-%zu%s "
                     "at depth %d",
                     getName().c_str(), path.size(), int(r.witness->segment), r.witness->t, lo, hi,
                     to_goal ? " (to the goal)" : "", d);
    const bool capped = d < options_.certified_repair_depth;
    auto attempt = [&](const Config& from, const Config* to) {
      const auto t_repair = std::chrono::steady_clock::now();
      const auto for_a_repair = ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(repair_cap));
      std::vector<Config> out;
      if (capped) {
        out = Sampled(d, from, to, for_a_repair, false);
      } else {
        // Certified: short motions first, for a repair's time (a rejected stretch often ends in
        // a pocket that long ones do not leave), then the planner's own range, uncapped (a
        // roadmap planner's range is its connection radius: LazyPRM's roadmap falls apart
        // at a tenth of it).
        if (options_.certified_repair_range != 1.0)
          out = Sampled(d, from, to, for_a_repair, false, options_.certified_repair_range);
        if (out.size() < 2) out = Sampled(d, from, to, ptc, false);
      }
      ::ompl::msg::log(__FILE__, __LINE__, ::ompl::msg::LOG_DEBUG, "%s: repair to %s %s after %.0f ms (%zu waypoints)",
                       getName().c_str(), to == nullptr ? "the goal" : "the next waypoint",
                       out.size() < 2 ? "failed" : "found", 1e-6 * double(Ns(std::chrono::steady_clock::now() - t_repair)),
                       out.size());
      return out;
    };
    std::vector<Config> detour = attempt(path[lo], to_goal ? nullptr : &path[hi]);
    if (detour.size() < 2 && capped && !ptc() && !to_goal) {
      // Its two waypoints would not join in time: the rest of the way from the first instead.
      ++stats_.widened;
      hi = path.size() - 1;
      detour = attempt(path[lo], nullptr);
    }
    if (detour.size() < 2 && capped && !ptc()) {
      // Nothing joins from there either: a new candidate from the start, at this depth, for
      // twice a repair's time ...
      ++stats_.restarts;
      lo = 0;
      hi = path.size() - 1;
      detour = Sampled(d, start, nullptr,
                       ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(2 * repair_cap)),
                       false);
      if (detour.size() < 2 && !ptc()) {
        // ... and when that fails too, with certified edges from here on. Measured on
        // MotionBenchMaker's bookshelf_small 93: a goal in a pocket that no long motion at the
        // finer sampling leaves, where the sampled restart grew 9,650 start states and no goal
        // state in the 10 s, and every later stretch kept failing the same way.
        ++stats_.escalations;
        d = std::max(d, options_.certified_repair_depth);
        detour = Sampled(d, start, nullptr, ptc, false, options_.escalation_range);
        if (detour.size() < 2) detour = Sampled(d, start, nullptr, ptc, false);  // no range to scale (or out of time)
      }
    }
    if (detour.size() < 2) break;
    ++stats_.repairs;
    const auto at = static_cast<std::ptrdiff_t>(lo);
    path.erase(path.begin() + at, path.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
    path.insert(path.begin() + at, detour.begin(), detour.end());
    depth.erase(depth.begin() + at, depth.begin() + static_cast<std::ptrdiff_t>(hi));
    depth.insert(depth.begin() + at, detour.size() - 1, d);
  }
  return ob::PlannerStatus::TIMEOUT;
}

void CertifiedPlanner::Keep(const std::vector<Config>& path) {
  auto kept = std::make_shared<og::PathGeometric>(si_);
  ob::State* st = si_->allocState();
  for (const Config& q : path) {
    CopyToState(q, st);
    kept->append(st);  // copies
  }
  si_->freeState(st);
  last_path_ = std::move(kept);
}

void CertifiedPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // PlannerData keeps pointers to the states: they are last_path_'s, alive until clear().
  if (last_path_ && last_path_->getStateCount() >= 2) {
    const auto& states = last_path_->getStates();
    const unsigned tag = stats_.certified ? 1 : 0;  // 1: a certified path, 0: a rejected candidate
    data.addStartVertex(ob::PlannerDataVertex(states.front(), static_cast<int>(tag)));
    data.addGoalVertex(ob::PlannerDataVertex(states.back(), static_cast<int>(tag)));
    for (size_t i = 1; i < states.size(); ++i)
      data.addEdge(ob::PlannerDataVertex(states[i - 1], static_cast<int>(tag)),
                   ob::PlannerDataVertex(states[i], static_cast<int>(tag)));
  }
  data.properties["certified BOOLEAN"] = stats_.certified ? "1" : "0";
  data.properties["candidates INTEGER"] = std::to_string(stats_.candidates.load());
  data.properties["certifications INTEGER"] = std::to_string(stats_.certifications.load());
  data.properties["repairs INTEGER"] = std::to_string(stats_.repairs.load());
  data.properties["widened repairs INTEGER"] = std::to_string(stats_.widened.load());
  data.properties["restarts INTEGER"] = std::to_string(stats_.restarts.load());
  data.properties["escalations INTEGER"] = std::to_string(stats_.escalations.load());
  data.properties["certify ns INTEGER"] = std::to_string(stats_.certify_ns.load());
  data.properties["certify bv tests INTEGER"] = std::to_string(stats_.bv_tests.load());
}

}  // namespace adcc::ompl
