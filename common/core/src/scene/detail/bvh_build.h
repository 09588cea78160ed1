// Builds RSS and OBB hierarchies with FCL's builders and flattens them into adcc's records.
#pragma once

#include <vector>

#include "adcc/geometry/triangle_mesh.h"
#include "adcc/scene/flat_layout.h"

namespace adcc::internal {

void BuildRssHierarchy(const TriangleMesh& mesh, std::vector<flat::RssNode>& out);
void BuildObbHierarchy(const TriangleMesh& mesh, std::vector<flat::ObbNode>& out);

}  // namespace adcc::internal
