// The OMPL bindings against adccd (a daemon this test starts on loopback with a private
// domain): the same validator and certified planner over RemotePathChecker answer as in process.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "adcc/client/remote_path_checker.h"
#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_validity_checker.h"
#include "ompl_test_util.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

TEST(OmplRemote, ValidatorAndCertifiedPlannerAgainstADaemonEqualLocal) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  test::Daemon daemon({"--threads", "2"});
  Client client(daemon.client_options());
  const RemoteScene remote = client.UploadScene("builtin:demo");
  const auto scene = test::OmplScene();
  ASSERT_EQ(remote.id, scene->id());
  ompl::PathCheckerFactory remote_checkers = [&client, remote] {
    return std::make_unique<RemotePathChecker>(client, remote);
  };
  const auto si = test::OmplSpaceInformation(*scene);
  CheckOptions o = ompl::MotionValidatorDefaults();
  o.max_seconds = 0;
  ompl::MotionValidator local(si, ompl::LocalCheckers(scene), o), far(si, remote_checkers, o);
  ompl::StateValidityChecker local_svc(si, ompl::LocalCheckers(scene)), far_svc(si, remote_checkers);
  size_t colliding = 0;
  for (const auto& [a, b] : test::OmplSegments(*scene, 30, 0.8, 21)) {
    ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
    ompl::CopyToState(a, s.get());
    ompl::CopyToState(b, g.get());
    const bool expect = local.checkMotion(s.get(), g.get());
    EXPECT_EQ(far.checkMotion(s.get(), g.get()), expect);
    ob::ScopedState<> l1(si->getStateSpace()), l2(si->getStateSpace());
    std::pair<ob::State*, double> v1{l1.get(), -1}, v2{l2.get(), -1};
    EXPECT_EQ(local.checkMotion(s.get(), g.get(), v1), expect);
    EXPECT_EQ(far.checkMotion(s.get(), g.get(), v2), expect);
    EXPECT_EQ(v1.second, v2.second) << "the same blob gives the same certified prefix";
    EXPECT_EQ(local_svc.isValid(s.get()), far_svc.isValid(s.get()));
    colliding += !expect;
  }
  EXPECT_GT(colliding, 3u);

  // The certified planner over the daemon: every returned path certified by a local dense check.
  ::ompl::RNG::setSeed(9);
  og::SimpleSetup ss(ompl::MakeStateSpace(PlanningSpace::FromScene(*scene)));
  ss.setStateValidityChecker(
      std::make_shared<ompl::StateValidityChecker>(ss.getSpaceInformation(), ompl::LocalCheckers(scene)));
  auto planner = std::make_shared<ompl::CertifiedPlanner>(
      ss.getSpaceInformation(), [](const ob::SpaceInformationPtr& s) { return std::make_shared<og::RRTConnect>(s); },
      remote_checkers);
  ss.setPlanner(planner);
  DynamicChecker verify(scene);
  CheckerWorkspace ws;
  std::mt19937 rng(4);
  size_t solved = 0;
  for (int q = 0; q < 4; ++q) {
    Config a, b;
    do a = test::RandomConfig(*scene, rng);
    while (verify.CheckSegment(a, a, CheckOptions{}, ws).verdict != Verdict::kFree);
    do b = test::RandomConfig(*scene, rng);
    while (verify.CheckSegment(b, b, CheckOptions{}, ws).verdict != Verdict::kFree);
    if (test::Solve(ss, a, b, 5.0) != ob::PlannerStatus::EXACT_SOLUTION) continue;
    ++solved;
    test::ExpectCertifiedAndFree(scene, test::SolutionConfigs(ss, scene->dof()), "remote");
  }
  EXPECT_GE(solved, 3u);
  EXPECT_GT(planner->statistics().certifications.load(), 0u);
  daemon.Stop();
  daemon.RemoveSegments();
}

}  // namespace
}  // namespace adcc
