#include "adcc/proximity/detail/shape_distance.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>

#include <algorithm>
#include <cmath>

#include "adcc/geometry/primitive_shape.h"

namespace adcc::internal {
namespace {

// The gap along u from the shape (in S) to the triangle, divided by |u|; -inf for u = 0.
double Gap(const std::array<Vec3, 3>& p, const flat::ShapeRecord& s, const Vec3& u) {
  const double n = u.norm();
  if (!(n > 0.0)) return -std::numeric_limits<double>::infinity();
  const double lo = std::min({u.dot(p[0]), u.dot(p[1]), u.dot(p[2])});
  return (lo - ShapeSupport(s, u)) / n;
}

// FCL's GJK between the shape at the identity and the triangle: the closest points' difference
// (shape to triangle), or zero when GJK finds them overlapping or fails. The result is only a
// direction to try (see the header): its accuracy matters for tightness, never for soundness.
template <typename Shape>
Vec3 GjkDirection(const Shape& shape, const std::array<Vec3, 3>& p) {
  static thread_local const fcl::detail::GJKSolver_indep<double> solver;
  double d = -1.0;
  fcl::Vector3d p1, p2;
  if (!solver.shapeTriangleDistance(shape, fcl::Transform3d::Identity(), p[0], p[1], p[2], &d, &p1, &p2) || !(d > 0.0))
    return Vec3::Zero();
  return p2 - p1;
}

Vec3 GjkDirection(const flat::ShapeRecord& s, const std::array<Vec3, 3>& p) {
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: return GjkDirection(fcl::Boxd(2.0 * s.half[0], 2.0 * s.half[1], 2.0 * s.half[2]), p);
    case ShapeKind::kSphere: return GjkDirection(fcl::Sphered(s.radius), p);
    case ShapeKind::kCylinder: return GjkDirection(fcl::Cylinderd(s.radius, 2.0 * s.half_length), p);
    case ShapeKind::kCapsule: return GjkDirection(fcl::Capsuled(s.radius, 2.0 * s.half_length), p);
  }
  return Vec3::Zero();
}

}  // namespace

double ShapeSupport(const flat::ShapeRecord& s, const Vec3& u) {
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: return s.half[0] * std::abs(u.x()) + s.half[1] * std::abs(u.y()) + s.half[2] * std::abs(u.z());
    case ShapeKind::kSphere: return s.radius * u.norm();
    // |(u_x, u_y)| as a norm of the components, not sqrt(|u|^2 - u_z^2), whose cancellation
    // could lose half the digits.
    case ShapeKind::kCylinder: return s.half_length * std::abs(u.z()) + s.radius * std::hypot(u.x(), u.y());
    case ShapeKind::kCapsule: return s.half_length * std::abs(u.z()) + s.radius * u.norm();
  }
  // Unknown kinds are refused when a blob is loaded (CompiledScene::FromBytes); infinite
  // support keeps the bound sound regardless.
  return std::numeric_limits<double>::infinity();
}

double TriangleShapeLowerBound(const std::array<Vec3, 3>& p, const flat::ShapeRecord& s) {
  double best = Gap(p, s, GjkDirection(s, p));
  const Vec3 normal = (p[1] - p[0]).cross(p[2] - p[0]);
  best = std::max({best, Gap(p, s, normal), Gap(p, s, -normal)});
  const Vec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
  best = std::max(best, Gap(p, s, centroid));
  for (int k = 0; k < 3; ++k) {
    if (s.kind != static_cast<int32_t>(ShapeKind::kBox) && k < 2) continue;  // round across x, y
    Vec3 e = Vec3::Zero();
    e[k] = 1.0;
    best = std::max({best, Gap(p, s, e), Gap(p, s, -e)});
  }
  if (s.kind == static_cast<int32_t>(ShapeKind::kCylinder) || s.kind == static_cast<int32_t>(ShapeKind::kCapsule))
    best = std::max(best, Gap(p, s, Vec3(centroid.x(), centroid.y(), 0.0)));  // radially out
  return best > 0.0 ? best : 0.0;
}

double ShapeShapeLowerBound(const flat::ShapeRecord& a, const flat::ShapeRecord& b, const Mat3& R, const Vec3& t) {
  // In a's frame: b's support along u is u.t + h_b(R^T u).
  auto gap = [&](const Vec3& u) {
    const double n = u.norm();
    if (!(n > 0.0)) return -std::numeric_limits<double>::infinity();
    return (u.dot(t) - ShapeSupport(b, -(R.transpose() * u)) - ShapeSupport(a, u)) / n;
  };
  double best = gap(t);
  for (int k = 0; k < 3; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = 1.0;
    best = std::max({best, gap(e), gap(-e), gap(R.col(k)), gap(-R.col(k))});
  }
  return best > 0.0 ? best : 0.0;
}

}  // namespace adcc::internal

// PairView's out-of-line leaf distance (proximity/detail/pair_view.h).
#include "adcc/proximity/detail/pair_view.h"

namespace adcc::internal {

double PairView::ShapeElementDistance(uint32_t i, uint32_t j) const {
  if (!sa.empty() && !sb.empty()) {
    // Shape b in shape a's frame: X_SaSb = X_SaA X_AB X_BSb.
    const flat::ShapeRecord &a = sa[i], &b = sb[j];
    const Mat3 Ra = ShapeAxes(a);
    const Mat3 R = Ra.transpose() * (R_AB * ShapeAxes(b));
    const Vec3 t = Ra.transpose() * (R_AB * ShapeCenter(b) + p_AB - ShapeCenter(a));
    return ShapeShapeLowerBound(a, b, R, t);
  }
  std::array<Vec3, 3> p;
  if (!sb.empty()) {
    // Triangle i of a into b's frame (X_BA = X_AB^-1), then into the shape's.
    const flat::ShapeRecord& s = sb[j];
    const Mat3 R = R_AB.transpose();
    const Mat3 Rs = ShapeAxes(s).transpose();
    for (int k = 0; k < 3; ++k) p[k] = Rs * (R * (Point(va, ta[i].v[k]) - p_AB) - ShapeCenter(s));
    return TriangleShapeLowerBound(p, s);
  }
  // Triangle j of b into a's frame, then into the shape's.
  const flat::ShapeRecord& s = sa[i];
  const Mat3 Rs = ShapeAxes(s).transpose();
  for (int k = 0; k < 3; ++k) p[k] = Rs * (R_AB * Point(vb, tb[j].v[k]) + p_AB - ShapeCenter(s));
  return TriangleShapeLowerBound(p, s);
}

}  // namespace adcc::internal
