// Mesh generators for the builtin scenes (internal/builtin_meshes.h).
#include <cmath>

#include "adcc/geometry/shapes.h"
#include "scene/detail/builtin_meshes.h"

namespace adcc::internal::builtin {

Pose T(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(x, y, z);
  return X;
}

Pose R(const Vec3& axis, double angle) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return X;
}

// Rotations taking the shapes' z axis onto x or y.
const Pose& ZToX() {
  static const Pose X = R(Vec3::UnitY(), kPi / 2);
  return X;
}
const Pose& ZToY() {
  static const Pose X = R(Vec3::UnitX(), -kPi / 2);
  return X;
}

TriangleMesh Placed(const TriangleMesh& m, const Pose& X) {
  TriangleMesh out;
  out.Append(m, X);
  return out;
}

namespace {

// A flat rectangle [-w/2, w/2] x [-h/2, h/2] in the plane z = 0, split into nx * ny cells of
// two triangles each, leaving out the cells `hole(i, j)` names: a finely tessellated floor or
// box face (Fig. 14), or a perforated panel.

template <typename Hole>
TriangleMesh MakeGridSheet(double w, double h, int nx, int ny, Hole hole) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.emplace_back(-0.5 * w + w * i / nx, -0.5 * h + h * j / ny, 0.0);
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (hole(i, j)) continue;
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

}  // namespace

TriangleMesh MakeGridPlane(double w, double h, int nx, int ny) {
  return MakeGridSheet(w, h, nx, ny, [](int, int) { return false; });
}

TriangleMesh MakeGridBox(const Vec3& size, int nx, int ny) {
  TriangleMesh m;
  const Vec3 h = 0.5 * size;
  // +z / -z, +x / -x, +y / -y: each face is the grid plane rotated so its normal points out.
  m.Append(MakeGridPlane(size.x(), size.y(), nx, ny), T(0, 0, h.z()));
  m.Append(MakeGridPlane(size.x(), size.y(), nx, ny), T(0, 0, -h.z()) * R(Vec3::UnitX(), kPi));
  m.Append(MakeGridPlane(size.z(), size.y(), nx, ny), T(h.x(), 0, 0) * ZToX());
  m.Append(MakeGridPlane(size.z(), size.y(), nx, ny), T(-h.x(), 0, 0) * ZToX().inverse());
  m.Append(MakeGridPlane(size.x(), size.z(), nx, ny), T(0, h.y(), 0) * ZToY());
  m.Append(MakeGridPlane(size.x(), size.z(), nx, ny), T(0, -h.y(), 0) * ZToY().inverse());
  return m;
}

// A thin sheet of w x h in the plane z = 0 with a regular grid of hx * hy square-ish holes
// (a perforated guard panel): the sheet is a (2hx+1) x (2hy+1) grid with every odd/odd cell
// left out, i.e. 2 * ((2hx+1)(2hy+1) - hx*hy) triangles.
TriangleMesh MakePerforatedPanel(double w, double h, int hx, int hy) {
  return MakeGridSheet(w, h, 2 * hx + 1, 2 * hy + 1, [](int i, int j) { return i % 2 == 1 && j % 2 == 1; });
}

namespace {
double SignedPow(double v, double e) { return std::copysign(std::pow(std::abs(v), e), v); }
}  // namespace

// Superellipsoid |x/a|^n + |y/b|^n + |z/c|^n = 1 (a smooth, boxy car-body panel): nu points
// around, nv latitude bands, pole fans; 2 * nu * (nv - 1) triangles.
TriangleMesh MakeSuperellipsoid(const Vec3& abc, double n, int nu, int nv) {
  const double e = 2.0 / n;
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, -abc.z());
  for (int s = 1; s < nv; ++s) {
    const double v = -kPi / 2 + kPi * s / nv;
    for (int i = 0; i < nu; ++i) {
      const double u = 2.0 * kPi * i / nu;
      m.vertices.emplace_back(abc.x() * SignedPow(std::cos(v), e) * SignedPow(std::cos(u), e),
                              abc.y() * SignedPow(std::cos(v), e) * SignedPow(std::sin(u), e),
                              abc.z() * SignedPow(std::sin(v), e));
    }
  }
  const auto top = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, abc.z());
  auto ring = [&](int s, int i) { return static_cast<uint32_t>(1 + (s - 1) * nu + (i % nu)); };
  for (int i = 0; i < nu; ++i) {
    m.triangles.push_back({0, ring(1, i + 1), ring(1, i)});
    m.triangles.push_back({top, ring(nv - 1, i), ring(nv - 1, i + 1)});
    for (int s = 1; s + 1 < nv; ++s) {
      m.triangles.push_back({ring(s, i), ring(s, i + 1), ring(s + 1, i + 1)});
      m.triangles.push_back({ring(s, i), ring(s + 1, i + 1), ring(s + 1, i)});
    }
  }
  return m;
}

