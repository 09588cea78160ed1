// Requests and results of the dynamic checkers: the types that the service's IDL mirrors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adcc/core/types.h"

namespace adcc {

enum class CheckMethod : int32_t {
  kAdaptive = 0,  ///< ADAPTIVE-BISECTION (Fig. 2), per object pair, GREEDY-DIST
  kRefined = 1,   ///< REFINED-ADAPTIVE-BISECTION (Section VI), per BV pair
  kFixed = 2,     ///< FIXED-RES-BISECTION, the baseline (may miss collisions)
};
const char* CheckMethodName(CheckMethod m);

enum class Verdict : int32_t {
  kFree = 0,       ///< certified collision-free along the whole segment (path)
  kColliding = 1,  ///< a configuration on it collides, or is closer than epsilon (witness)
  kUndecided = 2,  ///< the work or time budget ran out first (never reported as free)
  kInvalid = 3,    ///< bad input (message says which)
};
const char* VerdictName(Verdict v);

/// Options of one query (request-level; every segment of a batch shares them).
struct CheckOptions {
  CheckMethod method = CheckMethod::kAdaptive;
  /// Clearance threshold epsilon (II-F), workspace units: pairs closer than this count as
  /// colliding. Bounds the work near grazing contacts; 0 demands exactness.
  double epsilon = 1e-3;
  /// Clearance guarantee mu (METHOD.md 8): certify no two objects come closer than mu.
  double clearance = 0.0;
  /// FIXED-RES-BISECTION resolution in c-space (Euclidean norm of the sub-segment).
  double delta = 0.01;
  /// Work budget: BV tests per query (segment or path). 0 = unlimited.
  uint64_t max_bv_tests = 200'000'000;
  /// Time budget per query in seconds. 0 = unlimited.
  double max_seconds = 30.0;
  /// Compute the certified-free prefix of colliding segments.
  bool free_prefix = true;
  /// Use (and fill) the partial-queue cache.
  bool use_cache = true;
};

/// Work counters of one query.
struct CheckStats {
  uint64_t bv_tests = 0;
  uint64_t tri_tests = 0;
  uint64_t distance_queries = 0;  ///< eta evaluations (object pairs at configurations)
  uint64_t fk_configs = 0;        ///< configurations at which forward kinematics ran
  uint64_t queue_pops = 0;
  uint64_t cache_hits = 0;        ///< segments answered or resumed from the cache
  uint64_t resumed_entries = 0;   ///< queue entries restored from the cache
  double time_us = 0;
  CheckStats& operator+=(const CheckStats& o);
};

struct Witness {
  double t = 0;          ///< along the segment, in [0, 1]
  int32_t segment = 0;   ///< for paths: which segment
  Config q;              ///< the colliding configuration
  uint32_t a = 0, b = 0; ///< object indices of the pair
};

struct CheckResult {
  Verdict verdict = Verdict::kFree;
  std::string message;  ///< for invalid / undecided
  Witness witness;      ///< when colliding
  /// Certified-free fraction from q_a (for paths: of the colliding segment; the segments
  /// before it are free). 1 for free results.
  double free_prefix = 1.0;
  CheckStats stats;
};

}  // namespace adcc
