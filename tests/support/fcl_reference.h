// Reference answers from FCL's own queries on the same geometry, for property tests: the
// triangles, or FCL's solid primitives for an object of shapes (flat::ShapeRecord).
#pragma once

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/detail/fcl_solid.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::test {

class FclReference {
 public:
  explicit FclReference(const CompiledScene& scene) : scene_(scene) {
    for (const auto& o : scene.objects()) {
      auto& parts = parts_.emplace_back();
      if (o.shape_count > 0) {
        for (const auto& s : scene.shapes(o)) parts.push_back(internal::FclSolidOf(s));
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
