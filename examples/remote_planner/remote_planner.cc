// A lazy planner loop against adccd: guess a path, let the service certify it, and when it
// collides mend only the colliding segment and ask again. The segments that did not change
// come back from the daemon's partial-queue cache, so a re-check costs little more than the
// new segments.
//
//   build/server/adccd --preload builtin:demo &
//   build/examples/remote_planner/remote_planner --rounds 5
//
// Each round draws a random start and goal, submits --candidates paths between them (the
// straight line with a few randomly displaced intermediate waypoints), streams each path's
// verdict as the daemon decides it (CallOptions::on_path), and re-plans every colliding path
// around its colliding segment (a detour through a random waypoint that looks collision-free)
// until a path is certified free or --replans runs out.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "adcc/client/client.h"

namespace {

using adcc::Config;
using Path = std::vector<Config>;

struct Planner {
  Planner(adcc::Client& c, const adcc::RemoteScene& s, uint64_t seed) : client(c), scene(s), rng(seed) {}

  adcc::Client& client;
  const adcc::RemoteScene& scene;
  std::mt19937_64 rng;
  uint64_t cache_hits = 0;  ///< summed over every submission's stats
  std::mutex print;         ///< on_path runs on the client's receive thread

  // Sampling box: the joint limits, with continuous joints (infinite limits) taken as one turn.
  double Lower(size_t j) const { return std::isfinite(scene.lower[j]) ? scene.lower[j] : -std::numbers::pi; }
  double Upper(size_t j) const { return std::isfinite(scene.upper[j]) ? scene.upper[j] : std::numbers::pi; }

  Config Clamp(Config q) const {
    for (size_t j = 0; j < scene.dof(); ++j) q[j] = std::clamp(q[j], Lower(j), Upper(j));
    return q;
  }
  Config Uniform() {
    Config q(scene.dof());
    for (size_t j = 0; j < scene.dof(); ++j) q[j] = std::uniform_real_distribution<double>(Lower(j), Upper(j))(rng);
    return q;
  }
  /// `q` moved by a random offset of up to `scale` times each joint's range.
  Config Jitter(const Config& q, double scale) {
    Config out = q;
    for (size_t j = 0; j < scene.dof(); ++j)
      out[j] += scale * (Upper(j) - Lower(j)) * std::uniform_real_distribution<double>(-1, 1)(rng);
    return Clamp(out);
  }

  adcc::BatchResult Check(const std::vector<Path>& paths, adcc::CallOptions options = {}) {
    adcc::CheckRequest request{scene.id, paths, {}};  // default options: adaptive, cache on
    options.deadline = std::chrono::seconds(60);
    adcc::BatchResult r = client.Check(request, std::move(options));
    if (r.error != adcc::ErrorCode::kOk)
      throw adcc::ClientError(r.error, "adccd answered " + std::string(adcc::ErrorCodeName(r.error)) + ": " + r.message);
    return r;
  }

  /// For each target, the first of `tries` random configurations within `scale` (a fraction
  /// of each joint's range) of it that looks collision-free, or nullopt. A configuration looks
  /// free when its zero-length segment (q, q) is certified free; all of them go in one request.
  std::vector<std::optional<Config>> FreeLookingNear(const std::vector<Config>& targets, double scale, int tries) {
    std::vector<Path> probes;
    for (const Config& t : targets)
      for (int i = 0; i < tries; ++i) {
        const Config q = scale > 0 ? Jitter(t, scale) : Uniform();
        probes.push_back({q, q});
      }
    const adcc::BatchResult r = Check(probes);
    std::vector<std::optional<Config>> out(targets.size());
    for (size_t k = 0; k < probes.size(); ++k)
      if (!out[k / tries] && r.paths[k].verdict == adcc::Verdict::kFree) out[k / tries] = probes[k][0];
    return out;
  }

  /// Start, `inner` collision-free-looking waypoints near the straight line, goal.
  Path Candidate(const Config& start, const Config& goal, int inner) {
    std::vector<Config> line;
    for (int k = 1; k <= inner; ++k) line.push_back(start + (goal - start) * (double(k) / (inner + 1)));
    const auto near = FreeLookingNear(line, 0.1, 8);
    Path p = {start};
    for (int k = 0; k < inner; ++k)
      if (near[k]) p.push_back(*near[k]);  // none found: leave that waypoint out
    p.push_back(goal);
    return p;
  }

  /// Replaces segment k of `path` by two segments through a collision-free-looking detour
  /// waypoint near its middle, looking further away when nothing near looks free.
  std::optional<Path> Detour(const Path& path, int k) {
    const Config mid = 0.5 * (path[k] + path[k + 1]);
    for (double scale : {0.15, 0.3, 0.5})
      if (auto w = FreeLookingNear({mid}, scale, 16)[0]) {
        Path out(path.begin(), path.begin() + k + 1);
        out.push_back(*w);
        out.insert(out.end(), path.begin() + k + 1, path.end());
        return out;
      }
    return std::nullopt;
  }

