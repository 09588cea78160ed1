// adcc plan: SBL / A-SBL (planner/sbl_planner.h) from a start to a goal, in process or through
// an adccd daemon (--domain), with optional shortcut smoothing, a path file that `adcc check
// --paths` and `adcc submit --paths` read back, and a PNG of the path's clearance profile.
// The planning itself lives in the core; this file parses, reports and writes.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "adcc/client/remote_path_checker.h"
#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/planner/clearance_profile.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/path_smoothing.h"
#include "adcc/planner/planning_query.h"
#include "adcc/planner/sbl_planner.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "cli_common.h"

namespace adcc::cli {
namespace {

struct PlanArgs {
  SceneArgs scene;
  std::string start, goal, method = "refined", output, clearance_png;
  std::string query_file, query_name;  // --query FILE [--name NAME]: a problem of examples/queries/
  double epsilon = 1e-3, delta = 0.01, clearance = 0.0, time = 60.0, rho = 0.25;
  uint64_t seed = 1;
  int smooth = 0;
  bool quiet = false;
  ServiceArgs service;
  bool remote = false;  // set when --domain (or another service option) is given
  bool time_given = false;
};

CheckOptions OptionsOf(const PlanArgs& a) {
  CheckOptions o;
  o.method = ParseCheckMethod(a.method).value_or(CheckMethod::kRefined);  // CLI::IsMember checked the name
  auto finite_nonneg = [](double v, const char* name) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError(name, "", "must be a finite number >= 0, got " + FormatNumber(v));
  };
  finite_nonneg(a.epsilon, "--epsilon");
  finite_nonneg(a.clearance, "--clearance");
  finite_nonneg(a.time, "--time");
  if (!(a.delta > 0) || !std::isfinite(a.delta)) throw InputError("--delta", "", "must be > 0, got " + FormatNumber(a.delta));
  if (!(a.rho > 0) || a.rho > 1) throw InputError("--rho", "", "must be in (0, 1], got " + FormatNumber(a.rho));
  o.epsilon = a.epsilon;
  o.clearance = a.clearance;
  o.delta = a.delta;
  return o;
}

void WritePath(const std::string& file, const std::vector<Config>& path) {
  std::ofstream out(file, std::ios::trunc);
  if (!out) throw InputError(file, "", "cannot write the path file");
  out << "# adcc plan: one waypoint per line (adcc check --paths reads it)\n";
  char buf[32];
  for (const Config& q : path) {
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.17g", q[j]);
      out << (j ? " " : "") << buf;
    }
    out << "\n";
  }
  if (!out) throw InputError(file, "", "cannot write the path file");
}

// The profile as CSV on a pipe into matplotlib (python3-matplotlib is a dependency of the
// project's plots); a missing python3 is a clear error, not a crash.
void PlotClearance(const std::string& png, const std::vector<ClearanceSample>& profile, double epsilon,
                   const std::string& title) {
  const std::string script =
      "import sys, matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.pyplot as plt\n"
      "rows=[tuple(map(float,l.split(','))) for l in sys.stdin if l.strip()]\n"
      "x=[r[0] for r in rows]; y=[r[1] for r in rows]\n"
      "fig,ax=plt.subplots(figsize=(8,3.2))\nax.plot(x,y,lw=1.2,label='certified distance lower bound')\n"
      "ax.axhline(float(sys.argv[2]),color='r',ls='--',lw=0.8,label='epsilon')\n"
      "ax.set_xlabel('along the path (segments)'); ax.set_ylabel('clearance (workspace units)')\n"
      "ax.set_title(sys.argv[3]); ax.set_ylim(bottom=0); ax.legend(loc='upper right',fontsize=8)\n"
      "fig.tight_layout(); fig.savefig(sys.argv[1],dpi=120)\n";
  const std::string script_file = png + ".plot.py";
  std::ofstream(script_file) << script;
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  // Debian's interpreter first: it is the one install-deps.sh gives matplotlib to.
  const std::string python = std::ifstream("/usr/bin/python3").good() ? "/usr/bin/python3" : "python3";
  const std::string cmd =
      python + " " + quote(script_file) + " " + quote(png) + " " + FormatNumber(epsilon) + " " + quote(title);
  FILE* pipe = popen(cmd.c_str(), "w");
  if (pipe == nullptr) throw std::runtime_error("cannot run python3 for --clearance-png");
  for (const ClearanceSample& c : profile) std::fprintf(pipe, "%.9g,%.9g\n", c.segment, c.lower_bound);
  const int status = pclose(pipe);
  std::remove(script_file.c_str());
  if (status != 0) throw std::runtime_error("python3/matplotlib failed to write " + png);
}

