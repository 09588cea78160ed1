// A compiled shape as FCL's own solid (fcl::Box, Sphere, Cylinder, Capsule) and its pose in its
// object's frame: what the references that check adcc against FCL build (tests/support,
// bench/support). Not used by the checkers.
#pragma once

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <memory>
#include <utility>

#include "adcc/geometry/primitive_shape.h"
#include "adcc/scene/flat_layout.h"

namespace adcc::internal {

inline std::pair<std::shared_ptr<fcl::CollisionGeometryd>, fcl::Transform3d> FclSolidOf(const flat::ShapeRecord& s) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: g = std::make_shared<fcl::Boxd>(2 * s.half[0], 2 * s.half[1], 2 * s.half[2]); break;
    case ShapeKind::kSphere: g = std::make_shared<fcl::Sphered>(s.radius); break;
    case ShapeKind::kCylinder: g = std::make_shared<fcl::Cylinderd>(s.radius, 2 * s.half_length); break;
    case ShapeKind::kCapsule: g = std::make_shared<fcl::Capsuled>(s.radius, 2 * s.half_length); break;
  }
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.axis);
  X.translation() = Eigen::Vector3d(s.center[0], s.center[1], s.center[2]);
  return {g, X};
}

}  // namespace adcc::internal
