#include "adcc/proximity/distance_queries.h"

#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include <algorithm>

#include "internal/flat_access.h"

namespace adcc {
namespace {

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

}  // namespace

double GreedyDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                      QueryCounters& counters, DistanceWorkspace& ws) noexcept {
  const PairView v(scene, a, b, X_AB);
  double best = std::numeric_limits<double>::infinity();
  auto& stack = ws.stack;
  stack.clear();
  stack.emplace_back(0, 0);
  // Fig. 4, iteratively: the minimum over the first separated BV pair on every search path
  // of a collision query; 0 as soon as a path reaches two triangles closer than epsilon.
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const flat::RssNode& n1 = v.na[i];
    const flat::RssNode& n2 = v.nb[j];
    ++counters.bv_tests;
    const double d = v.BvDistance(n1, n2);
    if (d > epsilon) {
      best = std::min(best, d);
      continue;
    }
    if (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child)) {
      ++counters.tri_tests;
      const double dt = v.TriDistance(flat::LeafTriangle(n1.child), flat::LeafTriangle(n2.child));
      if (dt <= epsilon) return 0.0;
      best = std::min(best, dt);
      continue;
    }
    if (v.SplitFirst(n1, n2)) {
      stack.emplace_back(n1.child + 1, j);
      stack.emplace_back(n1.child, j);
    } else {
      stack.emplace_back(i, n2.child + 1);
      stack.emplace_back(i, n2.child);
    }
  }
  return v.Lower(best);
}

namespace {

// Best-first branch and bound shared by the exact and approximate queries: pops the closest
// BV pair, stops when it cannot beat the best triangle pair by more than the factor
// (1 + rel_err). Returns the lower bound min(best triangle, smallest unexplored BV distance).
double BestFirst(const PairView& v, double rel_err, QueryCounters& counters, DistanceWorkspace& ws,
                 TrianglePairCache* cache) {
  double ub = std::numeric_limits<double>::infinity();
  int32_t best_a = -1, best_b = -1;
  if (cache != nullptr && cache->tri_a >= 0 && static_cast<size_t>(cache->tri_a) < v.ta.size() &&
      cache->tri_b >= 0 && static_cast<size_t>(cache->tri_b) < v.tb.size()) {
    ++counters.tri_tests;
    ub = v.TriDistance(cache->tri_a, cache->tri_b);
    best_a = cache->tri_a;
    best_b = cache->tri_b;
  }
  auto& heap = ws.heap;
  heap.clear();
  ++counters.bv_tests;
  heap.push_back({v.BvDistance(v.na[0], v.nb[0]), 0, 0});
  double frontier = std::numeric_limits<double>::infinity();
  const double factor = 1.0 + rel_err;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const auto e = heap.back();
    heap.pop_back();
    if (e.d * factor >= ub) {
      frontier = std::min(frontier, e.d);  // the heap's minimum: nothing unexplored is closer
      break;
    }
    const flat::RssNode& n1 = v.na[e.i];
    const flat::RssNode& n2 = v.nb[e.j];
    if (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child)) {
      ++counters.tri_tests;
      const auto t1 = static_cast<int32_t>(flat::LeafTriangle(n1.child));
      const auto t2 = static_cast<int32_t>(flat::LeafTriangle(n2.child));
      const double dt = v.TriDistance(t1, t2);
      if (dt < ub) {
        ub = dt;
        best_a = t1;
        best_b = t2;
        if (ub <= 0.0) break;
      }
      continue;
    }
    const bool split1 = v.SplitFirst(n1, n2);
    for (int c = 0; c < 2; ++c) {
      const int32_t ci = split1 ? n1.child + c : e.i;
      const int32_t cj = split1 ? e.j : n2.child + c;
      ++counters.bv_tests;
      const double d = v.BvDistance(v.na[ci], v.nb[cj]);
      if (d * factor < ub) {
        heap.push_back({d, ci, cj});
        std::push_heap(heap.begin(), heap.end());
      } else {
        frontier = std::min(frontier, d);  // pruned, but still part of the lower bound
      }
    }
  }
  if (cache != nullptr && best_a >= 0) *cache = {best_a, best_b};
  return v.Lower(std::min(ub, frontier));
}

}  // namespace

double ExactDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, QueryCounters& counters,
                     DistanceWorkspace& ws, TrianglePairCache* cache) noexcept {
  return BestFirst(PairView(scene, a, b, X_AB), 0.0, counters, ws, cache);
}

double ApproxDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double rel_err,
                      QueryCounters& counters, DistanceWorkspace& ws) noexcept {
  return BestFirst(PairView(scene, a, b, X_AB), rel_err, counters, ws, nullptr);
}

}  // namespace adcc
