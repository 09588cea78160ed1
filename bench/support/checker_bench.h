// Shared pieces of the checker benchmarks (Tables III, VI, VIII-XI, threads): run one checker
// configuration over a set of segments and aggregate its work and time.
#pragma once

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "adcc/base/format.h"
#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"

namespace adcc::bench {

using Segments = std::vector<std::pair<Config, Config>>;

struct Aggregate {
  size_t n = 0, free = 0, colliding = 0, undecided = 0;
  double seconds = 0;  ///< CPU time of the thread (CpuSeconds): single-threaded, robust to neighbours' load
  uint64_t bv = 0, tri = 0, fk = 0;
  std::vector<Verdict> verdicts;
  double ms_per() const { return n ? 1e3 * seconds / n : 0; }
  double bv_per() const { return n ? double(bv) / n : 0; }
  double tri_per() const { return n ? double(tri) / n : 0; }
};

/// Runs every segment once with `o` (no cache), timing the whole loop in thread CPU time.
inline Aggregate Run(const DynamicChecker& checker, const Segments& segs, CheckOptions o) {
  o.use_cache = false;
  CheckerWorkspace ws;
  Aggregate a;
  a.n = segs.size();
  const double t0 = CpuSeconds();
  for (const auto& [q_a, q_b] : segs) {
    const CheckResult r = checker.CheckSegment(q_a, q_b, o, ws);
    a.bv += r.stats.bv_tests;
    a.tri += r.stats.tri_tests;
    a.fk += r.stats.fk_configs;
    a.free += r.verdict == Verdict::kFree;
    a.colliding += r.verdict == Verdict::kColliding;
    a.undecided += r.verdict == Verdict::kUndecided;
    a.verdicts.push_back(r.verdict);
  }
  a.seconds = CpuSeconds() - t0;
  return a;
}

inline std::shared_ptr<const CompiledScene> Builtin(const std::string& name) {
  return std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name, BuiltinOptions())));
}

/// Samples n segments of the kind; `undecided` (optional) receives the number of candidates
/// the classification budget could not settle (the sample's bias against grazing segments).
inline Segments Sample(const DynamicChecker& checker, size_t n, SegmentKind kind, uint64_t seed,
                       size_t* undecided = nullptr) {
  SegmentSamplerOptions so;
  so.seed = seed;
  so.kind = kind;
  so.max_attempts = 2000 * n;
  SegmentSamplerStats st;
  Segments out = SampleSegments(checker, n, so, &st);
  if (undecided != nullptr) *undecided = st.rejected_undecided;
  return out;
}

/// Parses `--name value` pairs; unknown names print usage and exit.
inline std::map<std::string, std::string> Args(int argc, char** argv,
                                               const std::map<std::string, std::string>& defaults, const char* usage) {
  std::map<std::string, std::string> a = defaults;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k.rfind("--", 0) != 0 || i + 1 >= argc || !a.count(k.substr(2))) {
      std::fprintf(stderr, "usage: %s %s\n", argv[0], usage);
      std::exit(2);
    }
    a[k.substr(2)] = argv[i + 1];
  }
  return a;
}

inline std::vector<std::string> Split(const std::string& s) { return SplitCommas(s); }

inline void Write(const std::string& name, const std::string& text) {
  const std::string path = ResultsDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  if (f != nullptr) {
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  std::fprintf(stderr, "wrote %s\n", path.c_str());
}

}  // namespace adcc::bench
