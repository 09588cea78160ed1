// What the compile sandbox (server/compile_sandbox/include/adcc/server/compile_sandbox.h) costs an upload: per scene, the wall
// time of compiling its bundle in this process (CompileHere, what adccd did before) against
// compiling it in an adcc-compile-worker process (CompileInWorker: a process start, the
// bundle through a pipe, the blob back through another and validated), alternating the two,
// best and median of the rounds. The blobs must be identical (the run fails otherwise).
//
//   build/bench/adcc_bench_compile_sandbox [--scenes builtin:demo,...] [--rounds 5]
//
// Default scenes: four builtins (whose bundles only name the scene: the server generates it)
// and, with the shared models, two robot URDFs whose bundles carry every mesh (MiB through the
// pipe, as a real upload).
//
// Writes bench/results/compile_sandbox.{md,csv}.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "adcc/scene/scene_bundle.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"
#include "adcc/server/compile_sandbox.h"

using namespace adcc;

namespace {

struct Times {
  std::vector<double> ms;
  double best() const { return *std::min_element(ms.begin(), ms.end()); }
  double median() const {
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    return s[s.size() / 2];
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string scenes = "builtin:demo,builtin:fig11c,builtin:fig1a,builtin:fig14_floor";
  if (const std::string models = bench::ModelsDir(); !models.empty())
    scenes += "," + models + "/franka_fer/robot.urdf," + models + "/kuka_iiwa14/robot.urdf";
  auto args = bench::Args(argc, argv, {{"scenes", scenes},
                                       {"rounds", "5"}, {"out", "compile_sandbox"}},
                          "[--scenes a,b,...] [--rounds N] [--out NAME]");
  const int rounds = std::max(1, std::stoi(args["rounds"]));
  std::ostringstream md, csv;
  md << "# The compile sandbox's cost per upload\n\n"
     << "Machine: " << bench::CpuName() << " (" << std::thread::hardware_concurrency()
     << " cores, shared). Command: `build/bench/adcc_bench_compile_sandbox"
     << (args["scenes"] == scenes ? "" : " --scenes " + args["scenes"]) << " --rounds " << rounds << "`. Per scene: its bundle (`BundleScene`, the shared models "
     << (bench::ModelsDir().empty() ? "absent" : "present") << ") compiled in this process (`CompileHere`, what adccd "
     << "did before the sandbox) and in an `adcc-compile-worker` process (`CompileInWorker`: process start, bundle "
     << "in, blob out, validated), alternating, " << rounds
     << " rounds each; wall-clock ms (the worker's time is not this thread's CPU time). Baseline: in process.\n\n"
     << "| scene | bundle bytes (files) | blob bytes | in process ms (best / median) | in worker ms (best / median) | "
        "ratio (median) | overhead ms (median) |\n|---|---|---|---|---|---|---|\n";
  csv << "scene,bundle_bytes,blob_bytes,in_process_best_ms,in_process_median_ms,in_worker_best_ms,in_worker_median_ms,"
         "ratio_median,overhead_median_ms\n";
  std::vector<double> ratios;
  for (const std::string& arg : bench::Split(args["scenes"])) {
    const SceneBundle bundle = BundleScene(arg, "", bench::BuiltinOptions());
    // A path shows as its last two parts (models/franka_fer/robot.urdf -> franka_fer/robot.urdf).
    const std::filesystem::path p(arg);
    const std::string name =
        arg.rfind("builtin:", 0) == 0 ? arg : (p.parent_path().filename() / p.filename()).string();
    const std::string encoded = server::EncodeBundle(bundle);
    Times here, there;
    size_t blob = 0;
    for (int r = 0; r < rounds; ++r) {
      bench::Progress(name, static_cast<size_t>(r), static_cast<size_t>(rounds));
      double t0 = bench::Seconds();
      const server::CompileOutcome a = server::CompileHere(bundle);
      here.ms.push_back(1e3 * (bench::Seconds() - t0));
      t0 = bench::Seconds();
      const server::CompileOutcome b = server::CompileInWorker(ADCC_COMPILE_WORKER_PATH, encoded, {}, {});
      there.ms.push_back(1e3 * (bench::Seconds() - t0));
      if (a.status != server::CompileOutcome::Status::kOk || b.status != server::CompileOutcome::Status::kOk ||
          a.scene.id() != b.scene.id()) {
        std::fprintf(stderr, "%s: the two compiles differ (%s: %s / %s: %s)\n", name.c_str(),
                     server::CompileStatusName(a.status), a.message.c_str(), server::CompileStatusName(b.status),
                     b.message.c_str());
        return 1;
      }
      blob = a.scene.bytes().size();
    }
    bench::Progress(name, static_cast<size_t>(rounds), static_cast<size_t>(rounds));
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %zu (%zu) | %zu | %.1f / %.1f | %.1f / %.1f | %.2f | %.1f |\n",
                  name.c_str(), encoded.size(), bundle.files.size(), blob, here.best(), here.median(), there.best(), there.median(),
                  there.median() / here.median(), there.median() - here.median());
    md << row;
    std::printf("%s", row);
    ratios.push_back(there.median() / here.median());
    std::snprintf(row, sizeof row, "%s,%zu,%zu,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f\n", name.c_str(), encoded.size(), blob,
                  here.best(), here.median(), there.best(), there.median(), there.median() / here.median(),
                  there.median() - here.median());
    csv << row;
  }
  std::sort(ratios.begin(), ratios.end());
  char tail[256];
  std::snprintf(tail, sizeof tail, "\nMedian ratio over %zu scenes: %.2f (min %.2f, max %.2f).\n", ratios.size(),
                ratios[ratios.size() / 2], ratios.front(), ratios.back());
  md << tail
     << "The overhead is a process start, the bundle and the blob through two pipes, and the daemon's validation "
        "of the blob (`CompiledScene::FromBytes`: a copy, its checksum, every section's bounds), so it grows with "
        "the blob.\n";
  bench::Write(args["out"] + ".md", md.str());
  bench::Write(args["out"] + ".csv", csv.str());
  return 0;
}
