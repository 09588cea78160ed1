// Writes the benchmark cells and their segments to files (bench/cells/README.md), so that
// another peer (hpp-core, ...) loads the very same cells:
//
//   build/bench/adcc_bench_cells --out DIR [--segments 300] [--seed 1] [--cells a,b,...] [--check 1]
//
// With --check 1 it reads every written cell back through LoadSceneFile and its segments
// through ReadSegments and exits 1 unless both match what was written.
#include <cstdio>

#include "adcc/base/errors.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"
#include "cells/cells.h"

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(argc, argv, {{"out", ""}, {"segments", "300"}, {"seed", "1"}, {"cells", ""}, {"check", "0"}, {"reach", "1"}},
                          "--out DIR [--segments N] [--seed S] [--cells a,b,...] [--check 0|1]");
  if (args["out"].empty()) {
    std::fprintf(stderr, "usage: %s --out DIR [--segments N] [--seed S] [--cells a,b,...] [--check 0|1]\n", argv[0]);
    return 2;
  }
  const std::string models = bench::ModelsDir();
  if (models.empty()) std::fprintf(stderr, "shared models not found: writing the builtin cells only\n");
  const auto names = args["cells"].empty() ? bench::cells::CellNames(models) : bench::Split(args["cells"]);
  const uint64_t seed = std::stoull(args["seed"]);
  int failures = 0;
  try {
    for (const std::string& name : names) {
      const bench::cells::Cell cell = bench::cells::MakeCell(name, models, seed);
      const CompiledScene compiled = CompileScene(cell.scene);
      bench::cells::SegmentOptions so;
      so.seed = seed;
      so.reach = std::stod(args["reach"]);
      const auto segs = bench::cells::MakeSegments(compiled, std::stoul(args["segments"]), so);
      const std::string path = bench::cells::ExportCell(cell, compiled, segs, args["out"]);
      std::printf("%-22s %3zu dof %6zu pairs %4zu segments -> %s\n", name.c_str(), compiled.dof(), compiled.pairs().size(),
                  segs.size(), path.c_str());
      if (args["check"] != "1") continue;
      const CompiledScene back = CompileScene(LoadSceneFile(path));
      auto diff = bench::cells::CompareCompiled(compiled, back);
      const auto segs_back =
          bench::cells::ReadSegments(path.substr(0, path.size() - 10) + "segments.csv", compiled.dof());
      if (segs_back.size() != segs.size()) diff.push_back("segment count");
      for (size_t i = 0; i < std::min(segs.size(), segs_back.size()); ++i)
        if (segs[i].first != segs_back[i].first || segs[i].second != segs_back[i].second) {
          diff.push_back("segment " + std::to_string(i) + " differs");
          break;
        }
      for (const std::string& d : diff) std::printf("  MISMATCH %s: %s\n", name.c_str(), d.c_str());
      failures += !diff.empty();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adcc_bench_cells: %s\n", e.what());
    return 1;
  }
  if (args["check"] == "1") std::printf("%s\n", failures ? "check FAILED" : "check ok: every cell reads back the same");
  return failures ? 1 : 0;
}
