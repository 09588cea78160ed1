// The lane kernel of RssLowerBounds (adcc/proximity/detail/rss_lower_bound.h), written once
// over a lane type V and included by each instruction set's source file inside an anonymous
// namespace, so that no inline function is shared between translation units built for
// different instruction sets. V provides + - * and Splat, Load, Store, Min, Max, Abs,
// Rsqrt (1 / sqrt within 1.5 * 2^-12 relative, the bound Intel and AMD document for rsqrtps),
// SelectGt(a, b, x, y) = (a > b ? x : y).
//
// Per lane it computes, in rectangle 1's frame (FCL's convention: rectangle 1 is
// [0, a0] x [0, a1] x {0}, rectangle 2 is T + R [0, b0] x [0, b1] x {0}):
//   q = max over directions n of G(n) / |n|, G(n) = n.T + min(0, (n.R0) b0) + min(0, (n.R1) b1)
//       - max(0, n_x a0) - max(0, n_y a1) - r |n|     (r = r1 + r2)
//   m = |o1|_1 + |o2|_1 + |p|_1 + a0 + a1 + b0 + b1 + r, the magnitude the rounding bound uses.

// Alternating projections between the rectangles (each a clamp in the rectangle's own
// coordinates) before the direction is taken: measured on the BV pairs of real checks, 3
// rounds bring the bound within a few percent of the exact distance on nearly all pairs.
constexpr int kProjectionRounds = 3;

