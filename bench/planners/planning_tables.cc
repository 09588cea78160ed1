// Tables IV and V (Section V-D): SBL, over FIXED-RES-BISECTION, against A-SBL, over the
// certified checker, on one query per environment (examples/queries/<env>.yaml).
//
// Table IV, the paper's protocol: runs of SBL with a new seed each at a fixed delta; each
// returned path is tested by ADAPTIVE-BISECTION at epsilon 0; at the first colliding path the
// series ends, delta is cut by 1.2 and a new series starts. The first delta giving N (then M)
// consecutive runs without a colliding path is reported with SBL's mean time over them.
// Table V: A-SBL's mean time over R runs for each epsilon (refined checker, the default), and
// how many of its paths collide (must be 0: each is tested like SBL's).
//
//   build/bench/adcc_bench_planning [--envs fig11a,fig11b,fig12a,fig12b,fig12c,fig12d]
//       [--series 50,100] [--runs 100] [--epsilons 0.01,...,0] [--delta0 0.1] [--time 60]
// writes bench/results/<out>.{md,csv} and <out>.png (default out: planning_tables), after each
// environment.
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "support/planner_bench.h"

namespace {

using namespace adcc;

// Three significant digits: tables to read, the CSV keeps full precision.
std::string G(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

const std::map<std::string, std::vector<double>> kPaperTable4 = {  // delta(50), T, delta(100), T
    {"fig11a", {0.00402, 4.13, 0.00232, 5.15}}, {"fig11b", {0.00078, 12.26, 0.00078, 13.87}},
    {"fig12a", {0.00833, 0.17, 0.00833, 0.17}}, {"fig12b", {0.00162, 7.52, 0.00038, 16.45}},
    {"fig12c", {0.00694, 2.72, 0.00279, 3.82}}, {"fig12d", {0.01200, 0.67, 0.00833, 0.92}}};
const std::vector<double> kPaperEpsilons = {0.01, 0.005, 0.001, 0.0005, 0.0001, 0.00005, 0.00001, 0};
const std::map<std::string, std::vector<double>> kPaperTable5 = {
    {"fig11a", {5.59, 5.04, 5.60, 7.95, 11.17, 13.38, 17.07, 24.85}},
    {"fig11b", {11.78, 12.37, 11.47, 13.17, 16.03, 16.99, 20.59, 27.54}},
    {"fig12a", {0.16, 0.22, 0.42, 0.49, 1.32, 1.87, 3.48, 21.48}},
    {"fig12b", {6.71, 7.33, 9.55, 12.63, 27.53, 31.91, 67.52, 251.56}},
    {"fig12c", {2.00, 1.59, 1.80, 1.76, 2.95, 2.89, 3.83, 5.54}},
    {"fig12d", {0.43, 0.65, 0.71, 0.86, 2.05, 2.42, 3.23, 10.90}}};

struct Series {
  double delta = 0, mean_s = 0;
  size_t runs_total = 0, unsolved = 0, undecided = 0;
  bool found = false;
};

// Table IV for one environment: returns the series for each N in `ns` (ascending).
std::vector<Series> ShrinkDelta(const bench::PlanningEnv& env, const std::vector<size_t>& ns, double delta0,
                                double max_seconds, double min_delta, uint64_t& seed) {
  const PlanningQuery& q = bench::PlanningProblem(env);
  std::vector<Series> out(ns.size());
  double delta = delta0;
  size_t total = 0;
  while (delta >= min_delta) {
    std::vector<double> times;
    size_t unsolved = 0, undecided = 0;
    bool colliding = false;
    size_t next = 0;
    while (next < ns.size() && out[next].found) ++next;
    if (next == ns.size()) break;
    while (times.size() < ns.back()) {
      SblOptions o;
      o.seed = seed++;
      o.check.method = CheckMethod::kFixed;
      o.check.delta = delta;
      const bench::PlanRun run = bench::RunSbl(env.scene, q, o, max_seconds);
      ++total;
      times.push_back(run.cpu_seconds);
      if (run.result.status != PlanStatus::kSolved) {
        ++unsolved;
      } else {
        const bench::PathTruth truth = bench::TestPath(env.scene, run.result.path);
        if (truth == bench::PathTruth::kColliding) {
          colliding = true;
          break;
        }
        undecided += truth == bench::PathTruth::kUndecided;
      }
      for (size_t k = 0; k < ns.size(); ++k)
        if (!out[k].found && times.size() == ns[k]) {
          out[k] = {delta, std::accumulate(times.begin(), times.end(), 0.0) / times.size(), total, unsolved, undecided, true};
        }
      std::fprintf(stderr, "\r  %s SBL delta %.5f: %zu consecutive    ", env.name.c_str(), delta, times.size());
    }
    std::fprintf(stderr, "\n");
    if (!colliding) break;
    delta /= 1.2;
  }
  return out;
}

struct AsblRow {
  double mean_s = 0;
  size_t runs = 0, solved = 0, colliding = 0, undecided = 0;
};

AsblRow RunAsbl(const bench::PlanningEnv& env, double epsilon, size_t runs, double max_seconds, uint64_t seed0) {
  const PlanningQuery& q = bench::PlanningProblem(env);
  AsblRow row;
  double sum = 0;
  for (size_t i = 0; i < runs; ++i) {
    SblOptions o;
    o.seed = seed0 + i;
    o.check.epsilon = epsilon;  // method: refined, the default
    const bench::PlanRun run = bench::RunSbl(env.scene, q, o, max_seconds);
    sum += run.cpu_seconds;
    ++row.runs;
    if (run.result.status == PlanStatus::kSolved) {
      ++row.solved;
      const bench::PathTruth truth = bench::TestPath(env.scene, run.result.path);
      row.colliding += truth == bench::PathTruth::kColliding;
      row.undecided += truth == bench::PathTruth::kUndecided;
    }
    bench::Progress(env.name + " A-SBL e=" + FormatNumber(epsilon), i + 1, runs);
  }
  row.mean_s = sum / static_cast<double>(runs);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"envs", "fig11a,fig11b,fig12a,fig12b,fig12c,fig12d"},
                           {"series", "50,100"},
                           {"runs", "100"},
                           {"epsilons", "0.01,0.005,0.001,0.0005,0.0001,0.00005,0.00001,0"},
                           {"delta0", "0.1"},
                           {"min-delta", "1e-5"},
                           {"time", "60"},
                           {"tables", "IV,V"},
                           {"out", "planning_tables"}},
                          "[--envs a,b] [--series 50,100] [--runs R] [--epsilons e1,e2] [--delta0 D] [--time T] [--tables IV,V] [--out NAME]");
  // --tables V runs Table V alone (e.g. beside a Table IV run of the same environment, on the
  // other core; bench/planners/merge_planning.py joins them and computes the ratio).
  const auto tables = bench::Split(args["tables"]);
  const bool do4 = std::find(tables.begin(), tables.end(), "IV") != tables.end();
  const bool do5 = std::find(tables.begin(), tables.end(), "V") != tables.end();
  std::vector<size_t> ns;
  for (const auto& s : bench::Split(args["series"])) ns.push_back(std::stoul(s));
  std::sort(ns.begin(), ns.end());
  std::vector<double> epsilons;
  for (const auto& s : bench::Split(args["epsilons"])) epsilons.push_back(std::stod(s));
  const size_t runs = std::stoul(args["runs"]);
  const double max_seconds = std::stod(args["time"]);

  std::ostringstream head, iv, v, csv, plot;
  std::ostringstream cmd;
  cmd << "build/bench/adcc_bench_planning --envs " << args["envs"] << " --series " << args["series"] << " --runs "
      << runs << " --epsilons " << args["epsilons"] << " --delta0 " << args["delta0"] << " --time " << args["time"]
      << (do4 && do5 ? "" : " --tables " + args["tables"]);
  head << "# Tables IV and V: SBL (fixed resolution) vs A-SBL (certified)\n\nMachine: " << bench::CpuName()
       << " (2 shared cores; times are the planner thread's CPU time). Command: `" << cmd.str()
       << "`. One query per environment (`examples/queries/<env>.yaml`, the first with a goal). Our scenes are "
          "procedural stand-ins with the paper's triangle counts; delta is in radians of c-space, epsilon in "
          "workspace units (metres for the IRB 2400 URDF). The paper ran a 1 GHz Pentium III.\n\n";
  iv << "## Table IV: SBL, delta cut by 1.2 until N consecutive runs return no colliding path\n\n"
        "Each returned path tested by ADAPTIVE-BISECTION at epsilon 0. `runs` counts every SBL run of the "
        "shrinking, `unsolved` the runs of the retained series that hit the time limit (" << args["time"] << " s).\n\n"
        "| env | N | delta | SBL mean T (s) | runs | unsolved | untested (undecided) | paper delta | paper T (s) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  v << "\n## Table V: A-SBL mean time (s) over " << runs << " runs by epsilon (refined checker)\n\n"
       "Each cell: ours / the paper's. `colliding` counts A-SBL paths that ADAPTIVE-BISECTION at epsilon 0 "
       "finds colliding over all epsilons (must be 0).\n\n| env |";
  for (double e : epsilons) v << " " << G(e) << " |";
  v << " solved | colliding | A-SBL(1e-3) / SBL(N=" << ns.back() << ") |\n|---|";
  for (size_t i = 0; i < epsilons.size(); ++i) v << "---|";
  v << "---|---|---|\n";
  csv << "table,env,n_or_epsilon,delta,mean_s,runs,solved_or_unsolved,colliding,undecided\n";
  plot << "env,epsilon,asbl_s,sbl_s\n";
  const std::string out = args["out"];
  uint64_t seed = 1;
  std::vector<bench::PlanningEnv> envs;
  for (const std::string& name : bench::Split(args["envs"])) envs.push_back(bench::LoadPlanningEnv(name));
  // Environment by environment, Table IV then Table V, the files rewritten after each one (a
  // long run leaves what it has measured).
  std::ostringstream load;
  load << "\n## Machine load (shared machine; the times above are CPU time)\n\n"
          "| env | start | Table IV done | Table V done | wall (s) |\n|---|---|---|---|---|\n";
  auto write = [&](const std::string& pending) {
    bench::Write(out + ".md", head.str() + iv.str() + v.str() + pending + load.str());
    bench::Write(out + ".csv", csv.str());
    bench::Write(out + "_plot.csv", plot.str());
  };
  for (const auto& env : envs) {
    const std::string load_start = bench::MachineLoad();
    const double wall0 = bench::Seconds();
    const std::vector<Series> table4 =
        do4 ? ShrinkDelta(env, ns, std::stod(args["delta0"]), max_seconds, std::stod(args["min-delta"]), seed)
            : std::vector<Series>(ns.size());
    const auto& paper4 = kPaperTable4.count(env.name) ? kPaperTable4.at(env.name) : std::vector<double>{};
    for (size_t k = 0; do4 && k < ns.size(); ++k) {
      const Series& s = table4[k];
      const int p = ns[k] == 50 ? 0 : ns[k] == 100 ? 2 : -1;
      char line[400];
      std::snprintf(line, sizeof line, "| %s | %zu | %s | %s | %zu | %zu | %zu | %s | %s |\n", env.name.c_str(), ns[k],
                    s.found ? G(s.delta).c_str() : "not reached", s.found ? G(s.mean_s).c_str() : "-",
                    s.runs_total, s.unsolved, s.undecided,
                    p >= 0 && !paper4.empty() ? G(paper4[p]).c_str() : "",
                    p >= 0 && !paper4.empty() ? G(paper4[p + 1]).c_str() : "");
      iv << line;
      csv << "IV," << env.name << "," << ns[k] << "," << s.delta << "," << s.mean_s << "," << s.runs_total << ","
          << s.unsolved << ",0," << s.undecided << "\n";
    }
    const std::string load_iv = bench::MachineLoad();
    // Table IV is the long part: keep it even if Table V does not finish.
    if (do4) write(do5 ? "| " + env.name + " | Table V running |\n" : "");
    const Series& sbl = table4.back();
    if (do5) v << "| " << env.name << " |";
    size_t solved = 0, total = 0, colliding = 0;
    double asbl_1e3 = -1;
    for (size_t i = 0; do5 && i < epsilons.size(); ++i) {
      const AsblRow row = RunAsbl(env, epsilons[i], runs, max_seconds, 1000);
      solved += row.solved;
      total += row.runs;
      colliding += row.colliding;
      if (epsilons[i] == 1e-3) asbl_1e3 = row.mean_s;
      const auto& paper = kPaperTable5.count(env.name) ? kPaperTable5.at(env.name) : std::vector<double>{};
      const auto it = std::find(kPaperEpsilons.begin(), kPaperEpsilons.end(), epsilons[i]);
      v << " " << G(row.mean_s)
        << (paper.empty() || it == kPaperEpsilons.end() ? "" : " / " + G(paper[it - kPaperEpsilons.begin()])) << " |";
      csv << "V," << env.name << "," << epsilons[i] << ",," << row.mean_s << "," << row.runs << "," << row.solved << ","
          << row.colliding << "," << row.undecided << "\n";
      plot << env.name << "," << epsilons[i] << "," << row.mean_s << "," << (sbl.found ? sbl.mean_s : -1) << "\n";
    }
    if (do5)
      v << " " << solved << "/" << total << " | " << colliding << " | "
        << (sbl.found && asbl_1e3 >= 0 ? G(asbl_1e3 / sbl.mean_s) : std::string("-")) << " |\n";
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.0f", bench::Seconds() - wall0);
    load << "| " << env.name << " | " << load_start << " | " << load_iv << " | " << bench::MachineLoad() << " | " << wall
         << " |\n";
    write("");
  }
  const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3 " : "python3 ";
  const std::string cmd_plot = py + ADCC_BENCH_SOURCE_DIR + "/plot_planning.py " + bench::ResultsDir() + "/" + out +
                               "_plot.csv " + bench::ResultsDir() + "/" + out + ".png";
  if (std::system(cmd_plot.c_str()) != 0) std::fprintf(stderr, "plot skipped (needs python3-matplotlib)\n");
  std::printf("%s", (head.str() + iv.str() + v.str() + load.str()).c_str());
  return 0;
}
