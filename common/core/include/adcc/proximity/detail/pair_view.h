// The relative placement of two objects and their flat data, with the BV and leaf distance
// primitives every distance query uses (FCL's rectDistance and triDistance; the shape bounds of
// shape_distance.h for objects of primitive shapes).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/detail/flat_access.h"
#include "adcc/proximity/detail/rss_lower_bound.h"
#include "adcc/proximity/detail/shape_distance.h"

namespace adcc::internal {

// The relative placement of object b in object a, and their flat data, for one query.
struct PairView {
  std::span<const flat::RssNode> na, nb;
  std::span<const flat::Vertex> va, vb;
  std::span<const flat::Triangle> ta, tb;
  std::span<const flat::ShapeRecord> sa, sb;  // empty for objects of triangles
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
    sa = s.shapes(oa);
    sb = s.shapes(ob);
    R_AB = X_AB.linear();
    p_AB = X_AB.translation();
    // Coordinates involved are at most this large (object frames to the BVs, plus the offset).
    const double scale =
        p_AB.norm() + AsVec3(na[0].origin).norm() + AsVec3(nb[0].origin).norm() + na[0].size + nb[0].size;
    slack = DistanceSlack(scale);
    // Single precision only where every coordinate converts without overflow, with a wide
    // margin (nodes lie within a few root sizes of the root); FCL's double distance elsewhere.
    single_ = scale < 1e15;
    Place();
  }

  // A bare placement without objects, for the BV primitives alone (tests, microbenchmarks).
  PairView(const Pose& X_AB, double slack_) : R_AB(X_AB.linear()), p_AB(X_AB.translation()), slack(slack_) {
    single_ = p_AB.norm() < 1e15;
    Place();
  }

  // Node n2 relative to n1: rectangle 2 is T + R [0, l2[0]] x [0, l2[1]] x {0} in rectangle 1's
  // frame (FCL's convention for rectDistance).
  struct Relative {
    Mat3 R;
    Vec3 T;
  };
  Relative Relate(const flat::RssNode& n1, const flat::RssNode& n2) const {
    const auto A1 = internal::Axes(n1.axis);
    return {A1.transpose() * (R_AB * internal::Axes(n2.axis)),
            A1.transpose() * (R_AB * AsVec3(n2.origin) + p_AB - AsVec3(n1.origin))};
  }

  // RSS-RSS distance: the rectangles' distance (FCL's rectDistance, in rss1's frame) minus
  // both radii, clamped at 0 (FCL's RSS distance without constructing fcl::RSS objects).
  double BvDistance(const flat::RssNode& n1, const flat::RssNode& n2) const {
    return BvDistance(n1, n2, Relate(n1, n2));
  }
  double BvDistance(const flat::RssNode& n1, const flat::RssNode& n2, const Relative& x) const {
    const double d = fcl::rectDistance<double>(x.R, x.T, n1.l, n2.l) - (n1.r + n2.r);
    return d < 0.0 ? 0.0 : d;
  }

  // What the descents test BV pairs with: lower bounds for `count` (<= RssLanes::kMax) node
  // pairs (ij[k] = (node of a, node of b)). One pair alone takes BvDistance: the lane kernel
  // costs about as much for one lane as for eight (bench/results/table1_bv.md), so it pays
  // from two. So do objects with coordinates near 1e15 and beyond. Both are sound after the
  // caller's slack.
  void BvBounds(const std::pair<int32_t, int32_t>* ij, int count, double* out) const {
    if (count == 1 || !single_) {
      for (int k = 0; k < count; ++k) out[k] = BvDistance(na[ij[k].first], nb[ij[k].second]);
      return;
    }
    BvLowerBounds(ij, count, out);
  }

  // A descent's step: takes up to RssLanes::kMax pairs off the top of `stack` into `batch` and
  // bounds them into `bound` (BvBounds); returns how many.
  int BoundTop(std::vector<std::pair<int32_t, int32_t>>& stack, std::pair<int32_t, int32_t>* batch,
               double* bound) const {
    const int count = static_cast<int>(std::min<size_t>(stack.size(), RssLanes::kMax));
    std::copy(stack.end() - count, stack.end(), batch);
    stack.resize(stack.size() - count);
    BvBounds(batch, count, bound);
    return count;
  }

  // Lower bounds on BvDistance for `count` (<= RssLanes::kMax) node pairs at once: the
  // single-precision bound (rss_lower_bound.h), several pairs per instruction. Sound like
  // BvDistance (never above the exact distance; the caller's slack covers the axes'
  // orthonormality to ~1e-15 for both); within about 64 u times the data's magnitude (u =
  // 2^-24) and a few percent of it on the BV pairs of real checks.
  void BvLowerBounds(const std::pair<int32_t, int32_t>* ij, int count, double* out) const {
    // Per thread, zeroed once: lanes past `count` hold an earlier call's pairs (finite values,
    // computed and ignored), so only `count` lanes are converted.
    static thread_local RssLanes lanes_{};
    for (int k = 0; k < count; ++k) {
      const auto [i, j] = ij[k];
      const flat::RssNode& n1 = na[i];
      const flat::RssNode& n2 = nb[j];
      for (int e = 0; e < 9; ++e) {
        lanes_.v[RssLanes::kA1 + e][k] = static_cast<float>(n1.axis[e]);
        lanes_.v[RssLanes::kA2 + e][k] = static_cast<float>(n2.axis[e]);
      }
      for (int e = 0; e < 3; ++e) {
        lanes_.v[RssLanes::kO1 + e][k] = static_cast<float>(n1.origin[e]);
        lanes_.v[RssLanes::kO2 + e][k] = static_cast<float>(n2.origin[e]);
      }
      for (int e = 0; e < 2; ++e) {
        lanes_.v[RssLanes::kL1 + e][k] = static_cast<float>(n1.l[e]);
        lanes_.v[RssLanes::kL2 + e][k] = static_cast<float>(n2.l[e]);
      }
      lanes_.v[RssLanes::kR][k] = static_cast<float>(n1.r + n2.r);
    }
    RssLowerBounds(placement_, lanes_, count, out);
  }

