// The one statistics type of every query (static checks, distance queries, dynamic checks):
// fixed-width counters, so that results map one to one onto the wire (idl/adcc.idl).
#pragma once

#include <cstdint>

namespace adcc {

struct CheckStats {
  uint64_t bv_tests = 0;          ///< bounding-volume pair tests (overlap or distance)
  uint64_t tri_tests = 0;         ///< triangle pair tests
  uint64_t distance_queries = 0;  ///< eta evaluations (object pairs at configurations)
  uint64_t fk_configs = 0;        ///< configurations at which forward kinematics ran
  uint64_t queue_pops = 0;        ///< priority-queue entries worked
  uint64_t cache_hits = 0;        ///< segments answered or resumed from the partial-queue cache
  uint64_t resumed_entries = 0;   ///< queue entries restored from the cache
  uint64_t time_ns = 0;           ///< wall time of the query (monotonic clock)

  CheckStats& operator+=(const CheckStats& o) {
    bv_tests += o.bv_tests;
    tri_tests += o.tri_tests;
    distance_queries += o.distance_queries;
    fk_configs += o.fk_configs;
    queue_pops += o.queue_pops;
    cache_hits += o.cache_hits;
    resumed_entries += o.resumed_entries;
    time_ns += o.time_ns;
    return *this;
  }
};

}  // namespace adcc
