// The relative placement of two objects and their flat data, with the BV and triangle
// distance primitives every distance query uses (FCL's rectDistance and triDistance).
#pragma once

#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include "adcc/proximity/distance_queries.h"
#include "internal/flat_access.h"

namespace adcc::internal {

// The relative placement of object b in object a, and their flat data, for one query.
struct PairView {
  std::span<const flat::RssNode> na, nb;
  std::span<const flat::Vertex> va, vb;
  std::span<const flat::Triangle> ta, tb;
  Mat3 R_AB;
  Vec3 p_AB;
  double slack;

  PairView(const CompiledScene& s, uint32_t a, uint32_t b, const Pose& X_AB) {
    const auto& oa = s.objects()[a];
    const auto& ob = s.objects()[b];
    na = s.rss_nodes(oa);
    nb = s.rss_nodes(ob);
    va = s.vertices(oa);
    vb = s.vertices(ob);
    ta = s.triangles(oa);
    tb = s.triangles(ob);
    R_AB = X_AB.linear();
    p_AB = X_AB.translation();
    // Coordinates involved are at most this large (object frames to the BVs, plus the offset).
    slack = DistanceSlack(p_AB.norm() + AsVec3(na[0].origin).norm() + AsVec3(nb[0].origin).norm() + na[0].size +
                          nb[0].size);
  }

  // RSS-RSS distance: the rectangles' distance (FCL's rectDistance, in rss1's frame) minus
  // both radii, clamped at 0 (FCL's RSS distance without constructing fcl::RSS objects).
  double BvDistance(const flat::RssNode& n1, const flat::RssNode& n2) const {
    const auto A1 = internal::Axes(n1.axis);
    const Mat3 R = A1.transpose() * R_AB * internal::Axes(n2.axis);
    const Vec3 T = A1.transpose() * (R_AB * AsVec3(n2.origin) + p_AB - AsVec3(n1.origin));
    const double d = fcl::rectDistance<double>(R, T, n1.l, n2.l) - (n1.r + n2.r);
    return d < 0.0 ? 0.0 : d;
  }

  double TriDistance(uint32_t i, uint32_t j) const {
    const flat::Triangle& t1 = ta[i];
    const flat::Triangle& t2 = tb[j];
    Vec3 P, Q;
    return fcl::detail::TriangleDistance<double>::triDistance(
        internal::Point(va, t1.v[0]), internal::Point(va, t1.v[1]), internal::Point(va, t1.v[2]),
        internal::Point(vb, t2.v[0]), internal::Point(vb, t2.v[1]), internal::Point(vb, t2.v[2]), R_AB, p_AB, P, Q);
  }

  // Soundness: the computed value may exceed the true distance by rounding; subtracting the
  // slack (far above that error) makes it a lower bound again.
  double Lower(double d) const { return d > slack ? d - slack : 0.0; }

  // Which node to split: the bigger volume, as FCL and PQP do (a leaf is never split).
  bool SplitFirst(const flat::RssNode& n1, const flat::RssNode& n2) const {
    return flat::IsLeaf(n2.child) || (!flat::IsLeaf(n1.child) && n1.size > n2.size);
  }
};


}  // namespace adcc::internal
