// Builds RSS and OBB hierarchies with FCL's builders and flattens them into adcc's records.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "adcc/geometry/triangle_mesh.h"
#include "adcc/scene/flat_layout.h"

namespace adcc::internal {

void BuildRssHierarchy(const TriangleMesh& mesh, std::vector<flat::RssNode>& out);
void BuildObbHierarchy(const TriangleMesh& mesh, std::vector<flat::ObbNode>& out);

/// Both hierarchies over an object's shapes (issue 32 item 2), with the same topology: a
/// shape's leaf RSS is fitted to its kind (a box's two largest sides swept by the third half
/// size, a sphere as a point, a capsule as its segment, a cylinder as the tighter of those two
/// forms), its leaf OBB is its tight box; parents contain their children. Every BV contains
/// what it bounds with a positive margin, like the triangle hierarchies.
void BuildShapeHierarchies(std::span<const flat::ShapeRecord> shapes, std::vector<flat::RssNode>& rss,
                           std::vector<flat::ObbNode>& obb);

/// The 8 corners of a shape's tight box, in its object's frame: their hull contains the shape.
std::array<Vec3, 8> ShapeCorners(const flat::ShapeRecord& s);

}  // namespace adcc::internal