  std::string Describe(const adcc::CheckResult& r) const {
    char buf[256];
    if (r.verdict == adcc::Verdict::kColliding && r.witness) {
      const auto name = [&](uint32_t i) { return i < scene.object_names.size() ? scene.object_names[i] : "?"; };
      std::snprintf(buf, sizeof buf, "colliding at segment %d (t = %.3f), witness %s x %s; free prefix %.2f",
                    r.witness->segment, r.witness->t, name(r.witness->a).c_str(), name(r.witness->b).c_str(),
                    r.free_prefix);
    } else if (r.verdict == adcc::Verdict::kFree) {
      std::snprintf(buf, sizeof buf, "certified free");
    } else {
      std::snprintf(buf, sizeof buf, "%s (%s): %s", adcc::VerdictName(r.verdict), adcc::ErrorCodeName(r.error),
                    r.message.c_str());
    }
    return std::string(buf) + "; cache hits " + std::to_string(r.stats.cache_hits) + ", BV tests " +
           std::to_string(r.stats.bv_tests);
  }

  /// One round (one start/goal query): every candidate path is re-planned around its
  /// colliding segment until it is certified free or `replans` runs out. Returns how many
  /// candidates ended certified free.
  int Round(int round, int candidates, int inner, int replans) {
    const auto ends = FreeLookingNear({Uniform(), Uniform()}, 0, 32);  // scale 0: uniform samples
    if (!ends[0] || !ends[1]) {
      std::printf("round %d: no collision-free-looking start/goal among 32 random configurations; skipped\n", round);
      return 0;
    }
    std::vector<Path> paths;
    for (int c = 0; c < candidates; ++c) paths.push_back(Candidate(*ends[0], *ends[1], inner));
    std::vector<int> candidate(paths.size());  // which candidate each live path is
    for (size_t i = 0; i < candidate.size(); ++i) candidate[i] = static_cast<int>(i);
    int certified = 0;
    for (int attempt = 0; attempt <= replans && !paths.empty(); ++attempt) {
      std::printf("round %d, submission %d: %zu path(s)\n", round, attempt, paths.size());
      adcc::CallOptions streamed;
      streamed.on_path = [&](size_t i, const adcc::CheckResult& r) {  // as soon as the daemon decides path i
        std::lock_guard<std::mutex> lock(print);
        std::printf("  candidate %d (%zu waypoints): %s\n", candidate[i], paths[i].size(), Describe(r).c_str());
      };
      const adcc::BatchResult r = Check(paths, streamed);
      cache_hits += r.stats.cache_hits;
      std::printf("  => %llu cache hits, %llu BV tests, %.1f ms of checking on the server\n",
                  static_cast<unsigned long long>(r.stats.cache_hits), static_cast<unsigned long long>(r.stats.bv_tests),
                  1e-6 * double(r.stats.time_ns));
      std::vector<Path> next;
      std::vector<int> next_candidate;
      for (size_t i = 0; i < paths.size(); ++i) {
        const adcc::CheckResult& p = r.paths[i];
        if (p.verdict == adcc::Verdict::kFree) {
          ++certified;
          continue;
        }
        if (p.verdict != adcc::Verdict::kColliding || !p.witness || attempt == replans) continue;  // given up
        if (auto mended = Detour(paths[i], p.witness->segment)) {
          next.push_back(std::move(*mended));
          next_candidate.push_back(candidate[i]);
        }
      }
      paths = std::move(next);
      candidate = std::move(next_candidate);
    }
    std::printf("round %d: %d of %d candidate path(s) certified collision-free\n", round, certified, candidates);
    return certified;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string scene_arg = "builtin:demo";
  int rounds = 5, candidates = 3, inner = 3, replans = 6;
  uint64_t seed = 1;
  uint32_t domain = 0;
  double connect_s = 5;
  CLI::App app{"remote_planner: a lazy planner loop against adccd (certified dynamic collision checking over DDS)"};
  app.add_option("--scene", scene_arg, "scene to upload (builtin:NAME)")->capture_default_str();
  app.add_option("--rounds", rounds, "start/goal queries")->capture_default_str();
  app.add_option("--candidates", candidates, "candidate paths per query")->capture_default_str();
  app.add_option("--waypoints", inner, "intermediate waypoints per candidate path")->capture_default_str();
  app.add_option("--replans", replans, "re-plans of colliding paths per query")->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id of the adccd to use")->capture_default_str();
  app.add_option("--connect-timeout", connect_s, "seconds to wait for a server")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    adcc::ClientOptions options;
    options.dds.domain = domain;
    options.connect_timeout = std::chrono::milliseconds(static_cast<int64_t>(1e3 * connect_s));
    adcc::Client client(options);
    const adcc::RemoteScene scene = client.UploadScene(scene_arg);
    std::printf("connected to %s; scene '%s' (%zu dof, %zu objects), id %s\n", scene.server_id.c_str(),
                scene.name.c_str(), scene.dof(), scene.object_names.size(), scene.id.hex().substr(0, 12).c_str());

    Planner planner(client, scene, seed);
    int certified = 0, solved = 0;
    for (int round = 0; round < rounds; ++round) {
      const int c = planner.Round(round, candidates, inner, replans);
      certified += c;
      solved += c > 0;
    }
    std::printf("\n%d of %d paths certified collision-free (%d of %d queries solved); %llu cache hits in all\n",
                certified, rounds * candidates, solved, rounds, static_cast<unsigned long long>(planner.cache_hits));
    return 0;
  } catch (const adcc::ClientError& e) {
    if (e.code() == adcc::ErrorCode::kUnavailable) {
      std::fprintf(stderr,
                   "remote_planner: %s\n  Start one first:  build/server/adccd --domain %u --preload builtin:demo\n",
                   e.what(), domain);
      return 2;
    }
    std::fprintf(stderr, "remote_planner: %s (%s)\n", e.what(), adcc::ErrorCodeName(e.code()));
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "remote_planner: %s\n", e.what());
    return 1;
  }
}
