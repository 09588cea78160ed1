#include "adcc/scene/scene_digest.h"

#include <cstring>
#include <string>
#include <vector>

namespace adcc {
namespace {

/// The description as bytes: every field length-prefixed, so that no two descriptions meet.
class Bytes {
 public:
  void U64(uint64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Str(const std::string& s) {
    U64(s.size());
    Raw(s.data(), s.size());
  }
  void Pose3(const Pose& X) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) F64(X.matrix()(r, c));
  }
  void Mesh(const TriangleMesh& m) {
    U64(m.vertices.size());
    for (const Vec3& v : m.vertices) Raw(v.data(), 3 * sizeof(double));
    U64(m.triangles.size());
    for (const auto& t : m.triangles) Raw(t.data(), sizeof t);
  }
  void Shapes(const std::vector<PrimitiveShape>& shapes) {
    U64(shapes.size());
    for (const PrimitiveShape& sh : shapes) {
      U64(static_cast<uint64_t>(sh.kind));
      for (int k = 0; k < 3; ++k) F64(sh.box_size[k]);
      F64(sh.radius);
      F64(sh.length);
      Pose3(sh.X_OS);
    }
  }
  void Pairs(const std::vector<std::pair<std::string, std::string>>& pairs) {
    U64(pairs.size());
    for (const auto& [a, b] : pairs) {
      Str(a);
      Str(b);
    }
  }
  SceneId Digest() const { return SceneId::Of({reinterpret_cast<const std::byte*>(data_.data()), data_.size()}); }

 private:
  void Raw(const void* p, size_t n) {
    const size_t at = data_.size();
    data_.resize(at + n);
    if (n != 0) std::memcpy(data_.data() + at, p, n);
  }
  std::vector<char> data_;
};

}  // namespace

SceneId DescriptionDigest(const SceneDescription& scene) {
  Bytes b;
  b.Str("adcc description digest 1");
  b.U64(scene.robots.size());
  for (const RobotInstance& r : scene.robots) {
    b.Str(r.robot.name);
    b.Str(r.robot.root_link);
    b.Pose3(r.X_WB);
    b.U64(r.moving_obstacle);
    b.U64(r.robot.links.size());
    for (const LinkDescription& l : r.robot.links) {
      b.Str(l.name);
      b.Mesh(l.collision);
    }
    b.U64(r.robot.joints.size());
    for (const JointDescription& j : r.robot.joints) {
      b.Str(j.name);
      b.U64(static_cast<uint64_t>(j.type));
      b.Str(j.parent_link);
      b.Str(j.child_link);
      b.Pose3(j.X_PJ);
      for (int k = 0; k < 3; ++k) b.F64(j.axis[k]);
      b.F64(j.lower);
      b.F64(j.upper);
      b.U64(j.mimic.has_value());
      if (j.mimic) {
        b.Str(j.mimic->joint);
        b.F64(j.mimic->multiplier);
        b.F64(j.mimic->offset);
      }
    }
    b.Pairs(r.robot.disabled_pairs);
  }
  b.U64(scene.obstacles.size());
  for (const ObstacleDescription& o : scene.obstacles) {
    b.Str(o.name);
    b.Mesh(o.mesh);
    b.Pose3(o.X_WO);
    b.Shapes(o.shapes);
  }
  b.Pairs(scene.disabled_pairs);
  b.U64(scene.exclude_adjacent);
  b.F64(scene.reference_length);
  return b.Digest();
}

}  // namespace adcc
