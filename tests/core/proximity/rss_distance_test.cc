// GREEDY-DIST's BV primitives against FCL's RSS distance (issue 9): the exact RSS distance
// agrees with fcl::distance, and the cheap lower bounds (enclosing spheres, separating axes)
// never exceed it by more than rounding, on random, touching, overlapping, parallel and
// degenerate (zero-length sides, zero radius) RSS pairs.
#include <fcl/math/bv/RSS.h>
#include <gtest/gtest.h>

#include <random>

#include "adcc/proximity/detail/pair_view.h"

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
// FCL's distance is ~0).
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
  if (kind == 4) {
    // Slide b towards a along the line between the centres until the RSSs just touch.
    const Vec3 dir = (PairView::RectCentre(c.n1) - (c.X_AB * PairView::RectCentre(c.n2))).normalized();
    for (int it = 0; it < 60; ++it) {
      const double d = PairView(c.X_AB, 0.0).BvDistance(c.n1, c.n2);
      if (d <= 1e-12) break;
      c.X_AB.translation() += dir * d;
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

}  // namespace
}  // namespace adcc
