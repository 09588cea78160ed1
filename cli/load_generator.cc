// Open-loop load generator for adccd (issue 8): M threads in this process, each with its own
// adcc::Client (its own lane on the server), send a mix of requests at fixed *intended* send
// times; latency counts from the intended time, so a server (or a generator) that falls
// behind shows up as latency instead of silently lowering the offered rate.
//
//   adcc_load_generator --domain 60 --scene builtin:fig11c --rate 40 --threads 2 --duration 15
//   adcc_load_generator --prepare-only --pool /tmp/pool.bin ...   # reference verdicts only
//
// Every answer is checked: exactly one final per request (counted by the client library *and*
// by an unfiltered wire monitor reading adcc/check_result for this process's client ids), the
// request id and path count of the request sent, and each decided verdict equal to the
// reference computed in-process beforehand (CheckerPool, same options, no cache) on a pool of
// segments and 6-waypoint paths that the requests are drawn from. Prints one JSON line on
// stdout; `--samples FILE` writes one CSV row per request for the driver (run_load.py).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "adcc/checker/checker_pool.h"
#include "adcc/base/format.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/client/client.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/wire/dds.h"
#include "adcc_service.h"
#include <CLI/CLI.hpp>

#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"

namespace adcc::load {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;
using Segments = std::vector<std::pair<Config, Config>>;

double WallSeconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

/// The builtin scenes' options: the IRB 2400 scenes use the shared model when present.
LoadOptions BuiltinLoadOptions() {
  LoadOptions o;
  o.models_dir = ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
  return o;
}

Segments SampleOf(const DynamicChecker& checker, size_t n, SegmentKind kind, uint64_t seed) {
  SegmentSamplerOptions so;
  so.seed = seed;
  so.kind = kind;
  so.max_attempts = 2000 * n;
  return SampleSegments(checker, n, so);
}

enum Kind : int { kProbe = 0, kPath = 1, kBatch = 2 };
constexpr int kKinds = 3;
const char* const kKindName[kKinds] = {"probe", "path", "batch"};

// ---- the reference pool --------------------------------------------------------------------

/// Segments and paths with their in-process verdicts; requests are drawn from it.
struct Pool {
  std::string scene_hex;
  uint32_t dof = 0, waypoints = 0;
  std::vector<std::pair<Config, Config>> segments;
  std::vector<int32_t> seg_verdict;
  std::vector<double> seg_prefix;
  std::vector<std::vector<Config>> paths;
  std::vector<int32_t> path_verdict;
  std::vector<double> path_prefix;
  size_t dropped_undecided = 0;                  ///< candidates whose reference was undecided (not in the pool)
  double ref_seg_per_s = 0, ref_path_per_s = 0;  ///< in-process throughput of the reference run
  int ref_threads = 0;
};

constexpr char kPoolMagic[8] = {'A', 'D', 'C', 'C', 'L', 'D', '0', '1'};

void WriteConfig(std::ofstream& f, const Config& q) { f.write(reinterpret_cast<const char*>(q.data()), q.size() * 8); }
Config ReadConfig(std::ifstream& f, uint32_t dof) {
  Config q(dof);
  f.read(reinterpret_cast<char*>(q.data()), dof * 8);
  return q;
}
template <typename T>
void Put(std::ofstream& f, const T& v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
T Get(std::ifstream& f) {
  T v{};
  f.read(reinterpret_cast<char*>(&v), sizeof v);
  return v;
}

/// The key under which a pool file is valid: scene, sizes, seed and checker options.
std::string PoolKey(const std::string& scene_hex, size_t nseg, size_t npaths, uint32_t waypoints, uint64_t seed,
                    const CheckOptions& o) {
  char b[256];
  std::snprintf(b, sizeof b, "%s|%zu|%zu|%u|%llu|%d|%.17g|%.17g", scene_hex.c_str(), nseg, npaths, waypoints,
                static_cast<unsigned long long>(seed), static_cast<int>(o.method), o.epsilon, o.delta);
  return b;
}

void SavePool(const Pool& p, const std::string& key, const std::string& path) {
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(kPoolMagic, 8);
    Put<uint32_t>(f, static_cast<uint32_t>(key.size()));
    f.write(key.data(), key.size());
    Put(f, p.dof);
    Put(f, p.waypoints);
    Put<uint64_t>(f, p.segments.size());
    Put<uint64_t>(f, p.paths.size());
    Put<uint64_t>(f, p.dropped_undecided);
    Put(f, p.ref_seg_per_s);
    Put(f, p.ref_path_per_s);
    Put<int32_t>(f, p.ref_threads);
    for (size_t i = 0; i < p.segments.size(); ++i) {
      WriteConfig(f, p.segments[i].first);
      WriteConfig(f, p.segments[i].second);
      Put(f, p.seg_verdict[i]);
      Put(f, p.seg_prefix[i]);
    }
    for (size_t i = 0; i < p.paths.size(); ++i) {
      for (const Config& q : p.paths[i]) WriteConfig(f, q);
      Put(f, p.path_verdict[i]);
      Put(f, p.path_prefix[i]);
    }
  }
  std::rename(tmp.c_str(), path.c_str());  // atomic: concurrent readers see all or nothing
}

bool LoadPool(Pool& p, const std::string& key, const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  char magic[8];
  f.read(magic, 8);
  if (!f || !std::equal(magic, magic + 8, kPoolMagic)) return false;
  std::string k(Get<uint32_t>(f), '\0');
  f.read(k.data(), k.size());
  if (k != key) return false;
  p.scene_hex = key.substr(0, key.find('|'));
  p.dof = Get<uint32_t>(f);
  p.waypoints = Get<uint32_t>(f);
  const auto nseg = Get<uint64_t>(f), npaths = Get<uint64_t>(f);
  p.dropped_undecided = Get<uint64_t>(f);
  p.ref_seg_per_s = Get<double>(f);
  p.ref_path_per_s = Get<double>(f);
  p.ref_threads = Get<int32_t>(f);
  for (uint64_t i = 0; i < nseg; ++i) {
    Config a = ReadConfig(f, p.dof), b = ReadConfig(f, p.dof);
    p.segments.emplace_back(std::move(a), std::move(b));
    p.seg_verdict.push_back(Get<int32_t>(f));
    p.seg_prefix.push_back(Get<double>(f));
  }
  for (uint64_t i = 0; i < npaths; ++i) {
    std::vector<Config> w;
    for (uint32_t k2 = 0; k2 < p.waypoints; ++k2) w.push_back(ReadConfig(f, p.dof));
    p.paths.push_back(std::move(w));
    p.path_verdict.push_back(Get<int32_t>(f));
    p.path_prefix.push_back(Get<double>(f));
  }
  return static_cast<bool>(f);
}

bool Decided(Verdict v) { return v == Verdict::kFree || v == Verdict::kColliding; }

/// Samples the pool and computes its reference verdicts in-process (no cache). Paths: the
/// straight line between a sampled segment's ends, its inner waypoints pushed sideways by
/// other sampled segments' displacements (kept only where within the joint limits).
Pool BuildPool(const std::shared_ptr<const CompiledScene>& scene, size_t nseg, size_t npaths, uint32_t waypoints,
               uint64_t seed, const CheckOptions& o) {
  Pool p;
  p.scene_hex = scene->id().hex();
  p.dof = static_cast<uint32_t>(scene->dof());
  p.waypoints = waypoints;
  DynamicChecker checker(scene);
  const auto segs = SampleOf(checker, nseg + nseg / 20 + 8, SegmentKind::kAny, seed);
  const auto base = SampleOf(checker, npaths + npaths / 20 + 8, SegmentKind::kAny, seed + 7);
  const auto push = SampleOf(checker, (npaths + npaths / 20 + 8) * waypoints, SegmentKind::kAny, seed + 13);
  std::vector<std::vector<Config>> paths;
  for (size_t i = 0; i < base.size(); ++i) {
    std::vector<Config> w;
    const auto& [q_a, q_b] = base[i];
    for (uint32_t k = 0; k < waypoints; ++k) {
      const double s = double(k) / (waypoints - 1);
      Config q = q_a + s * (q_b - q_a);
      if (k > 0 && k + 1 < waypoints) {
        const auto& [p_a, p_b] = push[i * waypoints + k];
        Config pushed = q + 0.5 * (p_b - p_a);
        try {
          scene->ValidateConfig(pushed);
          q = pushed;
        } catch (const std::exception&) {  // outside the limits: keep the straight-line waypoint
        }
      }
      w.push_back(std::move(q));
    }
    paths.push_back(std::move(w));
  }
  CheckOptions ref = o;
  ref.use_cache = false;
  CheckerPool pool({.threads = 0});
  p.ref_threads = pool.threads();
  double t0 = WallSeconds();
  const auto seg_results = pool.Check(scene, SegmentRequest(segs, ref, scene->id()));
  p.ref_seg_per_s = segs.size() / (WallSeconds() - t0);
  CheckRequest path_request{scene->id(), paths, ref};
  t0 = WallSeconds();
  const auto path_results = pool.Check(scene, path_request);
  p.ref_path_per_s = paths.size() / (WallSeconds() - t0);
  for (size_t i = 0; i < segs.size() && p.segments.size() < nseg; ++i) {
    if (!Decided(seg_results[i].verdict)) {
      ++p.dropped_undecided;
      continue;
    }
    p.segments.push_back(segs[i]);
    p.seg_verdict.push_back(static_cast<int32_t>(seg_results[i].verdict));
    p.seg_prefix.push_back(seg_results[i].free_prefix);
  }
  for (size_t i = 0; i < paths.size() && p.paths.size() < npaths; ++i) {
    if (!Decided(path_results[i].verdict)) {
      ++p.dropped_undecided;
      continue;
    }
    p.paths.push_back(paths[i]);
    p.path_verdict.push_back(static_cast<int32_t>(path_results[i].verdict));
    p.path_prefix.push_back(path_results[i].free_prefix);
  }
  if (p.segments.size() < nseg || p.paths.size() < npaths)
    throw std::runtime_error("too many undecided reference verdicts to fill the pool");
  return p;
}

// ---- the wire monitor ----------------------------------------------------------------------

/// Counts final (and streamed) result messages per (client, request) straight off the wire,
/// below the client library's de-duplication. Only this process's clients (a content filter
/// on the client id prefix), so a result addressed elsewhere never reaches it. It reads in the
/// answer partitions of this process's `clients` clients (ids prefix + 0, 1, ...) and the
/// default partition, as the clients do (wire::AnswerPartition).
class WireMonitor {
 public:
  WireMonitor(const wire::DomainSettings& dds, std::string prefix, int clients) : prefix_(std::move(prefix)) {
    participant_ = wire::CreateParticipant(dds);
    dds_topic_filter filter{};
    filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    filter.f.sample_arg = &Mine;
    filter.arg = &prefix_;
    topic_ = wire::CreateTopic(participant_, &adcc_wire_CheckResult_desc, wire::topics::kCheckResult, &filter);
    const wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
    std::vector<std::string> partitions = {""};
    for (int i = 0; i < clients; ++i) partitions.push_back(wire::AnswerPartition(prefix_ + std::to_string(i), false));
    subscriber_ = wire::CreateSubscriber(participant_, partitions);
    reader_ = wire::Entity(
        wire::Check(dds_create_reader(subscriber_.get(), topic_.get(), q.get(), nullptr), "dds_create_reader"));
    thread_ = std::thread([this] { Loop(); });
  }
  ~WireMonitor() { Stop(); }
  bool WaitMatched(std::chrono::milliseconds t) const { return wire::WaitMatched(reader_.get(), false, 1, t); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// (finals, streamed) per request id for `client`.
  std::map<uint64_t, std::pair<int, int>> Counts(const std::string& client) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = counts_.find(client);
    return it == counts_.end() ? std::map<uint64_t, std::pair<int, int>>{} : it->second;
  }
  /// Clients (of this prefix) seen on the wire.
  std::set<std::string> Clients() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<std::string> s;
    for (const auto& [c, m] : counts_) s.insert(c);
    return s;
  }

