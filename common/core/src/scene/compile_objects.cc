// Stage 2 of the scene compiler (internal/scene_build.h): objects, their geometry, hierarchies
// and motion terms.
#include <Eigen/SVD>

#include <stdexcept>
#include <string>
#include <vector>

#include "adcc/base/errors.h"
#include "scene/detail/bvh_build.h"
#include "scene/detail/scene_build.h"

namespace adcc::internal {
namespace {

// What every object gets after its geometry: its hierarchies appended, Lemma 2's motion terms
// and the spheres (COMPUTE-SPHERE, motion/compute_sphere.h) from `points` (whose hull contains
// the object), and the record itself.
void FinishObject(SceneBuild& b, flat::ObjectRecord& o, const std::vector<Vec3>& points,
                  const std::vector<flat::RssNode>& rss, const std::vector<flat::ObbNode>& obb) {
  o.rss_begin = static_cast<uint32_t>(b.out.rss.size());
  o.rss_count = static_cast<uint32_t>(rss.size());
  b.out.rss.insert(b.out.rss.end(), rss.begin(), rss.end());
  o.obb_begin = static_cast<uint32_t>(b.out.obb.size());
  o.obb_count = static_cast<uint32_t>(obb.size());
  b.out.obb.insert(b.out.obb.end(), obb.begin(), obb.end());
  const ObjectMotion motion = ComputeObjectMotion(b.tree(), points, rss, o.frame);
  Eigen::Map<Vec3>(o.sphere_center) = motion.tight.center;
  o.sphere_radius = motion.tight.radius;
  o.motion_begin = static_cast<uint32_t>(b.out.motion.size());
  o.motion_count = static_cast<uint32_t>(motion.terms.size());
  b.out.motion.insert(b.out.motion.end(), motion.terms.begin(), motion.terms.end());
  Eigen::Map<Vec3>(o.swept_center) = motion.swept.center;
  o.swept_radius = motion.swept.radius;
  o.node_alpha_begin = static_cast<uint32_t>(b.out.node_alpha.size());
  b.out.node_alpha.insert(b.out.node_alpha.end(), motion.node_alpha.begin(), motion.node_alpha.end());
  b.out.objects.push_back(o);
}

}  // namespace

void AddObject(SceneBuild& b, const std::string& name, int32_t frame, flat::ObjectKind kind, int32_t robot,
               const TriangleMesh& mesh, const std::string& source) {
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t)
      if (v >= mesh.vertices.size()) throw InputError(source, "object '" + name + "'", "triangle index out of range");
  for (const Vec3& p : mesh.vertices)
    if (!p.allFinite()) throw InputError(source, "object '" + name + "'", "non-finite vertex");
  flat::ObjectRecord o{};
  o.name = b.out.strings.Add(name);
  o.frame = frame;
  o.kind = static_cast<int32_t>(kind);
  o.robot = robot;
  o.vertex_begin = static_cast<uint32_t>(b.out.vertices.size());
  o.vertex_count = static_cast<uint32_t>(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) b.out.vertices.push_back({{p.x(), p.y(), p.z()}});
  o.triangle_begin = static_cast<uint32_t>(b.out.triangles.size());
  o.triangle_count = static_cast<uint32_t>(mesh.triangles.size());
  for (const auto& t : mesh.triangles) b.out.triangles.push_back({{t[0], t[1], t[2]}});
  std::vector<flat::RssNode> rss;
  std::vector<flat::ObbNode> obb;
  internal::BuildRssHierarchy(mesh, rss);
  internal::BuildObbHierarchy(mesh, obb);
  FinishObject(b, o, mesh.vertices, rss, obb);
}

