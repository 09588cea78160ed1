// A solid primitive kept exact (issue 32 item 2): box, sphere, cylinder or capsule, placed in
// its object's frame. Obstacles made of these are compiled as shapes, not tessellated, and the
// checkers bound their distance to a robot's RSSs and triangles directly
// (proximity/detail/shape_distance.h).
#pragma once

#include <cstdint>
#include <string>

#include "adcc/base/types.h"
#include "adcc/geometry/triangle_mesh.h"

namespace adcc {

/// Same values as flat::ShapeRecord::kind.
enum class ShapeKind : int32_t { kBox = 1, kSphere = 2, kCylinder = 3, kCapsule = 4 };

/// "box", "sphere", "cylinder", "capsule".
const char* ShapeKindName(ShapeKind kind);

/// A solid primitive, centred at X_OS's origin. Cylinders and capsules run along X_OS's z
/// axis (URDF's and shape_msgs' convention); a capsule is the cylinder plus a hemisphere of
/// its radius on each end (total extent length + 2 radius).
struct PrimitiveShape {
  ShapeKind kind = ShapeKind::kBox;
  Vec3 box_size = Vec3::Zero();  ///< full side lengths (box)
  double radius = 0.0;           ///< sphere, cylinder, capsule
  double length = 0.0;           ///< cylinder and capsule: between the end faces (centres)
  Pose X_OS = Pose::Identity();  ///< pose in the object frame O

  static PrimitiveShape Box(const Vec3& size, const Pose& X = Pose::Identity());
  static PrimitiveShape Sphere(double radius, const Pose& X = Pose::Identity());
  static PrimitiveShape Cylinder(double radius, double length, const Pose& X = Pose::Identity());
  static PrimitiveShape Capsule(double radius, double length, const Pose& X = Pose::Identity());

  /// Half extents of the shape's tight box in its own frame S (a box's half sizes; a capsule's
  /// z extent includes its caps).
  Vec3 HalfExtents() const;
};

/// Throws std::invalid_argument naming what is wrong (a size that is not positive and finite,
/// a pose that is not a finite rigid transform); `what` prefixes the message.
void ValidateShape(const PrimitiveShape& s, const std::string& what);

/// The shape as triangles that contain it (geometry/shapes.h), in the object frame: for
/// display, export, and where a caller asks for tessellation.
TriangleMesh TessellateShape(const PrimitiveShape& s);

}  // namespace adcc
