// A small OMPL planner on the installed ompl component: SimpleSetup, adcc's validators, and
// RRTConnect wrapped by the certified planner; exits 0 when the returned path is certified.
#include <cstdio>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_validity_checker.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main() {
  ompl::RNG::setSeed(1);
  auto scene = std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::MakeBuiltinScene("demo")));
  auto checkers = adcc::ompl::LocalCheckers(scene);
  og::SimpleSetup ss(adcc::ompl::MakeStateSpace(adcc::PlanningSpace::FromScene(*scene)));
  auto si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<adcc::ompl::StateValidityChecker>(si, checkers));
  auto planner = std::make_shared<adcc::ompl::CertifiedPlanner>(
      si, [](const ob::SpaceInformationPtr& s) { return std::make_shared<og::RRTConnect>(s); }, checkers);
  ss.setPlanner(planner);
  ob::ScopedState<> start(ss.getStateSpace()), goal(ss.getStateSpace());
  do start.random(); while (!ss.getStateValidityChecker()->isValid(start.get()));
  do goal.random(); while (!ss.getStateValidityChecker()->isValid(goal.get()));
  ss.setStartAndGoalStates(start, goal);
  if (ss.solve(20.0) != ob::PlannerStatus::EXACT_SOLUTION) return std::puts("no certified path"), 1;
  // An independent check of the returned path by adcc's motion validator.
  adcc::ompl::MotionValidator mv(si, checkers);
  const auto& states = ss.getSolutionPath().getStates();
  for (size_t i = 1; i < states.size(); ++i)
    if (!mv.checkMotion(states[i - 1], states[i])) return std::puts("a returned segment is not certified"), 1;
  std::printf("certified path of %zu waypoints, %llu certification(s)\n", states.size(),
              static_cast<unsigned long long>(planner->statistics().certifications.load()));
  return 0;
}
