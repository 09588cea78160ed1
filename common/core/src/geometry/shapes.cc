#include "adcc/geometry/shapes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace adcc {
namespace {

void Quad(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}

void RequirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("shape ") + what + " must be positive and finite");
}

}  // namespace

TriangleMesh MakeBox(const Vec3& size) {
  RequirePositive(size.minCoeff(), "box size");
  TriangleMesh m;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  Quad(m, 0, 2, 3, 1);  // -z
  Quad(m, 4, 5, 7, 6);  // +z
  Quad(m, 0, 1, 5, 4);  // -y
  Quad(m, 2, 6, 7, 3);  // +y
  Quad(m, 0, 4, 6, 2);  // -x
  Quad(m, 1, 3, 7, 5);  // +x
  return m;
}

TriangleMesh MakeCylinder(double radius, double length, int segments) {
  RequirePositive(radius, "cylinder radius");
  RequirePositive(length, "cylinder length");
  if (segments < 3) throw std::invalid_argument("cylinder needs at least 3 segments");
  TriangleMesh m;
  // Circumscribed polygon: edge midpoints touch the circle, so the prism contains it.
  const double R = radius / std::cos(M_PI / segments);
  const double h = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), -h);
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), h);
  }
  const auto bottom = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h);
  m.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < segments; ++i) {
    const uint32_t j = (i + 1) % segments;
    const uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    Quad(m, b0, b1, t1, t0);
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({bottom + 1, t0, t1});
  }
  return m;
}

TriangleMesh MakeCone(double radius, double length, int segments) {
  RequirePositive(radius, "cone radius");
  RequirePositive(length, "cone length");
  if (segments < 3) throw std::invalid_argument("cone needs at least 3 segments");
  TriangleMesh m;
  const double R = radius / std::cos(M_PI / segments);  // edge midpoints touch the base circle
  const double h = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), -h);
  }
  const auto centre = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h);
  m.vertices.emplace_back(0, 0, h);
  for (int i = 0; i < segments; ++i) {
    const uint32_t j = (i + 1) % segments;
    m.triangles.push_back({centre, uint32_t(j), uint32_t(i)});
    m.triangles.push_back({centre + 1, uint32_t(i), uint32_t(j)});
  }
  return m;
}

TriangleMesh MakeSphere(double radius, int segments, int stacks) {
  RequirePositive(radius, "sphere radius");
  if (segments < 3 || stacks < 2) throw std::invalid_argument("sphere needs >= 3 segments, >= 2 stacks");
  // Build a UV polyhedron on the unit sphere, measure the smallest distance of a face plane
  // from the centre, and scale so that distance becomes `radius` (plus a relative margin for
  // rounding): every face then lies outside the true sphere, so the polyhedron contains it.
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, -1);
  for (int s = 1; s < stacks; ++s) {
    const double phi = -M_PI / 2 + M_PI * s / stacks;
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * M_PI * i / segments;
      m.vertices.emplace_back(std::cos(phi) * std::cos(a), std::cos(phi) * std::sin(a), std::sin(phi));
    }
  }
  const auto top = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 1);
  auto ring = [&](int s, int i) { return static_cast<uint32_t>(1 + (s - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) {
    m.triangles.push_back({0, ring(1, i + 1), ring(1, i)});
    m.triangles.push_back({top, ring(stacks - 1, i), ring(stacks - 1, i + 1)});
    for (int s = 1; s + 1 < stacks; ++s) Quad(m, ring(s, i), ring(s, i + 1), ring(s + 1, i + 1), ring(s + 1, i));
  }
  double min_plane = 1.0;
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3 n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).normalized();
    min_plane = std::min(min_plane, std::abs(n.dot(a)));
  }
  const double R = radius / min_plane * (1.0 + 1e-9);
  for (Vec3& p : m.vertices) p *= R;
  return m;
}

TriangleMesh MakeTorus(double major, double minor, int major_segments, int minor_segments) {
  RequirePositive(major, "torus major radius");
  RequirePositive(minor, "torus minor radius");
  if (major_segments < 3 || minor_segments < 3) throw std::invalid_argument("torus needs >= 3 segments");
  // Circumscribe the tube cross-section polygon, then the ring polygon around z.
  const double r = minor / std::cos(M_PI / minor_segments);
  const double ring_scale = 1.0 / std::cos(M_PI / major_segments);
  TriangleMesh m;
  for (int i = 0; i < major_segments; ++i) {
    const double a = 2.0 * M_PI * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double b = 2.0 * M_PI * j / minor_segments;
      // Outer points are pushed out by the ring factor; inner ones stay, so the polygonal
      // ring still contains the round one on both sides.
      const double rho = major + r * std::cos(b);
      const double scale = std::cos(b) >= 0 ? ring_scale : 1.0;
      m.vertices.emplace_back(rho * scale * std::cos(a), rho * scale * std::sin(a), r * std::sin(b));
    }
  }
  auto at = [&](int i, int j) {
    return static_cast<uint32_t>((i % major_segments) * minor_segments + (j % minor_segments));
  };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) Quad(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return m;
}

}  // namespace adcc
