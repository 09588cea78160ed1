#include "adcc/proximity/static_check.h"

#include <gtest/gtest.h>

#include <random>

#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fcl_reference.h"
#include "test_util.h"

namespace adcc {
namespace {

Config RandomConfig(const CompiledScene& s, std::mt19937& rng) {
  Config q(s.dof());
  for (size_t i = 0; i < s.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(s.dofs()[i].lower, s.dofs()[i].upper)(rng);
  return q;
}

// Our OBB traversal and fcl::collide give the same verdict for every candidate pair.
// Adds to *colliding how many configurations collide.
void CompareWithFcl(const CompiledScene& scene, int samples, uint32_t seed, int* colliding) {
  test::FclReference ref(scene);
  std::mt19937 rng(seed);
  int colliding_configs = 0;
  for (int k = 0; k < samples; ++k) {
    const Config q = RandomConfig(scene, rng);
    ref.SetConfig(q);
    const StaticCheckResult r = StaticCheck(scene, q, true);
    std::vector<std::pair<uint32_t, uint32_t>> expected;
    for (const auto& p : scene.pairs())
      if (ref.Collide(p.a, p.b)) expected.emplace_back(p.a, p.b);
    ASSERT_EQ(r.pairs, expected) << "sample " << k;
    ASSERT_EQ(r.collides, !expected.empty());
    colliding_configs += r.collides;
  }
  ::testing::Test::RecordProperty("colliding_configs", colliding_configs);
  *colliding += colliding_configs;
}

TEST(StaticCheck, KnownAnswers) {
  const CompiledScene s = CompileScene(test::MakeArmAndBox(2, Vec3(1.5, 0, 0), Vec3(0.2, 0.2, 0.2)));
  EXPECT_TRUE(StaticCheck(s, Config::Zero(2)).collides);  // arm stretched along x through the box
  Config q(2);
  q << M_PI / 2, 0;
  EXPECT_FALSE(StaticCheck(s, q).collides);
  q << 0, M_PI / 2;  // link2 turns up at x = 1: clear of the box at x in [1.4, 1.6]
  EXPECT_FALSE(StaticCheck(s, q).collides);
  const auto r = StaticCheck(s, Config::Zero(2));
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_EQ(s.object_name(r.pairs[0].first), "link2");
  EXPECT_EQ(s.object_name(r.pairs[0].second), "box");
}

TEST(StaticCheck, AgreesWithFclOnBuiltinScenes) {
  int colliding = 0, samples = 0;
  for (const auto& info : ListBuiltinScenes()) {
    SCOPED_TRACE(info.name);
    CompareWithFcl(CompileScene(MakeBuiltinScene(info.name, test::SharedModelsOptions())), 40 * test::SampleScale(),
                   11, &colliding);
    samples += 40 * test::SampleScale();
  }
  // Both answers were compared (some scenes collide everywhere, some nowhere, not all).
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, samples);
}

TEST(StaticCheck, AgreesWithFclOnSharedModels) {
  ADCC_REQUIRE_SHARED_MODEL(root, "");
  int colliding = 0, samples = 0;
  for (const char* m : {"abb_irb2400", "abb_irb2400_12_155", "ur5", "franka_fer", "fetch", "kuka_iiwa14"}) {
    SCOPED_TRACE(m);
    const std::string urdf = root + "/" + m + "/robot.urdf";
    CompareWithFcl(CompileScene(LoadSceneArgument(urdf)), 60 * test::SampleScale(), 13, &colliding);
    samples += 60 * test::SampleScale();
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, samples);
}

}  // namespace
}  // namespace adcc