  // Cheap lower bounds on BvDistance, for rejections that cannot change a query's answer.
  // Their rounding error (a few ulps of the coordinates) is far below `slack`, which every
  // returned bound subtracts (Lower), so a pair rejected because its computed bound is >= a
  // value v has true distance >= v - slack.
  //
  // Enclosing spheres: an RSS lies within r + half the rectangle's diagonal of its rectangle's
  // centre. Needs no relative rotation: 21 multiplications and three square roots.
  double SphereLower(const flat::RssNode& n1, const flat::RssNode& n2) const {
    const Vec3 c1 = RectCentre(n1);
    const Vec3 c2 = R_AB * RectCentre(n2) + p_AB;
    return (c2 - c1).norm() - (EnclosingRadius(n1) + EnclosingRadius(n2));
  }
  // The radius of that sphere, from the extents the RSS distance uses. Not from `size`, which
  // only steers descents: a mesh node's r grows after FCL's size is taken, when the builder
  // makes it contain every vertex (bvh_build.cc), so size / 2 may fall short of the RSS.
  static double EnclosingRadius(const flat::RssNode& n) {
    return 0.5 * std::sqrt(n.l[0] * n.l[0] + n.l[1] * n.l[1]) + n.r;
  }
  // Separating axes: the gap between the two rectangles along each of the six face normals
  // and edge directions (as in the OBB overlap test, with a flat third extent), minus the
  // radii. Any unit axis gives a lower bound on the distance between two convex sets.
  static double AxesLower(const flat::RssNode& n1, const flat::RssNode& n2, const Relative& x) {
    const Vec3 h1(0.5 * n1.l[0], 0.5 * n1.l[1], 0.0);
    const Vec3 h2(0.5 * n2.l[0], 0.5 * n2.l[1], 0.0);
    const Vec3 D = x.T + x.R * h2 - h1;  // centre 2 - centre 1, frame 1
    const Mat3 Ra = x.R.cwiseAbs();
    const Vec3 g1 = D.cwiseAbs() - h1 - Ra * h2;
    const Vec3 g2 = (x.R.transpose() * D).cwiseAbs() - h2 - Ra.transpose() * h1;
    return std::max(g1.maxCoeff(), g2.maxCoeff()) - (n1.r + n2.r);
  }
  static Vec3 RectCentre(const flat::RssNode& n) {
    const auto A = internal::Axes(n.axis);
    return AsVec3(n.origin) + A.col(0) * (0.5 * n.l[0]) + A.col(1) * (0.5 * n.l[1]);
  }

  // Leaves in a's and b's index spaces: triangles, or shapes for an object of shapes.
  size_t LeavesA() const { return sa.empty() ? ta.size() : sa.size(); }
  size_t LeavesB() const { return sb.empty() ? tb.size() : sb.size(); }

  // The distance (before slack) between leaf i of a and leaf j of b: two triangles' exact
  // distance, or a shape's lower bound (shape_distance.h).
  double ElementDistance(uint32_t i, uint32_t j) const {
    if (sa.empty() && sb.empty()) [[likely]]
      return TriDistance(i, j);
    return ShapeElementDistance(i, j);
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

  // The two BV pairs below (i, j) (not both leaves): the split node's children with the other.
  std::array<std::pair<int32_t, int32_t>, 2> Split(int32_t i, int32_t j) const {
    const flat::RssNode& n1 = na[i];
    const flat::RssNode& n2 = nb[j];
    if (SplitFirst(n1, n2)) return {{{n1.child, j}, {n1.child + 1, j}}};
    return {{{i, n2.child}, {i, n2.child + 1}}};
  }

  // The triangle distance below a pair of leaves (counted in `counters`), or -1 when either
  // node has children.
  double LeafDistance(int32_t i, int32_t j, CheckStats& counters) const {
    const flat::RssNode& n1 = na[i];
    const flat::RssNode& n2 = nb[j];
    if (!flat::IsLeaf(n1.child) || !flat::IsLeaf(n2.child)) return -1.0;
    ++counters.tri_tests;
    return ElementDistance(flat::LeafTriangle(n1.child), flat::LeafTriangle(n2.child));
  }

 private:
  // Leaves with a shape on either side, out of line (shape_distance.cc): the triangle brought
  // into the shape's frame, or two shapes placed in a's shape frame.
  double ShapeElementDistance(uint32_t i, uint32_t j) const;

  void Place() {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) placement_.M[3 * r + c] = static_cast<float>(R_AB(r, c));
      placement_.p[r] = static_cast<float>(p_AB[r]);
    }
  }

  RssPlacement placement_;
  bool single_ = true;  // the single-precision bound may be used (coordinates far below float's range)
};

}  // namespace adcc::internal
