// One robot, many worlds, through adccd (issue 31): MotionBenchMaker's Panda uploaded once (the
// robot part of its MoveIt files: a scene file whose `moveit` entry says `world: false`), then
// world update after world update (adcc::Client::UploadWorld), each the world of one of the 700
// problems in turn, so that past --max-worlds every update is a compile and a drop.
// Per update: the client's round trip (send, validate, CompileWorld, store in shared memory,
// reply), against CompileWorld of the same world in this process, measured in the same run
// (the baseline; both on a machine shared with other jobs). Every 100 updates: the daemon's
// resident memory, its shared-memory bytes, and one segment checked through it against the
// same world compiled here.
//
//   build/bench/adcc_bench_world_updates [--updates 10000] [--max-worlds 64] [--out world_updates]
// writes bench/results/<out>.{md,csv} and <out>.png (plot_world_updates.py).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "adcc/checker/checker_pool.h"
#include "adcc/client/client.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_digest.h"
#include "adcc/scene/scene_file.h"
#include "adcc/scene/world_compiler.h"
#include "support/bench_daemon.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"
#include "support/mbm_set.h"

namespace {

using namespace adcc;
namespace fs = std::filesystem;

struct Problem {
  std::string scenario;
  int index = 0;
  WorldDescription world;
  Config start, goal;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

/// A /proc/<pid>/status field in kB (VmRSS, VmHWM), 0 when unreadable.
double StatusKb(pid_t pid, const std::string& field) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1));
  return 0;
}

/// Pid's mappings of its /dev/shm segments (`prefix`): how many, and their resident kB. A
/// world this daemon published is mapped under its temporary name (unlinked once linked to its
/// final one); a dropped world that something still held would show as one mapping too many.
std::pair<size_t, double> MappedShm(pid_t pid, const std::string& prefix) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/smaps");
  size_t n = 0;
  double kb = 0;
  bool shm = false;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && std::isxdigit(static_cast<unsigned char>(line[0])) && line.find('-') < 16) {
      shm = line.find("/dev/shm/" + prefix) != std::string::npos;
      n += shm;
    } else if (shm && line.rfind("Rss:", 0) == 0) {
      kb += std::stod(line.substr(4));
    }
  }
  return {n, kb};
}

/// Bytes and count of the /dev/shm segments of `prefix`.
std::pair<double, size_t> ShmBytes(const std::string& prefix) {
  double bytes = 0;
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec))
    if (e.path().filename().string().rfind(prefix + ".", 0) == 0) {
      bytes += double(fs::file_size(e.path(), ec));
      ++n;
    }
  return {bytes, n};
}

