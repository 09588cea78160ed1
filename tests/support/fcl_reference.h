// Reference answers from FCL's own queries on the same geometry, for property tests: the
// triangles, or FCL's solid primitives for an object of shapes (flat::ShapeRecord).
#pragma once

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "adcc/geometry/primitive_shape.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::test {

/// FCL's solid for a shape record, and its pose in the object frame.
inline std::pair<std::shared_ptr<fcl::CollisionGeometryd>, fcl::Transform3d> FclShape(const flat::ShapeRecord& s) {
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

class FclReference {
 public:
  explicit FclReference(const CompiledScene& scene) : scene_(scene) {
    for (const auto& o : scene.objects()) {
      auto& parts = parts_.emplace_back();
      if (o.shape_count > 0) {
        for (const auto& s : scene.shapes(o)) parts.push_back(FclShape(s));
        continue;
      }
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> v;
      std::vector<fcl::Triangle> t;
      for (const auto& p : scene.vertices(o)) v.emplace_back(p.p[0], p.p[1], p.p[2]);
      for (const auto& tr : scene.triangles(o)) t.emplace_back(tr.v[0], tr.v[1], tr.v[2]);
      m->beginModel();
      m->addSubModel(v, t);
      m->endModel();
      parts.emplace_back(m, fcl::Transform3d::Identity());
    }
  }

  void SetConfig(const Config& q) { ForwardKinematics(scene_, q.data(), X_WF_); }

  fcl::Transform3d Pose(uint32_t i) const { return fcl::Transform3d(ObjectPose(scene_, X_WF_, i).matrix()); }

  bool Collide(uint32_t a, uint32_t b) const {
    for (const auto& [ga, Xa] : parts_[a])
      for (const auto& [gb, Xb] : parts_[b]) {
        fcl::CollisionObjectd oa(ga, Pose(a) * Xa), ob(gb, Pose(b) * Xb);
        fcl::CollisionRequestd req;
        fcl::CollisionResultd res;
        if (fcl::collide(&oa, &ob, req, res) > 0) return true;
      }
    return false;
  }

  double Distance(uint32_t a, uint32_t b) const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& [ga, Xa] : parts_[a])
      for (const auto& [gb, Xb] : parts_[b]) {
        fcl::CollisionObjectd oa(ga, Pose(a) * Xa), ob(gb, Pose(b) * Xb);
        fcl::DistanceRequestd req;
        req.enable_nearest_points = false;
        fcl::DistanceResultd res;
        d = std::min(d, fcl::distance(&oa, &ob, req, res));
      }
    return d;
  }

 private:
  const CompiledScene& scene_;
  std::vector<std::vector<std::pair<std::shared_ptr<fcl::CollisionGeometryd>, fcl::Transform3d>>> parts_;
  std::vector<adcc::Pose> X_WF_;
};

}  // namespace adcc::test
