// Certified pair pruning (motion/pair_pruning.h): pruned pairs never come within the proven
// threshold (checked by dense random sampling with exact distance), and a request asking for
// more than that threshold tests every pair.
#include "adcc/motion/pair_pruning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

// A one-joint arm: a small cube at radius 1 from a vertical axis, and a fixed cube whose
// nearest approach to it over the joint range is exactly `gap` (cubes 0.1 wide, same height).
SceneDescription RingScene(double gap) {
  SceneDescription s;
  s.name = "ring";
  s.source = "test:ring";
  TriangleMesh cube = MakeBox(Vec3(0.1, 0.1, 0.1));
  cube.Transform(test::Translation(1.0, 0, 0));
  s.robots.push_back({test::MakeOneJointRobot("arm", cube, JointType::kRevolute, Vec3::UnitZ(), -1.0, 1.0),
                      Pose::Identity(), false});
  // The post sits inside the ring swept by the tip (so the swept spheres overlap and the pair
  // is a candidate), facing the tip's inner face (x = 0.95) at q = 0, where they are closest:
  // turning the joint only moves the tip away.
  s.obstacles.push_back({"post", MakeBox(Vec3(0.1, 0.1, 0.1)), test::Translation(0.95 - gap - 0.05, 0, 0)});
  return s;
}

// Every pruned pair stays farther than the threshold at densely sampled configurations.
void ExpectPrunedPairsFar(const CompiledScene& s, int samples, uint32_t seed) {
  std::mt19937 rng(seed);
  const auto pairs = s.pairs();
  const size_t active = s.pairs_for(s.prune_threshold()).size();
  DistanceWorkspace ws;
  CheckStats stats;
  std::vector<Pose> X;
  for (int k = 0; k < samples; ++k) {
    const Config q = test::RandomConfig(s, rng);
    ForwardKinematics(s, q.data(), X);
    for (size_t p = active; p < pairs.size(); ++p) {
      const Pose X_AB = X[s.objects()[pairs[p].a].frame].inverse() * X[s.objects()[pairs[p].b].frame];
      const double d = ExactDistance(s, pairs[p].a, pairs[p].b, X_AB, stats, ws);
      ASSERT_GT(d, s.prune_threshold()) << s.object_name(pairs[p].a) << " - " << s.object_name(pairs[p].b);
    }
  }
}

TEST(PairPruning, RingPairIsPrunedOnlyBelowItsGap) {
  const double gap = 0.05;
  CompileOptions o;
  o.prune_threshold = 0.02;
  const CompiledScene s = CompileScene(RingScene(gap), o);
  ASSERT_EQ(s.pairs().size(), 1u);
  EXPECT_EQ(s.pair_counts().pruned, 1u);
  EXPECT_EQ(s.prune_threshold(), 0.02);
  EXPECT_EQ(s.pairs_for(0.02).size(), 0u);
  EXPECT_EQ(s.pairs_for(0.021).size(), 1u);  // asks for more than was proven: all pairs
  ExpectPrunedPairsFar(s, 2000, 1);

  // Proven for a threshold above the gap: impossible, nothing pruned.
  o.prune_threshold = 0.06;
  const CompiledScene t = CompileScene(RingScene(gap), o);
  EXPECT_EQ(t.pair_counts().pruned, 0u);
  EXPECT_EQ(t.prune_threshold(), 0.0);
  EXPECT_EQ(t.pairs_for(0.0).size(), 1u);
}

TEST(PairPruning, CheckerUsesAllPairsWhenEpsilonExceedsTheThreshold) {
  CompileOptions o;
  o.prune_threshold = 0.02;
  auto s = std::make_shared<const CompiledScene>(CompileScene(RingScene(0.05), o));
  ASSERT_EQ(s->pair_counts().pruned, 1u);
  const DynamicChecker checker(s);
  CheckerWorkspace ws;
  Config q_a(1), q_b(1);
  q_a << -0.5;
  q_b << 0.5;  // passes q = 0, where tip and post are 0.05 apart
  for (CheckMethod m : {CheckMethod::kAdaptive, CheckMethod::kRefined}) {
    CheckOptions co;
    co.method = m;
    co.use_cache = false;
    co.epsilon = 0.01;  // within the certificate: the pair is skipped, and rightly free
    EXPECT_EQ(checker.CheckSegment(q_a, q_b, co, ws).verdict, Verdict::kFree);
    co.epsilon = 0.1;  // beyond it: the pair is tested and comes within epsilon
    EXPECT_EQ(checker.CheckSegment(q_a, q_b, co, ws).verdict, Verdict::kColliding);
    co.epsilon = 0.01;
    co.clearance = 0.06;  // epsilon + clearance beyond it too
    EXPECT_EQ(checker.CheckSegment(q_a, q_b, co, ws).verdict, Verdict::kColliding);
  }
}

TEST(PairPruning, SharedModelsPrunedPairsNeverComeClose) {
  for (const char* name : {"abb_irb2400", "kuka_iiwa14", "franka_fer"}) {
    const std::string dir = test::SharedModel(name);
    if (dir.empty()) GTEST_SKIP() << "shared models absent";
    const CompiledScene s = CompileScene(LoadSceneArgument(dir + "/robot.urdf", "", test::SharedModelsOptions()));
    SCOPED_TRACE(name);
    EXPECT_GT(s.pair_counts().pruned, 0u);
    ExpectPrunedPairsFar(s, 3000, 7);
  }
}

// The pruning fields live in the header, outside the checksum: Validate checks them itself.
TEST(PairPruning, InconsistentPruningHeadersAreRejected) {
  CompileOptions o;
  o.prune_threshold = 0.02;
  const CompiledScene s = CompileScene(RingScene(0.05), o);
  ASSERT_EQ(s.pair_counts().pruned, 1u);
  const std::vector<std::byte> bytes(s.bytes().begin(), s.bytes().end());
  auto patched = [&](auto edit) {
    std::vector<std::byte> b = bytes;
    flat::Header h;
    std::memcpy(&h, b.data(), sizeof h);
    edit(h);
    std::memcpy(b.data(), &h, sizeof h);
    return b;
  };
  EXPECT_NO_THROW(CompiledScene::FromBytes(patched([](flat::Header&) {})));
  EXPECT_THROW(CompiledScene::FromBytes(patched([](flat::Header& h) { h.active_pairs = 1; })), BlobError);
  EXPECT_THROW(CompiledScene::FromBytes(patched([](flat::Header& h) { h.active_pairs = 2; })), BlobError);
  EXPECT_THROW(CompiledScene::FromBytes(patched([](flat::Header& h) { h.prune_threshold = NAN; })), BlobError);
  EXPECT_THROW(CompiledScene::FromBytes(patched([](flat::Header& h) { h.prune_threshold = -1.0; })), BlobError);
  EXPECT_THROW(CompiledScene::FromBytes(patched([](flat::Header& h) { h.pair_counts.pruned = 0; })), BlobError);
}

TEST(PairPruning, DeterministicBlobs) {
  const SceneDescription d = RingScene(0.05);
  EXPECT_EQ(CompileScene(d).id(), CompileScene(d).id());
  CompileOptions off;
  off.prune_pairs = false;
  EXPECT_EQ(CompileScene(d, off).pair_counts().pruned, 0u);
}

}  // namespace
}  // namespace adcc
