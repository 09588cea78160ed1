// The instruction-set variants of RssLowerBounds' lane kernel (rss_kernel.inc), each filling
// q (the best G(n) / |n|) and m (the rounding bound's magnitude) for lanes [0, count) rounded up
// to its width.
#pragma once

#include "adcc/proximity/detail/rss_lower_bound.h"

namespace adcc::internal {

#if defined(ADCC_RSS_AVX2)
void RssKernelAvx2(const RssPlacement& placement, const RssLanes& lanes, int count, float* q, float* m) noexcept;
#endif

}  // namespace adcc::internal
