// The planner seam answers alike in process and through adccd: the same seeded A-SBL query
// gives the same path through both, a batch stops at its first collision remotely too, and a
// daemon's milestone answers equal the local ones.
#include <gtest/gtest.h>

#include <memory>

#include "adcc/client/remote_path_checker.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/path_smoothing.h"
#include "adcc/planner/sbl_planner.h"
#include "adcc/scene/builtin_scenes.h"
#include "planner/planner_test_util.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

class RemotePlanner : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2"});
    client = std::make_unique<Client>(daemon->client_options());
    remote = client->UploadScene("builtin:demo");
    scene = test::CompileShared(MakeBuiltinScene("demo"));
    ASSERT_EQ(remote.id, scene->id());
  }
  void TearDown() override {
    client.reset();
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  std::unique_ptr<test::Daemon> daemon;
  std::unique_ptr<Client> client;
  RemoteScene remote;
  std::shared_ptr<const CompiledScene> scene;
};

TEST_F(RemotePlanner, SameSeedSamePathLocallyAndThroughTheDaemon) {
  const auto queries = test::HardQueries(scene, 2, 31);
  for (size_t i = 0; i < queries.size(); ++i) {
    SCOPED_TRACE(i);
    LocalPathChecker local(scene);
    const PlanResult here = SblPlanner(local, {.seed = 7 + i}).Solve(queries[i].first, queries[i].second, {.max_seconds = 30});
    ASSERT_EQ(here.status, PlanStatus::kSolved) << here.message;
    // Milestones on the daemon itself for the first query, on the local copy of the blob for the second.
    RemotePathChecker there(*client, remote, {.local_scene = i == 0 ? nullptr : scene});
    const PlanResult away = SblPlanner(there, {.seed = 7 + i}).Solve(queries[i].first, queries[i].second, {.max_seconds = 30});
    ASSERT_EQ(away.status, PlanStatus::kSolved) << away.message;
    EXPECT_EQ(away.path, here.path);
    EXPECT_EQ(away.progress.candidates, here.progress.candidates);
    EXPECT_EQ(away.progress.segments_rejected, here.progress.segments_rejected);
    EXPECT_GE(there.requests(), away.progress.candidates);  // one request per candidate path (at least)
    test::ExpectDenseFree(*scene, away.path, 1e-3);

    // Smoothing through the daemon: never longer, still free.
    SmoothingOptions so;
    so.iterations = 20;
    const SmoothingResult s = ShortcutSmoothing(there, away.path, so);
    ASSERT_EQ(s.status, PlanStatus::kSolved) << s.message;
    EXPECT_LE(s.final_length, s.initial_length * (1 + 1e-12));
    test::ExpectDenseFree(*scene, s.path, 1e-3);
  }
}

TEST_F(RemotePlanner, ABatchStopsAtItsFirstCollision) {
  const auto queries = test::HardQueries(scene, 1, 33);
  // A colliding segment first, then many free zero-length ones: the rest is cancelled or
  // answered, never called free wrongly, and the colliding one is reported.
  std::vector<std::vector<Config>> paths{{queries[0].first, queries[0].second}};
  for (int k = 0; k < 200; ++k) paths.push_back({queries[0].first, queries[0].first});
  RemotePathChecker there(*client, remote);
  PathCheckControl control;
  control.stop_at_first_collision = true;
  const std::vector<CheckResult> r = there.Check(paths, CheckOptions{}, control);
  ASSERT_EQ(r.size(), paths.size());
  EXPECT_EQ(r[0].verdict, Verdict::kColliding);
  for (size_t i = 1; i < r.size(); ++i)
    EXPECT_TRUE(r[i].verdict == Verdict::kFree || (r[i].verdict == Verdict::kUndecided && r[i].error == ErrorCode::kCancelled))
        << i << ": " << VerdictName(r[i].verdict);

  LocalPathChecker local(scene);
  const std::vector<CheckResult> l = local.Check(paths, CheckOptions{}, control);
  ASSERT_EQ(l.size(), paths.size());
  EXPECT_EQ(l[0].verdict, Verdict::kColliding);
  size_t cancelled = 0;
  for (size_t i = 1; i < l.size(); ++i) cancelled += l[i].verdict == Verdict::kUndecided;
  EXPECT_EQ(cancelled, l.size() - 1);  // in process, one thread: nothing after the collision runs
}

TEST_F(RemotePlanner, MilestoneAnswersEqualLocalOnes) {
  LocalPathChecker local(scene);
  RemotePathChecker there(*client, remote);
  std::vector<Config> configs;
  for (const auto& [a, b] : test::HardQueries(scene, 3, 35)) configs.insert(configs.end(), {a, b});
  for (uint64_t k = 0; k < 6; ++k) configs.push_back(test::CollidingConfig(scene, 40 + k));
  const auto l = local.CheckConfigs(configs, CheckOptions{});
  const auto r = there.CheckConfigs(configs, CheckOptions{});
  ASSERT_EQ(l.size(), configs.size());
  ASSERT_EQ(r.size(), configs.size());
  size_t colliding = 0;
  for (size_t i = 0; i < configs.size(); ++i) {
    EXPECT_EQ(r[i].verdict, l[i].verdict) << i;
    colliding += l[i].verdict == Verdict::kColliding;
  }
  EXPECT_EQ(colliding, 6u);
}

}  // namespace
}  // namespace adcc
