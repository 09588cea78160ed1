// Circumscribed tessellations: every point of the true primitive's surface must lie inside
// (or on) every face plane of the convex polyhedron, with outward-facing triangles.
#include "adcc/geometry/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "test_util.h"

namespace adcc {
namespace {

struct Plane {
  Vec3 n;    // unit outward normal
  double d;  // n . x <= d inside
};

// Face planes of a convex mesh that contains the origin, checking that each triangle winds
// counter-clockwise seen from outside (normal pointing away from the centre).
std::vector<Plane> OutwardPlanes(const TriangleMesh& m) {
  std::vector<Plane> planes;
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3 cross = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    EXPECT_GT(cross.norm(), 0.0) << "degenerate triangle";
    const Vec3 n = cross.normalized();
    EXPECT_GT(n.dot(a), 0.0) << "triangle faces inwards";
    planes.push_back({n, n.dot(a)});
  }
  return planes;
}

// Samples `count` points of the true surface and checks each against every face plane.
void ExpectContains(const TriangleMesh& m, const std::function<Vec3(std::mt19937&)>& sample,
                    int count, double scale) {
  const std::vector<Plane> planes = OutwardPlanes(m);
  std::mt19937 rng(12345);
  const double tol = 1e-12 * scale;
  int violations = 0;
  double worst = 0.0;
  for (int i = 0; i < count; ++i) {
    const Vec3 p = sample(rng);
    for (const Plane& pl : planes) {
      const double excess = pl.n.dot(p) - pl.d;
      if (excess > tol) {
        ++violations;
        worst = std::max(worst, excess);
      }
    }
  }
  EXPECT_EQ(violations, 0) << "worst excess " << worst;
}

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 OnSphere(std::mt19937& rng, double r) {
  std::normal_distribution<double> g;
  Vec3 v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-9) v = Vec3(g(rng), g(rng), g(rng));
  return r * v.normalized();
}

TEST(ShapeBox, TwelveTrianglesExactAndOutward) {
  const Vec3 size(1.0, 0.6, 0.05);
  const TriangleMesh m = MakeBox(size);
  EXPECT_EQ(m.num_triangles(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  const auto [lo, hi] = m.Bounds();
  EXPECT_TRUE(lo.isApprox(-0.5 * size));
  EXPECT_TRUE(hi.isApprox(0.5 * size));
  // Points on the true surface (including corners and edges) are inside every face plane.
  const Vec3 h = 0.5 * size;
  ExpectContains(
      m,
      [&](std::mt19937& rng) {
        Vec3 p(Uniform(rng, -h.x(), h.x()), Uniform(rng, -h.y(), h.y()),
               Uniform(rng, -h.z(), h.z()));
        const int axis = static_cast<int>(rng() % 3);
        p[axis] = (rng() % 2) ? h[axis] : -h[axis];
        return p;
      },
      2000 * test::SampleScale(), 1.0);
  // Every face plane is at the half-extent: the box is exact, not inflated.
  for (const Plane& pl : OutwardPlanes(m))
    EXPECT_NEAR(pl.d, h.cwiseProduct(pl.n.cwiseAbs()).sum(), 1e-12);
}

TEST(ShapeBox, RejectsNonPositiveSize) {
  EXPECT_THROW(MakeBox(Vec3(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(MakeBox(Vec3(1, -1, 1)), std::invalid_argument);
}

class ShapeCylinder : public ::testing::TestWithParam<int> {};

TEST_P(ShapeCylinder, ContainsTrueCylinder) {
  const int segments = GetParam();
  const double r = 0.3, l = 1.7;
  const TriangleMesh m = MakeCylinder(r, l, segments);
  // Side quads (2 triangles each) plus a fan on each cap.
  EXPECT_EQ(m.num_triangles(), static_cast<size_t>(4 * segments));
  ExpectContains(
      m,
      [&](std::mt19937& rng) {
        const double a = Uniform(rng, 0.0, 2.0 * M_PI);
        const int part = static_cast<int>(rng() % 3);
        if (part == 0) return Vec3(r * std::cos(a), r * std::sin(a), Uniform(rng, -l / 2, l / 2));
        // Caps: the full disc, rim included.
        const double rho = part == 1 ? r : r * std::sqrt(Uniform(rng, 0.0, 1.0));
        return Vec3(rho * std::cos(a), rho * std::sin(a), (rng() % 2) ? l / 2 : -l / 2);
      },
      3000 * test::SampleScale(), 1.0);
  // Not inflated beyond the circumscribed polygon.
  const double R = r / std::cos(M_PI / segments);
  for (const Vec3& p : m.vertices) {
    EXPECT_LE(std::hypot(p.x(), p.y()), R * (1 + 1e-12));
    EXPECT_LE(std::abs(p.z()), l / 2 * (1 + 1e-12));
  }
}

INSTANTIATE_TEST_SUITE_P(ShapeSegments, ShapeCylinder,
                         ::testing::Values(3, 8, kCircleSegments, 61));

TEST(ShapeCylinderDefault, TriangleCount) { EXPECT_EQ(MakeCylinder(1, 1).num_triangles(), 96u); }

struct SphereParams {
  int segments, stacks;
};

class ShapeSphere : public ::testing::TestWithParam<SphereParams> {};

TEST_P(ShapeSphere, ContainsTrueSphere) {
  const auto [segments, stacks] = GetParam();
  const double r = 0.82;
  const TriangleMesh m = MakeSphere(r, segments, stacks);
  // Two polar fans plus (stacks - 2) bands of quads.
  EXPECT_EQ(m.num_triangles(), static_cast<size_t>(2 * segments + 2 * segments * (stacks - 2)));
  ExpectContains(
      m, [&](std::mt19937& rng) { return OnSphere(rng, r); }, 3000 * test::SampleScale(), 1.0);
  // The poles and the equator directions are on the surface too (worst cases for UV spheres).
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
    for (const Plane& pl : OutwardPlanes(m)) EXPECT_LE(pl.n.dot(r * d), pl.d + 1e-12);
  // Circumscribed but not wildly so: every face plane at least r from the centre, and every
  // vertex within r / (cos(pi / segments) cos(pi / (2 stacks))), the UV polyhedron whose
  // equatorial quads touch the sphere (1.7% for the default 24 x 12; 2.83 for the coarsest 3 x 2).
  for (const Plane& pl : OutwardPlanes(m)) EXPECT_GE(pl.d, r * (1 - 1e-12));
  const double bound = r / (std::cos(M_PI / segments) * std::cos(M_PI / (2 * stacks))) * (1 + 1e-6);
  for (const Vec3& v : m.vertices) EXPECT_LE(v.norm(), bound) << segments << " x " << stacks;
}

INSTANTIATE_TEST_SUITE_P(ShapeResolutions, ShapeSphere,
                         ::testing::Values(SphereParams{kCircleSegments, kSphereStacks},
                                           SphereParams{3, 2}, SphereParams{6, 3},
                                           SphereParams{17, 9}));

TEST(ShapeSphereDefault, TriangleCount) { EXPECT_EQ(MakeSphere(1).num_triangles(), 528u); }

TEST(ShapeSphereDefault, RejectsBadArguments) {
  EXPECT_THROW(MakeSphere(0.0), std::invalid_argument);
  EXPECT_THROW(MakeSphere(1.0, 2, 5), std::invalid_argument);
  EXPECT_THROW(MakeCylinder(1.0, 1.0, 2), std::invalid_argument);
  EXPECT_THROW(MakeCylinder(std::nan(""), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace adcc
