#include "adcc/ompl/state_validity_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/ompl/state_space.h"
#include "adcc/proximity/distance_queries.h"

namespace adcc::ompl {

namespace ob = ::ompl::base;

StateValidityChecker::StateValidityChecker(const ob::SpaceInformationPtr& si, PathCheckerFactory checkers,
                                           StateValidityOptions options)
    : ob::StateValidityChecker(si), checkers_(std::move(checkers)), options_(std::move(options)) {
  specs_.clearanceComputationType = options_.scene ? ob::StateValidityCheckerSpecs::BOUNDED_APPROXIMATE
                                                   : ob::StateValidityCheckerSpecs::NONE;
}

bool StateValidityChecker::isValid(const ob::State* state) const {
  if (state == nullptr) return false;
  PathChecker& checker = checkers_.Get();
  const Config q = ToConfig(state, checker.space().dof());
  if (!StateProblem(checker.space(), q).empty()) return false;
  return checker.IsFree(q, options_.check);
}

double StateValidityChecker::clearance(const ob::State* state) const {
  if (state == nullptr) return 0;
  const PlanningSpace& space = checkers_.space();
  const Config q = ToConfig(state, space.dof());
  if (!StateProblem(space, q).empty()) return 0;
  if (!options_.scene) return isValid(state) ? options_.check.epsilon + options_.check.clearance : 0.0;
  // Every candidate pair, pruned ones included (their certificate covers a threshold, not a
  // distance). ApproxDistance returns a lower bound, slack already subtracted.
  const CompiledScene& scene = *options_.scene;
  if (scene.dof() != space.dof()) return 0;  // not this space's scene: no bound to give
  thread_local std::vector<Pose> X_WF;
  thread_local DistanceWorkspace ws;
  ForwardKinematics(scene, q.data(), X_WF);
  CheckStats stats;
  double d = std::numeric_limits<double>::infinity();
  for (const flat::PairRecord& p : scene.pairs()) {
    const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
    d = std::min(d, ApproxDistance(scene, p.a, p.b, X_AB, options_.clearance_rel_err, stats, ws));
    if (d <= 0) return 0;
  }
  return std::isfinite(d) ? std::max(d, 0.0) : 0.0;
}

}  // namespace adcc::ompl
