#include "adcc/geometry/triangle_mesh.h"

namespace adcc {

void TriangleMesh::Append(const TriangleMesh& other, const Pose& X_FO) {
  const auto base = static_cast<uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Vec3& p_OV : other.vertices) vertices.push_back(X_FO * p_OV);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::Transform(const Pose& X) {
  for (Vec3& p : vertices) p = X * p;
}

std::pair<Vec3, Vec3> TriangleMesh::Bounds() const {
  if (vertices.empty()) return {Vec3::Zero(), Vec3::Zero()};
  Vec3 lo = vertices[0], hi = vertices[0];
  for (const Vec3& p : vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

}  // namespace adcc
