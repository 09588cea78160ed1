// A-SBL in process against A-SBL through adccd (issue 14): the same seeded queries planned by
// the same SblPlanner over LocalPathChecker and over RemotePathChecker, interleaved run by run
// (the machine is shared: neighbours hit both alike). Remote runs send one request per
// candidate path (streamed, cancelled at the first collision); milestones are checked either
// on a local copy of the same blob (same SHA-256 id) or on the daemon too. adccd runs with one
// worker, as the in-process planner checks on its own thread. Wall times (the daemon's CPU is
// part of the remote cost).
//
//   build/bench/adcc_bench_planner_remote [--envs fig11a,fig12a,fig12d] [--runs 10] [--time 60]
// writes bench/results/planner_remote.{md,csv}.
#include <chrono>
#include <sstream>

#include "adcc/client/remote_path_checker.h"
#include "support/bench_daemon.h"
#include "support/planner_bench.h"

namespace {

using namespace adcc;

double Wall(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"envs", "fig11a,fig12a,fig12d"}, {"runs", "10"}, {"time", "60"}, {"domain", "94"},
                           {"shm-prefix", "adccbenchplan"}},
                          "[--envs a,b] [--runs R] [--time T] [--domain D] [--shm-prefix P]");
  std::signal(SIGINT, bench::OnStopSignal);
  std::signal(SIGTERM, bench::OnStopSignal);
  const size_t runs = std::stoul(args["runs"]);
  const double max_seconds = std::stod(args["time"]);
  // Two daemons, one per remote variant, so that each daemon's partial-queue cache sees the same
  // sequence of queries as the in-process planner's cache (kept across the runs of an
  // environment, as a long-lived daemon keeps its own): which colliding segment of a candidate
  // is found first can depend on what the cache holds, and the same cache history gives the
  // same paths.
  const uint32_t domain = static_cast<uint32_t>(std::stoul(args["domain"]));
  auto start = [&](uint32_t d, const std::string& tag) {
    return std::make_unique<bench::Daemon>(
        std::vector<std::string>{"--domain", std::to_string(d), "--threads", "1", "--shm-prefix",
                                 args["shm-prefix"] + tag, "--lease", "2", "--models-dir", bench::ModelsDir()},
        "/tmp/adcc_bench_planner_remote." + std::to_string(getpid()) + tag + ".adccd.log");
  };
  auto daemon = start(domain, "a");
  auto daemon_all = start(domain + 1, "b");
  auto connect = [](uint32_t d) {
    ClientOptions co;
    co.dds.domain = d;
    co.dds.lease_s = 2;
    co.connect_timeout = std::chrono::milliseconds(20'000);
    return std::make_unique<Client>(co);
  };
  auto client_ptr = connect(domain);
  auto client_all_ptr = connect(domain + 1);
  Client& client = *client_ptr;
  Client& client_all = *client_all_ptr;

  std::ostringstream md, csv;
  md << "# A-SBL in process vs through adccd\n\nMachine: " << bench::CpuName()
     << " (2 shared cores). Command: `build/bench/adcc_bench_planner_remote --envs " << args["envs"] << " --runs "
     << runs << "`. Refined checker, epsilon 1e-3; the first query with a goal of `examples/queries/<env>.yaml`, seeds "
        "1.." << runs << "; two adccd daemons (one per remote variant) with one worker each on loopback; the in-process cache is kept across an environment's runs, as each daemon's is. Mean wall time per run; `same path` counts runs whose "
        "remote path equals the in-process one waypoint for waypoint.\n\n"
        "| env | in process (s) | remote, milestones local (s) | ratio | remote, milestones on adccd (s) | ratio | "
        "requests per run | same path |\n|---|---|---|---|---|---|---|---|\n";
  csv << "env,run,local_s,remote_s,remote_all_s,same_path,requests\n";
  for (const std::string& name : bench::Split(args["envs"])) {
    const bench::PlanningEnv env = bench::LoadPlanningEnv(name);
    const PlanningQuery& q = bench::PlanningProblem(env);
    UploadOptions up;
    up.load = bench::BuiltinOptions();
    const RemoteScene remote = client.UploadScene(env.queries.scene, up);
    const RemoteScene remote_all = client_all.UploadScene(env.queries.scene, up);
    if (!(remote.id == env.scene->id()) || !(remote_all.id == env.scene->id())) {
      std::fprintf(stderr, "%s: the daemon compiled another blob (models dir?); skipped\n", name.c_str());
      continue;
    }
    double local_sum = 0, remote_sum = 0, remote_all_sum = 0;
    size_t same = 0;
    uint64_t requests = 0;
    const auto cache = std::make_shared<QueueCache>();
    for (size_t i = 0; i < runs; ++i) {
      SblOptions o;
      o.seed = 1 + i;
      PlanResult here, away, away_all;
      const double t_local = Wall([&] {
        LocalPathChecker checker(env.scene, {.cache = cache});
        here = SblPlanner(checker, o).Solve(q.start, *q.goal, {.max_seconds = max_seconds});
      });
      RemotePathChecker with_local(client, remote, {.local_scene = env.scene});
      const double t_remote = Wall([&] { away = SblPlanner(with_local, o).Solve(q.start, *q.goal, {.max_seconds = max_seconds}); });
      RemotePathChecker all_remote(client_all, remote_all);
      const double t_all = Wall([&] { away_all = SblPlanner(all_remote, o).Solve(q.start, *q.goal, {.max_seconds = max_seconds}); });
      local_sum += t_local;
      remote_sum += t_remote;
      remote_all_sum += t_all;
      same += here.status == PlanStatus::kSolved && away.path == here.path && away_all.path == here.path;
      requests += with_local.requests();
      csv << name << "," << i << "," << t_local << "," << t_remote << "," << t_all << ","
          << (away.path == here.path && away_all.path == here.path) << "," << with_local.requests() << "\n";
      bench::Progress(name, i + 1, runs);
    }
    char line[400];
    const double n = static_cast<double>(runs);
    std::snprintf(line, sizeof line, "| %s | %.3g | %.3g | %.2f | %.3g | %.2f | %.1f | %zu / %zu |\n", name.c_str(),
                  local_sum / n, remote_sum / n, remote_sum / local_sum, remote_all_sum / n, remote_all_sum / local_sum,
                  static_cast<double>(requests) / n, same, runs);
    md << line;
    std::fprintf(stderr, "%s", line);
  }
  client_ptr.reset();
  client_all_ptr.reset();
  daemon->Stop();
  daemon_all->Stop();
  bench::RemoveSegments(args["shm-prefix"] + "a");
  bench::RemoveSegments(args["shm-prefix"] + "b");
  bench::Write("planner_remote.md", md.str());
  bench::Write("planner_remote.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
