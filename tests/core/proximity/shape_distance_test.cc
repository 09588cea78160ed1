// Exact primitive obstacles (issue 32 item 2): the triangle-shape and shape-shape lower bounds
// of shape_distance.h never exceed the true distance and are tight where GJK converges; the
// hierarchies built over shapes contain them; a compiled cylinder is the cylinder, not its
// circumscribed prism.
//
// The references are this file's own: the exact distance of a triangle lying in a plane tangent
// to the shape at a known point (the gap, by construction), and the exact point-to-shape
// distance minimised over a fine grid of the triangle (an upper bound on the true distance
// within the grid's spacing).
#include <gtest/gtest.h>

#include <random>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/detail/flat_access.h"
#include "adcc/proximity/detail/shape_distance.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

using internal::ShapeShapeLowerBound;
using internal::TriangleShapeLowerBound;

flat::ShapeRecord Record(ShapeKind kind, const Vec3& half, double radius, double half_length) {
  flat::ShapeRecord s{};
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.axis) = Mat3::Identity();
  for (int k = 0; k < 3; ++k) s.half[k] = half[k];
  s.radius = radius;
  s.half_length = half_length;
  s.kind = static_cast<int32_t>(kind);
  return s;
}

flat::ShapeRecord RandomShape(ShapeKind kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.01, 0.5);
  switch (kind) {
    case ShapeKind::kBox: return Record(kind, Vec3(size(rng), size(rng), size(rng)), 0.0, 0.0);
    case ShapeKind::kSphere: {
      const double r = size(rng);
      return Record(kind, Vec3::Constant(r), r, 0.0);
    }
    case ShapeKind::kCylinder: {
      const double r = size(rng), h = size(rng);
      return Record(kind, Vec3(r, r, h), r, h);
    }
    case ShapeKind::kCapsule: {
      const double r = size(rng), h = size(rng);
      return Record(kind, Vec3(r, r, h + r), r, h);
    }
  }
  return {};
}

// Exact distance from point p (shape frame) to the solid shape.
double PointDistance(const flat::ShapeRecord& s, const Vec3& p) {
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: return (p.cwiseAbs() - AsVec3(s.half)).cwiseMax(0.0).norm();
    case ShapeKind::kSphere: return std::max(p.norm() - s.radius, 0.0);
    case ShapeKind::kCylinder: {
      const double dr = std::max(std::hypot(p.x(), p.y()) - s.radius, 0.0);
      const double dz = std::max(std::abs(p.z()) - s.half_length, 0.0);
      return std::hypot(dr, dz);
    }
    case ShapeKind::kCapsule: {
      const Vec3 c(0, 0, std::clamp(p.z(), -s.half_length, s.half_length));
      return std::max((p - c).norm() - s.radius, 0.0);
    }
  }
  return 0.0;
}

// A point on the shape's surface and an outward normal there (faces, edges, vertices, caps,
// rims and sides, chosen at random).
std::pair<Vec3, Vec3> SurfacePoint(const flat::ShapeRecord& s, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  const int feature = std::uniform_int_distribution<int>(0, 2)(rng);
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: {
      // feature 0: a face; 1: an edge; 2: a vertex. Normals inside the normal cone.
      Vec3 p, n = Vec3::Zero();
      const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
      for (int k = 0; k < 3; ++k) {
        const bool on = k == axis || (feature >= 1 && k == (axis + 1) % 3) || feature == 2;
        const double sign = u(rng) < 0 ? -1.0 : 1.0;
        p[k] = on ? sign * s.half[k] : u(rng) * s.half[k];
        if (on) n[k] = sign * (0.05 + std::abs(u(rng)));
      }
      return {p, n.normalized()};
    }
    case ShapeKind::kSphere: {
      const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
      return {s.radius * n, n};
    }
    case ShapeKind::kCylinder: {
      const double a = M_PI * u(rng), sign = u(rng) < 0 ? -1.0 : 1.0;
      const Vec3 radial(std::cos(a), std::sin(a), 0.0);
      if (feature == 0) return {s.radius * radial + Vec3(0, 0, u(rng) * s.half_length), radial};  // side
      if (feature == 1) {  // cap
        const double rho = s.radius * std::sqrt(std::abs(u(rng)));
        return {rho * radial + Vec3(0, 0, sign * s.half_length), Vec3(0, 0, sign)};
      }
      const double phi = 0.5 * M_PI * std::abs(u(rng));  // rim: between the side's and the cap's normal
      return {s.radius * radial + Vec3(0, 0, sign * s.half_length),
              (std::cos(phi) * radial + Vec3(0, 0, sign * std::sin(phi))).normalized()};
    }
    case ShapeKind::kCapsule: {
      const double a = M_PI * u(rng);
      const Vec3 radial(std::cos(a), std::sin(a), 0.0);
      if (feature == 0) return {s.radius * radial + Vec3(0, 0, u(rng) * s.half_length), radial};
      Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
      const double sign = n.z() < 0 ? -1.0 : 1.0;
      return {Vec3(0, 0, sign * s.half_length) + s.radius * n, n};
    }
  }
  return {};
}

