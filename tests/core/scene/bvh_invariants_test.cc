// Every node of both hierarchies contains every triangle of its subtree, and every triangle
// sits in exactly one leaf: the premise of every distance bound. So does every RSS node's
// enclosing sphere (PairView::SphereLower's, which state checks prune with).
#include <gtest/gtest.h>

#include <algorithm>

#include "adcc/proximity/detail/pair_view.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "test_util.h"

namespace adcc {
namespace {

Vec3 V(const flat::Vertex& v) { return Vec3(v.p[0], v.p[1], v.p[2]); }
Eigen::Matrix3d Axes(const double* a) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a); }

// Distance of p from the RSS's rectangle minus its radius: <= 0 means inside.
double RssExcess(const flat::RssNode& n, const Vec3& p) {
  const Vec3 l = Axes(n.axis).transpose() * (p - Vec3(n.origin[0], n.origin[1], n.origin[2]));
  const double dx = l.x() - std::clamp(l.x(), 0.0, n.l[0]);
  const double dy = l.y() - std::clamp(l.y(), 0.0, n.l[1]);
  return std::sqrt(dx * dx + dy * dy + l.z() * l.z()) - n.r;
}
// Distance of p from the centre of the RSS's enclosing sphere minus its radius.
double SphereExcess(const flat::RssNode& n, const Vec3& p) {
  return (p - internal::PairView::RectCentre(n)).norm() - internal::PairView::EnclosingRadius(n);
}
double ObbExcess(const flat::ObbNode& n, const Vec3& p) {
  const Vec3 l = Axes(n.axis).transpose() * (p - Vec3(n.center[0], n.center[1], n.center[2]));
  return (l.cwiseAbs() - Vec3(n.extent[0], n.extent[1], n.extent[2])).maxCoeff();
}

template <typename Node, typename Excess>
void CheckHierarchy(const CompiledScene& s, const flat::ObjectRecord& o, std::span<const Node> nodes, Excess excess) {
  const auto verts = s.vertices(o);
  const auto tris = s.triangles(o);
  std::vector<int> leaf_count(o.triangle_count, 0);
  auto visit = [&](auto&& self, int32_t i, std::vector<int32_t>& path) -> void {
    const Node& n = nodes[i];
    path.push_back(i);
    if (flat::IsLeaf(n.child)) {
      const uint32_t t = flat::LeafTriangle(n.child);
      ++leaf_count[t];
      for (int32_t a : path)
        for (uint32_t v : tris[t].v) ASSERT_LE(excess(nodes[a], V(verts[v])), 0.0) << s.object_name(&o - s.objects().data());
    } else {
      self(self, n.child, path);
      self(self, n.child + 1, path);
    }
    path.pop_back();
  };
  std::vector<int32_t> path;
  visit(visit, 0, path);
  for (int c : leaf_count) ASSERT_EQ(c, 1);
}

void CheckScene(const CompiledScene& s) {
  for (const auto& o : s.objects()) {
    CheckHierarchy(s, o, s.rss_nodes(o), RssExcess);
    CheckHierarchy(s, o, s.rss_nodes(o), SphereExcess);
    CheckHierarchy(s, o, s.obb_nodes(o), ObbExcess);
    // Tight sphere contains the object.
    const Vec3 c(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2]);
    for (const auto& v : s.vertices(o)) ASSERT_LE((V(v) - c).norm(), o.sphere_radius);
  }
}

TEST(BvhInvariants, ArmAndBox) { CheckScene(CompileScene(test::MakeArmAndBox(3, Vec3(1, 1, 0), Vec3(1, 0.2, 0.3)))); }

TEST(BvhInvariants, BuiltinScenes) {
  for (const auto& info : ListBuiltinScenes()) {
    SCOPED_TRACE(info.name);
    CheckScene(CompileScene(MakeBuiltinScene(info.name, test::SharedModelsOptions())));
  }
}

TEST(BvhInvariants, SharedModels) {
  ADCC_REQUIRE_SHARED_MODEL(root, "");
  for (const char* m : {"abb_irb2400", "ur5", "franka_fer", "fetch"}) {
    SCOPED_TRACE(m);
    CheckScene(CompileScene(LoadSceneArgument(root + "/" + m + "/robot.urdf")));
  }
}

}  // namespace
}  // namespace adcc
