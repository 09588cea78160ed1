#include "adcc/geometry/enclosing_sphere.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace adcc {
namespace {

Sphere FromTwo(const Vec3& a, const Vec3& b) { return {0.5 * (a + b), 0.5 * (a - b).norm()}; }

// Smallest sphere with a, b, c on its boundary: the circumcircle, in their plane.
Sphere FromThree(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = ab.cross(ac);
  const double d = 2.0 * n.squaredNorm();
  if (d < 1e-300) {  // collinear: the farthest pair spans the others
    Sphere s = FromTwo(a, b);
    for (const Sphere& t : {FromTwo(a, c), FromTwo(b, c)})
      if (t.radius > s.radius) s = t;
    return s;
  }
  const Vec3 off = (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / d;
  return {a + off, off.norm()};
}

Sphere FromFour(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e) {
  Mat3 A;
  A.row(0) = b - a;
  A.row(1) = c - a;
  A.row(2) = e - a;
  const Vec3 rhs(0.5 * (b - a).squaredNorm(), 0.5 * (c - a).squaredNorm(), 0.5 * (e - a).squaredNorm());
  const double det = A.determinant();
  if (std::abs(det) < 1e-300) {  // coplanar: fall back to the best of the triples
    Sphere best{Vec3::Zero(), std::numeric_limits<double>::infinity()};
    const Vec3* p[4] = {&a, &b, &c, &e};
    for (int skip = 0; skip < 4; ++skip) {
      const Vec3* q[3];
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) q[k++] = p[i];
      Sphere s = FromThree(*q[0], *q[1], *q[2]);
      if ((*p[skip] - s.center).norm() <= s.radius * (1 + 1e-12) && s.radius < best.radius) best = s;
    }
    return std::isfinite(best.radius) ? best : FromThree(a, b, c);
  }
  const Vec3 off = A.partialPivLu().solve(rhs);
  return {a + off, off.norm()};
}

bool Inside(const Sphere& s, const Vec3& p) { return (p - s.center).norm() <= s.radius * (1.0 + 1e-12) + 1e-15; }

}  // namespace

Sphere MinimumEnclosingSphere(std::span<const Vec3> input) {
  if (input.empty()) return {};
  std::vector<Vec3> pts(input.begin(), input.end());
  std::mt19937 rng(12345);  // fixed seed: the same sphere every compile
  std::shuffle(pts.begin(), pts.end(), rng);
  Sphere s{pts[0], 0.0};
  for (size_t i = 1; i < pts.size(); ++i) {
    if (Inside(s, pts[i])) continue;
    s = {pts[i], 0.0};
    for (size_t j = 0; j < i; ++j) {
      if (Inside(s, pts[j])) continue;
      s = FromTwo(pts[i], pts[j]);
      for (size_t k = 0; k < j; ++k) {
        if (Inside(s, pts[k])) continue;
        s = FromThree(pts[i], pts[j], pts[k]);
        for (size_t l = 0; l < k; ++l)
          if (!Inside(s, pts[l])) s = FromFour(pts[i], pts[j], pts[k], pts[l]);
      }
    }
  }
  // Soundness: the radius is the true maximum distance, rounded up by a few ulps.
  double r = 0.0;
  for (const Vec3& p : input) r = std::max(r, (p - s.center).norm());
  s.radius = r * (1.0 + 4 * std::numeric_limits<double>::epsilon()) + std::numeric_limits<double>::denorm_min();
  return s;
}

}  // namespace adcc
