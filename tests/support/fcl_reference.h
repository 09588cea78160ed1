// Reference answers from FCL's own queries on the same triangles, for property tests.
#pragma once

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <memory>
#include <vector>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::test {

class FclReference {
 public:
  explicit FclReference(const CompiledScene& scene) : scene_(scene) {
    for (const auto& o : scene.objects()) {
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> v;
      std::vector<fcl::Triangle> t;
      for (const auto& p : scene.vertices(o)) v.emplace_back(p.p[0], p.p[1], p.p[2]);
      for (const auto& tr : scene.triangles(o)) t.emplace_back(tr.v[0], tr.v[1], tr.v[2]);
      m->beginModel();
      m->addSubModel(v, t);
      m->endModel();
      models_.push_back(m);
    }
  }

  void SetConfig(const Config& q) { ForwardKinematics(scene_, q.data(), X_WF_); }

  fcl::Transform3d Pose(uint32_t i) const { return fcl::Transform3d(ObjectPose(scene_, X_WF_, i).matrix()); }

  bool Collide(uint32_t a, uint32_t b) const {
    fcl::CollisionObjectd oa(models_[a], Pose(a)), ob(models_[b], Pose(b));
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    return fcl::collide(&oa, &ob, req, res) > 0;
  }

  double Distance(uint32_t a, uint32_t b) const {
    fcl::CollisionObjectd oa(models_[a], Pose(a)), ob(models_[b], Pose(b));
    fcl::DistanceRequestd req;
    req.enable_nearest_points = false;
    fcl::DistanceResultd res;
    return fcl::distance(&oa, &ob, req, res);
  }

 private:
  const CompiledScene& scene_;
  std::vector<std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>> models_;
  std::vector<adcc::Pose> X_WF_;
};

}  // namespace adcc::test
