// The C++ side of bench/service/python_overhead.py: one batch of segments (a file in `adcc check
// --segments` form) through CheckerPool::Check, `reps` times, each timed; prints one JSON line
// {"seconds": [...], "verdicts": [...]}. Built by bench/service/CMakeLists.txt (beside the bindings it
// measures them against); not a test.
//
//   adcc_bench_python_baseline SCENE SEGMENTS_FILE THREADS REPS
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "adcc/checker/checker_pool.h"
#include "adcc/base/errors.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s SCENE SEGMENTS_FILE THREADS REPS\n", argv[0]);
    return 2;
  }
  try {
    adcc::LoadOptions load;
    load.models_dir = adcc::ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
    auto scene = std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::LoadSceneArgument(argv[1], "", load)));
    const size_t dof = scene->dof();
    std::ifstream in(argv[2]);
    if (!in) throw adcc::InputError(argv[2], "", "cannot open the segment file");
    adcc::CheckRequest request{scene->id(), {}, {}};
    request.options.use_cache = false;  // every repetition does the whole work (as the Python side)
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::vector<double> v;
      for (double x; s >> x;) v.push_back(x);
      if (v.empty()) continue;
      if (v.size() != 2 * dof) throw adcc::InputError(argv[2], "", "expected 2 * dof numbers per line");
      request.paths.push_back({Eigen::Map<const adcc::VecX>(v.data(), dof), Eigen::Map<const adcc::VecX>(v.data() + dof, dof)});
    }
    adcc::CheckerPool pool({.threads = std::stoi(argv[3])});
    const int reps = std::stoi(argv[4]);
    std::string seconds, verdicts;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto results = pool.Check(scene, request);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      seconds += (r ? "," : "") + std::to_string(dt);
      if (r == 0)
        for (size_t i = 0; i < results.size(); ++i)
          verdicts += (i ? "," : "") + std::to_string(static_cast<int>(results[i].verdict));
    }
    std::printf("{\"seconds\": [%s], \"verdicts\": [%s]}\n", seconds.c_str(), verdicts.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adcc_bench_python_baseline: %s\n", e.what());
    return 1;
  }
}
