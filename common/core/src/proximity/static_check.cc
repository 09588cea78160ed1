#include "adcc/proximity/static_check.h"

#include <fcl/math/bv/OBB.h>

#include <optional>
#include <fcl/narrowphase/detail/traversal/collision/intersect.h>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/detail/flat_access.h"
#include "adcc/proximity/detail/pair_view.h"

namespace adcc {

bool ObbCollide(const CompiledScene& scene, uint32_t a, uint32_t b, const Pose& X_AB, CheckStats& counters,
                std::vector<std::pair<int32_t, int32_t>>& stack) noexcept {
  const flat::ObjectRecord& oa = scene.objects()[a];
  const flat::ObjectRecord& ob = scene.objects()[b];
  const auto na = scene.obb_nodes(oa), nb = scene.obb_nodes(ob);
  const auto va = scene.vertices(oa), vb = scene.vertices(ob);
  const auto ta = scene.triangles(oa), tb = scene.triangles(ob);
  const auto sa = scene.shapes(oa), sb = scene.shapes(ob);
  const Mat3 R_AB = X_AB.linear();
  const Vec3 p_AB = X_AB.translation();
  std::optional<internal::PairView> view;  // for shape leaves, made once
  stack.clear();
  stack.emplace_back(0, 0);
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const flat::ObbNode& n1 = na[i];
    const flat::ObbNode& n2 = nb[j];
    const bool leaf1 = flat::IsLeaf(n1.child), leaf2 = flat::IsLeaf(n2.child);
    ++counters.bv_tests;
    // Box 2 in box 1's frame: B = R1^T R_AB R2, T = R1^T (X_AB c2 - c1).
    const auto R1 = internal::Axes(n1.axis);
    const Mat3 B = R1.transpose() * R_AB * internal::Axes(n2.axis);
    const Vec3 T = R1.transpose() * (R_AB * AsVec3(n2.center) + p_AB - AsVec3(n1.center));
    if (fcl::obbDisjoint(B, T, Vec3(AsVec3(n1.extent)), Vec3(AsVec3(n2.extent)))) continue;
    if (leaf1 && leaf2 && (!sa.empty() || !sb.empty())) {
      // A shape on either side: overlap when the shape's lower bound (shape_distance.h) is
      // within the pair's rounding slack of 0 (PairView's). Sound: overlapping sets have every
      // gap <= 0.
      ++counters.tri_tests;
      if (!view) view.emplace(scene, a, b, X_AB);
      if (view->ElementDistance(flat::LeafTriangle(n1.child), flat::LeafTriangle(n2.child)) <= view->slack) return true;
      continue;
    }
    if (leaf1 && leaf2) {
      ++counters.tri_tests;
      const auto& t1 = ta[flat::LeafTriangle(n1.child)];
      const auto& t2 = tb[flat::LeafTriangle(n2.child)];
      // FCL maps triangle 2 by (R, T) into triangle 1's frame.
      if (fcl::detail::Intersect<double>::intersect_Triangle(
              internal::Point(va, t1.v[0]), internal::Point(va, t1.v[1]), internal::Point(va, t1.v[2]),
              internal::Point(vb, t2.v[0]), internal::Point(vb, t2.v[1]), internal::Point(vb, t2.v[2]), R_AB, p_AB))
        return true;
      continue;
    }
    // Descend the bigger volume (as FCL and PQP do).
    if (leaf2 || (!leaf1 && n1.size > n2.size)) {
      stack.emplace_back(n1.child + 1, j);
      stack.emplace_back(n1.child, j);
    } else {
      stack.emplace_back(i, n2.child + 1);
      stack.emplace_back(i, n2.child);
    }
  }
  return false;
}

StaticCheckResult StaticCheck(const CompiledScene& scene, const Config& q, bool all_pairs) {
  scene.ValidateConfig(q);
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  StaticCheckResult result;
  std::vector<std::pair<int32_t, int32_t>> stack;
  for (const flat::PairRecord& p : scene.pairs_for(0.0)) {  // pruned pairs never overlap
    const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
    if (ObbCollide(scene, p.a, p.b, X_AB, result.stats, stack)) {
      result.collides = true;
      result.pairs.emplace_back(p.a, p.b);
      if (!all_pairs) break;
    }
  }
  return result;
}

std::optional<std::pair<double, double>> BracketFirstContact(const CompiledScene& scene, const Config& q_a,
                                                             const Config& q_b, int samples, double tol) {
  auto collides = [&](double t) { return StaticCheck(scene, Config(q_a + t * (q_b - q_a)), false).collides; };
  int k = 1;
  while (k <= samples && !collides(double(k) / samples)) ++k;
  if (k > samples) return std::nullopt;
  double lo = double(k - 1) / samples, hi = double(k) / samples;
  while (hi - lo > tol) {
    const double m = 0.5 * (lo + hi);
    (collides(m) ? hi : lo) = m;
  }
  return std::pair{lo, hi};
}

}  // namespace adcc
