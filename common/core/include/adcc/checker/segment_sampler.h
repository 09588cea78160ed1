// Seeded random segments for the CLI, tests and benchmarks: q_a uniform within the joint
// limits, q_b = q_a moved towards another uniform configuration by a random fraction of the
// way (at most `reach`), optionally kept only when colliding or only when free by the
// adaptive checker (epsilon 0: exact classification up to the budget).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "adcc/checker/dynamic_checker.h"

namespace adcc {

enum class SegmentKind { kAny, kColliding, kFree };

struct SegmentSamplerOptions {
  uint64_t seed = 1;
  double reach = 0.3;           ///< largest fraction of the way to the second configuration
  bool free_endpoints = true;   ///< reject segments whose endpoints collide
  SegmentKind kind = SegmentKind::kAny;
  size_t max_attempts = 0;      ///< 0: 1000 per requested segment
};

/// What the sampler did: candidates rejected for a colliding endpoint, for the wrong kind, and
/// as undecided (near-grazing segments that the classification budget of 2e6 BV tests did
/// not settle; a kind-filtered sample is biased against them, so report this count).
struct SegmentSamplerStats {
  size_t attempts = 0, rejected_endpoints = 0, rejected_kind = 0, rejected_undecided = 0;
};

/// Throws InputError when it cannot find `n` segments of the kind within the attempts.
std::vector<std::pair<Config, Config>> SampleSegments(const DynamicChecker& checker, size_t n,
                                                      const SegmentSamplerOptions& options,
                                                      SegmentSamplerStats* stats = nullptr);

}  // namespace adcc