 private:
  static bool Mine(const void* sample, void* arg) {
    const std::string& prefix = *static_cast<const std::string*>(arg);
    return wire::FromBounded(static_cast<const adcc_wire_CheckResult*>(sample)->client_id).rfind(prefix, 0) == 0;
  }
  void Loop() {
    constexpr int kMax = 32;
    while (!stop_) {
      void* buf[kMax] = {nullptr};
      dds_sample_info_t info[kMax];
      const int n = dds_take(reader_.get(), buf, info, kMax, kMax);
      if (n <= 0) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (int i = 0; i < n; ++i) {
          if (!info[i].valid_data) continue;
          const auto& m = *static_cast<const adcc_wire_CheckResult*>(buf[i]);
          auto& c = counts_[wire::FromBounded(m.client_id)][m.request_id];
          (m.final ? c.first : c.second) += 1;
        }
      }
      dds_return_loan(reader_.get(), buf, n);
    }
  }
  std::string prefix_;
  wire::Entity participant_, topic_, subscriber_, reader_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::map<std::string, std::map<uint64_t, std::pair<int, int>>> counts_;
};

// ---- one sending thread ----------------------------------------------------------------------

struct Settings {
  std::string scene_arg;
  double rate = 10;  ///< requests/s offered by *all* processes together
  int processes = 1, process_index = 0, threads = 2;
  double duration_s = 10;
  uint64_t requests = 0;  ///< total over all processes; 0 = only the duration bounds it
  double weights[kKinds] = {0.6, 0.35, 0.05};
  size_t batch = 1000;
  double deadline_s = 30, drain_s = 40;
  bool stream = false;
  uint64_t seed = 1;
  std::chrono::microseconds poll{1000};
};

