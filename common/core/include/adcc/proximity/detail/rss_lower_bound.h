// A sound lower bound on the distance between RSS pairs in single precision, several pairs
// at a time (issue 32): the bound GREEDY-DIST's descent (Fig. 4), GREEDY-DIST2's trees
// (Section VI) and the cell certificates' proofs test BV pairs with, in place of FCL's
// double-precision rectDistance one pair at a time.
//
// The argument (docs/checker.md, "The single-precision BV bound"): for any vector n != 0,
//   G(n) = min over x in RSS2 of n.x  -  max over y in RSS1 of n.y
// is at most |n| times the distance between the two RSSs (and at most 0 when they meet), so
// G(n) / |n| is a lower bound whatever n is: the direction needs no accuracy for soundness,
// only for tightness. The kernel finds a direction by alternating projections between the
// two rectangles (it converges to the closest points' direction) and also tries both
// rectangles' normals, and evaluates G in closed form from the support functions of a
// rectangle swept by a sphere. Only that evaluation needs a rounding argument, and it is
// short: about 25 roundings of quantities bounded by the data's magnitudes, so the computed
// value exceeds the exact one by at most 64 u m (u = 2^-24, m the sum of the magnitudes of
// the lane's inputs), which is subtracted (RssLowerBounds' comment has the terms).
#pragma once

#include <cstdint>

namespace adcc::internal {

/// Up to kMax BV pairs of one object pair in single precision, structure of arrays: node 1 of
/// object a and node 2 of object b, each in its object's frame (axes row-major, columns the
/// RSS axes; origin the rectangle's corner; side lengths), and the sum of their radii.
struct RssLanes {
  static constexpr int kMax = 8;
  enum Field : int { kA1 = 0, kO1 = 9, kL1 = 12, kA2 = 14, kO2 = 23, kL2 = 26, kR = 28, kFields = 29 };
  alignas(32) float v[kFields][kMax];
};

/// The pose of object b's frame in object a's, rounded to single precision (row-major).
struct RssPlacement {
  float M[9];
  float p[3];
};

/// Writes a lower bound (never above the exact distance of the RSS pair, 0 when they may
/// meet) for each of the first `count` lanes (count <= RssLanes::kMax) into out. Lanes from
/// count up to RssLaneWidth()'s multiple are computed too and must hold finite values (any).
void RssLowerBounds(const RssPlacement& placement, const RssLanes& lanes, int count, double* out) noexcept;

/// The lane width of the kernel chosen at run time for this CPU: 8 (AVX2 + FMA), 4 (SSE2) or 1.
int RssLaneWidth() noexcept;

/// Its instruction set: "avx2", "sse2" or "scalar". ADCC_RSS_KERNEL=scalar or =sse2 in the
/// environment asks for a narrower one than the CPU has.
const char* RssKernelName() noexcept;

/// Switches to kernel `name` ("avx2", "sse2", "scalar") for the whole process, for tests and
/// benchmarks; false (and no change) when this CPU or build does not have it. Not thread-safe
/// against concurrent RssLowerBounds calls.
bool SelectRssKernel(const char* name) noexcept;

}  // namespace adcc::internal
