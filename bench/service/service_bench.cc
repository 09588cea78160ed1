// The service against the in-process pool, as ratios measured in one run: adccd is started
// here (fork/exec of the adccd built beside this driver) on a private DDS domain and shm
// prefix, and every daemon figure has an in-process baseline measured in the same run.
//
//   DDS overhead  a batch of --segments random segments through adccd --threads 2 vs the same
//                 batch on an in-process CheckerPool with 2 threads (no cache in either), and
//                 the one-segment round trip (p50/p99 over --probes sequential requests) beside
//                 the in-process compute time of the same segments
//   fairness      one client streams 2 x --segments batches back to back while a second client
//                 (its own adcc::Client, own DDS participant) sends the one-segment probes
//   throughput    the 2 x --segments batch against adccd --threads 1, then --threads 2, in
//                 --reps pairs of daemon runs (more, up to --max-pairs, while other processes
//                 disturb them), beside in-process pools of 1 and 2 threads
//   scale-out     the 2 x --segments batch on 2 adccd processes x 1 worker (same domain, same
//                 shm prefix) against 1 adccd x 1 worker, in pairs as the throughput phase; then
//                 --kill-reps times the batch while one of the 2 daemons is SIGKILLed at ~30 %:
//                 paths not decided (must be 0) and the time against the undisturbed run.
//                 --scale-out 0 skips the phase.
//   cache         the lazy planner's overlapping paths (bench/paper/threads_cache.cc) without the
//                 cache, on a fresh daemon cache, and re-submitted (use_cache = true)
//
//   build/bench/adcc_bench_service [--scene fig11c] [--segments 1000] [--probes 500] [--paths 300]
//                                  [--reps 5] [--max-pairs 10] [--domain 93] [--shm-prefix adccbench]
//                                  [--cache-mb 512] [--scale-out 1] [--kill-reps 3]
//
// The machine is shared: every timed batch also records the CPU that other processes used
// meanwhile (/proc/stat minus this process and the daemon), and the report shows it.
// writes bench/results/service.{md,csv}, service_probes.csv and service.png (plot_service.py).
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "adcc/client/client.h"
#include "support/bench_daemon.h"
#include "support/checker_bench.h"