/// One request's record, as the driver merges them.
struct Sample {
  int kind = 0;
  double intended_s = 0;   ///< from the common start
  double latency_ms = -1;  ///< intended send time -> final answer seen; -1 lost
  double send_lag_ms = 0;  ///< intended -> CheckAsync returned
  size_t paths = 0;
  size_t undecided = 0;  ///< paths of an ok answer that came back undecided (deadline, budget)
  std::string status;    ///< ok, busy, lost, or the error code's name
  std::string server;    ///< the servers that answered, '+'-separated (fault runs: who took over)
};

struct Tally {
  uint64_t sent = 0, answered = 0, ok = 0, busy = 0, lost = 0;
  uint64_t foreign = 0;          ///< an answer with another request id or path count
  uint64_t wrong = 0;            ///< decided verdicts different from the reference
  uint64_t prefix_mismatch = 0;  ///< same verdict, different certified-free prefix
  uint64_t stream_duplicated = 0, stream_missing = 0;
  uint64_t paths_ok = 0, decided_paths = 0, segments_ok = 0, cache_hits = 0;
  std::map<std::string, uint64_t> errors;           ///< request-level, by code
  std::map<std::string, uint64_t> undecided_paths;  ///< path-level, by code
  uint64_t wire_finals = 0, wire_duplicated = 0, wire_missing = 0, wire_unknown = 0;
  std::vector<Sample> samples;
  std::set<uint64_t> sent_ids, lost_ids;
  double last_completion_s = 0;
};