std::string Fmt(double v, int digits = 1) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv, {{"updates", "10000"}, {"max-worlds", "64"}, {"out", "world_updates"}},
                          "[--updates N] [--max-worlds N] [--out NAME]");
  std::signal(SIGINT, bench::OnStopSignal);
  std::signal(SIGTERM, bench::OnStopSignal);
  const auto mbm = bench::MbmSet::Unpack();
  if (!mbm) return 0;
  const size_t updates = std::stoul(args["updates"]);
  std::string command = "build/bench/adcc_bench_world_updates";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

  // Every problem's world, and its robot part's digest: the robot is uploaded once and serves
  // every problem whose robot part digests alike (all 700 here, as the table says).
  const MoveItRobot robot = LoadMoveItRobot(mbm->urdf(), mbm->srdf());
  std::vector<Problem> problems;
  std::map<std::string, size_t> digests;  // robot part digest (hex) -> problems
  SceneDescription robot_part;
  std::string first_scene, first_request;
  for (const std::string& scenario : bench::MbmSet::Scenarios())
    for (int k = 1; k <= 100; ++k) {
      const MoveItPlanningScene ps = LoadMoveItPlanningScene(mbm->scene(scenario, k));
      const MoveItRequest req = LoadMoveItRequest(mbm->request(scenario, k));
      auto [part, world] = SplitWorld(MakeMoveItScene(robot, req.group_name, ps, &req.start_state, req.source));
      const SceneId digest = DescriptionDigest(part);
      if (digests.empty()) {
        robot_part = part;
        first_scene = mbm->scene(scenario, k);
        first_request = mbm->request(scenario, k);
      }
      ++digests[digest.hex()];
      if (!(digest == DescriptionDigest(robot_part))) continue;  // another robot part: not this robot's world
      problems.push_back({scenario, k, std::move(world)});
      bench::Progress("reading problems", problems.size(), 700);
    }
  std::fprintf(stderr, "%zu problems, %zu robot part(s)\n", problems.size(), digests.size());

  // In process: the robot compiled once, each world put into it (the baseline).
  double t = bench::Seconds();
  const auto local_robot = std::make_shared<const CompiledScene>(CompileScene(robot_part));
  const double robot_ms = 1e3 * (bench::Seconds() - t);
  std::vector<double> local_ms;
  std::map<std::string, std::vector<double>> local_by_scenario;
  for (const Problem& p : problems) {
    t = bench::Seconds();
    const CompiledScene s = CompileWorld(*local_robot, p.world);
    local_ms.push_back(1e3 * (bench::Seconds() - t));
    local_by_scenario[p.scenario].push_back(local_ms.back());
  }

  // Through adccd: the robot part uploaded as a scene file of the first problem's files.
  const fs::path robot_file = fs::temp_directory_path() / ("adcc_world_updates_robot." + std::to_string(getpid()) + ".json");
  {
    std::ofstream f(robot_file);
    f << "{\"name\": \"panda\", \"moveit\": {\"urdf\": \"" << mbm->urdf() << "\", \"srdf\": \"" << mbm->srdf()
      << "\", \"planning_scene\": \"" << first_scene << "\", \"request\": \"" << first_request
      << "\", \"world\": false}}\n";
  }
  if (!(DescriptionDigest(LoadSceneArgument(robot_file.string())) == DescriptionDigest(robot_part))) {
    std::fprintf(stderr, "the robot scene file does not describe the first problem's robot part\n");
    return 1;
  }
  const uint32_t domain = 180 + uint32_t(getpid() % 40);
  const std::string prefix = "adccbenchworlds" + std::to_string(getpid());
  bench::Daemon daemon({"--domain", std::to_string(domain), "--threads", "1", "--shm-prefix", prefix, "--max-worlds",
                        args["max-worlds"], "--lease", "2"},
                       (fs::temp_directory_path() / ("adcc_world_updates." + std::to_string(getpid()) + ".log")).string());
  ClientOptions co;
  co.dds.domain = domain;
  co.dds.lease_s = 2;
  co.connect_timeout = std::chrono::seconds(20);
  Client client(co);
  t = bench::Seconds();
  const RemoteScene remote_robot = client.UploadScene(robot_file.string());
  const double upload_ms = 1e3 * (bench::Seconds() - t);
  const double rss_start = StatusKb(daemon.pid(), "VmRSS");

  struct Sample {
    size_t update;
    double rss_kb, shm_bytes;
    size_t segments;
    size_t mappings;
    double mapped_kb;
  };
  std::vector<double> remote_ms;
  std::map<std::string, std::vector<double>> remote_by_scenario;
  std::vector<Sample> samples;
  size_t mismatches = 0, checked = 0;
  CheckerPool pool({.threads = 1});
  for (size_t u = 0; u < updates; ++u) {
    const Problem& p = problems[u % problems.size()];
    t = bench::Seconds();
    const RemoteScene world = client.UploadWorld(remote_robot.id, p.world);
    remote_ms.push_back(1e3 * (bench::Seconds() - t));
    remote_by_scenario[p.scenario].push_back(remote_ms.back());
    if (u % 100 == 0 || u + 1 == updates) {
      const auto [bytes, n] = ShmBytes(prefix);
      const auto [mappings, mapped_kb] = MappedShm(daemon.pid(), prefix);
      samples.push_back({u + 1, StatusKb(daemon.pid(), "VmRSS"), bytes, n, mappings, mapped_kb});
      // One random segment through the daemon and here: the same verdict.
      const auto local = std::make_shared<const CompiledScene>(CompileWorld(*local_robot, p.world));
      const auto segments = bench::Sample(DynamicChecker(local), 1, SegmentKind::kAny, 100 + u);
      if (!segments.empty()) {
        const BatchResult r = client.Check(SegmentRequest(segments, {}, world.id));
        const auto expected = pool.Check(local, SegmentRequest(segments, {}, local->id()));
        ++checked;
        if (r.error != ErrorCode::kOk || r.paths[0].verdict != expected[0].verdict) {
          ++mismatches;
          std::fprintf(stderr, "\nupdate %zu: through adccd %s (%s), here %s\n", u + 1,
                       r.paths.empty() ? ErrorCodeName(r.error) : VerdictName(r.paths[0].verdict), r.message.c_str(),
                       VerdictName(expected[0].verdict));
        }
      }
    }
    bench::Progress("world updates", u + 1, updates);
  }
  const double rss_hwm = StatusKb(daemon.pid(), "VmHWM");
  daemon.Stop();
  const auto [left_bytes, left_segments] = ShmBytes(prefix);
  bench::RemoveSegments(prefix);
  fs::remove(robot_file);

  // Report.
  const double local_med = Quantile(local_ms, 0.5), remote_med = Quantile(remote_ms, 0.5);
  std::ostringstream md, csv;
  md << "# One robot, many worlds through adccd (MotionBenchMaker Panda)\n\n"
     << "`" << command << "` on " << bench::CpuName() << " (2 cores, shared with other jobs; adccd with one worker).\n\n"
     << "The Panda's robot part (MoveIt files, `world: false`) uploaded once, then " << updates
     << " world updates, each the world of one of the " << problems.size()
     << " problems in turn, through a daemon holding at most " << args["max-worlds"]
     << " worlds (`--max-worlds`): every update is a compile, and past the limit a drop. "
     << "The baseline is CompileWorld of the same worlds in this process, in the same run.\n\n"
     << "| | median ms | p95 ms | ratio to in process (median) |\n|---|---|---|---|\n"
     << "| robot compile, in process (once) | " << Fmt(robot_ms) << " | | |\n"
     << "| robot upload + compile in adccd (once) | " << Fmt(upload_ms) << " | | |\n"
     << "| world into the robot, in process | " << Fmt(local_med, 2) << " | " << Fmt(Quantile(local_ms, 0.95), 2)
     << " | 1.00x |\n"
     << "| world update through adccd (client round trip) | " << Fmt(remote_med, 2) << " | "
     << Fmt(Quantile(remote_ms, 0.95), 2) << " | " << Fmt(remote_med / local_med, 2) << "x |\n\n"
     << "Per scenario (median ms):\n\n| scenario | in process | through adccd | ratio |\n|---|---|---|---|\n";
  for (const auto& [scenario, v] : remote_by_scenario) {
    const double l = Quantile(local_by_scenario[scenario], 0.5), r = Quantile(v, 0.5);
    md << "| " << scenario << " | " << Fmt(l, 2) << " | " << Fmt(r, 2) << " | " << Fmt(r / l, 2) << "x |\n";
  }
  const Sample& first = samples.front();
  const Sample& last = samples.back();
  double max_shm = 0, max_rss = 0;
  size_t max_segments = 0, max_mappings = 0;
  for (const Sample& s : samples) {
    max_shm = std::max(max_shm, s.shm_bytes);
    max_rss = std::max(max_rss, s.rss_kb);
    max_segments = std::max(max_segments, s.segments);
    max_mappings = std::max(max_mappings, s.mappings);
  }
  md << "\nMemory of the daemon (every 100 updates):\n\n| | after update 1 | after update " << last.update
     << " | largest seen |\n|---|---|---|---|\n"
     << "| resident (VmRSS), MiB | " << Fmt(first.rss_kb / 1024) << " | " << Fmt(last.rss_kb / 1024) << " | "
     << Fmt(max_rss / 1024) << " (VmHWM " << Fmt(rss_hwm / 1024) << ") |\n"
     << "| shared-memory segments | " << first.segments << " | " << last.segments << " | " << max_segments << " |\n"
     << "| of them mapped by adccd | " << first.mappings << " | " << last.mappings << " | " << max_mappings << " |\n"
     << "| shared-memory bytes, MiB | " << Fmt(first.shm_bytes / 1048576) << " | " << Fmt(last.shm_bytes / 1048576)
     << " | " << Fmt(max_shm / 1048576) << " |\n\n"
     << "Resident before the first world: " << Fmt(rss_start / 1024) << " MiB. After a clean stop " << left_segments
     << " segment(s) of " << Fmt(left_bytes / 1048576) << " MiB remain (the uploaded robot; worlds go with the daemon).\n\n"
     << "Checked through the daemon against the same world compiled here: " << checked << " segments, " << mismatches
     << " verdicts differing.\n\nRobot parts among the problems: " << digests.size()
     << " (DescriptionDigest); a problem whose robot part differs would need its own robot upload.\n";
  csv << "update,scenario,problem,remote_ms\n";
  for (size_t u = 0; u < remote_ms.size(); ++u) {
    const Problem& p = problems[u % problems.size()];
    csv << u + 1 << "," << p.scenario << "," << p.index << "," << remote_ms[u] << "\n";
  }
  std::ostringstream mem;
  mem << "update,rss_kb,shm_bytes,segments,mappings,mapped_kb\n";
  for (const Sample& s : samples)
    mem << s.update << "," << s.rss_kb << "," << s.shm_bytes << "," << s.segments << "," << s.mappings << ","
        << s.mapped_kb << "\n";
  std::ostringstream lcsv;
  lcsv << "scenario,problem,local_ms\n";
  for (size_t i = 0; i < problems.size(); ++i) lcsv << problems[i].scenario << "," << problems[i].index << "," << local_ms[i] << "\n";
  bench::Write(args["out"] + ".md", md.str());
  bench::Write(args["out"] + ".csv", csv.str());
  bench::Write(args["out"] + "_memory.csv", mem.str());
  bench::Write(args["out"] + "_local.csv", lcsv.str());
  std::printf("%s", md.str().c_str());
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3 " : "python3 ";
  const std::string base = bench::ResultsDir() + "/" + args["out"];
  if (std::system((py + ADCC_BENCH_SOURCE_DIR + "/plot_world_updates.py " + base).c_str()) != 0)
    std::fprintf(stderr, "plot_world_updates.py failed (matplotlib missing?): no PNG\n");
  return mismatches == 0 ? 0 : 1;
}