namespace {
// The pose taking the shapes' z axis onto a -> b, centred between them.
Pose Between(const Vec3& a, const Vec3& b) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), (b - a).normalized()).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return X;
}
}  // namespace

// A straight bar between two points with a square cross-section of side `t`: 12 triangles.
TriangleMesh MakeBar(const Vec3& a, const Vec3& b, double t) {
  return Placed(MakeBox(Vec3(t, t, (b - a).norm())), Between(a, b));
}

TriangleMesh MakeRod(const Vec3& a, const Vec3& b, double r, int segments) {
  return Placed(MakeCylinder(r, (b - a).norm(), segments), Between(a, b));
}

// The cage of Fig. 11a / 11b: 36 bars of side t (432 triangles) on a square of half-width w,
// height h: per wall a corner post, a side post and five rails (the top one included), and a
// roof of three bars each way and two diagonals.
TriangleMesh MakeCage(double w, double h, double t) {
  TriangleMesh cage;
  const double corners[4][2] = {{w, w}, {-w, w}, {-w, -w}, {w, -w}};
  for (int c = 0; c < 4; ++c) {
    const double* p = corners[c];
    const double* q = corners[(c + 1) % 4];
    cage.Append(MakeBar(Vec3(p[0], p[1], 0), Vec3(p[0], p[1], h), t));  // corner post
    const Vec3 mid(0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0);
    cage.Append(MakeBar(mid, mid + Vec3(0, 0, h), t));  // side post
    for (int level = 1; level <= 5; ++level) {          // horizontal rails, the top one included
      const double z = h * level / 5.0;
      cage.Append(MakeBar(Vec3(p[0], p[1], z), Vec3(q[0], q[1], z), t));
    }
  }
  for (int i = -1; i <= 1; ++i) {  // roof: three bars each way and two diagonals
    cage.Append(MakeBar(Vec3(-w, 0.5 * i * w, h), Vec3(w, 0.5 * i * w, h), t));
    cage.Append(MakeBar(Vec3(0.5 * i * w, -w, h), Vec3(0.5 * i * w, w, h), t));
  }
  cage.Append(MakeBar(Vec3(-w, -w, h), Vec3(w, w, h), t));
  cage.Append(MakeBar(Vec3(-w, w, h), Vec3(w, -w, h), t));
  return cage;
}

// A car body (Fig. 12c, 12d) in IRB metres times k: a boxy superellipsoid body, a cabin and
// four tyres (tori). `fine` gives ~19,668 triangles, otherwise ~4,016.
TriangleMesh MakeCarBody(double k, bool fine) {
  TriangleMesh m;
  const int body_u = fine ? 144 : 60, body_v = fine ? 48 : 20;
  const int cabin_u = fine ? 96 : 32, cabin_v = fine ? 20 : 10;
  const int wheel_u = fine ? 40 : 24, wheel_v = fine ? 8 : 6;
  m.Append(MakeSuperellipsoid(Vec3(2.25, 0.9, 0.5) * k, 4.0, body_u, body_v), T(0, 0, 0.75 * k));
  m.Append(MakeSuperellipsoid(Vec3(1.2, 0.8, 0.35) * k, 3.0, cabin_u, cabin_v), T(-0.2 * k, 0, 1.25 * k));
  const TriangleMesh wheel = MakeTorus(0.25 * k, 0.1 * k, wheel_u, wheel_v);
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) m.Append(wheel, T(sx * 1.4 * k, sy * 0.85 * k, 0.35 * k) * ZToY());
  return m;
}

}  // namespace adcc::internal::builtin