namespace {

using namespace adcc;
using Clock = std::chrono::steady_clock;

constexpr double kQuiet = 0.25;  // cores used by other processes below which a repeat counts as quiet

using bench::Daemon;
using bench::OnStopSignal;
using bench::RemoveSegments;
using bench::kRestartGap;

/// CPU time in clock ticks: the whole machine's busy time (/proc/stat) and that of this
/// process and of the daemon (/proc/<pid>/stat utime + stime, every thread).
struct CpuTicks {
  uint64_t machine_busy = 0, ours = 0;
};

uint64_t ProcessTicks(const std::string& stat_path) {
  std::ifstream f(stat_path);
  std::string line;
  std::getline(f, line);
  const size_t close = line.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  std::istringstream in(line.substr(close + 2));
  std::string field;
  uint64_t utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {  // fields 14 and 15 (1-based) are utime and stime
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return utime + stime;
}

CpuTicks SampleCpu(const std::vector<pid_t>& daemons) {
  CpuTicks t;
  std::ifstream f("/proc/stat");
  std::string cpu;
  f >> cpu;
  uint64_t v[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // user nice system idle iowait irq softirq steal
  for (uint64_t& x : v) f >> x;
  t.machine_busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
  t.ours = ProcessTicks("/proc/self/stat");
  for (pid_t daemon : daemons)
    if (daemon > 0) t.ours += ProcessTicks("/proc/" + std::to_string(daemon) + "/stat");
  return t;
}
CpuTicks SampleCpu(pid_t daemon) { return SampleCpu(std::vector<pid_t>{daemon}); }

/// Cores that *other* processes (the other engineers' builds) kept busy between two samples:
/// the interference a measurement suffered, 0 on a quiet machine, up to the core count.
double OtherCores(const CpuTicks& a, const CpuTicks& b, double seconds) {
  const double tick = 1.0 / double(sysconf(_SC_CLK_TCK));
  const double others = double(b.machine_busy - a.machine_busy) - double(b.ours - a.ours);
  return std::max(0.0, others * tick / std::max(seconds, 1e-3));
}

struct Settings {
  std::string scene;
  uint32_t domain = 93;
  std::string prefix;
  std::string cache_mb;
};

// Every daemon (--lease) and every client of this process use a 2 s DDS lease: the restart gap
// below must exceed the lease of the daemon that exited last (adccd defaults to 5 s), a
// process creates a DDS domain once with one configuration (wire::CreateParticipant), and the
// scale-out phase wants a dead daemon noticed quickly.
constexpr double kClientLease = 2.0;
const char* const kDaemonLease = "2";

int daemon_runs = 0;  // numbers the daemons' log files

/// Starts adccd with `threads` workers and connects a client to it (and uploads the scene).
struct Service {
  Daemon daemon;
  std::unique_ptr<Client> client;
  RemoteScene scene;

  Service(const Settings& s, int threads)
      : daemon({"--domain", std::to_string(s.domain), "--threads", std::to_string(threads), "--shm-prefix", s.prefix,
                "--cache-mb", s.cache_mb, "--lease", kDaemonLease, "--log-level", "info"},
               "/tmp/adcc_bench_service." + std::to_string(getpid()) + "." + std::to_string(++daemon_runs) +
                   ".adccd.log") {
    client = Connect(s, "bench-main");
    scene = client->UploadScene("builtin:" + s.scene);
  }

  std::unique_ptr<Client> Connect(const Settings& s, const std::string& name) {
    ClientOptions o;
    o.dds.domain = s.domain;
    o.dds.lease_s = kClientLease;
    o.client_id = name + "-" + std::to_string(getpid());
    o.connect_timeout = std::chrono::milliseconds(20'000);
    try {
      return std::make_unique<Client>(o);
    } catch (const ClientError& e) {
      throw std::runtime_error(std::string(e.what()) + (daemon.alive() ? " (adccd still runs)" : " (adccd exited)") +
                               "; its log " + daemon.log_path() + " ends with:\n" + daemon.LogTail());
    }
  }
};

/// The scale-out fleet: `count` adccd processes with one worker each, on one DDS domain and one
/// shm prefix (they share the compiled scene's segment), with distinct server ids and a 2 s
/// lease, and one client (lease 2 s too) that sees them all and has uploaded the scene to each.
struct Fleet {
  std::vector<std::unique_ptr<Daemon>> daemons;
  std::vector<std::string> ids;
  std::unique_ptr<Client> client;
  RemoteScene scene;

  Fleet(const Settings& s, int count) {
    for (int i = 0; i < count; ++i) {
      ids.push_back("bench-scale-" + std::string(1, char('a' + i)));
      daemons.push_back(std::make_unique<Daemon>(
          std::vector<std::string>{"--domain", std::to_string(s.domain), "--threads", "1", "--shm-prefix", s.prefix,
                                   "--cache-mb", s.cache_mb, "--server-id", ids.back(), "--lease", kDaemonLease,
                                   "--log-level", "info"},
          "/tmp/adcc_bench_service." + std::to_string(getpid()) + "." + std::to_string(++daemon_runs) + "." +
              ids.back() + ".adccd.log"));
    }
    ClientOptions o;
    o.dds.domain = s.domain;
    o.dds.lease_s = kClientLease;
    o.client_id = "bench-scale-" + std::to_string(getpid());
    o.connect_timeout = std::chrono::milliseconds(20'000);
    try {
      client = std::make_unique<Client>(o);
    } catch (const ClientError& e) {
      throw std::runtime_error(std::string(e.what()) + Logs());
    }
    const auto until = Clock::now() + std::chrono::seconds(20);
    while (client->Servers().size() < size_t(count)) {
      if (Clock::now() > until)
        throw std::runtime_error("only " + std::to_string(client->Servers().size()) + " of " + std::to_string(count) +
                                 " adccd servers appeared within 20 s" + Logs());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    scene = client->UploadScene("builtin:" + s.scene);  // to every live server
  }

  std::vector<pid_t> pids() const {
    std::vector<pid_t> v;
    for (const auto& d : daemons) v.push_back(d->pid());
    return v;
  }

  std::string Logs() const {
    std::string out;
    for (const auto& d : daemons)
      out += std::string("; ") + (d->alive() ? "adccd still runs" : "adccd exited") + ", its log " + d->log_path() +
             " ends with:\n" + d->LogTail();
    return out;
  }
};

/// Whether the comma-separated `server_ids` names every id of `want`.
bool NamesAll(const std::string& server_ids, const std::vector<std::string>& want) {
  const std::vector<std::string> got = bench::Split(server_ids);
  for (const std::string& w : want)
    if (std::find(got.begin(), got.end(), w) == got.end()) return false;
  return true;
}

/// Paths not decided: undecided or invalid verdicts (the verdicts a lost server would leave).
size_t CountUndecided(const BatchResult& r) {
  size_t n = 0;
  for (const CheckResult& p : r.paths) n += p.verdict == Verdict::kUndecided || p.verdict == Verdict::kInvalid;
  return n;
}

// Paths the daemon answered undecided or invalid (e.g. cancelled because it took a live client
// for gone): they did not do the work being timed, so the report counts them.
std::atomic<uint64_t> g_bad_paths{0};

BatchResult CheckOrThrow(Client& client, const CheckRequest& request, CallOptions options = {}) {
  BatchResult r = client.Check(request, std::move(options));
  if (r.error != ErrorCode::kOk)
    throw std::runtime_error(std::string("adccd answered ") + ErrorCodeName(r.error) + ": " + r.message);
  size_t bad = 0;
  const CheckResult* first = nullptr;
  for (const CheckResult& p : r.paths)
    if (p.verdict == Verdict::kUndecided || p.verdict == Verdict::kInvalid) {
      if (bad++ == 0) first = &p;
    }
  if (bad > 0) {
    g_bad_paths += bad;
    std::fprintf(stderr, "\n  WARNING: request %llu: %zu of %zu paths undecided/invalid (first: %s, %s)\n",
                 static_cast<unsigned long long>(r.request_id), bad, r.paths.size(), ErrorCodeName(first->error),
                 first->message.c_str());
  }
  return r;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// Nearest-rank percentile, p in (0, 1].
double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(std::ceil(p * double(v.size())));
  return v[std::clamp<size_t>(k, 1, v.size()) - 1];
}

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One timed in-process run of `request`, the baseline measured beside a daemon run: its
// seconds; `other_max` keeps the most cores other processes used during such runs.
double TimedPoolRun(CheckerPool& pool, const std::shared_ptr<const CompiledScene>& scene, const CheckRequest& request,
                    int pair, int threads, double& other_max) {
  const CpuTicks c0 = SampleCpu(0);
  const auto t0 = Clock::now();
  pool.Check(scene, request);
  const double seconds = SecondsSince(t0);
  const double o = OtherCores(c0, SampleCpu(0), seconds);
  other_max = std::max(other_max, o);
  std::fprintf(stderr, "  pair %d, in-process %d thread(s): %.3f s, other processes %.2f cores\n", pair + 1, threads,
               seconds, o);
  return seconds;
}

size_t CountDifferent(const std::vector<CheckResult>& a, const std::vector<CheckResult>& b) {
  size_t n = a.size() != b.size() ? std::max(a.size(), b.size()) : 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i].verdict != b[i].verdict;
  return n;
}

/// One-segment requests sent one after the other; returns each round trip in ms.
std::vector<double> Probe(Client& client, const SceneId& scene, const bench::Segments& probes, const CheckOptions& o,
                          const char* what, std::vector<double>* server_ms = nullptr) {
  std::vector<double> ms;
  for (size_t i = 0; i < probes.size(); ++i) {
    const CheckRequest r = SegmentRequest({probes[i]}, o, scene);
    const auto t0 = Clock::now();
    const BatchResult b = CheckOrThrow(client, r);
    ms.push_back(1e3 * SecondsSince(t0));
    if (server_ms != nullptr) server_ms->push_back(1e-6 * double(b.stats.time_ns));
    bench::Progress(what, i + 1, probes.size());
  }
  return ms;
}

/// The median of the ratios whose repeat had less than `limit` cores of interference, with
/// how many those were.
std::string QuietMedian(const std::vector<double>& ratios, const std::vector<double>& others, double limit) {
  std::vector<double> quiet;
  for (size_t i = 0; i < ratios.size() && i < others.size(); ++i)
    if (others[i] < limit) quiet.push_back(ratios[i]);
  char buf[96];
  if (quiet.empty()) return "none of " + std::to_string(ratios.size());
  std::snprintf(buf, sizeof buf, "%.2f (%zu of %zu)", Median(quiet), quiet.size(), ratios.size());
  return buf;
}

/// "min-max" of the values.
std::string Range(const std::vector<double>& v) {
  if (v.empty()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f-%.2f", *std::min_element(v.begin(), v.end()),
                *std::max_element(v.begin(), v.end()));
  return buf;
}

/// The 1-minute load average (/proc/loadavg): how busy the shared machine was.
std::string LoadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one.empty() ? "?" : one;
}

std::string Fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"scene", "fig11c"},
                           {"segments", "1000"},
                           {"probes", "500"},
                           {"paths", "300"},
                           {"reps", "5"},
                           {"max-pairs", "10"},
                           {"domain", "93"},
                           {"shm-prefix", "adccbench"},
                           {"cache-mb", "512"},
                           {"scale-out", "1"},
                           {"kill-reps", "3"}},
                          "[--scene fig11c] [--segments 1000] [--probes 500] [--paths 300] [--reps 5] [--max-pairs 10] "
                          "[--domain 93] "
                          "[--shm-prefix adccbench] [--cache-mb 512] [--scale-out 1] [--kill-reps 3]");
  const Settings settings{args["scene"], static_cast<uint32_t>(std::stoul(args["domain"])), args["shm-prefix"],
                          args["cache-mb"]};
  const size_t n = std::stoul(args["segments"]), nprobes = std::stoul(args["probes"]);
  const size_t npaths = std::stoul(args["paths"]);
  const int reps = std::max(1, std::stoi(args["reps"]));
  const int max_pairs = std::max(reps, std::stoi(args["max-pairs"]));
  const bool scale_out = std::stoi(args["scale-out"]) != 0;  // --scale-out 0 skips the phase
  const int kill_reps = std::max(1, std::stoi(args["kill-reps"]));
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  RemoveSegments(settings.prefix);  // a previous run's scenes would be attached, not compiled
  const std::string load_before = LoadAverage();

