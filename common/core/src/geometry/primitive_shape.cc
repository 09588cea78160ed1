#include "adcc/geometry/primitive_shape.h"

#include <cmath>
#include <stdexcept>

#include "adcc/geometry/shapes.h"

namespace adcc {

const char* ShapeKindName(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox: return "box";
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kCylinder: return "cylinder";
    case ShapeKind::kCapsule: return "capsule";
  }
  return "unknown";
}

PrimitiveShape PrimitiveShape::Box(const Vec3& size, const Pose& X) {
  return {.kind = ShapeKind::kBox, .box_size = size, .X_OS = X};
}
PrimitiveShape PrimitiveShape::Sphere(double radius, const Pose& X) {
  return {.kind = ShapeKind::kSphere, .radius = radius, .X_OS = X};
}
PrimitiveShape PrimitiveShape::Cylinder(double radius, double length, const Pose& X) {
  return {.kind = ShapeKind::kCylinder, .radius = radius, .length = length, .X_OS = X};
}
PrimitiveShape PrimitiveShape::Capsule(double radius, double length, const Pose& X) {
  return {.kind = ShapeKind::kCapsule, .radius = radius, .length = length, .X_OS = X};
}

Vec3 PrimitiveShape::HalfExtents() const {
  switch (kind) {
    case ShapeKind::kBox: return 0.5 * box_size;
    case ShapeKind::kSphere: return Vec3::Constant(radius);
    case ShapeKind::kCylinder: return Vec3(radius, radius, 0.5 * length);
    case ShapeKind::kCapsule: return Vec3(radius, radius, 0.5 * length + radius);
  }
  return Vec3::Zero();
}

void ValidateShape(const PrimitiveShape& s, const std::string& what) {
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(what + ": " + ShapeKindName(s.kind) + " " + name + " must be positive and finite");
  };
  switch (s.kind) {
    case ShapeKind::kBox:
      for (int k = 0; k < 3; ++k) positive(s.box_size[k], "size");
      break;
    case ShapeKind::kSphere: positive(s.radius, "radius"); break;
    case ShapeKind::kCylinder:
      positive(s.radius, "radius");
      positive(s.length, "length");
      break;
    case ShapeKind::kCapsule:
      positive(s.radius, "radius");
      // A capsule of length 0 is a sphere: allowed.
      if (!(s.length >= 0.0) || !std::isfinite(s.length))
        throw std::invalid_argument(what + ": capsule length must be >= 0 and finite");
      break;
    default: throw std::invalid_argument(what + ": unknown shape kind " + std::to_string(int(s.kind)));
  }
  const Mat3 R = s.X_OS.linear();
  if (!R.allFinite() || !s.X_OS.translation().allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-9 ||
      R.determinant() < 0.0)
    throw std::invalid_argument(what + ": the shape's pose is not a finite rigid transform");
}

TriangleMesh TessellateShape(const PrimitiveShape& s) {
  TriangleMesh m;
  switch (s.kind) {
    case ShapeKind::kBox: m = MakeBox(s.box_size); break;
    case ShapeKind::kSphere: m = MakeSphere(s.radius); break;
    case ShapeKind::kCylinder: m = MakeCylinder(s.radius, s.length); break;
    case ShapeKind::kCapsule: {
      // The union of a cylinder and its two end spheres contains the capsule.
      if (s.length > 0.0) m = MakeCylinder(s.radius, s.length);
      const TriangleMesh ball = MakeSphere(s.radius);
      for (double z : {-0.5 * s.length, 0.5 * s.length}) m.Append(ball, Pose(Eigen::Translation3d(0, 0, z)));
      break;
    }
  }
  m.Transform(s.X_OS);
  return m;
}

}  // namespace adcc