// A triangle in the plane through c orthogonal to n, containing c (its vertices around it).
std::array<Vec3, 3> TriangleAround(const Vec3& c, const Vec3& n, std::mt19937& rng) {
  std::uniform_real_distribution<double> len(0.001, 0.6), jitter(-0.4, 0.4);  // gaps < pi: c inside
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const double a0 = M_PI * jitter(rng);
  std::array<Vec3, 3> t;
  for (int k = 0; k < 3; ++k) {
    const double a = a0 + 2.0 * M_PI * k / 3.0 + jitter(rng);
    t[k] = c + len(rng) * (std::cos(a) * e1 + std::sin(a) * e2);
  }
  return t;
}

constexpr ShapeKind kKinds[] = {ShapeKind::kBox, ShapeKind::kSphere, ShapeKind::kCylinder, ShapeKind::kCapsule};

// A triangle in a plane tangent to the shape, `gap` outside it, has distance exactly max(gap, 0):
// the bound must not exceed it (beyond rounding), and where GJK converges it equals it.
TEST(ShapeDistance, TangentTrianglesAreBoundedByTheirGap) {
  std::mt19937 rng(7);
  const int n = 4000 * test::SampleScale();
  const double gaps[] = {-1e-3, 0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.05, 0.3};
  for (ShapeKind kind : kKinds) {
    int tight = 0, measured = 0;
    for (int i = 0; i < n; ++i) {
      const flat::ShapeRecord s = RandomShape(kind, rng);
      const auto [p, normal] = SurfacePoint(s, rng);
      const double gap = gaps[i % std::size(gaps)];
      // A penetrating plane (gap < 0) cuts the shape: the triangle overlaps it (distance 0).
      const auto tri = TriangleAround(p + gap * normal, normal, rng);
      const double b = TriangleShapeLowerBound(tri, s);
      ASSERT_LE(b, std::max(gap, 0.0) + 1e-13) << ShapeKindName(kind) << " case " << i << " gap " << gap;
      ASSERT_GE(b, 0.0);
      if (gap >= 1e-3) {
        ++measured;
        if (b >= gap - 1e-6) ++tight;
      }
    }
    std::cout << "[ tight ] " << ShapeKindName(kind) << ": " << tight << " of " << measured
              << " tangent triangles at gaps >= 1e-3 bounded to within 1e-6\n";
    EXPECT_GE(tight, 0.98 * measured) << ShapeKindName(kind);
  }
}

