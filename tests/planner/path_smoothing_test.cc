// Shortcut smoothing (V-E) never lengthens a path and keeps it free; the random walk takes only
// free steps and follows its potential.
#include "adcc/planner/path_smoothing.h"

#include <gtest/gtest.h>

#include <set>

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


// How many entries two configurations differ in.
size_t Moved(const Config& a, const Config& b) {
  size_t n = 0;
  for (Eigen::Index j = 0; j < a.size(); ++j) n += a[j] != b[j];
  return n;
}

TEST(RandomWalk, JointsPerStepMovesThatManyJoints) {
  const auto scene = test::CompileShared(MakeBuiltinScene("fig11c"));  // one 20-joint linkage
  LocalPathChecker checker(scene);
  RandomWalkOptions o;
  o.seed = 4;
  o.max_steps = 300;
  o.step = 0.02;
  o.joints_per_step = 3;
  const Config start = Config::Zero(20);  // threaded straight through the lattice, free
  const RandomWalkResult r = RandomWalk(checker, start, o);
  EXPECT_EQ(r.status, PlanStatus::kIterationLimit) << r.message;
  ASSERT_GE(r.path.size(), 20u);
  std::set<Eigen::Index> touched;
  for (size_t i = 1; i < r.path.size(); ++i) {
    const size_t moved = Moved(r.path[i - 1], r.path[i]);
    EXPECT_GE(moved, 1u);
    EXPECT_LE(moved, 3u) << "step " << i;
    for (Eigen::Index j = 0; j < 20; ++j)
      if (r.path[i - 1][j] != r.path[i][j]) touched.insert(j);
  }
  EXPECT_GT(touched.size(), 15u);  // the three are drawn anew each step
  test::ExpectDenseFree(*scene, r.path, 1e-3);
}

TEST(RandomWalk, JointGroupsMoveOneGroupPerStep) {
  const auto scene = test::CompileShared(MakeBuiltinScene("fig1a"));  // two 20-joint arms
  LocalPathChecker checker(scene);
  RandomWalkOptions o;
  o.seed = 6;
  o.max_steps = 200;
  o.step = 0.005;
  o.joint_groups.resize(2);
  for (size_t j = 0; j < 40; ++j) o.joint_groups[j / 20].push_back(j);
  const RandomWalkResult r = RandomWalk(checker, Config::Zero(40), o);
  ASSERT_GE(r.path.size(), 20u) << r.message;
  size_t arm_steps[2] = {0, 0};
  for (size_t i = 1; i < r.path.size(); ++i) {
    const VecX d = r.path[i] - r.path[i - 1];
    const bool first = d.head(20).cwiseAbs().maxCoeff() > 0, second = d.tail(20).cwiseAbs().maxCoeff() > 0;
    EXPECT_NE(first, second) << "step " << i << " moved both arms or neither";
    ++arm_steps[second ? 1 : 0];
  }
  EXPECT_GT(arm_steps[0], 0u);
  EXPECT_GT(arm_steps[1], 0u);
  // Every accepted step was certified: the whole walk passes the checker again.
  EXPECT_EQ(checker.CheckPath(r.path, CheckOptions{}).verdict, Verdict::kFree);
}

TEST(RandomWalk, OneGroupOfEveryJointIsTheDefault) {
  const auto scene = test::CompileShared(MakeBuiltinScene("fig11c"));
  LocalPathChecker checker(scene);
  RandomWalkOptions o;
  o.seed = 8;
  o.max_steps = 60;
  const RandomWalkResult plain = RandomWalk(checker, Config::Zero(20), o);
  o.joint_groups.emplace_back();
  for (size_t j = 0; j < 20; ++j) o.joint_groups.back().push_back(j);
  const RandomWalkResult grouped = RandomWalk(checker, Config::Zero(20), o);
  ASSERT_EQ(plain.path.size(), grouped.path.size());
  for (size_t i = 0; i < plain.path.size(); ++i) EXPECT_EQ(plain.path[i], grouped.path[i]) << i;
  o.joints_per_step = 20;  // all of the group: the same walk again
  EXPECT_EQ(RandomWalk(checker, Config::Zero(20), o).path, plain.path);
}

TEST(RandomWalk, BadJointGroupsAreRefusedByIndex) {
  const auto scene = test::CompileShared(MakeBuiltinScene("fig11c"));
  LocalPathChecker checker(scene);
  RandomWalkOptions o;
  o.joint_groups = {{0, 1}, {2, 20}};
  RandomWalkResult r = RandomWalk(checker, Config::Zero(20), o);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("joint_groups[1][1] = 20"), std::string::npos) << r.message;
  o.joint_groups = {{0}, {}};
  r = RandomWalk(checker, Config::Zero(20), o);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("joint_groups[1] is empty"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace adcc
