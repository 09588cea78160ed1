// Distance lower bounds for primitive shapes (issue 32 item 2): a robot's triangle (or another
// shape) against a solid box, sphere, cylinder or capsule kept exact in the compiled scene.
//
// Support functions make any direction a proof. For convex sets P and Q and any vector u != 0,
//   dist(P, Q) >= (min_{y in Q} u.y - max_{x in P} u.x) / |u|,
// because P and Q lie on either side of the slab between the two support planes. So the
// direction needs no accuracy for soundness, only for tightness. The directions tried:
// - a capsule: the closest pairs of its axis segment and the triangle (edges against the
//   segment, the segment's ends against the triangle), among which is the closest pair: exact;
// - a cylinder: the same pairs, then as for a box;
// - a box, sphere or cylinder: the triangle's normal and the flat faces' normals, then
//   alternating projections between the two sets (closed-form projections onto each kind)
//   until the gap and the distance of the projected pair agree to 1e-7 + 1e-4 of it; FCL's GJK
//   (gjk_solver_indep) for what has not converged in 16 rounds.
// A triangle vertex inside the shape, or a capsule's or cylinder's axis crossing the triangle,
// is a contact (0, always a lower bound). Overlapping sets have every gap <= 0, so the bound is 0.
// Collision against the shape is therefore exact to that tolerance, and never missed.
//
// Rounding: the gap is a few dot products of coordinates no larger than the query's scale, so
// its computed value exceeds the exact one by at most ~10 u scale (u = 2^-53); the caller
// subtracts DistanceSlack(scale) = 1e-12 (1 + scale), as for triangles (PairView::Lower).
#pragma once

#include <array>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::internal {

/// max over the shape of u.x, the shape in its own frame S (centred, along its axes).
double ShapeSupport(const flat::ShapeRecord& s, const Vec3& u);

/// Lower bound (before slack; >= 0, 0 for contact) on the distance between the triangle
/// (p[0], p[1], p[2]), given in the shape's frame S, and the solid shape.
double TriangleShapeLowerBound(const std::array<Vec3, 3>& p, const flat::ShapeRecord& s);

/// Lower bound (before slack; >= 0) on the distance between two shapes, shape b placed in a's
/// frame S_a by (R, t). Separating directions only (the centres' and both shapes' axes), no
/// GJK: no compiled scene tests a shape against a shape today (shapes are fixed obstacles, and
/// fixed-fixed pairs are rigid), so this is the sound fallback, not a fast path.
double ShapeShapeLowerBound(const flat::ShapeRecord& a, const flat::ShapeRecord& b, const Mat3& R, const Vec3& t);

}  // namespace adcc::internal
