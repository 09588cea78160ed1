#include "scene/detail/bvh_build.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/RSS.h>
#include <fcl/math/bv/utility.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include "adcc/base/errors.h"
#include "adcc/geometry/primitive_shape.h"
#include "adcc/scene/compiled_scene.h"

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

// ---- Hierarchies over primitive shapes -----------------------------------------------------

namespace adcc::internal {
namespace {

Mat3 Axes(const double* m) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m); }

// FCL's OBB::size() (the squared half diagonal), as the triangle hierarchies store it: the
// descents compare it across objects to choose which box to split.
double ObbSize(const flat::ObbNode& n) { return AsVec3(n.extent).squaredNorm(); }

double RssSize(const flat::RssNode& n) { return std::sqrt(n.l[0] * n.l[0] + n.l[1] * n.l[1]) + 2.0 * n.r; }

flat::RssNode MakeRss(const Mat3& axes, const Vec3& origin, double l0, double l1, double r) {
  flat::RssNode n{};
  CopyAxes(axes, n.axis);
  Eigen::Map<Vec3>(n.origin) = origin;
  n.l[0] = l0;
  n.l[1] = l1;
  n.r = r;
  n.size = RssSize(n);
  return n;
}

// An RSS's volume: the slab, the four half-cylinders along the sides, the sphere at the corners.
double RssVolume(double l0, double l1, double r) {
  return 2.0 * r * l0 * l1 + M_PI * r * r * (l0 + l1) + 4.0 / 3.0 * M_PI * r * r * r;
}

// Columns (a, b, a x b): a right-handed frame whose first two axes span the rectangle.
Mat3 Frame(const Vec3& a, const Vec3& b) {
  Mat3 F;
  F.col(0) = a;
  F.col(1) = b;
  F.col(2) = a.cross(b);
  return F;
}

flat::RssNode LeafRss(const flat::ShapeRecord& s) {
  const Mat3 A = ShapeAxes(s);
  const Vec3 c = ShapeCenter(s);
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: {
      // The rectangle spans the two largest sides at the box's mid-plane; the smallest half
      // size is the radius: every point of the box is within it of the rectangle.
      int m = 0;
      for (int k = 1; k < 3; ++k)
        if (s.half[k] < s.half[m]) m = k;
      const int a = (m + 1) % 3, b = (m + 2) % 3;
      return MakeRss(Frame(A.col(a), A.col(b)), c - s.half[a] * A.col(a) - s.half[b] * A.col(b), 2.0 * s.half[a],
                     2.0 * s.half[b], s.half[m]);
    }
    case ShapeKind::kSphere: return MakeRss(A, c, 0.0, 0.0, s.radius);
    case ShapeKind::kCapsule:
      return MakeRss(Frame(A.col(2), A.col(0)), c - s.half_length * A.col(2), 2.0 * s.half_length, 0.0, s.radius);
    case ShapeKind::kCylinder: {
      // As its axis swept by the radius (a capsule around it), or as the square around its
      // mid-section swept by half its length: whichever is smaller.
      const double h = s.half_length, r = s.radius;
      if (RssVolume(2.0 * h, 0.0, r) <= RssVolume(2.0 * r, 2.0 * r, h))
        return MakeRss(Frame(A.col(2), A.col(0)), c - h * A.col(2), 2.0 * h, 0.0, r);
      return MakeRss(A, c - r * A.col(0) - r * A.col(1), 2.0 * r, 2.0 * r, h);
    }
  }
  ADCC_DEMAND(false);
  return {};
}

flat::ObbNode LeafObb(const flat::ShapeRecord& s) {
  flat::ObbNode n{};
  std::copy(s.axis, s.axis + 9, n.axis);
  std::copy(s.center, s.center + 3, n.center);
  std::copy(s.half, s.half + 3, n.extent);
  n.size = ObbSize(n);
  return n;
}

// Corners of an RSS's rectangle: with the radius, their hull swept by r is the RSS.
std::array<Vec3, 4> RectCorners(const flat::RssNode& n) {
  const Mat3 A = Axes(n.axis);
  const Vec3 o = AsVec3(n.origin);
  return {o, o + n.l[0] * A.col(0), o + n.l[1] * A.col(1), o + n.l[0] * A.col(0) + n.l[1] * A.col(1)};
}

std::array<Vec3, 8> BoxCorners(const flat::ObbNode& n) {
  const Mat3 A = Axes(n.axis);
  std::array<Vec3, 8> p;
  for (int i = 0; i < 8; ++i)
    p[i] = AsVec3(n.center) + ((i & 1) ? 1.0 : -1.0) * n.extent[0] * A.col(0) +
           ((i & 2) ? 1.0 : -1.0) * n.extent[1] * A.col(1) + ((i & 4) ? 1.0 : -1.0) * n.extent[2] * A.col(2);
  return p;
}

