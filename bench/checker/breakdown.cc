// Where the work of a certified check goes (issue 9): per cell, the default checker's work on
// the segments it calls free and on those it calls colliding (queue pops, distance queries,
// BV and triangle tests, forward-kinematics configurations, CPU ms), without and with the
// free prefix, on the very segments of adcc_bench_peer_ompl (bench/cells/README.md).
//
//   build/bench/adcc_bench_breakdown [--segments 100] [--cells a,b,...] [--reach 1]
//
// Writes bench/results/breakdown.{md,csv}.
#include <cstdio>
#include <sstream>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/checker_bench.h"

using namespace adcc;

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv, {{"segments", "100"}, {"cells", ""}, {"seed", "1"}, {"reach", "1"}},
                          "[--segments N] [--cells a,b,...] [--reach R]");
  const std::string models = bench::ModelsDir();
  const std::vector<std::string> names =
      args["cells"].empty() ? bench::cells::CellNames(models) : bench::Split(args["cells"]);
  const size_t n = std::stoul(args["segments"]);
  std::ostringstream md, csv;
  md << "# Where the work of a certified check goes\n\nMachine: " << bench::CpuName()
     << ". Command: `build/bench/adcc_bench_breakdown --segments " << n << " --reach " << args["reach"]
     << "`. The segments of `adcc_bench_peer_ompl` (seed " << args["seed"]
     << "), the default checker (refined, epsilon " << CheckOptions{}.epsilon
     << "), single thread, no cache; CPU ms and work per segment, split by verdict. `prefix` rows ask for the "
        "certified-free prefix of colliding segments (`--free-prefix`; the default does not).\n\n"
     << "| cell | options | verdict | segments | CPU ms | queue pops | distance queries | BV tests | triangle tests "
        "| FK configs |\n|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "cell,options,verdict,segments,cpu_ms,queue_pops,distance_queries,bv_tests,tri_tests,fk_configs\n";
  for (const std::string& name : names) {
    const auto cell = bench::cells::MakeCell(name, models, std::stoull(args["seed"]));
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    bench::cells::SegmentOptions so;
    so.seed = std::stoull(args["seed"]);
    so.reach = std::stod(args["reach"]);
    const auto segs = bench::cells::MakeSegments(*scene, n, so);
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    for (const bool prefix : {false, true}) {
      CheckOptions o;
      o.use_cache = false;
      o.free_prefix = prefix;
      CheckStats st[2];
      double cpu[2] = {0, 0};
      size_t count[2] = {0, 0};
      for (const auto& [a, b] : segs) {
        const double t0 = bench::CpuSeconds();
        const CheckResult r = checker.CheckSegment(a, b, o, ws);
        const int k = r.verdict == Verdict::kColliding ? 1 : 0;  // undecided ones count with free
        cpu[k] += bench::CpuSeconds() - t0;
        st[k] += r.stats;
        ++count[k];
      }
      for (int k = 0; k < 2; ++k) {
        if (prefix && k == 0) continue;  // the prefix changes nothing for free segments
        const double m = static_cast<double>(std::max<size_t>(count[k], 1));
        char line[320];
        std::snprintf(line, sizeof line, "| %s | %s | %s | %zu | %.3f | %.0f | %.0f | %.0f | %.0f | %.0f |\n",
                      name.c_str(), prefix ? "prefix" : "default", k ? "colliding" : "free", count[k],
                      1e3 * cpu[k] / m, st[k].queue_pops / m, st[k].distance_queries / m, st[k].bv_tests / m,
                      st[k].tri_tests / m, st[k].fk_configs / m);
        md << line;
        std::fprintf(stderr, "%s", line);
        csv << name << "," << (prefix ? "prefix" : "default") << "," << (k ? "colliding" : "free") << ","
            << count[k] << "," << 1e3 * cpu[k] / m << "," << st[k].queue_pops / m << ","
            << st[k].distance_queries / m << "," << st[k].bv_tests / m << "," << st[k].tri_tests / m << ","
            << st[k].fk_configs / m << "\n";
      }
    }
  }
  bench::Write("breakdown.md", md.str());
  bench::Write("breakdown.csv", csv.str());
  return 0;
}
