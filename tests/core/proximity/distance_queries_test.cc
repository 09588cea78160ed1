// Soundness of the distance bounds (issue 3): eta <= exact distance, eta == 0 iff contact,
// exact == fcl::distance, SeparatedBeyond is GREEDY-DIST's verdict, on random configurations
// of builtin scenes and shared models.
#include "adcc/proximity/distance_queries.h"

#include <gtest/gtest.h>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fcl_reference.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

struct Tally {
  int free_pairs = 0, contacts = 0;
};

void CheckBounds(const CompiledScene& scene, int samples, uint32_t seed, Tally& tally) {
  test::FclReference ref(scene);
  std::mt19937 rng(seed);
  DistanceWorkspace ws;
  std::vector<Pose> X_WF;
  std::vector<std::pair<int32_t, int32_t>> stack;
  std::vector<TrianglePairCache> caches(scene.pairs().size());
  for (int k = 0; k < samples; ++k) {
    const Config q = test::RandomConfig(scene, rng);
    ref.SetConfig(q);
    ForwardKinematics(scene, q.data(), X_WF);
    for (size_t pi = 0; pi < scene.pairs().size(); ++pi) {
      const auto& p = scene.pairs()[pi];
      const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
      CheckStats c;
      const bool contact = ref.Collide(p.a, p.b);
      const bool obb_contact = ObbCollide(scene, p.a, p.b, X_AB, c, stack);
      ASSERT_EQ(contact, obb_contact);
      const double greedy = GreedyDistance(scene, p.a, p.b, X_AB, 0.0, c, ws);
      const double approx = ApproxDistance(scene, p.a, p.b, X_AB, 0.2, c, ws);
      const double exact = ExactDistance(scene, p.a, p.b, X_AB, c, ws, &caches[pi]);
      const double exact_cold = ExactDistance(scene, p.a, p.b, X_AB, c, ws, nullptr);
      const std::string where = "sample " + std::to_string(k) + " pair " + std::string(scene.object_name(p.a)) +
                                " / " + std::string(scene.object_name(p.b));
      if (contact) {
        ++tally.contacts;
        ASSERT_EQ(greedy, 0.0) << where;
        ASSERT_EQ(GreedyDistance(scene, p.a, p.b, X_AB, 0.0, c, ws, 4), 0.0) << where;
        ASSERT_FALSE(SeparatedBeyond(scene, p.a, p.b, X_AB, 0.0, c, ws)) << where;
        ASSERT_EQ(exact, 0.0) << where;
        ASSERT_EQ(approx, 0.0) << where;
        continue;
      }
      ++tally.free_pairs;
      const double truth = ref.Distance(p.a, p.b);
      ASSERT_NEAR(exact, truth, 1e-9 * std::max(1.0, truth)) << where;
      ASSERT_EQ(exact, exact_cold) << where;  // the cache changes the work, not the answer
      // Lower bounds never exceed the truth (no tolerance: the slack is inside the bound).
      ASSERT_LE(greedy, truth) << where;
      ASSERT_LE(approx, truth) << where;
      ASSERT_GT(greedy, 0.0) << where;
      // The look-ahead only tightens GREEDY-DIST (issue 9), and stays a lower bound.
      const double greedy4 = GreedyDistance(scene, p.a, p.b, X_AB, 0.0, c, ws, 4);
      ASSERT_GE(greedy4, greedy) << where;
      ASSERT_LE(greedy4, truth) << where;
      ASSERT_GE(approx * 1.2, truth * (1 - 1e-9)) << where;
      // With a clearance threshold: 0 exactly when closer than epsilon, else > epsilon.
      const double eps = 0.5 * truth;
      const double ge = GreedyDistance(scene, p.a, p.b, X_AB, eps, c, ws);
      ASSERT_TRUE(ge == 0.0 || (ge > eps - 1e-9 && ge <= truth)) << where;
      const double ge4 = GreedyDistance(scene, p.a, p.b, X_AB, eps, c, ws, 4);
      ASSERT_TRUE(ge4 == 0.0 || (ge4 >= ge && ge4 <= truth)) << where;
      ASSERT_EQ(GreedyDistance(scene, p.a, p.b, X_AB, 2.0 * truth + 1e-9, c, ws), 0.0) << where;
      // The verdict alone (a state check's): GREEDY-DIST's, and never "farther than the truth".
      EXPECT_EQ(SeparatedBeyond(scene, p.a, p.b, X_AB, 0.0, c, ws), greedy > 0.0) << where;
      EXPECT_EQ(SeparatedBeyond(scene, p.a, p.b, X_AB, eps, c, ws), ge > 0.0) << where;
      ASSERT_FALSE(SeparatedBeyond(scene, p.a, p.b, X_AB, truth, c, ws)) << where;
      ASSERT_FALSE(SeparatedBeyond(scene, p.a, p.b, X_AB, 2.0 * truth + 1e-9, c, ws)) << where;
    }
  }
}

