// Peer benchmark, planner level (issue 9): OMPL's RRTConnect on seeded random start/goal queries
// in thin-obstacle cells (bench/cells/README.md), with (a) DiscreteMotionValidator over FCL at
// fractions 0.01 and 0.001 and (b) adcc as the motion validator (adcc::ompl::MotionValidator,
// ompl/), and (c) lazy certified planning (adcc::ompl::CertifiedPlanner around RRTConnect:
// sampled at 0.01, then only the returned path certified and its rejected segments re-planned).
// Every returned path is then checked with adcc's refined checker at epsilon 0: paths not
// certified free are counted.
//
//   build/bench/adcc_bench_peer_planner [--queries 15] [--cells ur10_thin,franka_fer_thin] [--time 2]
//
// Writes bench/results/peer_planner.{md,csv}.
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <numeric>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sstream>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "support/fcl_checker.h"
#include "cells/cells.h"
#include "support/checker_bench.h"
#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_space.h"

namespace {

using namespace adcc;
namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;
using adcc::bench::FclChecker;

struct Stats {
  std::string validator;
  size_t solved = 0, queries = 0, not_certified = 0, colliding = 0;
  std::vector<double> times;
  // A solved query: its time, and its path's check by adcc's refined checker at epsilon 0.
  void Solved(double ms, const CheckResult& verified) {
    ++solved;
    times.push_back(ms);
    not_certified += verified.verdict != Verdict::kFree;
    colliding += verified.verdict == Verdict::kColliding;
  }
};

// One table row (and CSV line) per validator: solved, median and mean planning time, and the
// paths adcc's refined checker at epsilon 0 does not certify free.
void Report(const std::string& cell, const Stats& st, std::ostringstream& md, std::ostringstream& csv) {
  std::vector<double> t = st.times;
  std::sort(t.begin(), t.end());
  const double median = t.empty() ? 0 : t[t.size() / 2];
  const double mean = t.empty() ? 0 : std::accumulate(t.begin(), t.end(), 0.0) / t.size();
  char line[320];
  std::snprintf(line, sizeof line, "| %s | %s | %zu/%zu | %.1f | %.1f | %zu (%zu) |\n", cell.c_str(),
                st.validator.c_str(), st.solved, st.queries, median, mean, st.not_certified, st.colliding);
  md << line;
  std::fprintf(stderr, "%s", line);
  csv << cell << "," << st.validator << "," << st.queries << "," << st.solved << "," << median << "," << mean << ","
      << st.not_certified << "," << st.colliding << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  auto args =
      bench::Args(argc, argv, {{"queries", "15"}, {"cells", "ur10_thin,franka_fer_thin"}, {"time", "2"}, {"seed", "1"}},
                  "[--queries N] [--cells a,b] [--time SECONDS] [--seed S]");
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_ERROR);
  const uint64_t seed = std::stoull(args["seed"]);
  ::ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  const size_t nq = std::stoul(args["queries"]);
  const double limit = std::stod(args["time"]);
  const std::string models = bench::ModelsDir();
  if (models.empty()) {
    std::fprintf(stderr, "shared models not found: the planner benchmark needs them; nothing to do\n");
    return 0;
  }
  std::ostringstream md, csv, lazy_notes;
  md << "# Peer benchmark, planner level: RRTConnect with OMPL + FCL vs adcc as motion validator\n\nMachine: "
     << bench::CpuName() << " (shared). Command: `build/bench/adcc_bench_peer_planner --queries " << nq << " --time "
     << limit << "`. " << nq << " seeded start/goal pairs (free by a static check) per cell, RRTConnect with its "
     << "default range, " << limit << " s per query, raw paths (no simplification). Paths are then checked with "
     << "adcc's refined checker at epsilon 0 (time budget 10 s per path).\n\n"
     << "| cell | validator | solved | median ms | mean ms | paths not certified free (colliding) |\n"
     << "|---|---|---|---|---|---|\n";
  csv << "cell,validator,queries,solved,median_ms,mean_ms,not_certified,colliding\n";
  for (const std::string& name : bench::Split(args["cells"])) {
    const bench::cells::Cell cell = bench::cells::MakeCell(name, models, seed);
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    auto checker = std::make_shared<const DynamicChecker>(scene);
    FclChecker fcl(*scene);
    // Queries: both ends free, from the cell's segment generator's endpoints (reach 1: uniform).
    bench::cells::SegmentOptions so;
    so.seed = seed + 1000;
    so.reach = 1.0;
    const auto queries = bench::cells::MakeSegments(*scene, nq, so);
    const size_t n = scene->dof();
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (size_t i = 0; i < n; ++i) {
      bounds.setLow(i, scene->dofs()[i].lower);
      bounds.setHigh(i, scene->dofs()[i].upper);
    }
    space->setBounds(bounds);
    struct V {
      std::string name;
      double fraction;  // 0: adcc
      CheckOptions o;
    };
    std::vector<V> vs = {{"OMPL+FCL f=0.01", 0.01, {}},
                         {"OMPL+FCL f=0.001", 0.001, {}},
                         {"adcc default", 0, {}},
                         {"adcc refined e=0", 0, {}},
                         {"adcc default without cells", 0, {}}};
    vs[3].o.method = CheckMethod::kRefined;
    vs[3].o.epsilon = 0;
    vs[4].o.use_cells = false;  // issue 20: the default without the cell certificates
    for (auto& v : vs) {
      v.o.use_cache = false;
      v.o.max_seconds = 2;
    }
    CheckOptions verify;
    verify.method = CheckMethod::kRefined;
    verify.epsilon = 0;
    verify.use_cache = false;
    verify.max_seconds = 10;
    CheckerWorkspace ws;
    for (const V& v : vs) {
      og::SimpleSetup ss(space);
      ss.setStateValidityChecker(
          [&fcl](const ob::State* st) { return !fcl.Collides(st->as<ob::RealVectorStateSpace::StateType>()->values); });
      auto si = ss.getSpaceInformation();
      if (v.fraction > 0) {
        si->setStateValidityCheckingResolution(v.fraction);
      } else {
        si->setMotionValidator(std::make_shared<adcc::ompl::MotionValidator>(si, adcc::ompl::LocalCheckers(scene), v.o));
      }
      auto planner = std::make_shared<og::RRTConnect>(si);
      ss.setPlanner(planner);
      ss.setup();
      Stats st{v.name};
      for (size_t k = 0; k < queries.size(); ++k) {
        ob::ScopedState<> start(space), goal(space);
        for (size_t i = 0; i < n; ++i) {
          start[i] = queries[k].first[i];
          goal[i] = queries[k].second[i];
        }
        ss.clear();
        ss.setStartAndGoalStates(start, goal);
        const double t0 = bench::Seconds();
        const ob::PlannerStatus status = ss.solve(limit);
        const double ms = 1e3 * (bench::Seconds() - t0);
        ++st.queries;
        if (status == ob::PlannerStatus::EXACT_SOLUTION) {
          std::vector<Config> wps;
          for (const ob::State* s : ss.getSolutionPath().getStates())
            wps.push_back(Eigen::Map<const Config>(s->as<ob::RealVectorStateSpace::StateType>()->values, n));
          st.Solved(ms, checker->CheckPath(wps, verify, ws));
        }
        bench::Progress(name + " " + v.name, k + 1, queries.size());
      }
      Report(name, st, md, csv);
    }
    // Lazy certified planning (adcc::ompl::CertifiedPlanner around RRTConnect): the same FCL
    // states at f = 0.01, then adcc certifies the returned path (refined, epsilon 0) and
    // re-plans each rejected segment finer. The time includes the certification; each query
    // starts with fresh queues (SimpleSetup::clear drops the planner's checkers).
    {
      CheckOptions lazy_o;
      lazy_o.epsilon = 0;
      lazy_o.max_seconds = 2;
      og::SimpleSetup ss(space);
      ss.setStateValidityChecker(
          [&fcl](const ob::State* st) { return !fcl.Collides(st->as<ob::RealVectorStateSpace::StateType>()->values); });
      auto lazy = std::make_shared<adcc::ompl::CertifiedPlanner>(
          ss.getSpaceInformation(),
          [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); },
          adcc::ompl::LocalCheckers(scene), adcc::ompl::CertifiedPlannerOptions{.check = lazy_o, .fraction = 0.01});
      ss.setPlanner(lazy);
      ss.setup();
      Stats st{"adcc lazy: f=0.01 + certify/repair"};
      for (size_t k = 0; k < queries.size(); ++k) {
        ob::ScopedState<> start(space), goal(space);
        adcc::ompl::CopyToState(queries[k].first, start.get());
        adcc::ompl::CopyToState(queries[k].second, goal.get());
        ss.clear();
        ss.setStartAndGoalStates(start, goal);
        const double t0 = bench::Seconds();
        const ob::PlannerStatus status = ss.solve(limit);
        const double ms = 1e3 * (bench::Seconds() - t0);
        ++st.queries;
        if (status == ob::PlannerStatus::EXACT_SOLUTION) {
          std::vector<Config> wps;
          for (const ob::State* s : ss.getSolutionPath().getStates()) wps.push_back(adcc::ompl::ToConfig(s, n));
          st.Solved(ms, checker->CheckPath(wps, verify, ws));
        }
        bench::Progress(name + " " + st.validator, k + 1, queries.size());
      }
      const size_t repairs = lazy->statistics().repairs.load();
      const double certify_ms = 1e-6 * static_cast<double>(lazy->statistics().certify_ns.load());
      Report(name, st, md, csv);
      char note[256];
      std::snprintf(note, sizeof note, "- %s: %zu segments re-planned over %zu queries; certification %.1f ms per query.\n",
                    name.c_str(), repairs, st.queries, certify_ms / std::max<size_t>(st.queries, 1));
      lazy_notes << note;
    }
  }
  md << "\nThe lazy row plans with the sampled validator at f = 0.01, thins the path (OMPL's reduceVertices, "
        "sampled) and certifies only that path (adcc::ompl::CertifiedPlanner): each segment adcc rejects is re-planned between its waypoints with "
        "certified edges (CertifiedPlannerOptions defaults: certified_repair_depth 1, short motions first) and spliced in; its "
        "time includes the certification. With the earlier defaults (a first repair at a 10x finer fraction, full range) "
        "a second run of the bench gave the lazy row ur10_thin 43.0 ms median, franka_fer_thin 6.9 ms (OMPL+FCL f=0.01: 5.7 and 3.3 "
        "ms in that run).\n\n"
     << lazy_notes.str();
  bench::Write("peer_planner.md", md.str());
  bench::Write("peer_planner.csv", csv.str());
  return 0;
}
