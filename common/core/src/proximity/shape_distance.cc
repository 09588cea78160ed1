#include "adcc/proximity/detail/shape_distance.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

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

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection, 5.1.5:
// by the Voronoi region of p).
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return a;  // degenerate (collinear or coincident vertices): a vertex will do
  return a + ab * (vb / sum) + ac * (vc / sum);
}

// The point of the solid shape (in S) closest to p: each kind's projection has a closed form.
Vec3 ClosestOnShape(const flat::ShapeRecord& s, const Vec3& p) {
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: {
      const Vec3 h(s.half[0], s.half[1], s.half[2]);
      return p.cwiseMax(-h).cwiseMin(h);
    }
    case ShapeKind::kSphere: {
      const double n = p.norm();
      return n <= s.radius ? p : Vec3(p * (s.radius / n));
    }
    case ShapeKind::kCapsule: {
      const Vec3 axis(0.0, 0.0, std::clamp(p.z(), -s.half_length, s.half_length));
      const Vec3 d = p - axis;
      const double n = d.norm();
      return n <= s.radius ? p : Vec3(axis + d * (s.radius / n));
    }
    case ShapeKind::kCylinder: {
      const double rho = std::hypot(p.x(), p.y()), z = std::clamp(p.z(), -s.half_length, s.half_length);
      if (rho <= s.radius) return Vec3(p.x(), p.y(), z);
      return Vec3(p.x() * (s.radius / rho), p.y() * (s.radius / rho), z);
    }
  }
  return p;
}

// Whether segment [a, b] crosses triangle p (its plane between them, the crossing point inside).
bool SegmentCrossesTriangle(const Vec3& a, const Vec3& b, const std::array<Vec3, 3>& p, const Vec3& normal) {
  const double da = normal.dot(a - p[0]), db = normal.dot(b - p[0]);
  if (da * db > 0.0 || da == db) return false;
  const Vec3 x = a + (da / (da - db)) * (b - a);
  for (int k = 0; k < 3; ++k)
    if ((p[(k + 1) % 3] - p[k]).cross(x - p[k]).dot(normal) < 0.0) return false;
  return true;
}

// For shapes around an axis segment (capsule, cylinder): the gaps along the closest pairs of the
// segment and the triangle (its three edges against the segment, the segment's ends against the
// triangle). For a capsule these pairs include the closest one (the segment and the triangle
// are convex polytopes), so the best gap is its distance; for a cylinder they are good
// candidates, and `start` (when given) receives the triangle point of them nearest the shape,
// where alternating projections start. Sets `contact` when the segment crosses the triangle.
double AxisGaps(const std::array<Vec3, 3>& p, const flat::ShapeRecord& s, const Vec3& normal, bool& contact,
                Vec3* start) {
  const Vec3 a(0.0, 0.0, -s.half_length), b(0.0, 0.0, s.half_length);
  contact = SegmentCrossesTriangle(a, b, p, normal);
  if (contact) return 0.0;
  double best = -std::numeric_limits<double>::infinity(), nearest = std::numeric_limits<double>::infinity();
  auto pair = [&](const Vec3& x, const Vec3& y) {  // x on the axis, y on the triangle
    best = std::max(best, Gap(p, s, y - x));
    if (start == nullptr) return;
    if (const double d = (y - ClosestOnShape(s, y)).norm(); d < nearest) {
      nearest = d;
      *start = y;
    }
  };
  for (int k = 0; k < 3; ++k) {
    fcl::Vector3d vec, x, y;
    fcl::detail::TriangleDistance<double>::segPoints(a, b - a, p[k], p[(k + 1) % 3] - p[k], vec, x, y);
    pair(x, y);
  }
  for (const Vec3& e : {a, b}) pair(e, ClosestOnTriangle(e, p[0], p[1], p[2]));
  return best;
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

// The support function of the solid shape in its own frame S: max over the shape of u.x.
double Support(const flat::ShapeRecord& s, const Vec3& u) {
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

}  // namespace

double ShapeSupport(const flat::ShapeRecord& s, const Vec3& u) {
#ifdef ADCC_MUTATION_SHAPE_LIE
  // Mutation check (tests/oracle/mutation_check.cmake): every shape bounded as if half its size.
  // A deliberately unsound core that the independent oracle must reject.
  flat::ShapeRecord half = s;
  for (double& h : half.half) h *= 0.5;
  half.radius *= 0.5;
  half.half_length *= 0.5;
  const flat::ShapeRecord& shape = half;
#else
  const flat::ShapeRecord& shape = s;
#endif
  return Support(shape, u);
}

double TriangleShapeLowerBound(const std::array<Vec3, 3>& p, const flat::ShapeRecord& s) {
  // A vertex inside the shape: contact.
  for (const Vec3& v : p)
    if (ClosestOnShape(s, v) == v) return 0.0;
  const Vec3 normal = (p[1] - p[0]).cross(p[2] - p[0]);
  double best = -std::numeric_limits<double>::infinity();
  const auto kind = static_cast<ShapeKind>(s.kind);
  Vec3 t = ClosestOnTriangle(Vec3::Zero(), p[0], p[1], p[2]);
  if (kind == ShapeKind::kCapsule || kind == ShapeKind::kCylinder) {
    bool contact = false;
    best = AxisGaps(p, s, normal, contact, kind == ShapeKind::kCylinder ? &t : nullptr);
    if (contact) return 0.0;  // the axis, inside the shape, crosses the triangle
    if (kind == ShapeKind::kCapsule) return best > 0.0 ? best : 0.0;  // exact: see AxisGaps
  }
  if (kind == ShapeKind::kBox || kind == ShapeKind::kCylinder) {
    // Fixed directions: the triangle's normal (both signs) and the shape's flat faces' normals,
    // the answer when a face of one lies parallel to the other (where projections crawl).
    best = std::max({best, Gap(p, s, normal), Gap(p, s, -normal)});
    for (int k = kind == ShapeKind::kBox ? 0 : 2; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = 1.0;
      best = std::max({best, Gap(p, s, e), Gap(p, s, -e)});
    }
  }
  // Alternating projections between the two convex sets (from the triangle's point nearest the
  // shape's centre, or nearest the shape among AxisGaps' candidates) converge to
  // a closest pair, or to a common point. Each round gives a lower bound, the gap along the
  // pair's difference, and an upper bound, the pair's distance: stop once they agree to
  // 1e-7 + 1e-4 of the distance (the bound is then exact to that; the upper bound is only a
  // stopping rule, never returned). What has not converged in kRounds goes on to GJK.
  auto converged = [&](double upper) { return upper - best <= 1e-7 + 1e-4 * upper; };
  constexpr int kRounds = 16;
  for (int k = 0; k < kRounds; ++k) {
    const Vec3 b = ClosestOnShape(s, t);
    const Vec3 d = t - b;  // from the shape to the triangle
    const double upper = d.norm();
    if (!(upper > 0.0)) return 0.0;  // a common point: contact (0 is always a lower bound)
    best = std::max(best, Gap(p, s, d));
    if (converged(upper)) return best > 0.0 ? best : 0.0;
    t = ClosestOnTriangle(b, p[0], p[1], p[2]);
  }
  best = std::max(best, Gap(p, s, GjkDirection(s, p)));
  const Vec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
  best = std::max(best, Gap(p, s, centroid));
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