  std::ostringstream md, csv;
  std::vector<std::pair<std::string, double>> probe_rows;  // condition, ms
  int rc = 0;
  try {
    // -- workload, sampled here and sent identically to both sides ---------------------------
    const auto local = bench::Builtin(settings.scene);
    DynamicChecker checker(local);
    std::fprintf(stderr, "sampling %zu + %zu segments of %s\n", 2 * n, nprobes, settings.scene.c_str());
    const bench::Segments large = bench::Sample(checker, 2 * n, SegmentKind::kAny, 2025);
    const bench::Segments batch(large.begin(), large.begin() + static_cast<std::ptrdiff_t>(n));
    const bench::Segments probes = bench::Sample(checker, nprobes, SegmentKind::kAny, 77);
    const bench::Segments chain = bench::Sample(checker, npaths + 6, SegmentKind::kAny, 4242);
    CheckOptions nocache;
    nocache.use_cache = false;

    // In-process baselines: the probes' compute time on one thread (the best of 3 passes, the
    // first one also warms up), and a 2-thread CheckerPool for batches.
    std::vector<double> compute_ms(probes.size(), 1e30), pool_ms;
    {
      CheckerWorkspace ws;
      for (int pass = 0; pass < 3; ++pass)
        for (size_t i = 0; i < probes.size(); ++i) {
          const auto t0 = Clock::now();
          checker.CheckSegment(probes[i].first, probes[i].second, nocache, ws);
          compute_ms[i] = std::min(compute_ms[i], 1e3 * SecondsSince(t0));
        }
    }
    CheckerPool pool({.threads = 2, .cache = nullptr});
    for (const auto& seg : probes) {
      const auto t0 = Clock::now();
      pool.Check(local, SegmentRequest({seg}, nocache));
      pool_ms.push_back(1e3 * SecondsSince(t0));
    }

    // -- throughput: adccd --threads 1, then --threads 2, each its own daemon run, --reps pairs
    // of runs (1, 2, 1, 2, ...), each daemon run followed by the same batch on an in-process
    // pool of as many threads (the machine's own speed-up at that moment). The machine is shared: each pair
    // gives one ratio, the median of those is reported, and so is the CPU that other
    // processes used meanwhile. A short warm-up batch precedes each timed daemon batch. -------
    std::vector<double> t_large[3], t_pool[3], pair_ratio, pool_ratio, pair_others, pool_others;
    std::vector<double> seg_ms;  // the daemon's compute time of each segment of the large batch
    const bench::Segments warm_up(large.begin(), large.begin() + static_cast<std::ptrdiff_t>(large.size() / 10 + 1));
    std::fprintf(stderr, "throughput: %d x (adccd --threads 1, adccd --threads 2, in-process 1 and 2), %zu segments\n",
                 reps, large.size());
    CheckerPool pool1({.threads = 1, .cache = nullptr});
    // Pairs that other processes disturbed (>= kQuiet cores) are repeated, up to --max-pairs in
    // all; every pair is reported and the headline median takes them all.
    int quiet_pairs = 0;
    const CheckRequest large_inproc = SegmentRequest(large, nocache);
    for (int k = 0; k < max_pairs && (k < reps || quiet_pairs < reps); ++k) {
      double others = 0, pool_other = 0;
      for (int threads : {1, 2}) {
        {
          Service svc(settings, threads);
          CheckOrThrow(*svc.client, SegmentRequest(warm_up, nocache, svc.scene.id));
          const CpuTicks c0 = SampleCpu(svc.daemon.pid());
          const auto t0 = Clock::now();
          const BatchResult r = CheckOrThrow(*svc.client, SegmentRequest(large, nocache, svc.scene.id));
          t_large[threads].push_back(SecondsSince(t0));
          const double o = OtherCores(c0, SampleCpu(svc.daemon.pid()), t_large[threads].back());
          others = std::max(others, o);
          // Busy workers: the paths' compute time over the wall time (2: both busy all along).
          std::fprintf(stderr, "  pair %d, adccd --threads %d: %.3f s, workers busy %.2f, other processes %.2f cores\n",
                       k + 1, threads, t_large[threads].back(),
                       1e-9 * double(r.stats.time_ns) / t_large[threads].back(), o);
          if (seg_ms.empty())
            for (const CheckResult& p : r.paths) seg_ms.push_back(1e-6 * double(p.stats.time_ns));
        }
        // The in-process pool of as many threads, while the next daemon waits out kRestartGap.
        t_pool[threads].push_back(
            TimedPoolRun(threads == 1 ? pool1 : pool, local, large_inproc, k, threads, pool_other));
      }
      pair_ratio.push_back(t_large[1].back() / t_large[2].back());
      pair_others.push_back(others);
      quiet_pairs += others < kQuiet;
      pool_ratio.push_back(t_pool[1].back() / t_pool[2].back());
      pool_others.push_back(pool_other);
    }

    // -- scale-out: 2 daemons x 1 worker against 1 daemon x 1 worker on the large batch, in
    // pairs of fleet runs (1, 2, 1, 2, ...) as above, each run followed by an in-process pool of
    // as many threads (also the verdicts to compare with); then, on fresh 2-daemon fleets, an
    // undisturbed batch and one during which a daemon is SIGKILLed at ~30 % of that time. ------
    std::vector<double> t_fleet[3], t_fleet_pool[3], fleet_ratio, fleet_pool_ratio, fleet_others, fleet_pool_others;
    std::vector<double> t_undisturbed, t_killed, t_killed_at, t_noticed, kill_others;
    std::vector<size_t> kill_undecided, kill_differ;
    std::vector<std::string> kill_victim, kill_servers, kill_errors;
    size_t fleet_differ = 0, fleet_not_both = 0, fleet_bad = 0;
    std::string fleet_servers;  // server_id of the first 2-daemon batch
    if (scale_out) {
      std::fprintf(stderr,
                   "scale-out: %d x (1 adccd x 1 worker, 2 adccd x 1 worker, in-process 1 and 2), %zu segments\n", reps,
                   large.size());
      std::vector<CheckResult> reference;  // in-process verdicts of the large batch
      int quiet = 0;
      for (int k = 0; k < max_pairs && (k < reps || quiet < reps); ++k) {
        double others = 0, pool_other = 0;
        for (int count : {1, 2}) {
          {
            Fleet fleet(settings, count);
            CheckOrThrow(*fleet.client, SegmentRequest(warm_up, nocache, fleet.scene.id));
            const CpuTicks c0 = SampleCpu(fleet.pids());
            const auto t0 = Clock::now();
            const BatchResult r = CheckOrThrow(*fleet.client, SegmentRequest(large, nocache, fleet.scene.id));
            t_fleet[count].push_back(SecondsSince(t0));
            const double o = OtherCores(c0, SampleCpu(fleet.pids()), t_fleet[count].back());
            others = std::max(others, o);
            fleet_bad += CountUndecided(r);
            if (count == 2) {
              if (fleet_servers.empty()) fleet_servers = r.server_id;
              if (!NamesAll(r.server_id, fleet.ids)) {
                ++fleet_not_both;
                std::fprintf(stderr, "\n  WARNING: the 2-daemon batch was answered by '%s' only\n",
                             r.server_id.c_str());
              }
            }
            if (reference.empty()) reference = pool.Check(local, large_inproc);  // once, untimed
            fleet_differ += CountDifferent(r.paths, reference);
            std::fprintf(
                stderr,
                "  pair %d, %d adccd x 1 worker: %.3f s (servers %s), workers busy %.2f, other processes %.2f cores\n",
                k + 1, count, t_fleet[count].back(), r.server_id.c_str(),
                1e-9 * double(r.stats.time_ns) / t_fleet[count].back(), o);
          }
          t_fleet_pool[count].push_back(
              TimedPoolRun(count == 1 ? pool1 : pool, local, large_inproc, k, count, pool_other));
        }
        fleet_ratio.push_back(t_fleet[1].back() / t_fleet[2].back());
        fleet_others.push_back(others);
        quiet += others < kQuiet;
        fleet_pool_ratio.push_back(t_fleet_pool[1].back() / t_fleet_pool[2].back());
        fleet_pool_others.push_back(pool_other);
      }

      std::fprintf(stderr, "scale-out: %d x (2 adccd x 1 worker, undisturbed then one SIGKILLed mid-batch)\n",
                   kill_reps);
      for (int k = 0; k < kill_reps; ++k) {
        Fleet fleet(settings, 2);
        const CheckRequest req = SegmentRequest(large, nocache, fleet.scene.id);
        CheckOrThrow(*fleet.client, SegmentRequest(warm_up, nocache, fleet.scene.id));
        auto t0 = Clock::now();
        const BatchResult calm = CheckOrThrow(*fleet.client, req);
        t_undisturbed.push_back(SecondsSince(t0));
        fleet_differ += CountDifferent(calm.paths, reference);
        if (!NamesAll(calm.server_id, fleet.ids)) ++fleet_not_both;
        // The victim alternates: the first daemon (which compiled the shared segment), then the second.
        const size_t victim = size_t(k) % 2;
        const CpuTicks c0 = SampleCpu(fleet.pids());
        t0 = Clock::now();
        Client::Pending pending = fleet.client->CheckAsync(req);
        std::this_thread::sleep_for(std::chrono::duration<double>(0.3 * t_undisturbed.back()));
        const double killed_at = SecondsSince(t0);
        fleet.daemons[victim]->Kill();
        double noticed = -1;
        while (pending.result.wait_for(std::chrono::milliseconds(5)) != std::future_status::ready) {
          if (noticed < 0 && fleet.client->Servers().size() < 2) noticed = SecondsSince(t0) - killed_at;
          if (SecondsSince(t0) > 120) throw std::runtime_error("the batch with a killed daemon took over 120 s");
        }
        const BatchResult r = pending.result.get();
        t_killed.push_back(SecondsSince(t0));
        const double o = OtherCores(c0, SampleCpu(fleet.pids()), t_killed.back());  // the victim is a zombie: readable
        kill_others.push_back(o);
        t_noticed.push_back(noticed);
        t_killed_at.push_back(killed_at);
        kill_undecided.push_back(CountUndecided(r) + (r.paths.size() != large.size() ? large.size() : 0));
        kill_differ.push_back(CountDifferent(r.paths, reference));
        kill_victim.push_back(fleet.ids[victim]);
        kill_servers.push_back(r.server_id);
        kill_errors.push_back(ErrorCodeName(r.error));
        std::fprintf(stderr,
                     "  kill %d: undisturbed %.3f s; %s killed at %.3f s, gone for the client %.3f s later, batch done "
                     "at %.3f s by %s (%s): %zu paths not decided, %zu verdicts differ, other processes %.2f cores\n",
                     k + 1, t_undisturbed.back(), fleet.ids[victim].c_str(), killed_at, noticed, t_killed.back(),
                     r.server_id.c_str(), ErrorCodeName(r.error), kill_undecided.back(), kill_differ.back(), o);
      }
    }

    // -- adccd --threads 2: cache, throughput, overhead, latency, fairness ------------------------
    Service svc(settings, 2);
    const SceneId& sid = svc.scene.id;
    if (sid != local->id())
      std::fprintf(stderr, "WARNING: the daemon's scene id %s differs from the local one %s\n", sid.hex().c_str(),
                   local->id().hex().c_str());
    std::fprintf(stderr, "adccd --threads 2: server %s\n", svc.client->Servers().at(0).id.c_str());

    // Cache first, while the daemon's cache is fresh (every later request has use_cache off).
    CheckRequest lazy{sid, {}, {}};
    for (size_t s = 0; s + 6 <= chain.size() && s < npaths; ++s) {
      std::vector<Config> path;
      for (size_t k = s; k < s + 6; ++k) path.push_back(chain[k].first);
      lazy.paths.push_back(std::move(path));
    }
    CheckRequest lazy_nocache = lazy;
    lazy_nocache.options.use_cache = false;
    struct CacheRow {
      const char* what;
      double seconds;
      BatchResult r;
    };
    std::vector<CacheRow> cache_rows;
    const std::pair<const char*, const CheckRequest*> cache_runs[] = {{"no cache", &lazy_nocache},
                                                                      {"fresh daemon cache (1st submission)", &lazy},
                                                                      {"re-submitted (2nd submission)", &lazy}};
    for (const auto& [what, req] : cache_runs) {
      const auto t0 = Clock::now();
      BatchResult r = CheckOrThrow(*svc.client, *req);
      cache_rows.push_back({what, SecondsSince(t0), std::move(r)});
      std::fprintf(stderr, "  cache: %s: %.3f s\n", what, cache_rows.back().seconds);
    }

    // DDS overhead: the same batch through the daemon and in-process, alternating.
    std::vector<double> t_daemon, t_inproc, overhead_others;
    size_t verdicts_differ = 0;
    {
      std::fprintf(stderr, "overhead: %zu-segment batch x %d, daemon and in-process alternating\n", n, reps);
      const CheckRequest remote = SegmentRequest(batch, nocache, sid), inproc = SegmentRequest(batch, nocache);
      const BatchResult warm = CheckOrThrow(*svc.client, remote);
      const std::vector<CheckResult> warm_local = pool.Check(local, inproc);
      verdicts_differ = CountDifferent(warm.paths, warm_local);
      for (int k = 0; k < reps; ++k) {
        CpuTicks c0 = SampleCpu(svc.daemon.pid());
        auto t0 = Clock::now();
        CheckOrThrow(*svc.client, remote);
        t_daemon.push_back(SecondsSince(t0));
        double o = OtherCores(c0, SampleCpu(svc.daemon.pid()), t_daemon.back());
        c0 = SampleCpu(svc.daemon.pid());
        t0 = Clock::now();
        pool.Check(local, inproc);
        t_inproc.push_back(SecondsSince(t0));
        o = std::max(o, OtherCores(c0, SampleCpu(svc.daemon.pid()), t_inproc.back()));
        overhead_others.push_back(o);
        std::fprintf(stderr, "  repeat %d: adccd %.3f s, in-process %.3f s, other processes %.2f cores\n", k + 1,
                     t_daemon.back(), t_inproc.back(), o);
      }
    }

    // Probes without load (also the one-segment round trip of the overhead table), from a
    // second client with its own participant, as under load.
    std::unique_ptr<Client> prober = svc.Connect(settings, "bench-probe");
    std::vector<double> server_ms;
    Probe(*prober, sid, {probes.begin(), probes.begin() + std::min<std::ptrdiff_t>(20, probes.size())}, nocache,
          "probe warm-up");
    CpuTicks c_idle = SampleCpu(svc.daemon.pid());
    const auto t_idle0 = Clock::now();
    const std::vector<double> idle_ms = Probe(*prober, sid, probes, nocache, "probes, no load", &server_ms);
    const double idle_others = OtherCores(c_idle, SampleCpu(svc.daemon.pid()), SecondsSince(t_idle0));

    // Probes under load: the main client keeps two streamed large batches in flight.
    std::atomic<bool> stop_load{false};
    std::atomic<uint64_t> load_paths{0};
    std::atomic<uint64_t> load_batches{0};
    std::string load_error;
    std::thread loader([&] {
      try {
        const CheckRequest r = SegmentRequest(large, nocache, sid);
        CallOptions co;
        co.on_path = [&](size_t, const CheckResult&) { load_paths.fetch_add(1, std::memory_order_relaxed); };
        std::deque<Client::Pending> in_flight;
        while (!stop_load.load()) {
          while (in_flight.size() < 2) in_flight.push_back(svc.client->CheckAsync(r, co));
          in_flight.front().result.wait();
          const BatchResult b = in_flight.front().result.get();
          if (b.error != ErrorCode::kOk)
            throw std::runtime_error(std::string("load: ") + ErrorCodeName(b.error) + ": " + b.message);
          in_flight.pop_front();
          ++load_batches;
        }
        for (auto& p : in_flight) svc.client->Cancel(p.request_id);
        for (auto& p : in_flight) p.result.wait();
      } catch (const std::exception& e) {
        load_error = e.what();
      }
    });
    // Let the first batch reach the workers before probing.
    const auto t_load0 = Clock::now();
    while (load_paths.load() < 20 && SecondsSince(t_load0) < 30)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const uint64_t paths_at_start = load_paths.load();
    const CpuTicks c_loaded = SampleCpu(svc.daemon.pid());
    const auto t_probe0 = Clock::now();
    std::vector<double> loaded_ms, loaded_server_ms;
    try {
      loaded_ms = Probe(*prober, sid, probes, nocache, "probes under load", &loaded_server_ms);
    } catch (...) {
      stop_load.store(true);
      loader.join();
      throw;
    }
    const double probe_window = SecondsSince(t_probe0);
    const double loaded_others = OtherCores(c_loaded, SampleCpu(svc.daemon.pid()), probe_window);
    const double load_rate = double(load_paths.load() - paths_at_start) / probe_window;
    stop_load.store(true);
    loader.join();
    if (!load_error.empty()) throw std::runtime_error(load_error);
    prober.reset();

    // -- report ----------------------------------------------------------------------------------
    const double inproc = Median(t_inproc), daemon = Median(t_daemon);
    const double c50 = Percentile(compute_ms, 0.5), c99 = Percentile(compute_ms, 0.99);
    const double i50 = Percentile(idle_ms, 0.5), i99 = Percentile(idle_ms, 0.99);
    const double l50 = Percentile(loaded_ms, 0.5), l99 = Percentile(loaded_ms, 0.99);
    const double p50 = Percentile(pool_ms, 0.5), p99 = Percentile(pool_ms, 0.99);
    const double rate1 = double(large.size()) / Median(t_large[1]), rate2 = double(large.size()) / Median(t_large[2]);
    const double pool_rate1 = double(large.size()) / Median(t_pool[1]);
    const double pool_rate2 = double(large.size()) / Median(t_pool[2]);
    double seg_sum = 0, seg_max = 0;
    for (double v : seg_ms) {
      seg_sum += v;
      seg_max = std::max(seg_max, v);
    }
    const double ideal = seg_sum / std::max(seg_sum / 2, seg_max);  // the longest path runs on one worker
    std::vector<double> per_rep;  // paired repeats: the noise of the shared machine hits both alike
    for (int k = 0; k < reps; ++k) per_rep.push_back(t_daemon[k] / t_inproc[k]);

    // The scale-out section (empty with --scale-out 0).
    std::ostringstream scale_md;
    if (scale_out) {
      const double frate1 = double(large.size()) / Median(t_fleet[1]),
                   frate2 = double(large.size()) / Median(t_fleet[2]);
      const double fpool1 = double(large.size()) / Median(t_fleet_pool[1]);
      const double fpool2 = double(large.size()) / Median(t_fleet_pool[2]);
      std::vector<double> kill_ratio;
      size_t lost = 0;
      for (size_t k = 0; k < t_killed.size(); ++k) {
        kill_ratio.push_back(t_killed[k] / t_undisturbed[k]);
        lost += kill_undecided[k];
      }
      // The client splits a batch once, one share per server (equal capacities: alternate paths),
      // and nothing moves between shares afterwards: the larger share's compute bounds the speed-up.
      double share_sum[2] = {0, 0};
      for (size_t i = 0; i < seg_ms.size(); ++i) share_sum[i % 2] += seg_ms[i];
      const double split_ideal = seg_sum / std::max(share_sum[0], share_sum[1]);
      scale_md
          << "## Scale-out: 2 daemons x 1 worker vs 1 daemon x 1 worker (" << large.size()
          << "-segment batch, cache off)\n\n"
          << "Two adccd processes on the same DDS domain and `--shm-prefix` (one shared-memory segment for the "
          << "compiled scene), distinct `--server-id`, each `--threads 1 --lease 2`; one client "
          << "(`ClientOptions::dds.lease_s = 2`) waits until `Servers()` lists both, uploads the scene (to "
          << "every live server), and its `Check` spreads the batch over both in proportion to their free "
          << "capacity, one share each. " << fleet_ratio.size() << " pairs of fleet runs one after the other "
          << "(1 daemon, then 2, then 1 again, ...), each a fresh fleet, a short warm-up batch, then the timed "
          << "one, and each followed by an in-process pool of as many threads; pairs repeated as in the "
          << "throughput section. The 1-daemon baseline is the same daemon command line (lease 2 s, one worker).\n\n"
          << "| | 1 daemon x 1 worker | 2 daemons x 1 worker | speed-up | pairs | quiet pairs | other processes "
             "(cores) | target |\n"
          << "|---|---|---|---|---|---|---|---|\n"
          << "| adccd fleet | " << Fmt("%.0f", frate1) << " seg/s | " << Fmt("%.0f", frate2) << " seg/s | **"
          << Fmt("%.2f", Median(fleet_ratio)) << "** | " << Range(fleet_ratio) << " | "
          << QuietMedian(fleet_ratio, fleet_others, kQuiet) << " | " << Range(fleet_others) << " | >= 1.8 |\n"
          << "| in-process CheckerPool, 1 vs 2 threads | " << Fmt("%.0f", fpool1) << " seg/s | " << Fmt("%.0f", fpool2)
          << " seg/s | " << Fmt("%.2f", Median(fleet_pool_ratio)) << " | " << Range(fleet_pool_ratio) << " | "
          << QuietMedian(fleet_pool_ratio, fleet_pool_others, kQuiet) << " | " << Range(fleet_pool_others) << " | |\n\n"
          << "`BatchResult::server_id` of the 2-daemon batches: `" << fleet_servers << "`; 2-daemon batches not "
          << "answered by both servers: " << fleet_not_both << ". Verdicts that differ from the in-process ones "
          << "(all fleet batches): " << fleet_differ << "; paths undecided or invalid: " << fleet_bad << ". "
          << "The client splits the batch once (equal free capacity: alternate paths to each server) and "
          << "nothing moves between the shares afterwards, so the larger share bounds the speed-up: with the "
          << "daemon compute times of the throughput section, the two halves take " << Fmt("%.3f", 1e-3 * share_sum[0])
          << " s and " << Fmt("%.3f", 1e-3 * share_sum[1]) << " s, a bound of " << Fmt("%.2f", split_ideal)
          << "x (the client's receive thread and two DDS "
          << "participants share the 2 cores with the two workers).\n\n"
          << "### A daemon SIGKILLed mid-batch\n\n"
          << kill_reps << " fresh 2-daemon fleets: a warm-up batch, the batch undisturbed, then the batch with "
          << "`CheckAsync` and a SIGKILL of one daemon at 30 % of the undisturbed time (the victim alternates "
          << "between the first and the second daemon). The client notices the loss when the victim's lease "
          << "(2 s) runs out and re-sends its whole share, same request id, to the survivor.\n\n"
          << "| run | killed | killed at (s) | gone for the client after (s) | undisturbed (s) | with the kill (s) | "
          << "vs undisturbed | answered by | paths not decided | verdicts differ | other processes (cores) |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (size_t k = 0; k < t_killed.size(); ++k)
        scale_md << "| " << k + 1 << " | " << kill_victim[k] << " | " << Fmt("%.3f", t_killed_at[k]) << " | "
                 << Fmt("%.2f", t_noticed[k]) << " | " << Fmt("%.3f", t_undisturbed[k]) << " | "
                 << Fmt("%.3f", t_killed[k]) << " | " << Fmt("%.2f", kill_ratio[k]) << "x | " << kill_servers[k] << " ("
                 << kill_errors[k] << ") | **" << kill_undecided[k] << "** | " << kill_differ[k] << " | "
                 << Fmt("%.2f", kill_others[k]) << " |\n";
      scale_md << "\nLost verdicts (paths not decided) over the " << t_killed.size() << " runs: **" << lost
               << "** (target 0); time with the kill: median " << Fmt("%.3f", Median(t_killed)) << " s, "
               << Fmt("%.2f", Median(kill_ratio)) << "x the undisturbed 2-daemon run (median "
               << Fmt("%.3f", Median(t_undisturbed)) << " s). Times from `CheckAsync`; gone for the client: "
               << "until `Servers()` stopped listing the victim.\n\n";
    }

    std::string command = "build/bench/adcc_bench_service";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    auto ms = [](double v) { return Fmt(v < 10 ? "%.3f" : "%.1f", v); };
    md << "# adcc over DDS: adccd against the in-process pool\n\n"
       << "Machine: " << bench::CpuName() << " (" << std::thread::hardware_concurrency()
       << " hardware threads), shared with other builds (load average " << load_before << " at the start, "
       << LoadAverage() << " at the end): times are medians of " << reps << " repeats, and ratios are medians "
       << "of paired repeats (daemon and baseline measured back to back) in the same run. Scene: builtin:"
       << settings.scene << " (" << local->dof() << " dof); random segments (adaptive, epsilon " << nocache.epsilon
       << "); adccd on loopback, DDS domain " << settings.domain << ". Command: `" << command << "`. Paths the "
       << "daemon answered undecided or invalid in timed requests (e.g. cancelled): " << g_bad_paths.load() << ".\n\n"
       << "## DDS overhead (cache off on both sides)\n\n"
       << "| measurement | in-process baseline | through adccd | ratio | target |\n|---|---|---|---|---|\n"
       << "| " << n << "-segment batch, 2 workers | CheckerPool, 2 threads: " << Fmt("%.3f", inproc) << " s | "
       << Fmt("%.3f", daemon) << " s | **" << Fmt("%.3f", Median(per_rep)) << "** (repeats " << Range(per_rep)
       << "; quiet repeats " << QuietMedian(per_rep, overhead_others, kQuiet) << ") | <= 1.10 |\n"
       << "| 1-segment round trip, p50 | compute on one thread: " << ms(c50) << " ms | " << ms(i50) << " ms | "
       << Fmt("%.2f", i50 / c50) << " | |\n"
       << "| 1-segment round trip, p99 | compute on one thread: " << ms(c99) << " ms | " << ms(i99) << " ms | "
       << Fmt("%.2f", i99 / c99) << " | |\n"
       << "| 1-segment job, p50 / p99 | CheckerPool::Check: " << ms(p50) << " / " << ms(p99) << " ms | " << ms(i50)
       << " / " << ms(i99) << " ms | " << Fmt("%.2f", i50 / p50) << " / " << Fmt("%.2f", i99 / p99) << " | |\n\n"
       << "Round trips: " << nprobes << " sequential one-segment requests from a second client; the daemon's own "
       << "compute time for them (stats.time_ns) has p50 " << ms(Percentile(server_ms, 0.5)) << " ms, so the DDS "
       << "round trip adds about " << ms(i50 - Percentile(server_ms, 0.5)) << " ms at p50. Verdicts of the batch "
       << "that differ between adccd and in-process: " << verdicts_differ << ". Other processes kept "
       << Fmt("%.2f", Median(overhead_others)) << " cores busy (median over the repeats, max "
       << Fmt("%.2f", *std::max_element(overhead_others.begin(), overhead_others.end()))
       << "); a quiet repeat is one with less than " << kQuiet << ".\n\n"
       << "## Fairness: one-segment probes while another client streams " << large.size() << "-segment batches\n\n"
       << "The loading client keeps two batches in flight (results streamed per path, `on_path`); the probing "
       << "client is a second adcc::Client (own DDS participant) in another thread. The daemon's pool as is "
       << "(round-robin over client lanes, one path at a time).\n\n"
       << "| probe latency | without load | under load | ratio | under load / compute |\n|---|---|---|---|---|\n"
       << "| p50 | " << ms(i50) << " ms | " << ms(l50) << " ms | **" << Fmt("%.2f", l50 / i50) << "** | "
       << Fmt("%.2f", l50 / c50) << " |\n"
       << "| p99 | " << ms(i99) << " ms | " << ms(l99) << " ms | **" << Fmt("%.2f", l99 / i99) << "** | "
       << Fmt("%.2f", l99 / c99) << " |\n\n"
       << "In-process compute of the probe segments: p50 " << ms(c50) << " ms, p99 " << ms(c99)
       << " ms; daemon compute under load p50 " << ms(Percentile(loaded_server_ms, 0.5)) << " ms. The load ran at "
       << Fmt("%.0f", load_rate) << " seg/s during the probes (" << Fmt("%.0f", rate2)
       << " seg/s alone); other processes kept " << Fmt("%.2f", idle_others) << " cores busy during the probes "
       << "without load, " << Fmt("%.2f", loaded_others) << " under load. Probe CDF: `service.png`.\n\n"
       << "## Throughput: 2 workers vs 1 (" << large.size() << "-segment batch)\n\n"
       << "Each batch on its own daemon run, " << pair_ratio.size()
       << " pairs of runs one after the other (--threads 1, "
       << "then 2, then 1 again, ...), each run a short warm-up batch then the timed one, and each followed by the "
       << "same batch on an in-process pool of as many threads (the machine's own speed-up at that moment). "
       << "Daemon restarts are kept " << kRestartGap.count() / 1000.0 << " s apart (see the note below). "
       << "Speed-up: the median over the pairs; quiet pairs: those in which other processes kept less than " << kQuiet
       << " cores busy in both runs; after the first " << reps << " pairs, disturbed pairs were repeated "
       << "until " << reps << " were quiet or " << max_pairs << " pairs had run.\n\n"
       << "| | 1 worker | 2 workers | speed-up | pairs | quiet pairs | other processes (cores) | target |\n"
       << "|---|---|---|---|---|---|---|---|\n"
       << "| adccd --threads N | " << Fmt("%.0f", rate1) << " seg/s | " << Fmt("%.0f", rate2) << " seg/s | **"
       << Fmt("%.2f", Median(pair_ratio)) << "** | " << Range(pair_ratio) << " | "
       << QuietMedian(pair_ratio, pair_others, kQuiet) << " | " << Range(pair_others) << " | >= 1.8 |\n"
       << "| in-process CheckerPool | " << Fmt("%.0f", pool_rate1) << " seg/s | " << Fmt("%.0f", pool_rate2)
       << " seg/s | " << Fmt("%.2f", Median(pool_ratio)) << " | " << Range(pool_ratio) << " | "
       << QuietMedian(pool_ratio, pool_others, kQuiet) << " | " << Range(pool_others) << " | |\n\n"
       << "The batch's segments take " << Fmt("%.3f", seg_sum / std::max<size_t>(1, seg_ms.size()))
       << " ms each on average, the longest " << ms(seg_max) << " ms (daemon compute time): with one path per "
       << "worker at a time, 2 workers can at best reach " << Fmt("%.2f", ideal) << "x.\n\n"
       << "Note: daemons here are restarted at least " << kRestartGap.count() / 1000.0 << " s apart, longer than the "
       << "lease of the daemon that exited. Before a cleanly stopped daemon disposed of its status instance "
       << "(docs/service.md, \"A clean exit no longer does\"), a restart with no gap routed the first large "
       << "request to the old daemon, still listed as live, for about 1.8 s, which made --threads 2 look "
       << "slower than --threads 1 (0.6x). The gap is kept so that a daemon killed outright cannot do the same: "
       << "every daemon here runs with --lease " << kDaemonLease
       << " (adccd's default is 5 s) and every client with a " << kClientLease << " s lease.\n\n"
       << scale_md.str() << "## Partial-queue cache through the daemon (lazy planner: " << lazy.paths.size()
       << " paths of 6 waypoints over sliding windows of a waypoint chain)\n\n"
       << "| submission | BV tests | vs no cache | time (s) | vs no cache | cache hits | verdicts free/colliding |\n"
       << "|---|---|---|---|---|---|---|\n";
    csv << "measurement,baseline,value,ratio,other_cores\n";
    const CacheRow& none = cache_rows[0];
    for (const CacheRow& c : cache_rows) {
      size_t free = 0, colliding = 0;
      for (const CheckResult& p : c.r.paths) {
        free += p.verdict == Verdict::kFree;
        colliding += p.verdict == Verdict::kColliding;
      }
      md << "| " << c.what << " | " << c.r.stats.bv_tests << " | "
         << Fmt("%.3f", double(c.r.stats.bv_tests) / std::max<uint64_t>(1, none.r.stats.bv_tests)) << " | "
         << Fmt("%.3f", c.seconds) << " | " << Fmt("%.3f", c.seconds / none.seconds) << " | " << c.r.stats.cache_hits
         << " | " << free << "/" << colliding << " |\n";
    }
    const CacheRow &first = cache_rows[1], &second = cache_rows[2];
    md << "\nSecond submission vs first: BV tests "
       << Fmt("%.4f", double(second.r.stats.bv_tests) / std::max<uint64_t>(1, first.r.stats.bv_tests)) << "x, time "
       << Fmt("%.3f", second.seconds / first.seconds) << "x. Verdicts that differ from the uncached "
       << "run: " << CountDifferent(first.r.paths, none.r.paths) + CountDifferent(second.r.paths, none.r.paths)
       << ".\n";

    // other_cores: CPU that other processes used meanwhile (-1: not measured).
    auto row = [&](const std::string& m, double base, double value, double other = -1) {
      csv << m << "," << base << "," << value << "," << (base != 0 ? value / base : 0) << ",";
      if (other >= 0) csv << other;
      csv << "\n";
    };
    row("batch_seconds_daemon_vs_inprocess", inproc, daemon);
    csv << "batch_seconds_daemon_vs_inprocess_paired_median,,," << Median(per_rep) << "," << Median(overhead_others)
        << "\n";
    for (int k = 0; k < reps; ++k)
      row("batch_seconds_repeat_" + std::to_string(k + 1), t_inproc[k], t_daemon[k], overhead_others[k]);
    row("rtt_ms_p50_vs_compute", c50, i50);
    row("rtt_ms_p99_vs_compute", c99, i99);
    row("rtt_ms_p50_vs_pool_job", p50, i50);
    row("rtt_ms_p99_vs_pool_job", p99, i99);
    row("probe_ms_p50_load_vs_idle", i50, l50, loaded_others);
    row("probe_ms_p99_load_vs_idle", i99, l99, loaded_others);
    row("probe_ms_p50_load_vs_compute", c50, l50);
    row("probe_ms_p99_load_vs_compute", c99, l99);
    row("throughput_seg_per_s_2_vs_1", rate1, rate2);
    csv << "throughput_2_vs_1_paired_median,,," << Median(pair_ratio) << "," << Median(pair_others) << "\n";
    for (size_t k = 0; k < pair_ratio.size(); ++k)  // seconds: the ratio is the speed-up
      row("throughput_pair_" + std::to_string(k + 1) + "_seconds_2_over_1", t_large[2][k], t_large[1][k],
          pair_others[k]);
    row("inprocess_seg_per_s_2_vs_1", pool_rate1, pool_rate2);
    csv << "inprocess_2_vs_1_paired_median,,," << Median(pool_ratio) << "," << Median(pool_others) << "\n";
    for (size_t k = 0; k < pool_ratio.size(); ++k)
      row("inprocess_pair_" + std::to_string(k + 1) + "_seconds_2_over_1", t_pool[2][k], t_pool[1][k], pool_others[k]);
    if (scale_out) {
      row("scale_out_seg_per_s_2x1_vs_1x1", double(large.size()) / Median(t_fleet[1]),
          double(large.size()) / Median(t_fleet[2]));
      csv << "scale_out_2x1_vs_1x1_paired_median,,," << Median(fleet_ratio) << "," << Median(fleet_others) << "\n";
      for (size_t k = 0; k < fleet_ratio.size(); ++k)  // seconds: the ratio is the speed-up
        row("scale_out_pair_" + std::to_string(k + 1) + "_seconds_2x1_over_1x1", t_fleet[2][k], t_fleet[1][k],
            fleet_others[k]);
      csv << "scale_out_inprocess_2_vs_1_paired_median,,," << Median(fleet_pool_ratio) << ","
          << Median(fleet_pool_others) << "\n";
      csv << "scale_out_verdicts_differ_vs_inprocess,,," << fleet_differ << ",\n";
      size_t lost = 0;
      std::vector<double> kill_ratio;
      for (size_t k = 0; k < t_killed.size(); ++k) {
        lost += kill_undecided[k];
        kill_ratio.push_back(t_killed[k] / t_undisturbed[k]);
        row("scale_out_kill_" + std::to_string(k + 1) + "_seconds_vs_undisturbed", t_undisturbed[k], t_killed[k],
            kill_others[k]);
        csv << "scale_out_kill_" << k + 1 << "_paths_not_decided,," << large.size() << "," << kill_undecided[k]
            << ",\n";
      }
      csv << "scale_out_kill_seconds_vs_undisturbed_median," << Median(t_undisturbed) << "," << Median(t_killed) << ","
          << Median(kill_ratio) << "," << Median(kill_others) << "\n";
      csv << "scale_out_kill_paths_not_decided_total,," << large.size() * t_killed.size() << "," << lost << ",\n";
    }
    row("cache_bv_first_vs_nocache", double(none.r.stats.bv_tests), double(first.r.stats.bv_tests));
    row("cache_bv_second_vs_first", double(first.r.stats.bv_tests), double(second.r.stats.bv_tests));
    row("cache_seconds_second_vs_first", first.seconds, second.seconds);
    row("cache_hits_first_second", double(first.r.stats.cache_hits), double(second.r.stats.cache_hits));
    for (double v : compute_ms) probe_rows.emplace_back("in-process compute", v);
    for (double v : idle_ms) probe_rows.emplace_back("adccd without load", v);
    for (double v : loaded_ms) probe_rows.emplace_back("adccd under load", v);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nadcc_bench_service: %s\n", e.what());
    rc = 1;
  }
  const size_t removed = RemoveSegments(settings.prefix);
  std::fprintf(stderr, "removed %zu shm segment(s) of prefix '%s'\n", removed, settings.prefix.c_str());
  if (rc != 0) return rc;

  const std::string dir = bench::ResultsDir();
  bench::Write("service.md", md.str());
  bench::Write("service.csv", csv.str());
  std::ostringstream raw;
  raw << "condition,latency_ms\n";
  for (const auto& [c, v] : probe_rows) raw << c << "," << v << "\n";
  bench::Write("service_probes.csv", raw.str());
  const std::string plot = std::string("/usr/bin/python3 ") + ADCC_BENCH_SOURCE_DIR + "/plot_service.py " + dir +
                           "/service_probes.csv " + dir + "/service.png";
  if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "plot skipped (needs python3-matplotlib)\n");
  std::printf("%s", md.str().c_str());
  return 0;
}