// The problem of --query FILE: the query named --name, else the first with a goal.
const PlanningQuery* SelectQuery(const QueryFile& file, const PlanArgs& a) {
  for (const PlanningQuery& q : file.queries)
    if (a.query_name.empty() ? q.goal.has_value() : q.name == a.query_name) return &q;
  std::string names;
  for (const PlanningQuery& q : file.queries) names += (names.empty() ? "" : ", ") + q.name;
  throw InputError(a.query_file, "queries",
                   a.query_name.empty() ? "no query with a goal (queries: " + names + ")"
                                        : "no query named '" + a.query_name + "' (queries: " + names + ")");
}

std::string Joined(const Config& q) {
  std::string s;
  for (Eigen::Index j = 0; j < q.size(); ++j) s += (j ? "," : "") + FormatNumber(q[j]);
  return s;
}

int Plan(PlanArgs a) {
  const CheckOptions options = OptionsOf(a);
  if (!a.query_file.empty()) {
    const QueryFile file = LoadQueryFile(a.query_file);
    const PlanningQuery& q = *SelectQuery(file, a);
    if (a.scene.scene.empty()) a.scene.scene = file.scene;
    if (a.start.empty()) a.start = Joined(q.start);
    if (a.goal.empty()) {
      if (!q.goal) throw InputError(a.query_file, q.name, "this query has no goal (a random-walk start): give --goal");
      a.goal = Joined(*q.goal);
    }
  }
  if (a.scene.scene.empty()) throw InputError("--scene", "", "give --scene, or --query with a query file");
  auto scene = std::make_shared<const CompiledScene>(Load(a.scene));
  if (!a.scene.request.empty()) {
    // A MoveIt request: its start state and joint goal, unless --start / --goal say otherwise;
    // its allowed_planning_time, unless --time does.
    const LoadOptions load = Options(a.scene);
    const MoveItRobot robot = LoadMoveItRobot(a.scene.robot, a.scene.moveit_srdf, load);
    MoveItPlanningScene ps;
    if (!a.scene.planning_scene.empty()) ps = LoadMoveItPlanningScene(a.scene.planning_scene, load);
    const MoveItRequest req = LoadMoveItRequest(a.scene.request, load);
    if (a.start.empty()) a.start = Joined(MoveItStart(*scene, robot, ps, req));
    if (a.goal.empty()) a.goal = Joined(MoveItConfig(*scene, req.goal, req.source, "goal_constraints[0].joint_constraints"));
    if (!a.time_given && req.allowed_planning_time > 0) a.time = req.allowed_planning_time;
  }
  if (a.start.empty() || a.goal.empty())
    throw InputError(a.start.empty() ? "--start" : "--goal", "", "is required without --query or --request");
  std::unique_ptr<Client> client;
  std::unique_ptr<PathChecker> checker;
  if (a.remote) {
    client = std::make_unique<Client>(ClientOptionsOf(a.service));
    UploadOptions up;
    up.srdf = a.scene.srdf;
    up.load = Options(a.scene);
    const RemoteScene remote = client->UploadScene(a.scene.scene, up);
    // Milestones are checked here on the same blob (same SHA-256 id), segments by the daemon.
    RemotePathCheckerOptions ro;
    if (remote.id == scene->id()) ro.local_scene = scene;
    checker = std::make_unique<RemotePathChecker>(*client, remote, ro);
  } else {
    checker = std::make_unique<LocalPathChecker>(scene);
  }
  const Config start = scene->ParseConfig(a.start, "--start");
  const Config goal = scene->ParseConfig(a.goal, "--goal");

  PlanControl control;
  control.max_seconds = a.time;
  if (!a.quiet)
    control.on_progress = [](const PlanProgress& p) {
      if (p.seconds < 1.0) return;  // short runs stay quiet
      std::fprintf(stderr, "adcc plan: %.1f s, %llu iterations, %llu milestones, %llu candidate paths, %llu rejected\n",
                   p.seconds, static_cast<unsigned long long>(p.iterations), static_cast<unsigned long long>(p.milestones),
                   static_cast<unsigned long long>(p.candidates), static_cast<unsigned long long>(p.segments_rejected));
    };
  SblOptions so;
  so.check = options;
  so.seed = a.seed;
  so.rho = a.rho;
  PlanResult r = SblPlanner(*checker, so).Solve(start, goal, control);

  json doc = {{"status", PlanStatusName(r.status)}, {"message", r.message},  {"method", a.method},
              {"epsilon", a.epsilon},               {"delta", a.delta},       {"seed", a.seed},
              {"certified", r.certified},           {"remote", a.remote},     {"seconds", r.progress.seconds},
              {"iterations", r.progress.iterations}, {"milestones", r.progress.milestones},
              {"candidates", r.progress.candidates}, {"segments_rejected", r.progress.segments_rejected},
              {"bv_tests", r.check_stats.bv_tests}};
  if (r.status == PlanStatus::kSolved) {
    doc["initial_length"] = PathLength(r.path);
    if (a.smooth > 0) {
      SmoothingOptions sm;
      sm.check = options;
      sm.seed = a.seed;
      sm.iterations = a.smooth;
      PlanControl smooth_control;
      smooth_control.max_seconds = a.time;
      const SmoothingResult s = ShortcutSmoothing(*checker, r.path, sm, smooth_control);
      doc["smoothing"] = {{"status", PlanStatusName(s.status)}, {"message", s.message}, {"iterations", a.smooth},
                          {"shortcuts", s.shortcuts}, {"seconds", s.progress.seconds},
                          {"final_over_initial", s.initial_length > 0 ? s.final_length / s.initial_length : 1.0}};
      r.path = s.path;
    }
    doc["length"] = PathLength(r.path);
    json waypoints = json::array();
    for (const Config& q : r.path) waypoints.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    doc["path"] = waypoints;
    if (!a.output.empty()) WritePath(a.output, r.path);
    if (!a.clearance_png.empty()) {
      const auto profile = ClearanceProfile(*scene, r.path);
      double lowest = std::numeric_limits<double>::infinity();
      for (const auto& c : profile) lowest = std::min(lowest, c.lower_bound);
      doc["min_sampled_clearance"] = lowest;
      PlotClearance(a.clearance_png, profile, a.epsilon,
                    std::string(scene->name()) + ": clearance along the planned path (" + a.method + ")");
    }
  }
  if (a.scene.json) {
    std::cout << doc.dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
  } else if (r.status == PlanStatus::kSolved) {
    std::printf("solved in %.3f s: %zu waypoints, length %.4g (%s%s), %llu iterations, %llu milestones, %llu candidate "
                "paths, %llu segments rejected\n",
                r.progress.seconds, r.path.size(), PathLength(r.path), r.certified ? "certified" : "sampled, not certified",
                a.smooth > 0 ? ", smoothed" : "", static_cast<unsigned long long>(r.progress.iterations),
                static_cast<unsigned long long>(r.progress.milestones), static_cast<unsigned long long>(r.progress.candidates),
                static_cast<unsigned long long>(r.progress.segments_rejected));
    if (!a.output.empty()) std::printf("path written to %s\n", a.output.c_str());
  } else {
    std::printf("no path: %s (%s)\n", r.message.c_str(), PlanStatusName(r.status));
  }
  if (r.status == PlanStatus::kInvalidQuery) return kExitInputError;
  return r.status == PlanStatus::kSolved ? kExitOk : kExitError;
}

}  // namespace

