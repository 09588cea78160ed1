// Shortcut smoothing (V-E) never lengthens a path and keeps it free; the random walk takes only
// free steps and follows its potential.
#include "adcc/planner/path_smoothing.h"

#include <gtest/gtest.h>

#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/sbl_planner.h"
#include "adcc/scene/builtin_scenes.h"
#include "planner/planner_test_util.h"

namespace adcc {
namespace {

TEST(PathSmoothing, NeverLongerAndStillFree) {
  for (const char* name : {"demo", "fig11a"}) {
    SCOPED_TRACE(name);
    const auto scene = test::CompileShared(MakeBuiltinScene(name));
    LocalPathChecker checker(scene);
    const auto q = test::HardQueries(scene, 1, 51).front();
    const PlanResult plan = SblPlanner(checker, {.seed = 5}).Solve(q.first, q.second, {.max_seconds = 20});
    ASSERT_EQ(plan.status, PlanStatus::kSolved) << plan.message;
    SmoothingOptions o;
    o.iterations = 60;
    o.seed = 9;
    const SmoothingResult s = ShortcutSmoothing(checker, plan.path, o);
    ASSERT_EQ(s.status, PlanStatus::kSolved) << s.message;
    EXPECT_DOUBLE_EQ(s.initial_length, PathLength(plan.path));
    EXPECT_LE(s.final_length, s.initial_length * (1 + 1e-12));
    EXPECT_GT(s.shortcuts, 0u);
    EXPECT_LT(s.final_length, s.initial_length);  // an SBL path always has slack
    EXPECT_EQ(s.path.front(), plan.path.front());
    EXPECT_EQ(s.path.back(), plan.path.back());
    // Certified whole by the checker, and free by the dense oracle.
    EXPECT_EQ(checker.CheckPath(s.path, CheckOptions{}).verdict, Verdict::kFree);
    test::ExpectDenseFree(*scene, s.path, 1e-3);
  }
}

TEST(PathSmoothing, BadPathsAreRefusedWithTheWaypoint) {
  const auto scene = test::CompileShared(MakeBuiltinScene("demo"));
  LocalPathChecker checker(scene);
  SmoothingResult s = ShortcutSmoothing(checker, {Config::Zero(6)}, {});
  EXPECT_EQ(s.status, PlanStatus::kInvalidQuery);
  Config nan = Config::Zero(6);
  nan[2] = std::nan("");
  s = ShortcutSmoothing(checker, {Config::Zero(6), nan}, {});
  EXPECT_EQ(s.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(s.message.find("waypoint 1"), std::string::npos) << s.message;
}

TEST(RandomWalk, StepsAreFreeAndFollowThePotential) {
  const auto scene = test::CompileShared(MakeBuiltinScene("fig11c"));
  LocalPathChecker checker(scene);
  const Config start = test::HardQueries(scene, 1, 61).front().first;
  RandomWalkOptions o;
  o.seed = 3;
  o.max_steps = 400;
  o.step = 0.02;
  // Drive joint 0 down: the walk must end lower than it started.
  o.potential = [](const Config& q) { return q[0]; };
  o.temperature = 1e-3;
  const RandomWalkResult r = RandomWalk(checker, start, o);
  EXPECT_EQ(r.status, PlanStatus::kIterationLimit) << r.message;
  ASSERT_GE(r.path.size(), 10u);
  EXPECT_LT(r.path.back()[0], start[0]);
  EXPECT_GE(r.segments_tested, r.path.size() - 1);
  test::ExpectDenseFree(*scene, r.path, 1e-3);

  o.done = [&](const Config& q) { return q[0] < start[0] - 0.05; };
  const RandomWalkResult reached = RandomWalk(checker, start, o);
  EXPECT_EQ(reached.status, PlanStatus::kSolved) << reached.message;
  EXPECT_LT(reached.path.back()[0], start[0] - 0.05);
}

}  // namespace
}  // namespace adcc
