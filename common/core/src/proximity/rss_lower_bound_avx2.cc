// RssLowerBounds' kernel for AVX2 + FMA, 8 lanes. This file alone is built with -mavx2 -mfma
// (common/core/CMakeLists.txt) and is only called after the CPU was seen to have both
// (rss_lower_bound.cc); it includes no header with inline functions that other files also
// instantiate, so no AVX2 code can stand in for theirs at link time.
#include "proximity/detail/rss_kernels.h"

#if defined(ADCC_RSS_AVX2)
#include <immintrin.h>


namespace adcc::internal {
namespace {

struct V {
  __m256 v;
};
inline V operator+(V a, V b) { return {_mm256_add_ps(a.v, b.v)}; }
inline V operator-(V a, V b) { return {_mm256_sub_ps(a.v, b.v)}; }
inline V operator*(V a, V b) { return {_mm256_mul_ps(a.v, b.v)}; }
inline V Splat(float x) { return {_mm256_set1_ps(x)}; }
inline V Load(const float* p) { return {_mm256_load_ps(p)}; }
inline void Store(float* p, V a) { _mm256_storeu_ps(p, a.v); }
inline V Min(V a, V b) { return {_mm256_min_ps(a.v, b.v)}; }
inline V Max(V a, V b) { return {_mm256_max_ps(a.v, b.v)}; }
inline V Rsqrt(V a) { return {_mm256_rsqrt_ps(a.v)}; }
inline V Abs(V a) { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }
inline V SelectGt(V a, V b, V x, V y) { return {_mm256_blendv_ps(y.v, x.v, _mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ))}; }

#include "proximity/detail/rss_kernel.inc"

}  // namespace

void RssKernelAvx2(const RssPlacement& placement, const RssLanes& lanes, int count, float* q, float* m) noexcept {
  for (int base = 0; base < count; base += 8) RssKernel(placement, lanes, base, q, m);
}

}  // namespace adcc::internal
#endif
