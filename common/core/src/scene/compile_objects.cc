// Stage 2 of the scene compiler (internal/scene_build.h): objects, their geometry, hierarchies
// and motion terms.
#include <string>
#include <vector>

#include "adcc/base/errors.h"
#include "scene/detail/bvh_build.h"
#include "scene/detail/scene_build.h"

namespace adcc::internal {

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
  o.rss_begin = static_cast<uint32_t>(b.out.rss.size());
  o.rss_count = static_cast<uint32_t>(rss.size());
  b.out.rss.insert(b.out.rss.end(), rss.begin(), rss.end());
  o.obb_begin = static_cast<uint32_t>(b.out.obb.size());
  o.obb_count = static_cast<uint32_t>(obb.size());
  b.out.obb.insert(b.out.obb.end(), obb.begin(), obb.end());
  // Lemma 2's motion terms and the spheres (COMPUTE-SPHERE, motion/compute_sphere.h).
  const ObjectMotion motion = ComputeObjectMotion(b.tree(), mesh.vertices, rss, frame);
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

}  // namespace adcc::internal
