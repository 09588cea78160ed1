// Mesh generators and pose shorthands for the builtin scenes (scene/builtin_scenes.cc): grids,
// perforated panels, superellipsoids, bars and the car body, on top of geometry/shapes.h.
#pragma once

#include "adcc/base/types.h"
#include "adcc/geometry/triangle_mesh.h"

namespace adcc::internal::builtin {

inline constexpr double kPi = M_PI;

/// Translation and rotation shorthands.
Pose T(double x, double y, double z);
Pose R(const Vec3& axis, double angle);
/// Rotations taking the shapes' z axis onto x or y.
const Pose& ZToX();
const Pose& ZToY();

/// `m` transformed by `X`.
TriangleMesh Placed(const TriangleMesh& m, const Pose& X);
/// A w x h rectangle in the plane z = 0 split into nx * ny cells of two triangles each.
TriangleMesh MakeGridPlane(double w, double h, int nx, int ny);
/// A box of `size` whose faces are nx * ny grid planes, normals out.
TriangleMesh MakeGridBox(const Vec3& size, int nx, int ny);
/// A w x h sheet with hx * hy holes: 2 * ((2hx+1)(2hy+1) - hx*hy) triangles.
TriangleMesh MakePerforatedPanel(double w, double h, int hx, int hy);
/// |x/a|^n + |y/b|^n + |z/c|^n = 1: 2 * nu * (nv - 1) triangles.
TriangleMesh MakeSuperellipsoid(const Vec3& abc, double n, int nu, int nv);
/// A straight bar from a to b with a square cross-section of side t: 12 triangles.
TriangleMesh MakeBar(const Vec3& a, const Vec3& b, double t);
/// A cylinder of radius r from a to b (4 * segments triangles).
TriangleMesh MakeRod(const Vec3& a, const Vec3& b, double r, int segments);
/// The cage of Fig. 11a / 11b: 36 bars of side t (432 triangles), half-width w, height h.
TriangleMesh MakeCage(double w, double h, double t);
/// The car body of Fig. 12c/12d in IRB metres times k: ~19,668 triangles if `fine`, else ~4,016.
TriangleMesh MakeCarBody(double k, bool fine);

}  // namespace adcc::internal::builtin