TEST(DistanceQueries, BoundsOnBuiltinScenes) {
  for (const auto& info : ListBuiltinScenes()) {
    SCOPED_TRACE(info.name);
    Tally t;
    CheckBounds(CompileScene(MakeBuiltinScene(info.name, test::SharedModelsOptions())), 8 * test::SampleScale(), 21, t);
    EXPECT_GT(t.free_pairs, 0);
  }
}

TEST(DistanceQueries, BoundsOnSharedModels) {
  ADCC_REQUIRE_SHARED_MODEL(root, "");
  Tally t;
  for (const char* m : {"abb_irb2400", "ur5", "franka_fer", "fetch", "abb_irb2400_12_155"}) {
    SCOPED_TRACE(m);
    CheckBounds(CompileScene(LoadSceneArgument(root + "/" + m + "/robot.urdf")), 100 * test::SampleScale(), 23, t);
  }
  EXPECT_GT(t.contacts, 0);
  EXPECT_GT(t.free_pairs, 1000);
}

// Regression: a BV pair separated by less than the rounding slack used to stop GREEDY-DIST's
// search path with a bound that the slack then rounded to 0, i.e. a false contact between
// triangles 0.03 apart (found by the Table VI benchmark on builtin:fig12a).
TEST(DistanceQueries, NearTouchingBvPairIsNotAContact) {
  const CompiledScene s = CompileScene(MakeBuiltinScene("fig12a"));
  Config q(6);
  q << -0.22121803566941808, 1.6095854200444797, -0.5501147923943883, -1.7624226159013947, 0.012738140735735193, -2.0241274702827345;
  std::vector<Pose> X_WF;
  ForwardKinematics(s, q.data(), X_WF);
  const int a = s.find_object("link_5"), b = s.find_object("machine_tool");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  const Pose X_AB = X_WF[s.objects()[a].frame].inverse() * X_WF[s.objects()[b].frame];
  DistanceWorkspace ws;
  CheckStats c;
  const double exact = ExactDistance(s, a, b, X_AB, c, ws);
  ASSERT_GT(exact, 0.01);
  const double greedy = GreedyDistance(s, a, b, X_AB, 0.0, c, ws);
  EXPECT_GT(greedy, 0.0);
  EXPECT_LE(greedy, exact);
  GreedyTree tree;
  EXPECT_GT(GreedyDistanceTree(s, a, b, X_AB, 0.0, 0, 0, c, tree), 0.0);
}

TEST(DistanceQueries, KnownAnswer) {
  // Two unit boxes, 3 apart along x (centres), so 2 apart face to face.
  const CompiledScene s = CompileScene(test::MakeArmAndBox(1, Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)));
  // link1 spans x in [0, 1]; the obstacle box is at the origin: a contact at q = 0.
  std::vector<Pose> X_WF;
  Config q(1);
  q << 0.0;
  ForwardKinematics(s, q.data(), X_WF);
  DistanceWorkspace ws;
  CheckStats c;
  const int link = s.find_object("link1"), box = s.find_object("box");
  const Pose X_AB = X_WF[s.objects()[link].frame].inverse() * X_WF[s.objects()[box].frame];
  EXPECT_EQ(GreedyDistance(s, link, box, X_AB, 0.0, c, ws), 0.0);
  EXPECT_GT(c.bv_tests, 0u);
}

}  // namespace
}  // namespace adcc