struct ShapeTreeBuild {
  std::span<const flat::ShapeRecord> shapes;
  std::vector<flat::RssNode> leaf_rss;
  std::vector<flat::ObbNode> leaf_obb;
  std::vector<flat::RssNode>& rss;
  std::vector<flat::ObbNode>& obb;

  // Fills node `at` (already allocated in both arrays) over leaves [begin, end) of `order`.
  void Node(int32_t at, std::vector<uint32_t>& order, size_t begin, size_t end) {
    if (end - begin == 1) {
      const uint32_t s = order[begin];
      rss[at] = leaf_rss[s];
      obb[at] = leaf_obb[s];
      rss[at].child = obb[at].child = -static_cast<int32_t>(s) - 1;
      return;
    }
    // RSS: fitted to the children's rectangle corners, grown until each corner is inside by the
    // margin, then by the largest leaf radius (a leaf is within its radius of its corners' hull,
    // which is inside the fitted rectangle's r-sweep). OBB: fitted to the leaf boxes' corners.
    std::vector<Vec3> rect_points, box_points;
    double leaf_r = 0.0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (size_t k = begin; k < end; ++k) {
      const uint32_t s = order[k];
      for (const Vec3& p : RectCorners(leaf_rss[s])) rect_points.push_back(p);
      for (const Vec3& p : BoxCorners(leaf_obb[s])) box_points.push_back(p);
      leaf_r = std::max(leaf_r, leaf_rss[s].r);
      lo = lo.cwiseMin(AsVec3(leaf_obb[s].center));
      hi = hi.cwiseMax(AsVec3(leaf_obb[s].center));
    }
    fcl::RSSd fr;
    fcl::fit(rect_points.data(), static_cast<int>(rect_points.size()), fr);
    flat::RssNode& rn = rss[at];
    rn = MakeRss(fr.axis, fr.To, fr.l[0], fr.l[1], fr.r);
    double worst = 0.0;
    for (const Vec3& p : rect_points) worst = std::max(worst, RssExcess(rn, p));
    rn.r += std::max(0.0, worst) + leaf_r;
    rn.r += Margin(RssSize(rn));
    rn.size = RssSize(rn);
    fcl::OBBd fo;
    fcl::fit(box_points.data(), static_cast<int>(box_points.size()), fo);
    flat::ObbNode& on = obb[at];
    on = flat::ObbNode{};
    CopyAxes(fo.axis, on.axis);
    Eigen::Map<Vec3>(on.center) = fo.To;
    Eigen::Map<Vec3>(on.extent) = fo.extent;
    worst = 0.0;
    for (const Vec3& p : box_points) worst = std::max(worst, ObbExcess(on, p));
    const double grow = std::max(0.0, worst) + Margin(ObbSize(on));
    for (double& e : on.extent) e += grow;
    on.size = ObbSize(on);
    // Median split of the shapes' centres along their widest spread.
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const size_t mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + long(begin), order.begin() + long(mid), order.begin() + long(end),
                     [&](uint32_t x, uint32_t y) { return leaf_obb[x].center[axis] < leaf_obb[y].center[axis]; });
    const auto child = static_cast<int32_t>(rss.size());
    rss[at].child = obb[at].child = child;
    rss.resize(rss.size() + 2);
    obb.resize(obb.size() + 2);
    Node(child, order, begin, mid);
    Node(child + 1, order, mid, end);
  }
};

}  // namespace

std::array<Vec3, 8> ShapeCorners(const flat::ShapeRecord& s) { return BoxCorners(LeafObb(s)); }

void BuildShapeHierarchies(std::span<const flat::ShapeRecord> shapes, std::vector<flat::RssNode>& rss,
                           std::vector<flat::ObbNode>& obb) {
  ADCC_DEMAND(!shapes.empty());
  ShapeTreeBuild t{shapes, {}, {}, rss, obb};
  for (const flat::ShapeRecord& s : shapes) {
    flat::RssNode r = LeafRss(s);
    r.r += Margin(r.size);  // the leaf's own rounding (its corners are at exactly r in exact arithmetic)
    r.size = RssSize(r);
    t.leaf_rss.push_back(r);
    flat::ObbNode o = LeafObb(s);
    for (double& e : o.extent) e += Margin(o.size);
    o.size = ObbSize(o);
    t.leaf_obb.push_back(o);
  }
  std::vector<uint32_t> order(shapes.size());
  for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  rss.assign(1, flat::RssNode{});
  obb.assign(1, flat::ObbNode{});
  t.Node(0, order, 0, order.size());
}

}  // namespace adcc::internal