namespace {

// The record of shape `s` placed at X_WS. The bounds read a record's axes as an exact rotation
// (their transpose as its inverse), but a pose composed from the inputs is orthonormal only to
// the inputs' accuracy (1e-6 on the wire). So the record takes the nearest rotation Q of the
// composed A, and the shape grows by |A - Q| |h| (h: its half extents), which moves no point
// of the shape by more: the stored solid contains the shape under either reading of the pose.
flat::ShapeRecord ShapeRecordOf(const PrimitiveShape& s, const Pose& X_WS) {
  const Mat3 A = X_WS.linear();
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3 Q = svd.matrixU() * svd.matrixV().transpose();
  const double grow = (A - Q).norm() * s.HalfExtents().norm() * (1.0 + 1e-9);  // Frobenius >= spectral
  flat::ShapeRecord r{};
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.axis) = Q;
  Eigen::Map<Vec3>(r.center) = X_WS.translation();
  r.kind = static_cast<int32_t>(s.kind);
  r.radius = s.kind == ShapeKind::kBox ? 0.0 : s.radius + grow;
  r.half_length = (s.kind == ShapeKind::kCylinder || s.kind == ShapeKind::kCapsule) ? 0.5 * s.length : 0.0;
  if (s.kind == ShapeKind::kCylinder) r.half_length += grow;
  // Half extents of the grown solid's tight box (a capsule's z extent includes its caps).
  Vec3 half = s.HalfExtents() + Vec3::Constant(grow);
  if (s.kind == ShapeKind::kCapsule) half = Vec3(r.radius, r.radius, r.half_length + r.radius);
  Eigen::Map<Vec3>(r.half) = half;
  return r;
}

// A rigid pose within the tolerance world updates accept (orthonormal to 1e-6, no mirror).
bool IsRigid(const Pose& X) {
  const Mat3 R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-6 &&
         R.determinant() > 0.0;
}

// An obstacle of shapes, in the world frame: its ShapeRecords and their hierarchies. A fixed
// obstacle has no motion terms; its spheres come from the shapes' box corners, whose hull
// contains every shape.
void AddShapeObject(SceneBuild& b, const ObstacleDescription& ob, const std::string& source) {
  flat::ObjectRecord o{};
  o.name = b.out.strings.Add(ob.name);
  o.frame = 0;
  o.kind = static_cast<int32_t>(flat::ObjectKind::kFixedObstacle);
  o.robot = -1;
  o.shape_begin = static_cast<uint32_t>(b.out.shapes.size());
  o.shape_count = static_cast<uint32_t>(ob.shapes.size());
  if (!IsRigid(ob.X_WO))
    throw InputError(source, "obstacle '" + ob.name + "'", "the pose is not a rigid transform (finite, orthonormal, no mirror)");
  std::vector<Vec3> corners;
  for (size_t k = 0; k < ob.shapes.size(); ++k) {
    b.out.shapes.push_back(ShapeRecordOf(ob.shapes[k], ob.X_WO * ob.shapes[k].X_OS));
    for (const Vec3& p : ShapeCorners(b.out.shapes.back())) corners.push_back(p);
  }
  std::vector<flat::RssNode> rss;
  std::vector<flat::ObbNode> obb;
  BuildShapeHierarchies(std::span<const flat::ShapeRecord>(b.out.shapes).subspan(o.shape_begin), rss, obb);
  FinishObject(b, o, corners, rss, obb);  // frame 0: no motion terms
}

}  // namespace

void ValidateObstacleShapes(const ObstacleDescription& ob, const std::string& source) {
  for (size_t k = 0; k < ob.shapes.size(); ++k) {
    try {
      ValidateShape(ob.shapes[k], "shapes[" + std::to_string(k) + "]");
    } catch (const std::invalid_argument& e) {
      throw InputError(source, "obstacle '" + ob.name + "'", e.what());
    }
  }
}

void AddFixedObstacle(SceneBuild& b, const ObstacleDescription& ob, const std::string& source) {
  const std::string el = "obstacle '" + ob.name + "'";
  if (ob.mesh.empty() && ob.shapes.empty()) throw InputError(source, el, "obstacle has no triangles or shapes");
  ValidateObstacleShapes(ob, source);
  if (ob.mesh.empty()) return AddShapeObject(b, ob, source);
  TriangleMesh world_mesh = ob.mesh;
  for (const PrimitiveShape& sh : ob.shapes) world_mesh.Append(TessellateShape(sh));
  world_mesh.Transform(ob.X_WO);
  AddObject(b, ob.name, 0, flat::ObjectKind::kFixedObstacle, -1, world_mesh, source);
}

}  // namespace adcc::internal