struct InFlight {
  Kind kind;
  Clock::time_point intended;
  double send_lag_ms;
  std::vector<uint32_t> items;  ///< pool indices (segments for probe/batch, a path for kPath)
  uint64_t request_id;
  std::future<BatchResult> result;
  std::shared_ptr<std::vector<std::atomic<int>>> streamed;
};

void Finish(InFlight& f, BatchResult r, Clock::time_point done, Clock::time_point start, const Pool& pool, Tally& t) {
  Sample s;
  s.kind = f.kind;
  s.intended_s = std::chrono::duration<double>(f.intended - start).count();
  s.send_lag_ms = f.send_lag_ms;
  s.paths = f.items.size();
  const bool client_timeout = r.paths.empty() && r.server_id.empty() &&
                              (r.error == ErrorCode::kUnavailable || r.error == ErrorCode::kDeadlineExceeded);
  if (client_timeout) {  // no server answered: the client library gave up
    ++t.lost;
    t.lost_ids.insert(f.request_id);
    s.status = "lost";
    t.samples.push_back(s);
    return;
  }
  ++t.answered;
  s.latency_ms = std::chrono::duration<double, std::milli>(done - f.intended).count();
  s.server = r.server_id;
  std::replace(s.server.begin(), s.server.end(), ',', '+');
  t.last_completion_s = std::max(t.last_completion_s, std::chrono::duration<double>(done - start).count());
  if (r.request_id != f.request_id) {
    ++t.foreign;
    s.status = "foreign";
  } else if (r.error == ErrorCode::kBusy) {
    ++t.busy;
    s.status = "busy";
  } else if (r.error != ErrorCode::kOk) {
    ++t.errors[ErrorCodeName(r.error)];
    s.status = ErrorCodeName(r.error);
  } else if (r.paths.size() != f.items.size()) {
    ++t.foreign;
    s.status = "foreign";
  } else {
    ++t.ok;
    s.status = "ok";
    t.paths_ok += r.paths.size();
    t.cache_hits += r.stats.cache_hits;
    for (size_t i = 0; i < r.paths.size(); ++i) {
      const CheckResult& got = r.paths[i];
      const bool is_path = f.kind == kPath;
      const auto want = static_cast<Verdict>(is_path ? pool.path_verdict[f.items[i]] : pool.seg_verdict[f.items[i]]);
      const double want_prefix = is_path ? pool.path_prefix[f.items[i]] : pool.seg_prefix[f.items[i]];
      t.segments_ok += is_path ? pool.waypoints - 1 : 1;
      if (!Decided(got.verdict)) {
        ++t.undecided_paths[ErrorCodeName(got.error)];
        ++s.undecided;
        continue;
      }
      ++t.decided_paths;
      if (got.verdict != want)
        ++t.wrong;
      else if (got.free_prefix != want_prefix)
        ++t.prefix_mismatch;
    }
    if (f.streamed) {
      for (auto& c : *f.streamed) {
        const int n = c.load();
        if (n > 1) t.stream_duplicated += n - 1;
        if (n == 0) ++t.stream_missing;
      }
    }
  }
  t.samples.push_back(s);
}

