// One robot, many worlds (world_compiler.h, editable_scene.h): a robot compiled once and put into
// worlds gives the verdicts of the whole scene compiled at once; an edited world is a new scene
// whose cached queues never answer for the old one.
#include <gtest/gtest.h>

#include <memory>

#include "adcc/base/errors.h"
#include "adcc/checker/checker_pool.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/editable_scene.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/world_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

std::shared_ptr<const CompiledScene> RobotOf(const SceneDescription& d) {
  return std::make_shared<const CompiledScene>(CompileScene(SplitWorld(d).first));
}

class WorldCompiler : public ::testing::TestWithParam<std::string> {};

// Every builtin scene: the same objects and the same verdicts, segment by segment, at epsilon 0
// and at the default epsilon, and the same static answers.
TEST_P(WorldCompiler, GivesTheVerdictsOfTheWholeScene) {
  const SceneDescription d = MakeBuiltinScene(GetParam(), test::SharedModelsOptions());
  if (d.obstacles.empty()) GTEST_SKIP() << GetParam() << " has no fixed obstacles";
  auto whole = std::make_shared<const CompiledScene>(CompileScene(d));
  auto [robot_only, world] = SplitWorld(d);
  const CompiledScene robot = CompileScene(robot_only);
  auto in_world = std::make_shared<const CompiledScene>(CompileWorld(robot, world));
  ASSERT_EQ(in_world->objects().size(), whole->objects().size());
  EXPECT_EQ(in_world->dof(), whole->dof());
  EXPECT_NE(in_world->id(), whole->id());  // a blob of its own (robot-world pairs not pruned)
  // The id that reused the robot's chunk digests is the id of the bytes, hashed afresh.
  EXPECT_EQ(in_world->id(), CompiledScene::FromBytes(in_world->bytes()).id());
  EXPECT_EQ(in_world->pair_counts().all, whole->pair_counts().all);

  const DynamicChecker a(whole), b(in_world);
  SegmentSamplerOptions so;
  so.seed = 5;
  so.max_attempts = 200'000;  // fig11c_9's nine arms leave few free endpoints
  const auto segments = SampleSegments(a, size_t(12 * test::SampleScale()), so);
  CheckerWorkspace wa, wb;
  for (const double epsilon : {0.0, 1e-3}) {
    CheckOptions o;
    o.epsilon = epsilon;
    o.use_cache = false;
    for (const auto& [q0, q1] : segments) {
      const CheckResult ra = a.CheckSegment(q0, q1, o, wa), rb = b.CheckSegment(q0, q1, o, wb);
      EXPECT_EQ(ra.verdict, rb.verdict) << GetParam() << " epsilon " << epsilon;
      EXPECT_EQ(StaticCheck(*whole, q1).collides, StaticCheck(*in_world, q1).collides);
    }
  }
}

std::vector<std::string> Builtins() {
  std::vector<std::string> names;
  for (const auto& info : ListBuiltinScenes())
    if (info.name != "fig14_floor") names.push_back(info.name);  // its compile alone takes minutes
  return names;
}

INSTANTIATE_TEST_SUITE_P(Builtins, WorldCompiler, ::testing::ValuesIn(Builtins()),
                         [](const auto& info) { return info.param; });

// A segment certified free (and cached), then an obstacle moved into its path: the new world's
// check finds the collision, through the same pool and cache.
TEST(EditableScene, AnObstacleMovedIntoACertifiedSegmentIsFoundColliding) {
  const SceneDescription d = MakeBuiltinScene("demo");
  EditableScene cell(RobotOf(d));
  WorldDescription world = SplitWorld(d).second;
  cell.Replace(world);
  const auto before = cell.scene();
  const DynamicChecker checker(before);
  SegmentSamplerOptions so;
  so.seed = 21;
  so.kind = SegmentKind::kFree;
  const auto segments = SampleSegments(checker, 1, so);
  ASSERT_EQ(segments.size(), 1u);
  const auto& [q0, q1] = segments[0];

  CheckerPool pool;
  CheckOptions o;
  o.use_cache = true;
  const auto first = pool.Check(before, SegmentRequest(segments, o));
  ASSERT_EQ(first[0].verdict, Verdict::kFree);
  const auto again = pool.Check(before, SegmentRequest(segments, o));
  ASSERT_EQ(again[0].verdict, Verdict::kFree);

  // A small box where a robot vertex is halfway along the segment.
  const Config mid = 0.5 * (q0 + q1);
  const auto vertex = test::MovingLinkVertexAt(*before, mid);
  ASSERT_TRUE(vertex.has_value());
  const Vec3 p = *vertex;
  cell.Add({.name = "intruder", .mesh = MakeBox(Vec3(0.05, 0.05, 0.05)), .X_WO = Pose(Eigen::Translation3d(p + Vec3(9, 9, 9)))});
  const auto far = cell.scene();
  EXPECT_EQ(pool.Check(far, SegmentRequest(segments, o))[0].verdict, Verdict::kFree);  // still out of reach
  cell.Move("intruder", Pose(Eigen::Translation3d(p)));
  const auto after = cell.scene();
  EXPECT_NE(after->id(), before->id());
  EXPECT_NE(after->id(), far->id());
  EXPECT_TRUE(StaticCheck(*after, mid).collides);
  const auto moved = pool.Check(after, SegmentRequest(segments, o));
  EXPECT_EQ(moved[0].verdict, Verdict::kColliding);
  ASSERT_TRUE(moved[0].witness.has_value());
  EXPECT_TRUE(after->object_name(moved[0].witness->a) == "intruder" ||
              after->object_name(moved[0].witness->b) == "intruder");
  // And removed again: free once more.
  cell.Remove("intruder");
  EXPECT_EQ(pool.Check(cell.scene(), SegmentRequest(segments, o))[0].verdict, Verdict::kFree);
}

TEST(EditableScene, BadEditsAreErrorsNamingTheObstacle) {
  const SceneDescription d = MakeBuiltinScene("demo");
  EXPECT_THROW(EditableScene(std::make_shared<const CompiledScene>(CompileScene(d))), InputError);  // has obstacles
  EditableScene cell(RobotOf(d));
  cell.Add({.name = "a", .mesh = MakeBox(Vec3(1, 1, 1))});
  EXPECT_THROW(cell.Add({.name = "a", .mesh = MakeBox(Vec3(1, 1, 1))}), InputError);
  EXPECT_THROW(cell.Add({.name = "empty"}), InputError);
  try {
    cell.Move("nothing", Pose::Identity());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 'nothing'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cell.Remove("nothing"), InputError);
  const std::string link(cell.robot()->object_name(0));
  EXPECT_THROW(cell.Add({.name = link, .mesh = MakeBox(Vec3(1, 1, 1))}), InputError);
  cell.Disable(link, "a");
  EXPECT_NO_THROW(cell.scene());
}

}  // namespace
}  // namespace adcc
