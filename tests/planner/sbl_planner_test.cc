// SBL / A-SBL (METHOD.md 6, V-D): every path A-SBL returns is free by a dense oracle that does
// not trust the planner; the same seed gives the same path; bad queries, the time budget and
// cancel end a run with a clear status.
#include "adcc/planner/sbl_planner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "adcc/checker/segment_sampler.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "planner/planner_test_util.h"
#include "test_util.h"

namespace adcc {
namespace {

TEST(SblPlanner, ASblPathsAreFreeByTheDenseOracle) {
  // fig12d: six robots in one composite configuration (36 DOF).
  for (const auto& [name, count] : {std::pair{"demo", 3}, {"fig11a", 3}, {"fig12d", 2}}) {
    SCOPED_TRACE(name);
    const auto scene = test::CompileShared(MakeBuiltinScene(name));
    const auto queries = test::HardQueries(scene, count, 11);
    int solved = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
      LocalPathChecker checker(scene);
      SblPlanner planner(checker, {.seed = 100 + i});
      const PlanResult r = planner.Solve(queries[i].first, queries[i].second, {.max_seconds = 10});
      if (r.status != PlanStatus::kSolved) {
        EXPECT_EQ(r.status, PlanStatus::kTimeLimit) << r.message;
        continue;
      }
      ++solved;
      EXPECT_TRUE(r.certified);
      ASSERT_GE(r.path.size(), 3u);  // the straight segment collides: a roadmap was needed
      EXPECT_EQ(r.path.front(), queries[i].first);
      EXPECT_EQ(r.path.back(), queries[i].second);
      EXPECT_GE(r.progress.candidates, 2u);
      EXPECT_GE(r.progress.segments_rejected, 1u);
      const auto t0 = std::chrono::steady_clock::now();
      test::ExpectDenseFree(*scene, r.path, 1e-3);
      std::printf("  %s query %zu: %.3f s planning, %zu waypoints, %llu candidates, oracle %.3f s\n", name, i,
                  r.progress.seconds, r.path.size(), static_cast<unsigned long long>(r.progress.candidates),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    EXPECT_GE(solved, 1) << "A-SBL solved none of the " << queries.size() << " queries";
  }
}

TEST(SblPlanner, SameSeedSamePath) {
  const auto scene = test::CompileShared(MakeBuiltinScene("demo"));
  const auto q = test::HardQueries(scene, 1, 5).front();
  std::vector<Config> first;
  for (int run = 0; run < 2; ++run) {
    LocalPathChecker checker(scene);  // a fresh cache each run: the answer may not depend on it
    const PlanResult r = SblPlanner(checker, {.seed = 42}).Solve(q.first, q.second, {.max_seconds = 20});
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    if (run == 0) first = r.path;
    else EXPECT_EQ(r.path, first);
  }
  // A different seed builds a different roadmap.
  LocalPathChecker checker(scene);
  const PlanResult other = SblPlanner(checker, {.seed = 43}).Solve(q.first, q.second, {.max_seconds = 20});
  ASSERT_EQ(other.status, PlanStatus::kSolved);
  EXPECT_NE(other.path, first);
}

TEST(SblPlanner, FixedResolutionSblRunsAndSaysItIsNotCertified) {
  const auto scene = test::CompileShared(MakeBuiltinScene("demo"));
  const auto q = test::HardQueries(scene, 1, 7).front();
  LocalPathChecker checker(scene);
  SblOptions o{.seed = 3};
  o.check.method = CheckMethod::kFixed;
  o.check.delta = 0.01;
  const PlanResult r = SblPlanner(checker, o).Solve(q.first, q.second, {.max_seconds = 20});
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_FALSE(r.certified);
  EXPECT_GE(r.path.size(), 3u);
}

TEST(SblPlanner, BadQueriesNameStartOrGoal) {
  const auto scene = test::CompileShared(MakeBuiltinScene("demo"));
  LocalPathChecker checker(scene);
  SblPlanner planner(checker);
  const auto q = test::HardQueries(scene, 1, 9).front();
  const Config good = q.first;

  Config short_q = Config::Zero(static_cast<Eigen::Index>(scene->dof() - 1));
  PlanResult r = planner.Solve(short_q, good);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("expected " + std::to_string(scene->dof())), std::string::npos) << r.message;

  Config nan_q = good;
  nan_q[1] = std::nan("");
  r = planner.Solve(good, nan_q);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;

  const PlanningSpace& space = checker.space();
  size_t bounded = 0;
  while (bounded < space.dof() && space.continuous[bounded]) ++bounded;
  ASSERT_LT(bounded, space.dof());
  Config out = good;
  out[static_cast<Eigen::Index>(bounded)] = space.upper[static_cast<Eigen::Index>(bounded)] + 0.5;
  r = planner.Solve(out, good);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("joint limits"), std::string::npos) << r.message;

  const Config colliding = test::CollidingConfig(scene, 13);
  r = planner.Solve(good, colliding);
  EXPECT_EQ(r.status, PlanStatus::kInvalidQuery);
  EXPECT_NE(r.message.find("goal collides"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
}

TEST(SblPlanner, TimeBudgetAndCancelStopWithAReason) {
  // A goal walled in: the robot's box around it is tiny, so no path exists in a short time.
  const auto scene = test::CompileShared(test::MakeArmAndBox(2, Vec3(1.2, 0, 0), Vec3(0.1, 0.1, 0.1)));
  LocalPathChecker checker(scene);
  const auto q = test::HardQueries(scene, 1, 21).front();
  SblOptions o{.seed = 1};
  o.rho = 1e-4;  // crawls: cannot reach the goal in 0.3 s
  o.tries = 1;
  const PlanResult timed = SblPlanner(checker, o).Solve(q.first, q.second, {.max_seconds = 0.3});
  EXPECT_EQ(timed.status, PlanStatus::kTimeLimit) << timed.message;
  EXPECT_NE(timed.message.find("time limit"), std::string::npos);
  EXPECT_TRUE(timed.path.empty());
  EXPECT_GT(timed.progress.iterations, 0u);

  std::atomic<bool> cancel{false};
  std::vector<PlanProgress> reports;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  PlanControl control{.max_seconds = 30, .cancel = &cancel,
                      .on_progress = [&](const PlanProgress& p) { reports.push_back(p); }, .progress_period_s = 0.05};
  const PlanResult cancelled = SblPlanner(checker, o).Solve(q.first, q.second, control);
  stopper.join();
  EXPECT_EQ(cancelled.status, PlanStatus::kCancelled) << cancelled.message;
  EXPECT_LT(cancelled.progress.seconds, 10.0);  // stopped by the flag, not by the 30 s budget
  ASSERT_GE(reports.size(), 2u);                // periodic reports and the final one
  EXPECT_EQ(reports.back().iterations, cancelled.progress.iterations);
  EXPECT_LE(reports.front().iterations, reports.back().iterations);
}

}  // namespace
}  // namespace adcc
