// An owning triangle soup: the description-side geometry of one rigid object.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "adcc/base/types.h"

namespace adcc {

struct TriangleMesh {
  std::vector<Vec3> vertices;                      ///< p_FV, in the object's frame F
  std::vector<std::array<uint32_t, 3>> triangles;  ///< indices into `vertices`

  bool empty() const { return triangles.empty(); }
  size_t num_triangles() const { return triangles.size(); }

  /// Appends `other`, its vertices mapped by X_FO (pose of other's frame O in ours).
  void Append(const TriangleMesh& other, const Pose& X_FO = Pose::Identity());
  /// Maps every vertex by X (in place).
  void Transform(const Pose& X);
  /// Axis-aligned bounds (min, max); zero for an empty mesh.
  std::pair<Vec3, Vec3> Bounds() const;
};

}  // namespace adcc
