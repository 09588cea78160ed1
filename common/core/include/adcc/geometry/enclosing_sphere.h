// Minimum enclosing sphere (Welzl's algorithm, move-to-front, expected linear time), used
// for the tight per-link spheres S(i,i) of COMPUTE-SPHERE (Fig. 7) and for pair culling.
#pragma once

#include <span>

#include "adcc/base/types.h"

namespace adcc {

struct Sphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// The smallest sphere containing all points (up to rounding). Soundness: the returned radius
/// is recomputed as the largest distance from the returned centre to any point and then
/// rounded up, so every point is inside whatever rounding Welzl's steps suffered.
/// An empty input gives a zero sphere at the origin.
Sphere MinimumEnclosingSphere(std::span<const Vec3> points);

}  // namespace adcc
