#include "scene/detail/bvh_build.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/RSS.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

#include "adcc/base/errors.h"

namespace adcc::internal {
namespace {

template <typename BV>
std::shared_ptr<fcl::BVHModel<BV>> Build(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  auto model = std::make_shared<fcl::BVHModel<BV>>();
  // FCL allocates with new(std::nothrow) and reports a failure as a return code: that is an
  // input too large for memory (an upload, in adccd), answered as out of memory, not an
  // invariant to abort on. Any other failure is ours.
  auto step = [](int rc) {
    if (rc == fcl::BVH_ERR_MODEL_OUT_OF_MEMORY) throw std::bad_alloc();
    ADCC_DEMAND(rc == fcl::BVH_OK);
  };
  // FCL counts in int (and doubles its arrays as they fill).
  constexpr size_t kMaxCount = size_t{1} << 29;
  if (triangles.size() > kMaxCount || vertices.size() > kMaxCount)
    throw std::length_error("a mesh of " + std::to_string(triangles.size()) + " triangles and " +
                            std::to_string(vertices.size()) + " vertices is past FCL's int counts");
  step(model->beginModel());
  step(model->addSubModel(vertices, triangles));
  step(model->endModel());
  return model;
}

// FCL keeps children at first_child and first_child + 1; a leaf's triangle is its
// primitiveId(), an index into the original (unpermuted) triangle list (DEPENDENCIES.md).
template <typename Node>
int32_t ChildLink(const Node& n) {
  return n.isLeaf() ? -(n.primitiveId() + 1) : n.leftChild();
}

void CopyAxes(const fcl::Matrix3d& R, double* out) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> M(out);
  M = R;
}

// Soundness: FCL fits BVs in floating point, so a vertex may poke out of its BV by a few
// ulps. Every node is grown until each vertex of its subtree is inside by a positive margin,
// so that a BV distance is never larger than the distance of what it bounds.
template <typename Node, typename Excess, typename Grow>
void EnsureContainment(const TriangleMesh& mesh, std::vector<Node>& nodes, Excess excess, Grow grow) {
  std::vector<uint32_t> tris;
  tris.reserve(mesh.triangles.size());
  auto visit = [&](auto&& self, int32_t index) -> void {
    const size_t begin = tris.size();
    Node& n = nodes[index];
    if (n.child < 0) {
      tris.push_back(static_cast<uint32_t>(-(n.child + 1)));
    } else {
      self(self, n.child);
      self(self, n.child + 1);
    }
    double worst = 0.0;
    for (size_t k = begin; k < tris.size(); ++k)
      for (uint32_t v : mesh.triangles[tris[k]]) worst = std::max(worst, excess(n, mesh.vertices[v]));
    grow(n, worst);
  };
  visit(visit, 0);
}

double RssExcess(const flat::RssNode& n, const Vec3& p) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(n.axis);
  const Vec3 local = R.transpose() * (p - Eigen::Map<const Vec3>(n.origin));
  const double dx = local.x() - std::clamp(local.x(), 0.0, n.l[0]);
  const double dy = local.y() - std::clamp(local.y(), 0.0, n.l[1]);
  return std::sqrt(dx * dx + dy * dy + local.z() * local.z()) - n.r;
}

double ObbExcess(const flat::ObbNode& n, const Vec3& p) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(n.axis);
  const Vec3 local = R.transpose() * (p - Eigen::Map<const Vec3>(n.center));
  return (local.cwiseAbs() - Eigen::Map<const Vec3>(n.extent)).maxCoeff();
}

// The margin: relative to the node's size, far above the rounding of the excess itself.
double Margin(double size) { return 1e-12 * std::max(1.0, size); }

}  // namespace

void BuildRssHierarchy(const TriangleMesh& mesh, std::vector<flat::RssNode>& out) {
  auto model = Build<fcl::RSSd>(mesh);
  out.resize(model->getNumBVs());
  for (int i = 0; i < model->getNumBVs(); ++i) {
    const auto& n = model->getBV(i);
    flat::RssNode& r = out[i];
    CopyAxes(n.bv.axis, r.axis);
    Eigen::Map<Vec3>(r.origin) = n.bv.To;
    r.l[0] = n.bv.l[0];
    r.l[1] = n.bv.l[1];
    r.r = n.bv.r;
    r.size = n.bv.size();
    r.child = ChildLink(n);
    r.reserved = 0;
  }
  EnsureContainment(mesh, out, RssExcess, [](flat::RssNode& n, double worst) {
    n.r += std::max(0.0, worst) + Margin(n.size);
  });
}

void BuildObbHierarchy(const TriangleMesh& mesh, std::vector<flat::ObbNode>& out) {
  auto model = Build<fcl::OBBd>(mesh);
  out.resize(model->getNumBVs());
  for (int i = 0; i < model->getNumBVs(); ++i) {
    const auto& n = model->getBV(i);
    flat::ObbNode& o = out[i];
    CopyAxes(n.bv.axis, o.axis);
    Eigen::Map<Vec3>(o.center) = n.bv.To;
    Eigen::Map<Vec3>(o.extent) = n.bv.extent;
    o.size = n.bv.size();
    o.child = ChildLink(n);
    o.reserved = 0;
  }
  EnsureContainment(mesh, out, ObbExcess, [](flat::ObbNode& n, double worst) {
    const double grow = std::max(0.0, worst) + Margin(n.size);
    for (double& e : n.extent) e += grow;
  });
}

}  // namespace adcc::internal
