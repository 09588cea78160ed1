#include "adcc/checker/check_types.h"

namespace adcc {

const char* CheckMethodName(CheckMethod m) {
  switch (m) {
    case CheckMethod::kAdaptive: return "adaptive";
    case CheckMethod::kRefined: return "refined";
    case CheckMethod::kFixed: return "fixed";
  }
  return "unknown";
}

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kFree: return "free";
    case Verdict::kColliding: return "colliding";
    case Verdict::kUndecided: return "undecided";
    case Verdict::kInvalid: return "invalid";
  }
  return "unknown";
}

CheckStats& CheckStats::operator+=(const CheckStats& o) {
  bv_tests += o.bv_tests;
  tri_tests += o.tri_tests;
  distance_queries += o.distance_queries;
  fk_configs += o.fk_configs;
  queue_pops += o.queue_pops;
  cache_hits += o.cache_hits;
  resumed_entries += o.resumed_entries;
  time_us += o.time_us;
  return *this;
}

}  // namespace adcc
