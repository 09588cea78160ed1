// Planner-level benchmark of the OMPL bindings (issue 15, docs/ompl.md): OMPL's RRTConnect,
// LazyPRM, SBL and RRT* (fixed time) on the thin-obstacle cells of the shared robot models
// (bench/cells), each with
//   - OMPL's DiscreteMotionValidator at fractions 0.01 / 0.005 / 0.001 (state checks by FCL),
//   - adcc's MotionValidator (adcc::ompl, in process, and remote through adccd),
//   - adcc's CertifiedPlanner wrapping it (sampled at 0.01 over FCL, the returned path
//     certified and repaired; in process and remote).
// Every returned path is then checked by adcc's refined checker at epsilon 0 and by dense
// static checks (adcc's StaticCheck every --dense radians of c-space): the paths that really
// collide are counted. Remote variants talk to an adccd this driver starts on loopback with a
// private DDS domain and shared-memory prefix.
//
//   build/bench/adcc_bench_ompl_planners [--queries 30] [--cells ur10_thin,franka_fer_thin]
//       [--planners rrtconnect,lazyprm,sbl,rrtstar] [--time 2] [--remote 1] [--domain 97]
//
// Writes bench/results/ompl_planners.{md,csv}; plot_ompl_planners.py draws ompl_planners.png.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sstream>
#include <thread>

#include "adcc/client/remote_path_checker.h"
#include "adcc/base/errors.h"
#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_space.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "support/bench_daemon.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/checker_bench.h"
#include "support/fcl_checker.h"

namespace {

using namespace adcc;
namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;
using adcc::bench::FclChecker;

// adccd for the remote variants (bench_daemon.h: SIGTERM then SIGKILL, and taken along when
// this driver dies), its scene segments (/dev/shm/<prefix>.<scene id>) removed once it stopped.
struct RemoteDaemon {
  RemoteDaemon(uint32_t domain, const std::string& prefix, const std::string& log)
      : daemon({"--domain", std::to_string(domain), "--shm-prefix", prefix, "--threads", "1", "--lease", "2"}, log),
        prefix(prefix) {}
  ~RemoteDaemon() {
    daemon.Stop();
    bench::RemoveSegments(prefix);
  }
  bench::Daemon daemon;
  std::string prefix;
};

enum class Kind { kSampled, kValidator, kCertified };
struct Variant {
  std::string name;
  Kind kind;
  double fraction = 0.01;
  bool remote = false;
};

struct Row {
  std::string cell, planner, variant;
  size_t queries = 0, solved = 0, not_certified = 0, colliding = 0, dense_colliding = 0;
  std::vector<double> ms;  // every query's planning time (an unsolved one counts what it used)
  uint64_t repairs = 0, candidates = 0;
  double certify_ms = 0;  // over all queries
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

adcc::ompl::PlannerFactory Planner(const std::string& name) {
  if (name == "rrtconnect") return [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); };
  if (name == "lazyprm") return [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRM>(si); };
  if (name == "sbl") return [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::SBL>(si); };
  if (name == "rrtstar") return [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); };
  throw InputError("--planners", name, "unknown planner (rrtconnect, lazyprm, sbl, rrtstar)");
}

