// Where the time of a certified check goes (issue 9): per cell, the default checker's work on
// free and on colliding segments (queue pops, distance queries, BV tests, FK configurations)
// beside the peer's static checks (OMPL f = 0.01 over FCL), same seeded segments as peer_ompl.
#include <cstdio>
#include "adcc/checker/dynamic_checker.h"
#include "adcc/scene/scene_compiler.h"
#include "bench_util.h"
#include "cells/cells.h"
#include "checker_bench.h"

using namespace adcc;

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv, {{"segments", "100"}, {"cells", "ur10_thin"}, {"seed", "1"}, {"method", "refined"},
                                       {"eps", "0.001"}, {"prefix", "1"}, {"reps", "1"}},
                          "[--segments N] [--cells a,b] [--method m] [--eps e] [--prefix 0|1]");
  const std::string models = bench::ModelsDir();
  for (const std::string& name : bench::Split(args["cells"])) {
    const auto cell = bench::cells::MakeCell(name, models, 1);
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    bench::cells::SegmentOptions so;
    const auto segs = bench::cells::MakeSegments(*scene, std::stoul(args["segments"]), so);
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    CheckOptions o;
    o.use_cache = false;
    o.method = args["method"] == "adaptive" ? CheckMethod::kAdaptive : CheckMethod::kRefined;
    o.epsilon = std::stod(args["eps"]);
    o.free_prefix = args["prefix"] == "1";
    CheckStats st[2];
    double cpu[2] = {0, 0};
    size_t cnt[2] = {0, 0};
    const int reps = std::stoi(args["reps"]);
    for (int r = 0; r < reps; ++r)
      for (const auto& [a, b] : segs) {
        const double t0 = bench::CpuSeconds();
        const CheckResult res = checker.CheckSegment(a, b, o, ws);
        const int k = res.verdict == Verdict::kColliding;
        cpu[k] += bench::CpuSeconds() - t0;
        st[k] += res.stats;
        ++cnt[k];
      }
    std::printf("%s: %zu pairs\n", name.c_str(), scene->pairs_for(o.epsilon).size());
    for (int k = 0; k < 2; ++k) {
      const double n = std::max<size_t>(cnt[k], 1);
      std::printf("  %-9s n=%4zu ms=%.3f pops=%.0f dq=%.0f bv=%.0f tri=%.0f fk=%.0f\n", k ? "colliding" : "free",
                  cnt[k], 1e3 * cpu[k] / n, st[k].queue_pops / n, st[k].distance_queries / n, st[k].bv_tests / n,
                  st[k].tri_tests / n, st[k].fk_configs / n);
    }
  }
}
