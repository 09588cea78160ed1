// What the compile sandbox (server/src/compile_sandbox.h) costs an upload: per scene, the wall
// time of compiling its bundle in this process (CompileHere, what adccd did before) against
// compiling it in an adcc-compile-worker process (CompileInWorker: a process start, the
// bundle through a pipe, the blob back through another and validated), alternating the two,
// best and median of the rounds. The blobs must be identical (the run fails otherwise).
//
//   build/bench/adcc_bench_compile_sandbox [--scenes builtin:demo,...] [--rounds 5]
//
// Writes bench/results/compile_sandbox.{md,csv}.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <thread>

#include "adcc/scene/scene_bundle.h"
#include "bench_util.h"
#include "checker_bench.h"
#include "compile_sandbox.h"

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
  auto args = bench::Args(argc, argv, {{"scenes", "builtin:demo,builtin:fig11c,builtin:fig1a,builtin:fig14_floor"},
                                       {"rounds", "5"}, {"out", "compile_sandbox"}},
                          "[--scenes a,b,...] [--rounds N] [--out NAME]");
  const int rounds = std::max(1, std::stoi(args["rounds"]));
  std::ostringstream md, csv;
  md << "# The compile sandbox's cost per upload\n\n"
     << "Machine: " << bench::CpuName() << " (" << std::thread::hardware_concurrency()
     << " cores, shared). Command: `build/bench/adcc_bench_compile_sandbox --scenes " << args["scenes"]
     << " --rounds " << rounds << "`. Per scene: its bundle (`BundleScene`, the shared models "
     << (bench::ModelsDir().empty() ? "absent" : "present") << ") compiled in this process (`CompileHere`, what adccd "
     << "did before the sandbox) and in an `adcc-compile-worker` process (`CompileInWorker`: process start, bundle "
     << "in, blob out, validated), alternating, " << rounds
     << " rounds each; wall-clock ms (the worker's time is not this thread's CPU time). Baseline: in process.\n\n"
     << "| scene | bundle bytes | blob bytes | in process ms (best / median) | in worker ms (best / median) | "
        "ratio (median) | overhead ms (median) |\n|---|---|---|---|---|---|---|\n";
  csv << "scene,bundle_bytes,blob_bytes,in_process_best_ms,in_process_median_ms,in_worker_best_ms,in_worker_median_ms,"
         "ratio_median,overhead_median_ms\n";
  for (const std::string& name : bench::Split(args["scenes"])) {
    const SceneBundle bundle = BundleScene(name, "", bench::BuiltinOptions());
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
    std::snprintf(row, sizeof row, "| %s | %zu | %zu | %.1f / %.1f | %.1f / %.1f | %.2f | %.1f |\n", name.c_str(),
                  encoded.size(), blob, here.best(), here.median(), there.best(), there.median(),
                  there.median() / here.median(), there.median() - here.median());
    md << row;
    std::printf("%s", row);
    std::snprintf(row, sizeof row, "%s,%zu,%zu,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f\n", name.c_str(), encoded.size(), blob,
                  here.best(), here.median(), there.best(), there.median(), there.median() / here.median(),
                  there.median() - here.median());
    csv << row;
  }
  bench::Write(args["out"] + ".md", md.str());
  bench::Write(args["out"] + ".csv", csv.str());
  return 0;
}