void RunThread(const Settings& cfg, int thread, Client& client, const SceneId& scene, const Pool& pool,
               const CheckOptions& options, Clock::time_point start, Tally& t) {
  const int total_threads = cfg.processes * cfg.threads;
  const int g = cfg.process_index * cfg.threads + thread;  // this thread's place among all
  const double interval = total_threads / cfg.rate;        // seconds between this thread's requests
  uint64_t quota = std::numeric_limits<uint64_t>::max();
  if (cfg.requests > 0) quota = cfg.requests / total_threads + (uint64_t(g) < cfg.requests % total_threads ? 1 : 0);
  const auto end_of_sends =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.duration_s));
  std::mt19937_64 rng(cfg.seed * 1'000'003 + g);
  std::discrete_distribution<int> pick_kind(cfg.weights, cfg.weights + kKinds);
  std::uniform_int_distribution<uint32_t> pick_seg(0, pool.segments.size() - 1), pick_path(0, pool.paths.size() - 1);
  std::vector<InFlight> flying;
  uint64_t k = 0;
  auto intended = [&](uint64_t i) {
    return start +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((g / cfg.rate) + i * interval));
  };
  auto more = [&] { return k < quota && intended(k) < end_of_sends; };
  Clock::time_point hard_end = Clock::time_point::max();
  for (;;) {
    Clock::time_point now = Clock::now();
    // Send every request whose intended time has come (a late thread sends its backlog at
    // once; each still counts from its own intended time).
    while (more() && intended(k) <= now) {
      InFlight f;
      f.kind = static_cast<Kind>(pick_kind(rng));
      f.intended = intended(k);
      CheckRequest request{scene, {}, options};
      if (f.kind == kPath) {
        f.items.push_back(pick_path(rng));
        request.paths.push_back(pool.paths[f.items[0]]);
      } else {
        const size_t n = f.kind == kProbe ? 1 : cfg.batch;
        for (size_t i = 0; i < n; ++i) {
          f.items.push_back(pick_seg(rng));
          const auto& [q_a, q_b] = pool.segments[f.items.back()];
          request.paths.push_back({q_a, q_b});
        }
      }
      CallOptions call;
      call.deadline = std::chrono::duration<double>(cfg.deadline_s);
      if (cfg.stream) {
        f.streamed = std::make_shared<std::vector<std::atomic<int>>>(f.items.size());
        call.on_path = [counts = f.streamed](size_t i, const CheckResult&) {
          if (i < counts->size()) (*counts)[i].fetch_add(1);
        };
      }
      auto pending = client.CheckAsync(request, std::move(call));
      now = Clock::now();
      f.send_lag_ms = std::chrono::duration<double, std::milli>(now - f.intended).count();
      f.request_id = pending.request_id;
      f.result = std::move(pending.result);
      t.sent_ids.insert(f.request_id);
      ++t.sent;
      flying.push_back(std::move(f));
      ++k;
    }
    if (!more() && hard_end == Clock::time_point::max())
      hard_end = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.drain_s));
    // Collect what has arrived.
    for (size_t i = 0; i < flying.size();) {
      if (flying[i].result.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        const auto done = Clock::now();
        Finish(flying[i], flying[i].result.get(), done, start, pool, t);
        flying[i] = std::move(flying.back());
        flying.pop_back();
      } else {
        ++i;
      }
    }
    if (!more() && flying.empty()) break;
    if (Clock::now() > hard_end) break;
    // Sleep until the next send or a poll tick; block on the oldest request meanwhile, so its
    // completion is seen at once (the others within a poll tick).
    const Clock::time_point next = more() ? intended(k) : hard_end;
    const Clock::time_point wake = std::min(next, Clock::now() + cfg.poll);
    if (!flying.empty()) {
      auto oldest = std::min_element(flying.begin(), flying.end(),
                                     [](const InFlight& a, const InFlight& b) { return a.intended < b.intended; });
      oldest->result.wait_until(wake);
    } else {
      std::this_thread::sleep_until(next);
    }
  }
  for (InFlight& f : flying) {  // never answered within the drain time
    ++t.lost;
    t.lost_ids.insert(f.request_id);
    Sample s;
    s.kind = f.kind;
    s.intended_s = std::chrono::duration<double>(f.intended - start).count();
    s.send_lag_ms = f.send_lag_ms;
    s.paths = f.items.size();
    s.status = "lost";
    t.samples.push_back(s);
  }
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double r = p / 100.0 * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(r)), hi = static_cast<size_t>(std::ceil(r));
  return v[lo] + (v[hi] - v[lo]) * (r - lo);
}

json LatencySummary(const std::vector<double>& ms) {
  json j;
  j["n"] = ms.size();
  j["p50_ms"] = Percentile(ms, 50);
  j["p90_ms"] = Percentile(ms, 90);
  j["p99_ms"] = Percentile(ms, 99);
  j["max_ms"] = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  return j;
}

