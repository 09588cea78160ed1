// The peer's state validity checker (issue 9): FCL 0.7 over the compiled scene's objects
// (BVHModel<OBBRSS> of the very same triangles, FCL's own solids for an object of primitive
// shapes) and the candidate pairs adcc tests at epsilon 0, plain overlap, first hit stops.
// Benchmarks only.
#pragma once

#include <fcl/narrowphase/collision.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/detail/fcl_solid.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::bench {

// FCL's own BVH (OBBRSS) of object `o`'s triangles, in the object's frame.
inline std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> FclMeshOf(const CompiledScene& s, size_t o) {
  const auto& rec = s.objects()[o];
  auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  for (const auto& p : s.vertices(rec)) v.emplace_back(p.p[0], p.p[1], p.p[2]);
  for (const auto& tr : s.triangles(rec)) t.emplace_back(tr.v[0], tr.v[1], tr.v[2]);
  m->beginModel();
  m->addSubModel(v, t);
  m->endModel();
  return m;
}

// FCL over the compiled scene's objects and candidate pairs: plain overlap, first hit stops.
class FclChecker {
 public:
  explicit FclChecker(const CompiledScene& s) : s_(s) {
    for (size_t o = 0; o < s.objects().size(); ++o) {
      auto& parts = objects_.emplace_back();
      if (s.objects()[o].shape_count == 0) {
        parts.push_back({std::make_unique<fcl::CollisionObjectd>(FclMeshOf(s, o)), Pose::Identity()});
        continue;
      }
      for (const auto& sh : s.shapes(s.objects()[o])) {
        auto [g, X] = internal::FclSolidOf(sh);
        parts.push_back({std::make_unique<fcl::CollisionObjectd>(g), Pose(X.matrix())});
      }
    }
  }
  bool Collides(const double* q) {
    ++calls_;
    ForwardKinematics(s_, q, X_WF_);
    for (size_t o = 0; o < objects_.size(); ++o) {
      for (auto& [obj, X_OS] : objects_[o]) {
        const Pose X = X_WF_[s_.objects()[o].frame] * X_OS;
        obj->setTransform(X.linear(), X.translation());
        obj->computeAABB();
      }
    }
    const fcl::CollisionRequestd req;          // one contact, no distances: plain overlap
    for (const auto& p : s_.pairs_for(0.0)) {  // the pairs adcc tests at epsilon 0 (pruned ones never touch)
      for (const auto& [oa, Xa] : objects_[p.a])
        for (const auto& [ob, Xb] : objects_[p.b]) {
          fcl::CollisionResultd res;
          if (fcl::collide(oa.get(), ob.get(), req, res) > 0) return true;
        }
    }
    return false;
  }
  uint64_t calls() const { return calls_; }

 private:
  const CompiledScene& s_;
  std::vector<std::vector<std::pair<std::unique_ptr<fcl::CollisionObjectd>, Pose>>> objects_;  // per object, its parts
  std::vector<Pose> X_WF_;
  uint64_t calls_ = 0;
};

}  // namespace adcc::bench