inline void RssKernel(const RssPlacement& P, const RssLanes& L, int base, float* out_q, float* out_m) {
  auto f = [&](int field) { return Load(&L.v[field][base]); };
  const V zero = Splat(0.0f);
  V A1[9], A2[9];
  for (int k = 0; k < 9; ++k) {
    A1[k] = f(RssLanes::kA1 + k);
    A2[k] = f(RssLanes::kA2 + k);
  }
  const V o1x = f(RssLanes::kO1), o1y = f(RssLanes::kO1 + 1), o1z = f(RssLanes::kO1 + 2);
  const V o2x = f(RssLanes::kO2), o2y = f(RssLanes::kO2 + 1), o2z = f(RssLanes::kO2 + 2);
  const V a0 = f(RssLanes::kL1), a1 = f(RssLanes::kL1 + 1);
  const V b0 = f(RssLanes::kL2), b1 = f(RssLanes::kL2 + 1);
  const V r = f(RssLanes::kR);
  V M[9];
  for (int k = 0; k < 9; ++k) M[k] = Splat(P.M[k]);

  // W = M o2 + p - o1 (object a's frame), T = A1^T W.
  V W[3];
  for (int i = 0; i < 3; ++i)
    W[i] = M[3 * i] * o2x + M[3 * i + 1] * o2y + M[3 * i + 2] * o2z + Splat(P.p[i]) - (i == 0 ? o1x : i == 1 ? o1y : o1z);
  V T[3];
  for (int j = 0; j < 3; ++j) T[j] = A1[j] * W[0] + A1[3 + j] * W[1] + A1[6 + j] * W[2];
  // R = A1^T (M A2): columns 0 and 1 span rectangle 2, column 2 is its normal.
  V R[3][3];  // R[k] is column k
  for (int k = 0; k < 3; ++k) {
    V N[3];
    for (int i = 0; i < 3; ++i) N[i] = M[3 * i] * A2[k] + M[3 * i + 1] * A2[3 + k] + M[3 * i + 2] * A2[6 + k];
    for (int l = 0; l < 3; ++l) R[k][l] = A1[l] * N[0] + A1[3 + l] * N[1] + A1[6 + l] * N[2];
  }

  // The direction: closest points by alternating projections, from rectangle 2's centre.
  auto clamp = [&](V x, V hi) { return Min(Max(x, zero), hi); };
  V t0 = Splat(0.5f) * b0, t1 = Splat(0.5f) * b1;
  V qx = T[0] + t0 * R[0][0] + t1 * R[1][0];
  V qy = T[1] + t0 * R[0][1] + t1 * R[1][1];
  V qz = T[2] + t0 * R[0][2] + t1 * R[1][2];
  V s0 = clamp(qx, a0), s1 = clamp(qy, a1);
  for (int round = 0; round < kProjectionRounds; ++round) {
    const V dx = s0 - T[0], dy = s1 - T[1], dz = zero - T[2];
    t0 = clamp(R[0][0] * dx + R[0][1] * dy + R[0][2] * dz, b0);
    t1 = clamp(R[1][0] * dx + R[1][1] * dy + R[1][2] * dz, b1);
    qx = T[0] + t0 * R[0][0] + t1 * R[1][0];
    qy = T[1] + t0 * R[0][1] + t1 * R[1][1];
    qz = T[2] + t0 * R[0][2] + t1 * R[1][2];
    s0 = clamp(qx, a0);
    s1 = clamp(qy, a1);
  }

  // max(G(n), G(-n)) for a direction n (both share the dot products); G(n) alone for the
  // closest points' direction.
  auto gap = [&](V nx, V ny, V nz, V len, bool both) {
    const V nR0 = nx * R[0][0] + ny * R[0][1] + nz * R[0][2];
    const V nR1 = nx * R[1][0] + ny * R[1][1] + nz * R[1][2];
    const V nT = nx * T[0] + ny * T[1] + nz * T[2];
    const V rl = r * len;
    V g = nT + Min(nR0 * b0, zero) + Min(nR1 * b1, zero) - Max(nx * a0, zero) - Max(ny * a1, zero) - rl;
    if (both) g = Max(g, zero - nT - Max(nR0 * b0, zero) - Max(nR1 * b1, zero) + Min(nx * a0, zero) + Min(ny * a1, zero) - rl);
    return g;
  };
  // G(n) / |n| from below without a division or a square root: rsqrt(|n|^2) is within
  // e0 = 1.5 * 2^-12 of 1 / |n| (the AVX/SSE rsqrt's documented accuracy); one Newton step
  // y (3 - x y^2) / 2 leaves a relative error of 1.5 e0^2 < 3.4 u, plus < 6 u from its roundings
  // and those of |n|^2. Scaled down by 2^-19 (32 u) it is below 1 / |n|, and |n|^2 y scaled up
  // by 2^-19 is above |n| (the radii's term). Directions too short to divide by give -inf.
  const V tiny = Splat(1e-30f), none = Splat(-3.0e38f), half = Splat(0.5f), three = Splat(3.0f);
  const V shrink = Splat(1.0f - 0x1p-19f), grow = Splat(1.0f + 0x1p-19f);
  auto over_len = [&](V nx, V ny, V nz, bool both) {
    const V len2 = nx * nx + ny * ny + nz * nz;
    const V y0 = Rsqrt(len2);
    const V y = half * y0 * (three - len2 * y0 * y0);
    return SelectGt(len2, tiny, gap(nx, ny, nz, len2 * y * grow, both) * (y * shrink), none);
  };
  V q = over_len(qx - s0, qy - s1, qz, false);
  // Both normals (face against vertex or face): rectangle 1's is exactly unit; rectangle 2's
  // is within 28 u of unit (the rounding of R), so dividing by it is scaling by 1 - 2^-19 (32 u).
  q = Max(q, gap(zero, zero, Splat(1.0f), Splat(1.0f), true));
  q = Max(q, gap(R[2][0], R[2][1], R[2][2], Splat(1.0f + 0x1p-19f), true) * Splat(1.0f - 0x1p-19f));
  // The four edge-edge directions, where alternating projections converge slowly
  // (rectangles crossing at a shallow angle).
  for (int k = 0; k < 2; ++k) {
    q = Max(q, over_len(zero, zero - R[k][2], R[k][1], true));  // e_x x R_k
    q = Max(q, over_len(R[k][2], zero, zero - R[k][0], true));  // e_y x R_k
  }
  Store(out_q + base, q);

  const V p1 = Splat(__builtin_fabsf(P.p[0]) + __builtin_fabsf(P.p[1]) + __builtin_fabsf(P.p[2]));
  const V m = Abs(o1x) + Abs(o1y) + Abs(o1z) + Abs(o2x) + Abs(o2y) + Abs(o2z) + p1 + a0 + a1 + b0 + b1 + r;
  Store(out_m + base, m);
}