std::vector<double> ParseList(const std::string& s) {
  std::vector<double> v;
  for (const auto& x : SplitCommas(s)) v.push_back(std::stod(x));
  return v;
}

int Main(int argc, char** argv) {
  std::map<std::string, std::string> a = {{"domain", "60"},
                        {"scene", "builtin:fig11c"},
                        {"rate", "10"},
                        {"processes", "1"},
                        {"process-index", "0"},
                        {"threads", "2"},
                        {"duration", "10"},
                        {"requests", "0"},
                        {"mix", "0.6,0.35,0.05"},
                        {"batch", "1000"},
                        {"waypoints", "6"},
                        {"pool", ""},
                        {"pool-segments", "6000"},
                        {"pool-paths", "1500"},
                        {"seed", "1"},
                        {"epsilon", "0.001"},
                        {"cache", "1"},
                        {"stream", "0"},
                        {"deadline", "30"},
                        {"drain", "40"},
                        {"poll-us", "1000"},
                        {"start-at", "0"},
                        {"samples", ""},
                        {"connect-timeout", "20"},
                        {"interface", "127.0.0.1"},
                        {"peers", ""},
                        {"lease", "5"},
                        {"prepare-only", "0"},
                        {"flip-reference", "0"}};
  CLI::App app{"adcc_load_generator: open-loop load on adccd, every answer verified (bench/service/load/README.md)"};
  app.footer("[--domain N] [--scene builtin:NAME] [--rate R (all processes)] [--processes N --process-index "
                       "I] [--threads M] [--duration S] [--requests N (all processes)] [--mix probe,path,batch] "
                       "[--batch 1000] [--pool FILE] [--pool-segments N] [--pool-paths N] [--seed S] [--cache 0|1] "
                       "[--stream 0|1] [--deadline S] [--drain S] [--start-at EPOCH_S] [--samples FILE.csv] "
                       "[--prepare-only 1] [--flip-reference N (self-check: N wrong references)] [--interface ADDRESS] "
                       "[--peers A,B,... (unicast discovery; default: the interface)] [--lease S]");
  for (auto& [name, value] : a) app.add_option("--" + name, value)->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::exit(app.exit(e));
  }
  Settings cfg;
  cfg.scene_arg = a["scene"];
  cfg.rate = std::stod(a["rate"]);
  cfg.processes = std::stoi(a["processes"]);
  cfg.process_index = std::stoi(a["process-index"]);
  cfg.threads = std::stoi(a["threads"]);
  cfg.duration_s = std::stod(a["duration"]);
  cfg.requests = std::stoull(a["requests"]);
  const auto mix = ParseList(a["mix"]);
  if (mix.size() != kKinds)
    throw std::invalid_argument("--mix: expected 3 weights (probe,path,batch), got " + a["mix"]);
  std::copy(mix.begin(), mix.end(), cfg.weights);
  cfg.batch = std::stoul(a["batch"]);
  cfg.deadline_s = std::stod(a["deadline"]);
  cfg.drain_s = std::stod(a["drain"]);
  cfg.stream = a["stream"] == "1";
  cfg.seed = std::stoull(a["seed"]);
  cfg.poll = std::chrono::microseconds(std::stoll(a["poll-us"]));
  if (!(cfg.rate > 0) || cfg.threads < 1 || cfg.processes < 1 || cfg.process_index >= cfg.processes)
    throw std::invalid_argument("need --rate > 0, --threads >= 1 and 0 <= --process-index < --processes");
  if (cfg.scene_arg.rfind("builtin:", 0) != 0)
    throw std::invalid_argument("--scene: expected builtin:NAME, got " + cfg.scene_arg);
  const uint32_t waypoints = static_cast<uint32_t>(std::stoul(a["waypoints"]));

  CheckOptions options;
  options.epsilon = std::stod(a["epsilon"]);
  options.use_cache = a["cache"] == "1";

  // The reference pool: from the pool file when it holds this key, else computed (and saved).
  const double t_prep = WallSeconds();
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(cfg.scene_arg.substr(8), BuiltinLoadOptions())));
  const std::string key = PoolKey(scene->id().hex(), std::stoul(a["pool-segments"]), std::stoul(a["pool-paths"]),
                                  waypoints, cfg.seed, options);
  Pool pool;
  bool loaded = !a["pool"].empty() && LoadPool(pool, key, a["pool"]);
  if (!loaded) {
    pool = BuildPool(scene, std::stoul(a["pool-segments"]), std::stoul(a["pool-paths"]), waypoints, cfg.seed, options);
    if (!a["pool"].empty()) SavePool(pool, key, a["pool"]);
  }
  // A check of the checks: flip the reference verdict of the first N pool segments, so that
  // every draw of one must be reported wrong.
  const size_t flip = std::min<size_t>(std::stoul(a["flip-reference"]), pool.segments.size());
  for (size_t i = 0; i < flip; ++i)
    pool.seg_verdict[i] = static_cast<int32_t>(
        pool.seg_verdict[i] == static_cast<int32_t>(Verdict::kFree) ? Verdict::kColliding : Verdict::kFree);
  size_t seg_colliding = 0, path_colliding = 0;
  for (int32_t v : pool.seg_verdict) seg_colliding += v == static_cast<int32_t>(Verdict::kColliding);
  for (int32_t v : pool.path_verdict) path_colliding += v == static_cast<int32_t>(Verdict::kColliding);
  json out;
  out["pool"] = {{"segments", pool.segments.size()},
                 {"paths", pool.paths.size()},
                 {"waypoints", pool.waypoints},
                 {"segments_colliding", seg_colliding},
                 {"paths_colliding", path_colliding},
                 {"dropped_undecided", pool.dropped_undecided},
                 {"loaded", loaded},
                 {"prepare_s", WallSeconds() - t_prep},
                 {"ref_threads", pool.ref_threads},
                 {"ref_segments_per_s", pool.ref_seg_per_s},
                 {"ref_paths_per_s", pool.ref_path_per_s}};
  if (a["prepare-only"] == "1") {
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }

  // Clients, one per thread (each its own lane on the server), and the wire monitor.
  const std::string prefix = "load-" + std::to_string(getpid()) + "-";
  ClientOptions copt;
  copt.dds.domain = static_cast<uint32_t>(std::stoul(a["domain"]));
  copt.dds.interface = a["interface"];  // other than loopback: the fault runs between namespaces
  if (!a["peers"].empty()) copt.dds.peers = SplitCommas(a["peers"]);
  copt.dds.lease_s = std::stod(a["lease"]);
  copt.connect_timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * std::stod(a["connect-timeout"])));
  WireMonitor monitor(copt.dds, prefix, cfg.threads);
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < cfg.threads; ++i) {
    ClientOptions o = copt;
    o.client_id = prefix + std::to_string(i);
    clients.push_back(std::make_unique<Client>(o));
  }
  const RemoteScene remote = clients[0]->UploadScene(cfg.scene_arg, {.load = BuiltinLoadOptions()});
  if (remote.id.hex() != pool.scene_hex)
    throw std::runtime_error("the server compiled scene " + remote.id.hex() + ", this process " + pool.scene_hex);
  if (!monitor.WaitMatched(copt.connect_timeout)) throw std::runtime_error("the wire monitor matched no server");

  // A common start for all processes (--start-at, wall clock), else now.
  const double start_at = std::stod(a["start-at"]);
  const double wall_now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const double wait_s = start_at > 0 ? start_at - wall_now : 0.0;
  const Clock::time_point start =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, wait_s)));
  out["start_late_s"] = std::max(0.0, -wait_s);

  std::vector<Tally> tallies(cfg.threads);
  std::vector<std::thread> workers;
  for (int i = 0; i < cfg.threads; ++i)
    workers.emplace_back([&, i] { RunThread(cfg, i, *clients[i], remote.id, pool, options, start, tallies[i]); });
  for (auto& w : workers) w.join();

  // Let the monitor and the servers' status (published each second) catch up.
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  json servers = json::array();
  for (const ServerInfo& s : clients[0]->Servers())
    servers.push_back({{"id", s.id},
                       {"workers", s.workers},
                       {"cache_hit_rate", s.cache_hit_rate},
                       {"paths_done", s.paths_done},
                       {"requests_done", s.requests_done},
                       {"queued_paths", s.queued_paths}});
  monitor.Stop();

  Tally total;
  uint64_t lost_union = 0;
  for (int i = 0; i < cfg.threads; ++i) {
    Tally& t = tallies[i];
    // Wire counts: exactly one final per wire request, none for an id never sent. A batch
    // spread over several servers goes out as several wire requests ("shares") with consecutive
    // ids from its own (Client::Impl::Submit), and one thread sends a client's requests in id
    // order: a wire id belongs to the greatest request id sent at or below it (at most
    // kMaxShares above it: servers x sample-limit splits of one batch).
    constexpr uint64_t kMaxShares = 64;
    const auto counts = monitor.Counts(prefix + std::to_string(i));
    for (const auto& [rid, c] : counts) {
      total.wire_finals += c.first;
      const auto owner = t.sent_ids.upper_bound(rid);
      if (owner == t.sent_ids.begin() || rid - *std::prev(owner) >= kMaxShares) {
        ++total.wire_unknown;
        continue;
      }
      if (c.first > 1) total.wire_duplicated += c.first - 1;
    }
    for (uint64_t rid : t.sent_ids) {
      auto it = counts.find(rid);
      const bool missing = it == counts.end() || it->second.first == 0;
      total.wire_missing += missing;
      lost_union += missing || t.lost_ids.count(rid) != 0;  // unanswered on the wire or in the library
    }
    total.sent += t.sent;
    total.answered += t.answered;
    total.ok += t.ok;
    total.busy += t.busy;
    total.lost += t.lost;
    total.foreign += t.foreign;
    total.wrong += t.wrong;
    total.prefix_mismatch += t.prefix_mismatch;
    total.stream_duplicated += t.stream_duplicated;
    total.stream_missing += t.stream_missing;
    total.paths_ok += t.paths_ok;
    total.decided_paths += t.decided_paths;
    total.segments_ok += t.segments_ok;
    total.cache_hits += t.cache_hits;
    for (const auto& [k2, v] : t.errors) total.errors[k2] += v;
    for (const auto& [k2, v] : t.undecided_paths) total.undecided_paths[k2] += v;
    total.last_completion_s = std::max(total.last_completion_s, t.last_completion_s);
    total.samples.insert(total.samples.end(), t.samples.begin(), t.samples.end());
  }
  for (const std::string& c : monitor.Clients())
    if (c.rfind(prefix, 0) == 0 && std::stoi(c.substr(prefix.size())) >= cfg.threads) ++total.wire_unknown;

  // A request answered twice shows as a duplicate on the wire (the library keeps the first).
  const uint64_t duplicated = total.wire_duplicated + total.stream_duplicated;
  const uint64_t lost = lost_union;
  out["process_index"] = cfg.process_index;
  out["pid"] = getpid();
  out["threads"] = cfg.threads;
  out["offered_rate"] = cfg.rate / cfg.processes;
  out["duration_s"] = cfg.duration_s;
  out["sent"] = total.sent;
  out["answered"] = total.answered;
  out["ok"] = total.ok;
  out["busy"] = total.busy;
  out["lost"] = lost;
  out["duplicated"] = duplicated;
  out["wrong"] = total.wrong + total.foreign + total.wire_unknown;
  out["detail"] = {{"client_lost", total.lost},
                   {"wire_missing", total.wire_missing},
                   {"wire_finals", total.wire_finals},
                   {"wire_duplicated", total.wire_duplicated},
                   {"wire_unknown", total.wire_unknown},
                   {"foreign", total.foreign},
                   {"wrong_verdicts", total.wrong},
                   {"stream_duplicated", total.stream_duplicated},
                   {"stream_missing", total.stream_missing}};
  out["prefix_mismatch"] = total.prefix_mismatch;
  out["errors"] = total.errors;
  out["undecided_paths"] = total.undecided_paths;
  out["paths_ok"] = total.paths_ok;
  out["decided_paths"] = total.decided_paths;
  out["segments_ok"] = total.segments_ok;
  out["client_cache_hits"] = total.cache_hits;
  out["last_completion_s"] = total.last_completion_s;
  out["paths_per_s"] = total.last_completion_s > 0 ? total.paths_ok / total.last_completion_s : 0.0;
  out["servers"] = servers;
  std::vector<double> lag;
  json kinds;
  for (int kind = 0; kind < kKinds; ++kind) {
    std::vector<double> ms;
    for (const Sample& s : total.samples)
      if (s.kind == kind && s.status == "ok") ms.push_back(s.latency_ms);
    kinds[kKindName[kind]] = LatencySummary(ms);
  }
  for (const Sample& s : total.samples) lag.push_back(s.send_lag_ms);
  out["latency"] = kinds;
  out["send_lag"] = LatencySummary(lag);

  if (!a["samples"].empty()) {
    FILE* f = std::fopen(a["samples"].c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + a["samples"]);
    std::fprintf(f, "process,kind,intended_s,latency_ms,send_lag_ms,paths,status,undecided,server\n");
    for (const Sample& s : total.samples)
      std::fprintf(f, "%d,%s,%.6f,%.3f,%.3f,%zu,%s,%zu,%s\n", cfg.process_index, kKindName[s.kind], s.intended_s,
                   s.latency_ms, s.send_lag_ms, s.paths, s.status.c_str(), s.undecided, s.server.c_str());
    std::fclose(f);
  }
  std::printf("%s\n", out.dump().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace
}  // namespace adcc::load

int main(int argc, char** argv) {
  try {
    return adcc::load::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adcc_load_generator: %s\n", e.what());
    return 1;
  }
}
