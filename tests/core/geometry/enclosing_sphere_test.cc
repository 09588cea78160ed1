#include "adcc/geometry/enclosing_sphere.h"

#include <gtest/gtest.h>

#include <random>

namespace adcc {
namespace {

TEST(EnclosingSphere, ContainsAllPointsAndIsTight) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec3> pts;
    const int n = 4 + trial * 20;
    for (int i = 0; i < n; ++i) pts.emplace_back(g(rng), 0.3 * g(rng), 2.0 * g(rng));
    const Sphere s = MinimumEnclosingSphere(pts);
    double farthest_pair = 0;
    for (const Vec3& p : pts) {
      EXPECT_LE((p - s.center).norm(), s.radius);
      for (const Vec3& q : pts) farthest_pair = std::max(farthest_pair, (p - q).norm());
    }
    // Any enclosing sphere has radius >= half the diameter; the minimum one is at most
    // diameter / sqrt(3) * ... (Jung's theorem in 3D: r <= d * sqrt(3/8)).
    EXPECT_GE(s.radius, 0.5 * farthest_pair * (1 - 1e-9));
    EXPECT_LE(s.radius, farthest_pair * std::sqrt(3.0 / 8.0) * (1 + 1e-9));
  }
}

TEST(EnclosingSphere, KnownAnswers) {
  // Points on a sphere of radius 2 around (1, 2, 3): that sphere.
  std::vector<Vec3> pts;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 500; ++i) pts.push_back(Vec3(1, 2, 3) + 2.0 * Vec3(g(rng), g(rng), g(rng)).normalized());
  const Sphere s = MinimumEnclosingSphere(pts);
  EXPECT_NEAR(s.radius, 2.0, 0.02);
  EXPECT_LT((s.center - Vec3(1, 2, 3)).norm(), 0.02);
  // Degenerate inputs: one point, collinear points, coplanar square.
  EXPECT_NEAR(MinimumEnclosingSphere(std::vector<Vec3>{Vec3(1, 1, 1)}).radius, 0.0, 1e-12);
  const Sphere line = MinimumEnclosingSphere(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(4, 0, 0)});
  EXPECT_NEAR(line.radius, 2.0, 1e-9);
  const Sphere square =
      MinimumEnclosingSphere(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)});
  EXPECT_NEAR(square.radius, std::sqrt(0.5), 1e-9);
}

}  // namespace
}  // namespace adcc
