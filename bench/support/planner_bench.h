// Shared pieces of the planner benchmarks (Tables IV, V, VII and local vs remote A-SBL): the
// environments' query files, one timed planner run, and the check of a returned path by
// ADAPTIVE-BISECTION at epsilon 0 (the paper's test of SBL's paths, V-D).
#pragma once

#include <ctime>
#include <fstream>
#include <memory>
#include <string>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/planning_query.h"
#include "adcc/planner/sbl_planner.h"
#include "adcc/scene/scene_file.h"
#include "support/checker_bench.h"

namespace adcc::bench {

/// "HH:MM UTC, load average 1.02 0.98 0.80": the machine is shared, so the planner tables say
/// how busy it was around each environment's runs (their times are CPU time; wall time is not).
inline std::string MachineLoad() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  f >> a >> b >> c;
  const std::time_t now = std::time(nullptr);
  char t[16];
  std::strftime(t, sizeof t, "%H:%M", std::gmtime(&now));
  char out[96];
  std::snprintf(out, sizeof out, "%s UTC, load average %.2f %.2f %.2f", t, a, b, c);
  return out;
}

/// examples/queries/<env>.yaml, its scene compiled (the IRB 2400 scenes use the shared model when
/// present) and its queries validated against it.
struct PlanningEnv {
  std::string name, file;
  QueryFile queries;
  std::shared_ptr<const CompiledScene> scene;
};

inline PlanningEnv LoadPlanningEnv(const std::string& name) {
  PlanningEnv env;
  env.name = name;
  env.file = std::string(ADCC_QUERIES_DIR) + "/" + name + ".yaml";
  env.queries = LoadQueryFile(env.file);
  env.scene = std::make_shared<const CompiledScene>(
      CompileScene(LoadSceneArgument(env.queries.scene, "", BuiltinOptions())));
  ValidateQueryFile(env.queries, *env.scene, env.file);
  return env;
}

/// The first query of the file that has a goal.
inline const PlanningQuery& PlanningProblem(const PlanningEnv& env) {
  for (const PlanningQuery& q : env.queries.queries)
    if (q.goal) return q;
  throw InputError(env.file, "queries", "no query with a goal");
}

/// What the paper asks of each returned path: does ADAPTIVE-BISECTION at epsilon 0 find a
/// collision on it? (Undecided within the budget is counted apart, never as colliding.)
enum class PathTruth { kFree, kColliding, kUndecided };

inline PathTruth TestPath(const std::shared_ptr<const CompiledScene>& scene, const std::vector<Config>& path) {
  DynamicChecker exact(scene);
  CheckerWorkspace ws;
  CheckOptions o;
  o.method = CheckMethod::kAdaptive;
  o.epsilon = 0;
  o.use_cache = false;
  o.max_seconds = 60;
  const CheckResult r = exact.CheckPath(path, o, ws);
  return r.verdict == Verdict::kFree ? PathTruth::kFree
         : r.verdict == Verdict::kColliding ? PathTruth::kColliding
                                            : PathTruth::kUndecided;
}

/// One planner run on a fresh checker (its own cache: runs are independent), timed in the
/// thread's CPU time (the machine is shared; the planner is single-threaded).
struct PlanRun {
  PlanResult result;
  double cpu_seconds = 0;
};

inline PlanRun RunSbl(const std::shared_ptr<const CompiledScene>& scene, const PlanningQuery& q,
                      const SblOptions& options, double max_seconds) {
  LocalPathChecker checker(scene);
  const double c0 = CpuSeconds();
  PlanRun run;
  run.result = SblPlanner(checker, options).Solve(q.start, *q.goal, {.max_seconds = max_seconds});
  run.cpu_seconds = CpuSeconds() - c0;
  return run;
}

}  // namespace adcc::bench
