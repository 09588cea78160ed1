// Planning with OMPL's SimpleSetup and adcc: RRTConnect wrapped by adcc's CertifiedPlanner, so
// the returned path is certified collision-free, in process or against a daemon.
//
//   build/examples/ompl_planning/ompl_planning builtin:demo                 # in process
//   build/server/adccd --domain 17 --preload builtin:demo &
//   build/examples/ompl_planning/ompl_planning builtin:demo --remote 17     # through adccd
#include <cstdio>
#include <iostream>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <string>

#include "adcc/client/remote_path_checker.h"
#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/state_validity_checker.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char** argv) try {
  const std::string arg = argc > 1 ? argv[1] : "builtin:demo";
  auto scene = std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::LoadSceneArgument(arg)));
  adcc::ompl::PathCheckerFactory checkers = adcc::ompl::LocalCheckers(scene);
  std::unique_ptr<adcc::Client> client;  // --remote DOMAIN: every check goes to adccd
  if (argc > 3 && std::string(argv[2]) == "--remote") {
    client = std::make_unique<adcc::Client>(adcc::ClientOptions{.dds = {.domain = static_cast<uint32_t>(std::stoul(argv[3]))}});
    checkers = [&client, scene, remote = client->UploadScene(arg)] {
      return std::make_unique<adcc::RemotePathChecker>(*client, remote, adcc::RemotePathCheckerOptions{scene});
    };
  }
  og::SimpleSetup ss(adcc::ompl::MakeStateSpace(adcc::PlanningSpace::FromScene(*scene)));
  ss.setStateValidityChecker(std::make_shared<adcc::ompl::StateValidityChecker>(ss.getSpaceInformation(), checkers));
  ss.setPlanner(std::make_shared<adcc::ompl::CertifiedPlanner>(
      ss.getSpaceInformation(), [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); },
      checkers));
  ob::ScopedState<> start(ss.getStateSpace()), goal(ss.getStateSpace());
  do start.random(); while (!ss.getStateValidityChecker()->isValid(start.get()));
  do goal.random(); while (!ss.getStateValidityChecker()->isValid(goal.get()));
  ss.setStartAndGoalStates(start, goal);
  if (ss.solve(10.0) != ob::PlannerStatus::EXACT_SOLUTION) return std::puts("no certified path in 10 s"), 1;
  std::printf("certified path of %zu waypoints:\n", ss.getSolutionPath().getStateCount());
  ss.getSolutionPath().printAsMatrix(std::cout);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "ompl_planning: %s\n", e.what());
  return 2;
}