// Writes the table (and CSV) of the rows so far, after every row, so that a long run that is
// stopped leaves what it measured. Ratios are to OMPL at f = 0.01 with the same planner on the
// same cell (same run, same queries).
void Report(const std::vector<Row>& rows, const std::string& command, size_t nq, double limit, double dense,
            const std::string& out) {
  std::ostringstream md, csv;
  md << "# OMPL planners with adcc (issue 15): sampled validators, adcc's validator, certified planning\n\n"
     << "Machine: " << bench::CpuName() << " (2 cores, shared with other jobs: wall times are noisy, ratios within "
     << "one run count). Command: `" << command << "`. " << nq << " seeded start/goal pairs per cell (both ends "
     << "free by a static check), " << limit << " s per query (RRT*: the whole time, it optimizes; its certified "
     << "variant plans the candidate for 3/4 of it). Planning time counts every query (an unsolved one counts the "
     << "time it used). State validity by FCL in every variant. Returned paths are checked by adcc's refined "
     << "checker at epsilon 0 (not certified / colliding) and by static checks every " << dense
     << " rad of c-space (dense colliding). Remote: adccd on loopback (1 worker), RemotePathChecker with the "
     << "local blob for milestones.\n\n"
     << "| cell | planner | variant | solved | median ms | p90 ms | x median vs f=0.01 | not certified | colliding "
        "(adcc e=0) | colliding (dense) | repairs | certify ms/query |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "cell,planner,variant,queries,solved,median_ms,p90_ms,ratio_median,not_certified,colliding,dense_colliding,"
         "repairs,certify_ms_per_query\n";
  for (const Row& r : rows) {
    double base = 0;
    for (const Row& b : rows)
      if (b.cell == r.cell && b.planner == r.planner && b.variant == "OMPL f=0.01") base = Quantile(b.ms, 0.5);
    const double med = Quantile(r.ms, 0.5), p90 = Quantile(r.ms, 0.9);
    const double certify = r.certify_ms / static_cast<double>(std::max<size_t>(r.queries, 1));
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %s | %s | %zu/%zu | %.1f | %.1f | %.2f | %zu | %zu | %zu | %llu | %.1f |\n",
                  r.cell.c_str(), r.planner.c_str(), r.variant.c_str(), r.solved, r.queries, med, p90,
                  base > 0 ? med / base : 0.0, r.not_certified, r.colliding, r.dense_colliding,
                  static_cast<unsigned long long>(r.repairs), certify);
    md << line;
    csv << r.cell << "," << r.planner << "," << r.variant << "," << r.queries << "," << r.solved << "," << med << ","
        << p90 << "," << (base > 0 ? med / base : 0.0) << "," << r.not_certified << "," << r.colliding << ","
        << r.dense_colliding << "," << r.repairs << "," << certify << "\n";
  }
  bench::Write(out + ".md", md.str());
  bench::Write(out + ".csv", csv.str());
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"queries", "30"},
                           {"cells", "ur10_thin,franka_fer_thin"},
                           {"planners", "rrtconnect,lazyprm,sbl,rrtstar"},
                           {"time", "2"},
                           {"remote", "1"},
                           {"domain", "97"},
                           {"dense", "0.005"},
                           {"variants", "0.01,0.005,0.001,validator,certified"},
                           {"out", "ompl_planners"},
                           {"seed", "1"}},
                          "[--queries N] [--cells a,b] [--planners p,q] [--time S] [--remote 0|1] [--domain D] "
                          "[--dense RAD] [--variants 0.01,0.005,0.001,validator,certified] [--out NAME] [--seed S]");
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const uint64_t seed = std::stoull(args["seed"]);
  const size_t nq = std::stoul(args["queries"]);
  const double limit = std::stod(args["time"]);
  const double dense = std::stod(args["dense"]);
  const bool remote = args["remote"] == "1";
  const std::string models = bench::ModelsDir();
  if (models.empty()) {
    std::fprintf(stderr, "shared models not found: the planner benchmark needs them; nothing to do\n");
    return 0;
  }
  std::string command = "build/bench/adcc_bench_ompl_planners";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

  // The cells go through their file export, so that the daemon compiles the very same blob
  // (same SHA-256 id) as this process: RemotePathChecker then checks milestones locally.
  const std::string tmp = (std::filesystem::temp_directory_path() / ("adcc_ompl_planners." + std::to_string(getpid())))
                              .string();
  std::unique_ptr<RemoteDaemon> daemon;
  std::unique_ptr<Client> client;
  const uint32_t domain = static_cast<uint32_t>(std::stoul(args["domain"]));
  if (remote) {
    daemon = std::make_unique<RemoteDaemon>(domain, "adccomplbench" + std::to_string(getpid()), tmp + ".adccd.log");
    ClientOptions o;
    o.dds.domain = domain;
    o.dds.lease_s = 2;
    o.connect_timeout = std::chrono::milliseconds(20'000);
    client = std::make_unique<Client>(o);
  }

  // OMPL at f = 0.01 always runs: it is every row's baseline.
  std::vector<Variant> variants = {{"OMPL f=0.01", Kind::kSampled, 0.01}};
  for (const std::string& key : bench::Split(args["variants"])) {
    if (key == "0.005" || key == "0.001") variants.push_back({"OMPL f=" + key, Kind::kSampled, std::stod(key)});
    if (key == "validator") variants.push_back({"adcc validator", Kind::kValidator});
    if (key == "certified") variants.push_back({"adcc certified", Kind::kCertified, 0.01});
  }
  for (size_t i = 0, local_count = variants.size(); remote && i < local_count; ++i)
    if (variants[i].kind != Kind::kSampled) {
      variants.push_back(variants[i]);
      variants.back().name += " remote";
      variants.back().remote = true;
    }
  std::vector<Row> rows;
  for (const std::string& cell_name : bench::Split(args["cells"])) {
    const bench::cells::Cell cell = bench::cells::MakeCell(cell_name, models, seed);
    const CompiledScene made = CompileScene(cell.scene);
    bench::cells::SegmentOptions so;
    so.seed = seed + 1000;
    so.reach = 1.0;
    const auto queries = bench::cells::MakeSegments(made, nq, so);
    const std::string file = bench::cells::ExportCell(cell, made, queries, tmp);
    auto scene = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(file)));
    RemoteScene remote_scene;
    if (remote) remote_scene = client->UploadScene(file);
    if (remote && !(remote_scene.id == scene->id())) throw std::runtime_error("the daemon compiled another blob");
    FclChecker fcl(*scene);
    const size_t n = scene->dof();
    const PlanningSpace space = PlanningSpace::FromScene(*scene);
    adcc::ompl::PathCheckerFactory local = adcc::ompl::LocalCheckers(scene);
    adcc::ompl::PathCheckerFactory far = [&client, remote_scene, scene] {
      return std::make_unique<RemotePathChecker>(*client, remote_scene, RemotePathCheckerOptions{scene});
    };
    DynamicChecker verifier(scene);
    CheckerWorkspace vws;
    CheckOptions verify;
    verify.method = CheckMethod::kRefined;
    verify.epsilon = 0;
    verify.use_cache = false;
    verify.max_seconds = 10;
    CheckOptions certify;  // the certificate of the adcc variants: the default checker
    certify.max_seconds = limit;
    for (const std::string& planner_name : bench::Split(args["planners"])) {
      const adcc::ompl::PlannerFactory make = Planner(planner_name);
      const bool optimizing = planner_name == "rrtstar";
      for (const Variant& v : variants) {
        ::ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
        og::SimpleSetup ss(adcc::ompl::MakeStateSpace(space));
        ss.setStateValidityChecker(
            [&fcl](const ob::State* st) { return !fcl.Collides(st->as<ob::RealVectorStateSpace::StateType>()->values); });
        auto si = ss.getSpaceInformation();
        std::shared_ptr<adcc::ompl::CertifiedPlanner> certified;
        if (v.kind == Kind::kSampled) {
          si->setStateValidityCheckingResolution(v.fraction);
          ss.setPlanner(make(si));
        } else if (v.kind == Kind::kValidator) {
          si->setMotionValidator(std::make_shared<adcc::ompl::MotionValidator>(si, v.remote ? far : local));
          ss.setPlanner(make(si));
        } else {
          adcc::ompl::CertifiedPlannerOptions co;
          co.check = certify;
          co.fraction = v.fraction;
          // RRT* plans its candidate for 3/4 of the time, certification and repairs get the rest.
          co.plan_time = optimizing ? 0.75 * limit : 0;
          certified = std::make_shared<adcc::ompl::CertifiedPlanner>(si, make, v.remote ? far : local, co);
          ss.setPlanner(certified);
        }
        ss.setup();
        Row row{cell_name, planner_name, v.name};
        for (size_t k = 0; k < queries.size(); ++k) {
          ob::ScopedState<> start(ss.getStateSpace()), goal(ss.getStateSpace());
          adcc::ompl::CopyToState(queries[k].first, start.get());
          adcc::ompl::CopyToState(queries[k].second, goal.get());
          ss.clear();
          ss.setStartAndGoalStates(start, goal);
          const double t0 = bench::Seconds();
          const ob::PlannerStatus status = ss.solve(limit);
          row.ms.push_back(1e3 * (bench::Seconds() - t0));
          ++row.queries;
          if (certified) {
            row.repairs = certified->statistics().repairs.load();
            row.candidates = certified->statistics().candidates.load();
            row.certify_ms = 1e-6 * static_cast<double>(certified->statistics().certify_ns.load());
          }
          if (std::getenv("ADCC_BENCH_VERBOSE") != nullptr)
            std::fprintf(stderr, "\n    query %zu: %s %.1f ms, %llu candidates, %.1f ms certifying so far\n", k,
                         status.asString().c_str(), row.ms.back(), static_cast<unsigned long long>(row.candidates),
                         row.certify_ms);
          if (status == ob::PlannerStatus::EXACT_SOLUTION) {
            ++row.solved;
            std::vector<Config> wps;
            for (const ob::State* s : ss.getSolutionPath().getStates()) wps.push_back(adcc::ompl::ToConfig(s, n));
            const CheckResult r = verifier.CheckPath(wps, verify, vws);
            row.not_certified += r.verdict != Verdict::kFree;
            row.colliding += r.verdict == Verdict::kColliding;
            bool hit = false;
            for (size_t i = 0; i + 1 < wps.size() && !hit; ++i) {
              const int steps = std::max(1, static_cast<int>(std::ceil((wps[i + 1] - wps[i]).norm() / dense)));
              for (int j = 0; j <= steps && !hit; ++j)
                hit = StaticCheck(*scene, wps[i] + (static_cast<double>(j) / steps) * (wps[i + 1] - wps[i]), false)
                          .collides;
            }
            row.dense_colliding += hit;
          }
          bench::Progress(cell_name + " " + planner_name + " " + v.name, k + 1, queries.size());
        }
        rows.push_back(std::move(row));
        Report(rows, command, nq, limit, dense, args["out"]);
      }
    }
  }

  Report(rows, command, nq, limit, dense, args["out"]);
  // The system python (python3-matplotlib, scripts/install-deps.sh), not a venv's.
  const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3 " : "python3 ";
  const std::string plot = py + ADCC_BENCH_SOURCE_DIR + "/plot_ompl_planners.py " +
                           bench::ResultsDir() + "/" + args["out"] + ".csv";
  if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "plot failed: %s\n", plot.c_str());
  client.reset();
  daemon.reset();
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  return 0;
}
