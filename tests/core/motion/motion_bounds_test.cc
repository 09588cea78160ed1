// Soundness of the motion bounds (Lemma 2): lambda >= the length of the curve traced by
// sampled points of every object along random segments, measured in the frame the checker
// uses (world for obstacle pairs, the common ancestor for self pairs).
#include "adcc/motion/motion_bounds.h"
#include "adcc/motion/sampled_motion.h"

#include <gtest/gtest.h>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

// Vertices plus random points on random triangles.
std::vector<Vec3> SamplePoints(const CompiledScene& s, const flat::ObjectRecord& o, std::mt19937& rng, int extra) {
  std::vector<Vec3> pts;
  const auto v = s.vertices(o);
  const auto t = s.triangles(o);
  for (const auto& p : v) pts.emplace_back(p.p[0], p.p[1], p.p[2]);
  std::uniform_int_distribution<size_t> tri(0, t.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < extra; ++k) {
    const auto& tr = t[tri(rng)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    auto P = [&](int i) { return Vec3(v[tr.v[i]].p[0], v[tr.v[i]].p[1], v[tr.v[i]].p[2]); };
    pts.push_back(P(0) + a * (P(1) - P(0)) + b * (P(2) - P(0)));
  }
  return pts;
}

// Max over sampled points of the polyline length (a lower bound of the curve length) of the
// point in frame `in`, along the straight segment, and the ratio statistics. Both Lambda and
// LocalLambda (factors taken at q_a) must bound it; counts into `tighter` how often the local
// bound was below 0.9 of the global one.
void CheckScene(const CompiledScene& s, int segments, uint32_t seed, double step, int* tighter = nullptr) {
  std::mt19937 rng(seed);
  std::vector<std::vector<Vec3>> points;
  for (const auto& o : s.objects()) {
    // Dense meshes: a subsample of vertices suffices for the test's purpose but we keep all
    // (the maximum distance to an axis is attained at a vertex).
    points.push_back(SamplePoints(s, o, rng, 50));
  }
  // Frames to measure in: world, and every pair's common frame.
  std::vector<std::pair<uint32_t, int32_t>> checks;
  for (uint32_t i = 0; i < s.objects().size(); ++i) checks.emplace_back(i, 0);
  for (const auto& p : s.pairs()) {
    checks.emplace_back(p.a, p.common_frame);
    checks.emplace_back(p.b, p.common_frame);
  }
  std::sort(checks.begin(), checks.end());
  checks.erase(std::unique(checks.begin(), checks.end()), checks.end());
  const int steps = 200;
  SampledPoses X(steps + 1);
  std::vector<double> travel(s.dof());
  std::vector<double> axis(s.motion_term_count());
  for (int seg = 0; seg < segments; ++seg) {
    const Config q_a = test::RandomConfig(s, rng);
    const Config q_b = step > 0 ? test::NearbyConfig(s, q_a, step, rng) : test::RandomConfig(s, rng);
    StraightTravel(q_a, q_b, travel.data());
    SamplePoses(s, q_a, q_b, X);
    for (const auto& [obj, frame] : checks) {
      const double lambda = Lambda(s, obj, frame, travel.data());
      const int32_t of = s.objects()[obj].frame;
      if (of == 0) {  // fixed obstacles never move
        ASSERT_EQ(lambda, 0.0);
        continue;
      }
      const double longest = LongestSampledCurve(X, of, frame, points[obj]);
      ASSERT_GE(lambda, longest * (1 - 1e-9) - 1e-9)  // the test's own FK rounds too
          << s.object_name(obj) << " measured in frame " << frame << ", segment " << seg;
      AxisDistances(s, obj, X[0], axis.data());
      const double local = LocalLambda(s, obj, frame, axis.data(), travel.data(), 1.0, 0.0);
      ASSERT_LE(local, lambda * (1 + 1e-12) + 1e-15);
      ASSERT_GE(local, longest * (1 - 1e-9) - 1e-9)
          << "local bound: " << s.object_name(obj) << " measured in frame " << frame << ", segment " << seg;
      if (tighter != nullptr) *tighter += local < 0.9 * lambda;
    }
  }
}

TEST(MotionBounds, LambdaBoundsSampledCurvesOnBuiltinScenes) {
  int tighter = 0;
  for (const auto& info : ListBuiltinScenes()) {
    SCOPED_TRACE(info.name);
    CheckScene(CompileScene(MakeBuiltinScene(info.name, test::SharedModelsOptions())), 4 * test::SampleScale(), 31,
               0.3, &tighter);
  }
  EXPECT_GT(tighter, 0);  // the local bound is not just the global one
}

TEST(MotionBounds, LambdaBoundsSampledCurvesOnSharedModels) {
  ADCC_REQUIRE_SHARED_MODEL(root, "");
  for (const char* m : {"abb_irb2400", "abb_irb2400_12_155", "ur5", "franka_fer", "fetch"}) {
    SCOPED_TRACE(m);
    CheckScene(CompileScene(LoadSceneArgument(root + "/" + m + "/robot.urdf")), 6 * test::SampleScale(), 33, 0.0);
    CheckScene(CompileScene(LoadSceneArgument(root + "/" + m + "/robot.urdf")), 6 * test::SampleScale(), 35, 0.2);
  }
}

// Section VI's per-BV bounds: for RSS nodes of every moving object, the vertices of the
// node's subtree trace curves no longer than NodeLambda, which is never above Lambda.
void CheckNodeLambdas(const CompiledScene& s, int segments, uint32_t seed) {
  std::mt19937 rng(seed);
  const int steps = 100;
  SampledPoses X(steps + 1);
  std::vector<double> travel(s.dof());
  for (int seg = 0; seg < segments; ++seg) {
    const Config q_a = test::RandomConfig(s, rng), q_b = test::RandomConfig(s, rng);
    StraightTravel(q_a, q_b, travel.data());
    SamplePoses(s, q_a, q_b, X);
    for (uint32_t i = 0; i < s.objects().size(); ++i) {
      const auto& o = s.objects()[i];
      if (o.motion_count == 0) continue;
      const auto nodes = s.rss_nodes(o);
      const auto tris = s.triangles(o);
      const auto verts = s.vertices(o);
      std::uniform_int_distribution<uint32_t> pick(0, o.rss_count - 1);
      for (int n = 0; n < 12; ++n) {
        const uint32_t node = n == 0 ? 0 : pick(rng);
        // The subtree's vertices.
        std::vector<uint32_t> vs;
        std::vector<int32_t> stack = {static_cast<int32_t>(node)};
        while (!stack.empty()) {
          const auto& nd = nodes[stack.back()];
          stack.pop_back();
          if (flat::IsLeaf(nd.child)) {
            for (uint32_t v : tris[flat::LeafTriangle(nd.child)].v) vs.push_back(v);
          } else {
            stack.push_back(nd.child);
            stack.push_back(nd.child + 1);
          }
        }
        const double lambda = NodeLambda(s, i, node, 0, travel.data());
        ASSERT_LE(lambda, Lambda(s, i, 0, travel.data()) * (1 + 1e-12));
        std::vector<Vec3> pts;
        for (uint32_t v : vs) pts.emplace_back(verts[v].p[0], verts[v].p[1], verts[v].p[2]);
        const double longest = LongestSampledCurve(X, o.frame, 0, pts);
        ASSERT_GE(lambda, longest * (1 - 1e-9) - 1e-9) << s.object_name(i) << " node " << node;
      }
    }
  }
}

TEST(MotionBounds, NodeLambdaBoundsSampledCurves) {
  for (const char* name : {"demo", "fig11c", "fig1a"}) {
    SCOPED_TRACE(name);
    CheckNodeLambdas(CompileScene(MakeBuiltinScene(name)), 3 * test::SampleScale(), 37);
  }
  const std::string root = test::SharedModel("");
  if (root.empty()) return;
  for (const char* m : {"abb_irb2400", "fetch", "abb_irb2400_12_155"}) {
    SCOPED_TRACE(m);
    CheckNodeLambdas(CompileScene(LoadSceneArgument(root + "/" + m + "/robot.urdf")), 3 * test::SampleScale(), 39);
  }
}

TEST(MotionBounds, KnownAlphaFactors) {
  // Planar 3R arm, unit links of width 0.1: the tip of link 3 is at most 3 (+ half width) from
  // joint 1's axis, 2 from joint 2's, 1 from joint 3's (Fig. 6 without the prismatic joint).
  SceneDescription d;
  d.robots.push_back({test::MakePlanarArm(3, 1.0, 0.1), Pose::Identity(), false});
  const CompiledScene s = CompileScene(d);
  const auto terms = s.motion_terms(s.objects()[s.find_object("link3")]);
  ASSERT_EQ(terms.size(), 3u);
  const double corner = std::hypot(1.0, 0.05);  // farthest vertex from the own axis
  EXPECT_NEAR(terms[0].alpha, corner, 1e-9);    // joint 3 (own): exact from the vertices
  EXPECT_GE(terms[1].alpha, 2.0);
  EXPECT_LE(terms[1].alpha, 2.0 + 0.2);
  EXPECT_GE(terms[2].alpha, 3.0);
  EXPECT_LE(terms[2].alpha, 3.0 + 0.4);
  // Same-chain: link3 measured in link1's frame counts only joints 2 and 3.
  std::vector<double> travel = {1.0, 0.0, 0.0};
  const int32_t link1_frame = s.objects()[s.find_object("link1")].frame;
  EXPECT_EQ(Lambda(s, s.find_object("link3"), link1_frame, travel.data()), 0.0);
  travel = {0.0, 1.0, 0.0};
  EXPECT_NEAR(Lambda(s, s.find_object("link3"), link1_frame, travel.data()), terms[1].alpha, 1e-12);
}

}  // namespace
}  // namespace adcc
