// Batch throughput at 1 and 2 threads (speed-up as a ratio, same run), and the work saved by
// the partial-queue cache on a lazy-planner-like workload: paths over overlapping windows of
// a random roadmap's waypoints, re-tested as SBL does after removing a colliding edge.
//
//   build/bench/adcc_bench_threads [--segments 2000] [--scenes fig11a,fig12c] [--paths 300]
// writes bench/results/threads_cache.{csv,md}.
#include <random>
#include <sstream>
#include <thread>

#include "support/checker_bench.h"

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(argc, argv, {{"segments", "2000"}, {"paths", "300"}, {"scenes", "fig11a,fig11c,fig12c"}},
                          "[--segments N] [--paths N] [--scenes a,b]");
  const size_t n = std::stoul(args["segments"]), npaths = std::stoul(args["paths"]);
  std::ostringstream md, csv;
  md << "# Threads and the partial-queue cache\n\nMachine: " << bench::CpuName() << " (" << std::thread::hardware_concurrency()
     << " hardware threads). Command: `build/bench/adcc_bench_threads --segments " << n << " --paths " << npaths
     << "`.\n\n## Batch throughput (adaptive, epsilon 0.001, random segments)\n\n"
     << "| env | segments | 1 thread (seg/s) | 2 threads (seg/s) | speed-up |\n|---|---|---|---|---|\n";
  csv << "scene,kind,a,b,ratio\n";
  std::ostringstream cache_md;
  cache_md << "\n## Partial-queue cache on overlapping paths (adaptive, epsilon 0.001)\n\n"
           << "| env | paths | BV tests without cache | with cache | work saved | time with / without | cache hits |\n"
           << "|---|---|---|---|---|---|---|\n";
  for (const std::string& name : bench::Split(args["scenes"])) {
    const auto scene = bench::Builtin(name);
    DynamicChecker probe(scene);
    const auto segs = bench::Sample(probe, n, SegmentKind::kAny, 2024);
    CheckOptions o;
    o.use_cache = false;
    double rate[3] = {0, 0, 0};
    for (int threads : {1, 2}) {
      CheckerPool pool({.threads = threads});
      const CheckRequest request = SegmentRequest(segs, o);
      pool.Check(scene, request);  // warm-up (page faults, allocator)
      const double t0 = bench::Seconds();
      for (int rep = 0; rep < 2; ++rep) pool.Check(scene, request);
      rate[threads] = 2.0 * segs.size() / (bench::Seconds() - t0);
    }
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %zu | %.0f | %.0f | %.2f |\n", name.c_str(), segs.size(), rate[1], rate[2],
                  rate[2] / rate[1]);
    md << line;
    std::fprintf(stderr, "  %s", line);
    csv << name << ",threads," << rate[1] << "," << rate[2] << "," << rate[2] / rate[1] << "\n";

    // A lazy planner's workload: a chain of waypoints (segment ends of the sample), paths of 6
    // waypoints over sliding windows that overlap by all but one segment.
    std::vector<Config> way;
    for (size_t i = 0; i < std::min(segs.size(), npaths + 6); ++i) way.push_back(segs[i].first);
    auto cache = std::make_shared<QueueCache>();
    DynamicChecker cached(scene, cache), plain(scene);
    CheckerWorkspace ws;
    CheckOptions c;
    uint64_t bv_cached = 0, bv_plain = 0;
    double t_cached = 0, t_plain = 0;
    size_t disagree = 0;
    for (size_t start = 0; start + 6 <= way.size() && start < npaths; ++start) {
      const std::vector<Config> path(way.begin() + start, way.begin() + start + 6);
      double t0 = bench::Seconds();
      const CheckResult a = cached.CheckPath(path, c, ws);
      t_cached += bench::Seconds() - t0;
      t0 = bench::Seconds();
      const CheckResult b = plain.CheckPath(path, c, ws);
      t_plain += bench::Seconds() - t0;
      bv_cached += a.stats.bv_tests;
      bv_plain += b.stats.bv_tests;
      disagree += a.verdict != b.verdict;
    }
    std::snprintf(line, sizeof line, "| %s | %zu | %llu | %llu | %.0f%% | %.2f | %llu |\n", name.c_str(), npaths,
                  static_cast<unsigned long long>(bv_plain), static_cast<unsigned long long>(bv_cached),
                  100.0 * (1.0 - double(bv_cached) / std::max<uint64_t>(1, bv_plain)), t_cached / t_plain,
                  static_cast<unsigned long long>(cache->stats().hits));
    cache_md << line;
    std::fprintf(stderr, "  %s", line);
    csv << name << ",cache_bv," << bv_plain << "," << bv_cached << "," << double(bv_cached) / bv_plain << "\n";
    if (disagree) std::fprintf(stderr, "  WARNING: %zu verdicts differ with the cache\n", disagree);
  }
  md << cache_md.str();
  bench::Write("threads_cache.md", md.str());
  bench::Write("threads_cache.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