// Random triangles near the shape: the bound never exceeds the exact point distance at any grid
// point of the triangle (each an upper bound on the triangle's distance), and is within the
// grid's spacing of their minimum almost always (collision is exact where GJK converges).
TEST(ShapeDistance, RandomTrianglesNeverAboveAnyPointOfThem) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 600 * test::SampleScale();
  constexpr int kGrid = 40;
  for (ShapeKind kind : kKinds) {
    int close = 0;
    for (int i = 0; i < n; ++i) {
      const flat::ShapeRecord s = RandomShape(kind, rng);
      const Vec3 reach = AsVec3(s.half) + Vec3::Constant(0.2);
      std::array<Vec3, 3> tri;
      const Vec3 c = reach.cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      for (Vec3& v : tri) v = c + 0.3 * Vec3(u(rng), u(rng), u(rng));
      const double b = TriangleShapeLowerBound(tri, s);
      double sampled = std::numeric_limits<double>::infinity();
      for (int a = 0; a <= kGrid; ++a)
        for (int k = 0; a + k <= kGrid; ++k) {
          const double wa = double(a) / kGrid, wk = double(k) / kGrid;
          sampled = std::min(sampled, PointDistance(s, (1 - wa - wk) * tri[0] + wa * tri[1] + wk * tri[2]));
        }
      ASSERT_LE(b, sampled + 1e-13) << ShapeKindName(kind) << " case " << i;
      const double spacing = std::max({(tri[1] - tri[0]).norm(), (tri[2] - tri[0]).norm()}) / kGrid;
      if (b >= sampled - spacing - 1e-6) ++close;
    }
    std::cout << "[ close ] " << ShapeKindName(kind) << ": " << close << " of " << n
              << " random triangles bounded to within the grid spacing\n";
    EXPECT_GE(close, 0.98 * n) << ShapeKindName(kind);
  }
}

// Shape against shape (the fallback): never above the distance from shape a of any point of b.
TEST(ShapeDistance, ShapePairsNeverAboveAnyPointOfThem) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  for (int i = 0; i < 400 * test::SampleScale(); ++i) {
    const flat::ShapeRecord a = RandomShape(kKinds[i % 4], rng), b = RandomShape(kKinds[(i / 4) % 4], rng);
    const Mat3 R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    const Vec3 t = 1.2 * Vec3(u(rng), u(rng), u(rng));
    const double bound = ShapeShapeLowerBound(a, b, R, t);
    for (int k = 0; k < 400; ++k) {
      // A point of b: in its tight box, kept when inside b.
      const Vec3 q = AsVec3(b.half).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
      if (PointDistance(b, q) > 0.0) continue;
      ASSERT_LE(bound, PointDistance(a, R * q + t) + 1e-13) << "pair " << i;
    }
  }
}

// A compiled obstacle of shapes: every BV on the path to a shape's leaf contains the shape
// (points sampled on and in it), in both hierarchies.
TEST(ShapeDistance, HierarchiesContainTheirShapes) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  SceneDescription d = test::MakeArmAndBox(2, Vec3(3, 0, 0), Vec3(0.2, 0.2, 0.2));
  ObstacleDescription many{.name = "clutter"};
  for (int k = 0; k < 13; ++k) {
    const Pose X(Eigen::Translation3d(Vec3(1.5 + u(rng), u(rng), u(rng))) *
                 Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized());
    const double r = 0.02 + 0.1 * std::abs(u(rng)), l = 0.05 + 0.3 * std::abs(u(rng));
    const PrimitiveShape shapes[] = {PrimitiveShape::Box(Vec3(l, r, 2 * r), X), PrimitiveShape::Sphere(r, X),
                                     PrimitiveShape::Cylinder(r, l, X), PrimitiveShape::Capsule(r, l, X)};
    many.shapes.push_back(shapes[k % 4]);
  }
  d.obstacles.push_back(many);
  const CompiledScene scene = CompileScene(d);
  const int c = scene.find_object("clutter");
  ASSERT_GE(c, 0);
  const flat::ObjectRecord& o = scene.objects()[c];
  ASSERT_EQ(o.shape_count, 13u);
  ASSERT_EQ(o.triangle_count, 0u);
  const auto rss = scene.rss_nodes(o);
  const auto obb = scene.obb_nodes(o);
  const auto shapes = scene.shapes(o);
  auto rss_excess = [](const flat::RssNode& n, const Vec3& p) {
    const Vec3 l = internal::Axes(n.axis).transpose() * (p - AsVec3(n.origin));
    const double dx = l.x() - std::clamp(l.x(), 0.0, n.l[0]), dy = l.y() - std::clamp(l.y(), 0.0, n.l[1]);
    return std::sqrt(dx * dx + dy * dy + l.z() * l.z()) - n.r;
  };
  auto obb_excess = [](const flat::ObbNode& n, const Vec3& p) {
    const Vec3 l = internal::Axes(n.axis).transpose() * (p - AsVec3(n.center));
    return (l.cwiseAbs() - AsVec3(n.extent)).maxCoeff();
  };
  // Depth-first with the path of ancestors.
  std::vector<int32_t> path;
  int leaves = 0;
  auto visit = [&](auto&& self, int32_t node) -> void {
    path.push_back(node);
    ASSERT_EQ(rss[node].child, obb[node].child);
    if (flat::IsLeaf(rss[node].child)) {
      ++leaves;
      const flat::ShapeRecord& s = shapes[flat::LeafTriangle(rss[node].child)];
      const Mat3 A = ShapeAxes(s);
      for (int k = 0; k < 2000; ++k) {
        // Half on the surface (faces, edges, rims, caps), half inside.
        Vec3 q = AsVec3(s.half).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
        if (k % 2 == 0)
          q = SurfacePoint(s, rng).first;
        else if (PointDistance(s, q) > 0.0)
          continue;
        const Vec3 p = A * q + ShapeCenter(s);
        for (int32_t a : path) {
          ASSERT_LE(rss_excess(rss[a], p), 0.0) << "rss node " << a;
          ASSERT_LE(obb_excess(obb[a], p), 0.0) << "obb node " << a;
        }
      }
    } else {
      self(self, rss[node].child);
      self(self, rss[node].child + 1);
    }
    path.pop_back();
  };
  visit(visit, 0);
  EXPECT_EQ(leaves, 13);
}

