// Cell certificates (issue 20) against the same checker without them, in one run: per cell,
// compile time and blob size with and without the certificates, and the default checker's
// CPU time, queue pops and distance queries per segment on the segments of
// adcc_bench_peer_ompl (bench/cells/README.md), each segment checked both ways back to back
// (the machine is shared: ratios are what count). Verdicts must agree (the certificates only
// remove work); the run fails otherwise. Also the share of queue pops per pair, top pairs,
// both ways: where the remaining work goes.
//
//   build/bench/adcc_bench_cell_certificates [--segments 100] [--cells a,b,...] [--reach 1]
//
// Writes bench/results/cell_certificates.{md,csv}; the table is the result (no plot).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/motion/cell_certificate.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/checker_bench.h"

using namespace adcc;

namespace {

std::string TopPairs(const CompiledScene& scene, const std::vector<uint64_t>& pops, int k) {
  const double total = std::accumulate(pops.begin(), pops.end(), 0.0);
  std::vector<uint32_t> order(pops.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return pops[a] > pops[b]; });
  std::ostringstream s;
  for (int i = 0; i < k && i < static_cast<int>(order.size()) && pops[order[i]] > 0; ++i) {
    const auto& pr = scene.pairs()[order[i]];
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s%s-%s %.0f%%", i ? ", " : "", std::string(scene.object_name(pr.a)).c_str(),
                  std::string(scene.object_name(pr.b)).c_str(), 100.0 * pops[order[i]] / total);
    s << buf;
  }
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv, {{"segments", "100"}, {"cells", ""}, {"seed", "1"}, {"reach", "1"}, {"max-boxes", ""},
                           {"per-pair", ""}, {"out", "cell_certificates"}},
                          "[--segments N] [--cells a,b,...] [--reach R] [--max-boxes N] [--per-pair N] [--out NAME]");
  CompileOptions on;  // the certificates' budgets: the defaults unless given
  if (!args["max-boxes"].empty()) on.cell_max_boxes = std::stoull(args["max-boxes"]);
  if (!args["per-pair"].empty()) on.cell_max_boxes_per_pair = static_cast<uint32_t>(std::stoul(args["per-pair"]));
  const std::string models = bench::ModelsDir();
  std::vector<std::string> names;
  if (!args["cells"].empty()) names = bench::Split(args["cells"]);
  else
    for (const std::string& c : bench::cells::CellNames(models))
      if (c.find("_thin") != std::string::npos && c.find("nosrdf") == std::string::npos) names.push_back(c);
  const size_t n = std::stoul(args["segments"]);
  std::ostringstream md, csv, pops_md;
  std::string load;
  {
    std::ifstream f("/proc/loadavg");
    std::getline(f, load);
  }
  md << "# Cell certificates: the default checker with and without them\n\nMachine: " << bench::CpuName()
     << " (2 cores, shared; /proc/loadavg at the start: " << load << "). Command: "
        "`build/bench/adcc_bench_cell_certificates --segments "
     << n << " --reach " << args["reach"] << (args["max-boxes"].empty() ? "" : " --max-boxes " + args["max-boxes"])
     << (args["per-pair"].empty() ? "" : " --per-pair " + args["per-pair"]) << "`; budgets " << on.cell_max_boxes
     << " sub-boxes per scene, " << on.cell_max_boxes_per_pair << " per pair. Segments of `adcc_bench_peer_ompl` (seed " << args["seed"]
     << "); default checker (refined, epsilon " << CheckOptions{}.epsilon
     << "), single thread, no cache; each segment checked without and with the certificates back to back "
        "(CheckOptions::use_cells). Compile: CPU s of CompileScene, best of 2, cells off / on "
        "(CompileOptions::cell_certificates). Verdicts agree on every segment (the run fails otherwise).\n\n"
     << "| cell | compile s off | compile s on | compile ratio | blob KiB off | blob KiB on | pairs with trees | "
        "ms/seg off | ms/seg on | time ratio | pops off | pops on | distance queries off | on |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "cell,compile_s_off,compile_s_on,blob_bytes_off,blob_bytes_on,tree_pairs,ms_off,ms_on,pops_off,pops_on,"
         "dq_off,dq_on\n";
  pops_md << "\n## Share of queue pops per pair (top 4)\n\n| cell | without certificates | with certificates |\n"
             "|---|---|---|\n";
  int mismatches = 0;
  for (const std::string& name : names) {
    const auto cell = bench::cells::MakeCell(name, models, std::stoull(args["seed"]));
    CompileOptions off;
    off.cell_certificates = false;
    double compile[2] = {1e300, 1e300};
    std::shared_ptr<const CompiledScene> scene[2];
    for (int rep = 0; rep < 2; ++rep)
      for (int k = 0; k < 2; ++k) {
        const double t0 = bench::CpuSeconds();
        auto s = std::make_shared<const CompiledScene>(CompileScene(cell.scene, k ? on : off));
        compile[k] = std::min(compile[k], bench::CpuSeconds() - t0);
        scene[k] = s;
      }
    bench::cells::SegmentOptions so;
    so.seed = std::stoull(args["seed"]);
    so.reach = std::stod(args["reach"]);
    const auto segs = bench::cells::MakeSegments(*scene[1], n, so);
    // The same scene both ways (the certificates' blob), so the only difference is use_cells.
    DynamicChecker checker(scene[1]);
    CheckerWorkspace ws;
    std::vector<uint64_t> pops[2];
    double cpu[2] = {0, 0};
    CheckStats st[2];
    for (size_t i = 0; i < segs.size(); ++i) {
      Verdict v[2];
      for (int k = 0; k < 2; ++k) {
        CheckOptions o;
        o.use_cache = false;
        o.use_cells = k == 1;
        pops[k].resize(scene[1]->pairs().size());
        ws.pops_per_pair = &pops[k];
        const double t0 = bench::CpuSeconds();
        const CheckResult r = checker.CheckSegment(segs[i].first, segs[i].second, o, ws);
        cpu[k] += bench::CpuSeconds() - t0;
        st[k] += r.stats;
        v[k] = r.verdict;
      }
      ws.pops_per_pair = nullptr;
      if (v[0] != v[1]) {
        ++mismatches;
        std::fprintf(stderr, "%s segment %zu: %s without cells, %s with\n", name.c_str(), i, VerdictName(v[0]),
                     VerdictName(v[1]));
      }
      bench::Progress(name, i + 1, segs.size());
    }
    size_t trees = 0;
    for (uint32_t p = 0; p < scene[1]->pairs().size(); ++p) trees += scene[1]->cell_tree(p).node_count > 0;
    const double m = static_cast<double>(std::max<size_t>(segs.size(), 1));
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %.2f | %.2f | %.2f | %.0f | %.0f | %zu | %.3f | %.3f | %.2f | %.0f | %.0f | %.0f | %.0f |\n",
                  name.c_str(), compile[0], compile[1], compile[1] / compile[0], scene[0]->bytes().size() / 1024.0,
                  scene[1]->bytes().size() / 1024.0, trees, 1e3 * cpu[0] / m, 1e3 * cpu[1] / m, cpu[1] / cpu[0],
                  st[0].queue_pops / m, st[1].queue_pops / m, st[0].distance_queries / m, st[1].distance_queries / m);
    md << line;
    std::fprintf(stderr, "%s", line);
    csv << name << "," << compile[0] << "," << compile[1] << "," << scene[0]->bytes().size() << ","
        << scene[1]->bytes().size() << "," << trees << "," << 1e3 * cpu[0] / m << "," << 1e3 * cpu[1] / m << ","
        << st[0].queue_pops / m << "," << st[1].queue_pops / m << "," << st[0].distance_queries / m << ","
        << st[1].distance_queries / m << "\n";
    pops_md << "| " << name << " | " << TopPairs(*scene[1], pops[0], 4) << " | " << TopPairs(*scene[1], pops[1], 4)
            << " |\n";
  }
  md << pops_md.str();

  // Compile time of every shared model (as `adcc scene info` loads it: URDF, SRDF when the model
  // has one, meshes), cells off and on; best of 2 each.
  md << "\n## Shared models: load + compile\n\nWall s of LoadSceneArgument (URDF, meshes) and of CompileScene, "
        "best of 2; ratio = (load + compile with cells) / (load + compile without).\n\n"
        "| model | load s | compile s off | compile s on | ratio | blob KiB off | on | pairs with trees | sub-boxes |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const char* model : {"abb_irb2400", "fetch", "franka_fer", "kuka_iiwa14", "ur10", "ur5"}) {
    const std::string urdf = models + "/" + model + "/robot.urdf";
    if (!std::filesystem::exists(urdf)) continue;
    const std::string srdf = models + "/" + model + "/robot.srdf";
    double load = 1e300, compile[2] = {1e300, 1e300};
    size_t bytes[2] = {0, 0};
    size_t trees = 0;
    uint64_t boxes = 0;
    for (int rep = 0; rep < 2; ++rep) {
      double t0 = bench::Seconds();
      const SceneDescription d =
          LoadSceneArgument(urdf, std::filesystem::exists(srdf) ? srdf : "", bench::BuiltinOptions());
      load = std::min(load, bench::Seconds() - t0);
      for (int k = 0; k < 2; ++k) {
        CompileOptions co = on;
        co.cell_certificates = k == 1;
        t0 = bench::Seconds();
        const CompiledScene s = CompileScene(d, co);
        compile[k] = std::min(compile[k], bench::Seconds() - t0);
        bytes[k] = s.bytes().size();
        if (k == 1) {
          trees = ReportCells(s).size();
          boxes = s.header().cell_boxes;
        }
      }
    }
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.2f | %.2f | %.0f | %.0f | %zu | %llu |\n", model, load,
                  compile[0], compile[1], (load + compile[1]) / (load + compile[0]), bytes[0] / 1024.0,
                  bytes[1] / 1024.0, trees, static_cast<unsigned long long>(boxes));
    md << line;
    std::fprintf(stderr, "%s", line);
  }
  md << "\nVerdict mismatches: " << mismatches << ".\n";
  bench::Write(args["out"] + ".md", md.str());
  bench::Write(args["out"] + ".csv", csv.str());
  return mismatches == 0 ? 0 : 1;
}
