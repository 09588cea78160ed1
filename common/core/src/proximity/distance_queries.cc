#include "adcc/proximity/distance_queries.h"

#include <algorithm>

#include "adcc/proximity/detail/pair_view.h"

namespace adcc {
using internal::PairView;

double GreedyDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                      CheckStats& counters, DistanceWorkspace& ws, int lookahead) noexcept {
  using Stop = DistanceWorkspace::Stop;
  const PairView v(scene, a, b, X_AB);
  // A search path stops only at a pair separated by more than epsilon + slack: a BV pair
  // within rounding of touching is descended, so a positive bound never rounds to 0 (which
  // would read as a contact between triangles that may be far apart).
  const double threshold = epsilon + v.slack;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto& stops = ws.stops;
  stops.clear();
  double lowest = kInf;  // the smallest bound of a stopped path so far
  // A pair's bound tightened to the exact RSS distance (from the sphere or axes level) or to
  // the triangle distance (from the RSS level), never below `floor` (the bound it had, or its
  // parent's: a parent's bound holds for its children).
  auto tighten = [&](int32_t i, int32_t j, int32_t level, double floor) -> Stop {
    const flat::RssNode& n1 = v.na[i];
    const flat::RssNode& n2 = v.nb[j];
    if (level < 2) return {std::max(v.BvDistance(n1, n2), floor), i, j, 2};
    ++counters.tri_tests;
    return {std::max(v.ElementDistance(flat::LeafTriangle(n1.child), flat::LeafTriangle(n2.child)), floor), i, j, 3};
  };
  auto& stack = ws.stack;
  stack.clear();
  stack.emplace_back(0, 0);
  // Fig. 4, iteratively: every search path of a collision query stops at its first separated
  // BV pair; 0 as soon as a path reaches two triangles closer than epsilon. The BV pairs on top
  // of the stack are bounded together, up to RssLanes::kMax at a time (the single-precision
  // bound, rss_lower_bound.h): the same pairs are visited as one at a time, in another order.
  // (Sphere and separating-axis rejections before the exact RSS distance were measured here
  // and cost more than they saved: +15-19% instructions on fig11a and fig12c's adaptive checks.)
  std::pair<int32_t, int32_t> batch[internal::RssLanes::kMax];
  double bound[internal::RssLanes::kMax];
  while (!stack.empty()) {
    const int count = v.BoundTop(stack, batch, bound);
    counters.bv_tests += count;
    for (int k = 0; k < count; ++k) {
      const auto [i, j] = batch[k];
      const double d = bound[k];
      if (d > threshold) {
        if (lookahead > 0) stops.push_back({d, i, j, 2});
        lowest = std::min(lowest, d);
        continue;
      }
      if (const double dt = v.LeafDistance(i, j, counters); dt >= 0.0) {
        if (dt <= threshold) return 0.0;
        if (lookahead > 0) stops.push_back({dt, i, j, 3});
        lowest = std::min(lowest, dt);
        continue;
      }
      const auto below = v.Split(i, j);
      stack.push_back(below[1]);
      stack.push_back(below[0]);
    }
  }
  if (lookahead <= 0 || stops.empty()) return v.Lower(lowest);  // Fig. 4's minimum
  // Look-ahead: tighten the smallest bound only: every other one already exceeds it. The minimum stays a
  // lower bound on the distance throughout (each stopped pair's bound is one for the triangles
  // below it, and tightening replaces a bound by a larger valid one).
  std::make_heap(stops.begin(), stops.end());
  auto replace_top = [&](const Stop& s) {
    std::pop_heap(stops.begin(), stops.end());
    stops.back() = s;
    std::push_heap(stops.begin(), stops.end());
  };
  while (true) {
    const Stop top = stops.front();
    if (top.level == 3) break;
    if (top.level < 2) {
      replace_top(tighten(top.i, top.j, top.level, top.d));
      continue;
    }
    // Look-ahead (exact RSS level): worth it only where the pair's bound is small next to the
    // BVs, i.e. where the triangles below may be much farther apart than their RSSs.
    const flat::RssNode& n1 = v.na[top.i];
    const flat::RssNode& n2 = v.nb[top.j];
    if (lookahead-- <= 0 || top.d >= std::max(n1.size, n2.size)) break;
    if (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child)) {
      replace_top(tighten(top.i, top.j, 2, top.d));
      continue;
    }
    // One level down, as the collision query would descend; the children start at the sphere
    // level and are tightened in turn if they become the minimum.
    const bool split1 = v.SplitFirst(n1, n2);
    for (int c = 0; c < 2; ++c) {
      ++counters.bv_tests;
      const int32_t ci = split1 ? n1.child + c : top.i, cj = split1 ? top.j : n2.child + c;
      const Stop child{std::max(v.SphereLower(v.na[ci], v.nb[cj]), top.d), ci, cj, 0};
      if (c == 0) {
        replace_top(child);
      } else {
        stops.push_back(child);
        std::push_heap(stops.begin(), stops.end());
      }
    }
  }
  return v.Lower(stops.front().d);
}

