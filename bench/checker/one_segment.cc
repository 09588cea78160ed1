// One long segment on many threads (issue 9): the latency of DynamicChecker::
// CheckSegmentOnThreads with 2 threads against CheckSegment on one, on the hardest free
// segments of each cell (the most queue pops among the peer benchmark's seeded segments).
// Wall-clock time, the best of `--rounds` runs of each in alternation (the machine is shared:
// the ratio within a round is what counts).
//
//   build/bench/adcc_bench_one_segment [--cells a,b] [--segments 100] [--hard 5] [--rounds 5]
//
// Writes bench/results/one_segment.{md,csv}.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/checker_bench.h"

using namespace adcc;

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"cells", "ur10_thin,franka_fer_thin,kuka_iiwa14_thin,fig1a,fig11c,fig12d"},
                           {"segments", "100"},
                           {"hard", "5"},
                           {"rounds", "5"},
                           {"threads", "2"}},
                          "[--cells a,b] [--segments N] [--hard K] [--rounds R] [--threads T]");
  const std::string models = bench::ModelsDir();
  const size_t nhard = std::stoul(args["hard"]);
  const int rounds = std::stoi(args["rounds"]);
  const size_t threads = std::stoul(args["threads"]);
  std::ostringstream md, csv;
  md << "# One segment on " << threads << " threads\n\nMachine: " << bench::CpuName()
     << " (2 cores, shared). Command: `build/bench/adcc_bench_one_segment --segments " << args["segments"]
     << " --hard " << nhard << " --rounds " << rounds << " --threads " << threads
     << "`. Per cell, the " << nhard << " free segments with the most queue pops among the seeded segments of "
     << "`adcc_bench_peer_ompl`; the default checker (refined, epsilon 1e-3); wall-clock ms, best of " << rounds
     << " alternating runs. `CheckSegmentOnThreads` works the entries that span more than 1/8 of the segment on "
        "the calling thread, then the eight parts on the threads. Target (issue 9): " << threads
     << " threads <= 0.6x one thread.\n\n"
     << "| cell | segment | queue pops | 1 thread ms | " << threads << " threads ms | ratio |\n|---|---|---|---|---|---|\n";
  csv << "cell,segment,queue_pops,one_thread_ms,threads_ms,ratio\n";
  std::vector<double> all;
  for (const std::string& name : bench::Split(args["cells"])) {
    const auto found = bench::cells::MakeCellOrSkip(name, models, 1);
    if (!found) continue;
    const bench::cells::Cell& cell = *found;
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    bench::cells::SegmentOptions so;
    const auto segs = bench::cells::MakeSegments(*scene, std::stoul(args["segments"]), so);
    DynamicChecker checker(scene);
    CheckOptions o;
    o.use_cache = false;
    std::vector<CheckerWorkspace> ws(threads);
    std::vector<std::pair<uint64_t, size_t>> work;  // pops, segment
    for (size_t i = 0; i < segs.size(); ++i) {
      const CheckResult r = checker.CheckSegment(segs[i].first, segs[i].second, o, ws[0]);
      if (r.verdict == Verdict::kFree) work.emplace_back(r.stats.queue_pops, i);
    }
    std::sort(work.rbegin(), work.rend());
    work.resize(std::min(work.size(), nhard));
    std::vector<double> ratios;
    for (const auto& [pops, i] : work) {
      double one = 1e30, many = 1e30;
      for (int k = 0; k < rounds; ++k) {
        double t0 = bench::Seconds();
        const CheckResult r1 = checker.CheckSegment(segs[i].first, segs[i].second, o, ws[0]);
        one = std::min(one, bench::Seconds() - t0);
        t0 = bench::Seconds();
        const CheckResult rn = checker.CheckSegmentOnThreads(segs[i].first, segs[i].second, o, ws);
        many = std::min(many, bench::Seconds() - t0);
        if (rn.verdict != r1.verdict) {
          std::fprintf(stderr, "VERDICT MISMATCH on %s segment %zu: %s vs %s\n", name.c_str(), i,
                       VerdictName(r1.verdict), VerdictName(rn.verdict));
          return 1;
        }
      }
      ratios.push_back(many / one);
      all.push_back(many / one);
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %zu | %llu | %.2f | %.2f | %.2f |\n", name.c_str(), i,
                    static_cast<unsigned long long>(pops), 1e3 * one, 1e3 * many, many / one);
      md << line;
      std::fprintf(stderr, "%s", line);
      csv << name << "," << i << "," << pops << "," << 1e3 * one << "," << 1e3 * many << "," << many / one << "\n";
    }
  }
  std::sort(all.begin(), all.end());
  if (!all.empty()) {
    char line[200];
    std::snprintf(line, sizeof line, "\nMedian ratio over %zu segments: %.2f (min %.2f, max %.2f).\n", all.size(),
                  all[all.size() / 2], all.front(), all.back());
    md << line;
    std::fprintf(stderr, "%s", line);
  }
  bench::Write("one_segment.md", md.str());
  bench::Write("one_segment.csv", csv.str());
  return 0;
}
