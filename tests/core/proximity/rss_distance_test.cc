// GREEDY-DIST's BV primitives against FCL's RSS distance (issue 9): the exact RSS distance
// agrees with fcl::distance, and the cheap lower bounds (enclosing spheres, separating axes)
// never exceed it by more than rounding, on random, touching, overlapping, parallel and
// degenerate (zero-length sides, zero radius) RSS pairs.
#include <fcl/math/bv/RSS.h>
#include <gtest/gtest.h>

#include <random>

#include "adcc/proximity/detail/pair_view.h"
#include "test_util.h"

namespace adcc {
namespace {

using internal::PairView;

struct Case {
  flat::RssNode n1, n2;
  Pose X_AB;
};

Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

flat::RssNode MakeNode(const Mat3& axes, const Vec3& origin, double l0, double l1, double r) {
  flat::RssNode n{};
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(n.axis) = axes;
  for (int k = 0; k < 3; ++k) n.origin[k] = origin[k];
  n.l[0] = l0;
  n.l[1] = l1;
  n.r = r;
  n.size = std::sqrt(l0 * l0 + l1 * l1) + 2 * r;  // FCL's RSS::size()
  return n;
}

fcl::RSSd ToFcl(const flat::RssNode& n) {
  fcl::RSSd b;
  b.axis = internal::Axes(n.axis);
  b.To = AsVec3(n.origin);
  b.l[0] = n.l[0];
  b.l[1] = n.l[1];
  b.r = n.r;
  return b;
}

// kind 0: random; 1: parallel rectangles offset along their normal; 2: zero-length sides
// (points and segments); 3: overlapping (origins close together); 4: touching (b moved until
// FCL's distance is ~0); 5: near (touching, then apart by 0.1-10 % of the larger size).
Case MakeCase(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  auto side = [&] { return kind == 2 && u(rng) < 0.5 ? 0.0 : u(rng); };
  auto radius = [&] { return u(rng) < 0.3 ? 0.0 : 0.2 * u(rng); };
  Case c;
  const Mat3 A1 = RandomRotation(rng);
  c.n1 = MakeNode(A1, Vec3(s(rng), s(rng), s(rng)), side(), side(), radius());
  const Mat3 A2 = kind == 1 ? Mat3::Identity() : RandomRotation(rng);
  c.n2 = MakeNode(A2, Vec3(s(rng), s(rng), s(rng)), side(), side(), radius());
  c.X_AB = Pose::Identity();
  if (kind == 1) {
    // Both rectangles in planes normal to A1's third axis, 0 to 2 apart.
    c.X_AB.linear() = A1;
    c.X_AB.translation() = A1.col(2) * (2.0 * u(rng)) + AsVec3(c.n1.origin) - A1 * AsVec3(c.n2.origin) +
                           A1.col(0) * s(rng) + A1.col(1) * s(rng);
  } else {
    c.X_AB.linear() = RandomRotation(rng);
    c.X_AB.translation() = Vec3(s(rng), s(rng), s(rng)) * (kind == 3 ? 0.1 : 3.0);
  }
  if (kind == 4 || kind == 5) {
    // Slide b towards a along the line between the centres until the RSSs just touch.
    const Vec3 dir = (PairView::RectCentre(c.n1) - (c.X_AB * PairView::RectCentre(c.n2))).normalized();
    for (int it = 0; it < 60; ++it) {
      const double d = PairView(c.X_AB, 0.0).BvDistance(c.n1, c.n2);
      if (d <= 1e-12) break;
      c.X_AB.translation() += dir * d;
    }
    if (kind == 5) {  // then apart again by 0.1 % to 10 % of their size, where checks work
      const double size = std::max(c.n1.size, c.n2.size);
      c.X_AB.translation() -= dir * (size * std::pow(10.0, -3.0 + 2.0 * u(rng)));
    }
  }
  return c;
}

TEST(RssDistance, LowerBoundsNeverExceedFclDistance) {
  std::mt19937 rng(9);
  double axes_ratio = 0, sphere_ratio = 0;
  int separated = 0;
  for (int k = 0; k < 200000; ++k) {
    const int kind = k % 5;
    const Case c = MakeCase(rng, kind);
    const double scale = c.X_AB.translation().norm() + AsVec3(c.n1.origin).norm() + AsVec3(c.n2.origin).norm() +
                         c.n1.size + c.n2.size;
    const double slack = DistanceSlack(scale);
    const PairView v(c.X_AB, slack);
    const double truth = fcl::distance(c.X_AB.linear(), c.X_AB.translation(), ToFcl(c.n1), ToFcl(c.n2));
    const double exact = v.BvDistance(c.n1, c.n2);
    const double sphere = v.SphereLower(c.n1, c.n2);
    const double axes = PairView::AxesLower(c.n1, c.n2, v.Relate(c.n1, c.n2));
    const std::string where = "case " + std::to_string(k) + " kind " + std::to_string(kind);
    // Same algorithm on the same numbers up to the order of operations.
    ASSERT_NEAR(exact, truth, 1e-12 * (1 + scale)) << where;
    // The bounds may exceed the truth by rounding only, which the slack (subtracted from
    // every returned bound: PairView::Lower) covers: bound - slack <= truth.
    ASSERT_LE(v.Lower(sphere), truth) << where;
    ASSERT_LE(v.Lower(axes), truth) << where;
    ASSERT_LE(v.Lower(exact), truth) << where;
    if (truth > 1e-9) {
      ++separated;
      sphere_ratio += std::max(0.0, sphere) / truth;
      axes_ratio += std::max(0.0, axes) / truth;
    }
    if (kind == 1 && truth > 1e-9) {
      // Parallel rectangles apart along their normal, overlapping in projection: the normal is
      // a separating axis at exactly the distance, so the axes bound is tight there.
      const Vec3 T = v.Relate(c.n1, c.n2).T;
      if (T.x() >= 0 && T.y() >= 0 && T.x() <= c.n1.l[0] && T.y() <= c.n1.l[1]) {
        ASSERT_NEAR(axes, truth, 1e-9) << where;
      }
    }
  }
  ASSERT_GT(separated, 100000);
  // Reported, not asserted: how close the cheap bounds get on average.
  std::printf("mean bound / distance over %d separated pairs: spheres %.3f, separating axes %.3f\n", separated,
              sphere_ratio / separated, axes_ratio / separated);
}

// An independent rectangle-rectangle distance in long double, for the single-precision bound's
// test: the smallest distance between an edge of one rectangle and the other rectangle (a
// closest pair can always be slid onto an edge of one of them). FCL's rectDistance is not the
// reference there: on some nearly touching pairs it returns 0 where the rectangles are apart
// (kind 4 below: 0 against 2.05e-4, confirmed by minimising over the rectangles), which is
// conservative but would fail a correct bound.
using LVec = Eigen::Matrix<long double, 3, 1>;
long double PointSegment(const LVec& p, const LVec& a, const LVec& d) {
  const long double dd = d.squaredNorm();
  const long double t = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0L, 1.0L) : 0.0L;
  return (a + t * d - p).norm();
}
long double SegmentSegment(const LVec& p, const LVec& u, const LVec& q, const LVec& v) {
  long double best = std::min({PointSegment(p, q, v), PointSegment(p + u, q, v), PointSegment(q, p, u),
                               PointSegment(q + v, p, u)});
  const LVec w = p - q;
  const long double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
  const long double den = a * c - b * b;
  if (den > 1e-24L * a * c) {
    const long double s = (b * e - c * d) / den, t = (a * e - b * d) / den;
    if (s >= 0 && s <= 1 && t >= 0 && t <= 1) best = std::min(best, (w + s * u - t * v).norm());
  }
  return best;
}
// Segment a + [0,1] d against the rectangle [0,l0] x [0,l1] x {0}.
long double SegmentRect(const LVec& a, const LVec& d, long double l0, long double l1) {
  auto inside = [&](const LVec& x) { return x.x() >= 0 && x.x() <= l0 && x.y() >= 0 && x.y() <= l1; };
  const LVec b = a + d;
  if ((a.z() <= 0 && b.z() >= 0) || (a.z() >= 0 && b.z() <= 0)) {
    const long double t = d.z() != 0 ? -a.z() / d.z() : 0.0L;
    if (inside(a + t * d)) return 0.0L;
  }
  auto to_rect = [&](const LVec& x) {
    return LVec(x.x() - std::clamp(x.x(), 0.0L, l0), x.y() - std::clamp(x.y(), 0.0L, l1), x.z()).norm();
  };
  long double best = std::min(to_rect(a), to_rect(b));
  const LVec c[4] = {LVec(0, 0, 0), LVec(l0, 0, 0), LVec(l0, l1, 0), LVec(0, l1, 0)};
  for (int k = 0; k < 4; ++k) best = std::min(best, SegmentSegment(a, d, c[k], c[(k + 1) % 4] - c[k]));
  return best;
}
long double ReferenceRssDistance(const flat::RssNode& n1, const flat::RssNode& n2, const Pose& X_AB) {
  const PairView::Relative x = PairView(X_AB, 0.0).Relate(n1, n2);
  const Eigen::Matrix<long double, 3, 3> R = x.R.cast<long double>();
  const LVec T = x.T.cast<long double>();
  const long double a0 = n1.l[0], a1 = n1.l[1], b0 = n2.l[0], b1 = n2.l[1];
  long double best = std::numeric_limits<long double>::infinity();
  // Rectangle 2's edges in frame 1, and rectangle 1's edges in frame 2.
  const LVec c2[4] = {T, T + b0 * R.col(0), T + b0 * R.col(0) + b1 * R.col(1), T + b1 * R.col(1)};
  for (int k = 0; k < 4; ++k) best = std::min(best, SegmentRect(c2[k], c2[(k + 1) % 4] - c2[k], a0, a1));
  const Eigen::Matrix<long double, 3, 3> Rt = R.transpose();
  const LVec c1[4] = {LVec(0, 0, 0), LVec(a0, 0, 0), LVec(a0, a1, 0), LVec(0, a1, 0)};
  for (int k = 0; k < 4; ++k) {
    const LVec p = Rt * (c1[k] - T), q = Rt * (c1[(k + 1) % 4] - T);
    best = std::min(best, SegmentRect(p, q - p, b0, b1));
  }
  return std::max(0.0L, best - static_cast<long double>(n1.r) - static_cast<long double>(n2.r));
}

// The single-precision bound (issue 32) on `count` pairs of MakeCase kinds, against FCL's double
// distance: never above it (the bound is returned as is, no slack subtracted, so the assertion
// is the claim of rss_lower_bound.h itself), and how close it gets.
struct FloatBoundTally {
  uint64_t pairs = 0, separated = 0, within_1pct = 0;
  double ratio_sum = 0, worst_ratio = 1;
  uint64_t kind_n[6] = {}, kind_1pct[6] = {}, fcl_below = 0;
  double kind_sum[6] = {};
};
void CheckFloatBound(std::mt19937& rng, uint64_t count, FloatBoundTally& tally) {
  constexpr int kLanes = internal::RssLanes::kMax;
  std::vector<Case> cases(kLanes);
  std::vector<std::pair<int32_t, int32_t>> ij(kLanes);
  for (uint64_t k = 0; k < count; ++k) {
    const int kind = static_cast<int>(k % 6);
    const Case c = MakeCase(rng, kind);
    // Eight pairs sharing the placement, as BvLowerBounds sees them: the case's nodes and
    // seven of its perturbations (the same placement, other rectangles).
    std::vector<flat::RssNode> a(kLanes, c.n1), b(kLanes, c.n2);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    for (int l = 1; l < kLanes; ++l) {
      for (int e = 0; e < 3; ++e) b[l].origin[e] += jitter(rng);
      a[l].l[0] = std::max(0.0, a[l].l[0] + jitter(rng));
      b[l].r = std::max(0.0, b[l].r + jitter(rng));
    }
    for (int l = 0; l < kLanes; ++l) ij[l] = {l, l};
    PairView v(c.X_AB, 0.0);
    v.na = a;
    v.nb = b;
    const int n = 1 + static_cast<int>(k % kLanes);
    double out[kLanes];
    v.BvLowerBounds(ij.data(), n, out);
    for (int l = 0; l < n; ++l) {
      const double fcl_d = fcl::distance(c.X_AB.linear(), c.X_AB.translation(), ToFcl(a[l]), ToFcl(b[l]));
      const double truth = static_cast<double>(ReferenceRssDistance(a[l], b[l], c.X_AB));
      ++tally.pairs;
      ASSERT_GE(out[l], 0.0);
      ASSERT_LE(out[l], truth) << "case " << k << " lane " << l << " kind " << kind << ": float bound " << out[l]
                               << " above the distance " << truth;
      // Against FCL too, wherever it agrees with the reference (it is below it on a few
      // nearly touching pairs, counted).
      if (std::abs(fcl_d - truth) <= 1e-9 * (1 + truth)) {
        ASSERT_LE(out[l], fcl_d) << "case " << k << " lane " << l;
      } else {
        ASSERT_LT(fcl_d, truth) << "case " << k << " lane " << l << ": FCL above the reference";
        ++tally.fcl_below;
      }
      if (truth > 1e-6) {
        ++tally.separated;
        const double ratio = out[l] / truth;
        tally.ratio_sum += ratio;
        tally.worst_ratio = std::min(tally.worst_ratio, ratio);
        tally.within_1pct += ratio >= 0.99;
        ++tally.kind_n[kind];
        tally.kind_1pct[kind] += ratio >= 0.99;
        tally.kind_sum[kind] += ratio;
      }
    }
  }
}

// 180,000 pairs per kernel in CI; ADCC_LONG_SAMPLES=56 makes it the 10^7 of issue 32. Every
// kernel this CPU has: the lanes of the wider ones are also compared with the scalar one.
TEST(RssDistance, FloatBoundNeverExceedsFclDistance) {
  const std::string chosen = internal::RssKernelName();
  for (const char* kernel : {"avx2", "sse2", "scalar"}) {
    if (!internal::SelectRssKernel(kernel)) continue;
    std::mt19937 rng(32);
    FloatBoundTally t;
    CheckFloatBound(rng, 40000 * static_cast<uint64_t>(test::SampleScale()), t);
    ASSERT_GT(t.separated, t.pairs / 2);
    std::printf("float bound (%s kernel): %llu pairs, mean bound / distance %.4f over %llu separated, %.1f %% within "
                "1 %%, worst %.3f; FCL below the reference on %llu\n",
                kernel, static_cast<unsigned long long>(t.pairs), t.ratio_sum / t.separated,
                static_cast<unsigned long long>(t.separated), 100.0 * t.within_1pct / t.separated, t.worst_ratio,
                static_cast<unsigned long long>(t.fcl_below));
    for (int kind = 0; kind < 6; ++kind)
      if (t.kind_n[kind] > 0)
        std::printf("  kind %d: mean %.4f, %.1f %% within 1 %%\n", kind, t.kind_sum[kind] / t.kind_n[kind],
                    100.0 * t.kind_1pct[kind] / t.kind_n[kind]);
  }
  ASSERT_TRUE(internal::SelectRssKernel(chosen.c_str()));
}

// Objects placed far beyond single precision's comfortable range take the double distance:
// the same values as BvDistance, pair by pair, never an overflowed float.
TEST(RssDistance, HugeCoordinatesTakeTheDoubleDistance) {
  std::mt19937 rng(15);
  for (int k = 0; k < 200; ++k) {
    Case c = MakeCase(rng, k % 6);
    c.X_AB.translation() += Vec3(3e15, -2e15, 1e15);
    std::vector<flat::RssNode> a(4, c.n1), b(4, c.n2);
    PairView v(c.X_AB, 0.0);
    v.na = a;
    v.nb = b;
    std::pair<int32_t, int32_t> ij[4] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
    double out[4];
    // The scene constructor decides from the roots; here the bare one from the placement.
    v.BvBounds(ij, 4, out);
    for (int l = 0; l < 4; ++l) ASSERT_EQ(out[l], v.BvDistance(a[l], b[l])) << "case " << k;
  }
}

// The wide kernels compute what the scalar one does, lane by lane, up to FMA contraction.
TEST(RssDistance, FloatKernelsAgreeLaneByLane) {
  const std::string chosen = internal::RssKernelName();
  std::mt19937 rng(7);
  for (int k = 0; k < 2000; ++k) {
    const Case c = MakeCase(rng, k % 6);
    std::vector<flat::RssNode> a(8, c.n1), b(8, c.n2);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    for (int l = 1; l < 8; ++l)
      for (int e = 0; e < 3; ++e) b[l].origin[e] += jitter(rng);
    PairView v(c.X_AB, 0.0);
    v.na = a;
    v.nb = b;
    std::pair<int32_t, int32_t> ij[8];
    for (int l = 0; l < 8; ++l) ij[l] = {l, l};
    double ref[8], out[8];
    ASSERT_TRUE(internal::SelectRssKernel("scalar"));
    v.BvLowerBounds(ij, 8, ref);
    for (const char* kernel : {"avx2", "sse2"}) {
      if (!internal::SelectRssKernel(kernel)) continue;
      v.BvLowerBounds(ij, 8, out);
      for (int l = 0; l < 8; ++l) ASSERT_NEAR(out[l], ref[l], 1e-5 * (1 + ref[l])) << kernel << " case " << k << " lane " << l;
    }
  }
  ASSERT_TRUE(internal::SelectRssKernel(chosen.c_str()));
}

}  // namespace
}  // namespace adcc
