#include "adcc/proximity/detail/rss_lower_bound.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "proximity/detail/rss_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace adcc::internal {
namespace {

// One lane, for CPUs without SSE2 and as the reference the others are tested against.
namespace scalar {
struct V {
  float v;
};
inline V operator+(V a, V b) { return {a.v + b.v}; }
inline V operator-(V a, V b) { return {a.v - b.v}; }
inline V operator*(V a, V b) { return {a.v * b.v}; }
inline V Splat(float x) { return {x}; }
inline V Load(const float* p) { return {*p}; }
inline void Store(float* p, V a) { *p = a.v; }
inline V Min(V a, V b) { return {b.v < a.v ? b.v : a.v}; }
inline V Max(V a, V b) { return {b.v > a.v ? b.v : a.v}; }
inline V Rsqrt(V a) { return {1.0f / std::sqrt(a.v)}; }
inline V Abs(V a) { return {std::fabs(a.v)}; }
inline V SelectGt(V a, V b, V x, V y) { return a.v > b.v ? x : y; }
#include "proximity/detail/rss_kernel.inc"
}  // namespace scalar

#if defined(__SSE2__)
// Four lanes: SSE2 is part of x86-64, so this needs no run-time check.
namespace sse2 {
struct V {
  __m128 v;
};
inline V operator+(V a, V b) { return {_mm_add_ps(a.v, b.v)}; }
inline V operator-(V a, V b) { return {_mm_sub_ps(a.v, b.v)}; }
inline V operator*(V a, V b) { return {_mm_mul_ps(a.v, b.v)}; }
inline V Splat(float x) { return {_mm_set1_ps(x)}; }
inline V Load(const float* p) { return {_mm_load_ps(p)}; }
inline void Store(float* p, V a) { _mm_storeu_ps(p, a.v); }
inline V Min(V a, V b) { return {_mm_min_ps(a.v, b.v)}; }
inline V Max(V a, V b) { return {_mm_max_ps(a.v, b.v)}; }
inline V Rsqrt(V a) { return {_mm_rsqrt_ps(a.v)}; }
inline V Abs(V a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
inline V SelectGt(V a, V b, V x, V y) {
  const __m128 gt = _mm_cmpgt_ps(a.v, b.v);
  return {_mm_or_ps(_mm_and_ps(gt, x.v), _mm_andnot_ps(gt, y.v))};
}
#include "proximity/detail/rss_kernel.inc"
}  // namespace sse2
#endif

enum class Kernel { kScalar, kSse2, kAvx2 };

Kernel Choose() {
  const char* ask = std::getenv("ADCC_RSS_KERNEL");
  const bool want_scalar = ask != nullptr && std::strcmp(ask, "scalar") == 0;
  const bool want_sse2 = ask != nullptr && std::strcmp(ask, "sse2") == 0;
  if (want_scalar) return Kernel::kScalar;
#if defined(ADCC_RSS_AVX2)
  __builtin_cpu_init();
  if (!want_sse2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Kernel::kAvx2;
#endif
#if defined(__SSE2__)
  return Kernel::kSse2;
#else
  return Kernel::kScalar;
#endif
}

Kernel kChosen = Choose();

}  // namespace

int RssLaneWidth() noexcept { return kChosen == Kernel::kAvx2 ? 8 : kChosen == Kernel::kSse2 ? 4 : 1; }

const char* RssKernelName() noexcept {
  return kChosen == Kernel::kAvx2 ? "avx2" : kChosen == Kernel::kSse2 ? "sse2" : "scalar";
}

bool SelectRssKernel(const char* name) noexcept {
  if (std::strcmp(name, "scalar") == 0) {
    kChosen = Kernel::kScalar;
    return true;
  }
#if defined(__SSE2__)
  if (std::strcmp(name, "sse2") == 0) {
    kChosen = Kernel::kSse2;
    return true;
  }
#endif
#if defined(ADCC_RSS_AVX2)
  if (std::strcmp(name, "avx2") == 0 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    kChosen = Kernel::kAvx2;
    return true;
  }
#endif
  return false;
}

void RssLowerBounds(const RssPlacement& placement, const RssLanes& lanes, int count, double* out) noexcept {
  alignas(32) float q[RssLanes::kMax], m[RssLanes::kMax];
  switch (kChosen) {
#if defined(ADCC_RSS_AVX2)
    case Kernel::kAvx2:
      RssKernelAvx2(placement, lanes, count, q, m);
      break;
#endif
#if defined(__SSE2__)
    case Kernel::kSse2:
      for (int base = 0; base < count; base += 4) sse2::RssKernel(placement, lanes, base, q, m);
      break;
#endif
    default:
      for (int base = 0; base < count; ++base) scalar::RssKernel(placement, lanes, base, q, m);
  }
  // The rounding bound (docs/checker.md, "The single-precision BV bound"); u = 2^-24, m the
  // lane's magnitude sum |o1|_1 + |o2|_1 + |p|_1 + a0 + a1 + b0 + b1 + r as computed (at least
  // (1 - 12 u) times the exact one). For the direction n the kernel used (any float vector):
  //  - the inputs' rounding to float and the float products forming T and R: |dT| <= 33.1 u
  //    (|o1| + |o2| + |p|) and |dR_k| <= 27.1 u per column (three sums of at most 11 roundings
  //    over orthonormal matrices, whose entrywise absolute values have 2-norm <= sqrt 3), and
  //    the side lengths' and radius' rounding (u each), move G by at most |n| times
  //    |dT| + b0 |dR0| + b1 |dR1| + u (a0 + a1 + b0 + b1 + r);
  //  - evaluating G from those inputs: at most 9 roundings deep over terms whose absolute values
  //    sum to <= |n| (|T| + a0 + a1 + 1.001 (b0 + b1 + r)), with |T| <= |o1| + |o2| + |p| + |dT|;
  //    and |n| itself rounded by <= 2.01 u relative, in the r |n| term;
  // so G_float <= G_exact + 44 u m |n| <= |n| (d + 44 u m), d the exact RSS distance (G_exact <=
  // |n| d for any n, <= 0 when they meet). The kernel's q = G_float / |n|_float has relative
  // error <= 3.1 u from the norm and the division, so d >= q (1 - 4 u) - 44 u m when q >= 0.
  // FMA contraction only removes roundings. The margins here, 64 u m and 4 u, cover the
  // remaining double rounding of this line. The RSS axes are orthonormal to ~1e-15, which the
  // caller's double slack (DistanceSlack) covers, as it does for FCL's rectDistance.
  constexpr double u = 0x1p-24;
  for (int k = 0; k < count; ++k) {
    const double lower = static_cast<double>(q[k]) * (1.0 - 4.0 * u) - 64.0 * u * static_cast<double>(m[k]);
    out[k] = lower > 0.0 ? lower : 0.0;
  }
}

}  // namespace adcc::internal
