// Tessellation of URDF primitives into triangles that *contain* the true shape
// (circumscribed), so that no contact with the URDF's primitive can be missed: a checker
// working on the triangles is conservative with respect to the primitive.
#pragma once

#include "adcc/geometry/triangle_mesh.h"

namespace adcc {

/// Default number of segments around a circle (cylinder, sphere longitude) and of stacks
/// (sphere latitude). 24 segments circumscribe with a radial excess of 1/cos(pi/24)-1 = 0.86%.
inline constexpr int kCircleSegments = 24;
inline constexpr int kSphereStacks = 12;

/// Box of full side lengths `size`, centred at the origin: 12 triangles.
TriangleMesh MakeBox(const Vec3& size);

/// Cylinder of `radius` and `length` along z, centred at the origin. The polygon's edges are
/// tangent to the circle (vertex radius r / cos(pi / segments)), so the prism contains the
/// cylinder.
TriangleMesh MakeCylinder(double radius, double length, int segments = kCircleSegments);

/// Cone of base `radius` and `length` along z, centred at the origin as shape_msgs/SolidPrimitive
/// places it (base at z = -length/2, apex at +length/2): a pyramid over the circumscribed polygon
/// of the base, which contains the cone (the hull of the apex and a set containing the base).
TriangleMesh MakeCone(double radius, double length, int segments = kCircleSegments);

/// Sphere of `radius` at the origin: a UV polyhedron whose faces all lie outside the sphere
/// (every face plane's distance from the centre is >= radius).
TriangleMesh MakeSphere(double radius, int segments = kCircleSegments, int stacks = kSphereStacks);

/// Torus around z: `major` radius to the tube centre, `minor` tube radius, circumscribed in
/// both directions. `major_segments * minor_segments * 2` triangles.
TriangleMesh MakeTorus(double major, double minor, int major_segments, int minor_segments);

}  // namespace adcc