void RegisterPlanCommands(CLI::App& app, Command& selected) {
  static PlanArgs a;
  CLI::App* cmd = app.add_subcommand("plan", "plan a path with A-SBL (certified) or SBL (fixed resolution)");
  AddSceneOptions(cmd, a.scene);
  a.scene.scene_optional = true;  // a query file names its scene
  cmd->add_option("--start", a.start, "start configuration, comma-separated, in `scene info` order");
  cmd->add_option("--goal", a.goal, "goal configuration");
  cmd->add_option("--query", a.query_file, "a query file (docs/query-format.md, e.g. examples/queries/fig11a.yaml)");
  cmd->add_option("--name", a.query_name, "with --query: which query (default: the first with a goal)");
  cmd->add_option("--method", a.method, "refined (default, A-SBL), adaptive (A-SBL), fixed (SBL)")
      ->check(CLI::IsMember(CheckMethodNames()));
  cmd->add_option("--epsilon", a.epsilon, "clearance threshold epsilon of A-SBL (default 1e-3)");
  cmd->add_option("--delta", a.delta, "resolution of SBL's fixed-resolution checker (default 0.01)");
  cmd->add_option("--clearance", a.clearance, "certify this minimum clearance mu (default 0)");
  cmd->add_option("--seed", a.seed, "random seed (same seed, same path)")->capture_default_str();
  cmd->add_option("--rho", a.rho, "sampling neighbourhood, fraction of each joint's range")->capture_default_str();
  cmd->add_option("--smooth", a.smooth, "shortcut smoothing iterations after planning (V-E)");
  cmd->add_option("--time", a.time, "time budget in seconds (planning; smoothing has its own)")->capture_default_str();
  cmd->add_option("-o,--output", a.output, "write the path: one waypoint per line (adcc check --paths)");
  cmd->add_option("--clearance-png", a.clearance_png, "plot the path's certified clearance profile to this PNG");
  cmd->add_flag("--quiet", a.quiet, "no progress lines on stderr");
  AddServiceOptions(cmd, a.service);
  cmd->callback([cmd, &selected] {
    for (const char* o : {"--domain", "--interface", "--peer", "--security-dir"}) a.remote |= cmd->count(o) > 0;
    a.time_given = cmd->count("--time") > 0;
    selected = [] { return Plan(a); };
  });
}

}  // namespace adcc::cli
