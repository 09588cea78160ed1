// Shared pieces of the benchmark drivers: machine description, results folder, progress.
#pragma once

#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "adcc/scene/load_options.h"

namespace adcc::bench {

/// The shared robot models ($ADCC_SHARED_MODELS, else ADCC_SHARED_DIR/models), or "" when absent.
inline std::string ModelsDir() { return ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models"); }

/// Options for the builtin scenes: the IRB 2400 scenes use the shared model when present.
inline LoadOptions BuiltinOptions() {
  LoadOptions o;
  o.models_dir = ModelsDir();
  return o;
}

inline std::string CpuName() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

/// bench/results/ of the source tree (ADCC_BENCH_RESULTS_DIR), created if needed.
inline std::string ResultsDir() {
  const char* env = std::getenv("ADCC_BENCH_RESULTS");
  const std::string dir = env != nullptr ? env : ADCC_BENCH_RESULTS_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

inline double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// CPU time of the calling thread: on a machine shared with other jobs (load averages of 7 on
/// 2 cores were seen) wall time mostly measures the neighbours; single-threaded checks are
/// timed by this instead.
inline double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// One progress line on stderr, overwritten in place.
inline void Progress(const std::string& what, size_t done, size_t total) {
  if (done % std::max<size_t>(1, total / 20) == 0 || done == total)
    std::fprintf(stderr, "\r  %-24s %3zu%%", what.c_str(), total ? done * 100 / total : 100);
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace adcc::bench