bool SeparatedBeyond(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                     CheckStats& counters, DistanceWorkspace& ws) noexcept {
  const PairView v(scene, a, b, X_AB);
  // GreedyDistance's search paths (Fig. 4) and threshold: a path stops at a BV pair bounded above
  // epsilon + slack, and the answer is false as soon as one reaches two leaves within it. A
  // sphere bound above the threshold stops a path where the RSS distance would (it is never
  // above it, and its rounding, a few ulps of the coordinates, is inside the slack:
  // PairView::SphereLower), so the verdict is GreedyDistance's (but where a bound lies within
  // rounding of the threshold), and as sound: each stop rests on a bound above epsilon + slack.
  const double threshold = epsilon + v.slack;
  auto& stack = ws.stack;
  stack.clear();
  stack.emplace_back(0, 0);
  std::pair<int32_t, int32_t> batch[internal::RssLanes::kMax];
  double bound[internal::RssLanes::kMax];
  while (!stack.empty()) {
    int count = 0;
    while (!stack.empty() && count < internal::RssLanes::kMax) {
      const auto ij = stack.back();
      stack.pop_back();
      ++counters.bv_tests;
      if (v.SphereLower(v.na[ij.first], v.nb[ij.second]) > threshold) continue;
      batch[count++] = ij;
    }
    if (count == 0) continue;
    v.BvBounds(batch, count, bound);
    counters.bv_tests += count;
    for (int k = 0; k < count; ++k) {
      if (bound[k] > threshold) continue;
      const auto [i, j] = batch[k];
      if (const double dt = v.LeafDistance(i, j, counters); dt >= 0.0) {
        if (dt <= threshold) return false;
        continue;
      }
      const auto below = v.Split(i, j);
      stack.push_back(below[1]);
      stack.push_back(below[0]);
    }
  }
  return true;
}

double GreedyDistanceTree(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double epsilon,
                          int32_t i0, int32_t j0, CheckStats& counters, GreedyTree& out) noexcept {
  const PairView v(scene, a, b, X_AB);
  const double threshold = epsilon + v.slack;  // as in GreedyDistance
  auto& nodes = out.nodes;
  nodes.clear();
  nodes.push_back({i0, j0, -1, 0, 0.0});
  // Fig. 4, recording every pair compared: a node's children are appended as a pair (at
  // `child`, `child + 1`), and up to RssLanes::kMax nodes off the top of the stack are bounded
  // together, as in GreedyDistance (depth first, so that a contact is reached as soon as one
  // search path gets there). `bound` holds the raw (slack-free) value until the end. Returns 0
  // on contact (the tree then partial).
  static thread_local std::vector<int32_t> stack;
  stack.assign(1, 0);
  std::pair<int32_t, int32_t> batch[internal::RssLanes::kMax];
  int32_t at[internal::RssLanes::kMax];
  double bound[internal::RssLanes::kMax];
  while (!stack.empty()) {
    const int count = static_cast<int>(std::min<size_t>(stack.size(), internal::RssLanes::kMax));
    for (int k = 0; k < count; ++k) {
      at[k] = stack[stack.size() - count + k];
      batch[k] = {nodes[at[k]].i, nodes[at[k]].j};
    }
    stack.resize(stack.size() - count);
    v.BvBounds(batch, count, bound);
    counters.bv_tests += count;
    for (int k = 0; k < count; ++k) {
      const auto [i, j] = batch[k];
      if (bound[k] > threshold) {
        nodes[at[k]].bound = bound[k];
        continue;
      }
      if (const double dt = v.LeafDistance(i, j, counters); dt >= 0.0) {
        if (dt <= threshold) return 0.0;
        nodes[at[k]].bound = dt;
        continue;
      }
      const auto c = static_cast<int32_t>(nodes.size());
      nodes[at[k]].child = c;
      for (const auto& [ci, cj] : v.Split(i, j)) nodes.push_back({ci, cj, -1, 0, 0.0});
      stack.push_back(c + 1);
      stack.push_back(c);
    }
  }
  // Children come after their parent: in reverse order every internal node takes the smaller
  // of its children's values (GREEDY-DIST's minimum of its subtree), then all lose the slack.
  for (size_t k = nodes.size(); k-- > 0;)
    if (nodes[k].child >= 0) nodes[k].bound = std::min(nodes[nodes[k].child].bound, nodes[nodes[k].child + 1].bound);
  for (GreedyTree::Node& n : nodes) n.bound = v.Lower(n.bound);
  return nodes[0].bound;
}

namespace {

// Best-first branch and bound shared by the exact and approximate queries: pops the closest
// BV pair, stops when it cannot beat the best triangle pair by more than the factor
// (1 + rel_err). Returns the lower bound min(best triangle, smallest unexplored BV distance).
double BestFirst(const PairView& v, double rel_err, CheckStats& counters, DistanceWorkspace& ws,
                 TrianglePairCache* cache) {
  double ub = std::numeric_limits<double>::infinity();
  int32_t best_a = -1, best_b = -1;
  if (cache != nullptr && cache->tri_a >= 0 && static_cast<size_t>(cache->tri_a) < v.LeavesA() && cache->tri_b >= 0 &&
      static_cast<size_t>(cache->tri_b) < v.LeavesB()) {
    ++counters.tri_tests;
    ub = v.ElementDistance(cache->tri_a, cache->tri_b);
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
      const double dt = v.ElementDistance(t1, t2);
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

const char* BvKernelName() noexcept { return internal::RssKernelName(); }

double ExactDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, CheckStats& counters,
                     DistanceWorkspace& ws, TrianglePairCache* cache) noexcept {
  return BestFirst(PairView(scene, a, b, X_AB), 0.0, counters, ws, cache);
}

double ApproxDistance(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, double rel_err,
                      CheckStats& counters, DistanceWorkspace& ws) noexcept {
  return BestFirst(PairView(scene, a, b, X_AB), rel_err, counters, ws, nullptr);
}

}  // namespace adcc