// The arm's end face 0.8 mm from a cylinder of radius 0.2 (on the side facing it, where the
// 24-gon that circumscribes the cylinder reaches 1.7 mm out): free against the exact cylinder,
// its distance the gap; colliding against the tessellation.
TEST(ShapeDistance, CompiledCylinderIsExactNotItsPrism) {
  constexpr double r = 0.2, gap = 0.0008;
  auto scene_with = [&](bool exact) {
    SceneDescription d = test::MakeArmAndBox(1, Vec3(0, 5, 0), Vec3(0.1, 0.1, 0.1));
    ObstacleDescription can{.name = "can", .X_WO = Pose(Eigen::Translation3d(1.0 + gap + r, 0, 0))};
    const PrimitiveShape cyl = PrimitiveShape::Cylinder(r, 0.5);
    if (exact)
      can.shapes = {cyl};
    else
      can.mesh = TessellateShape(cyl);
    d.obstacles.push_back(can);
    return std::make_shared<const CompiledScene>(CompileScene(d));
  };
  const auto exact = scene_with(true), prism = scene_with(false);
  const Config q0 = Config::Zero(1);
  EXPECT_FALSE(StaticCheck(*exact, q0).collides);
  EXPECT_TRUE(StaticCheck(*prism, q0).collides);

  // The distance of the link to the can: the gap, to within GJK's tolerance.
  const uint32_t link = static_cast<uint32_t>(exact->find_object("arm/link1") >= 0 ? exact->find_object("arm/link1")
                                                                                    : exact->find_object("link1"));
  const uint32_t can = static_cast<uint32_t>(exact->find_object("can"));
  std::vector<Pose> X;
  ForwardKinematics(*exact, q0.data(), X);
  const Pose X_AB = ObjectPose(*exact, X, link).inverse() * ObjectPose(*exact, X, can);
  CheckStats stats;
  DistanceWorkspace ws;
  const double d = ExactDistance(*exact, link, can, X_AB, stats, ws);
  EXPECT_LE(d, gap);
  EXPECT_NEAR(d, gap, 1e-6);

  // A small motion about the gap: certified free against the cylinder, colliding against the prism.
  CheckerWorkspace cws;
  CheckOptions o;
  o.use_cache = false;
  o.epsilon = 0.0;  // the gap (0.8 mm) is below the default clearance of 1 mm
  const Config qa = Config::Constant(1, -1e-3), qb = Config::Constant(1, 1e-3);
  EXPECT_EQ(DynamicChecker(exact).CheckSegment(qa, qb, o, cws).verdict, Verdict::kFree);
  EXPECT_EQ(DynamicChecker(prism).CheckSegment(qa, qb, o, cws).verdict, Verdict::kColliding);
}

}  // namespace
}  // namespace adcc
