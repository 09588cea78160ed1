// adcc as OMPL's state validity checker: a state is valid iff adcc certifies it (every
// candidate pair farther apart than epsilon + clearance mu, as an edge's endpoint is), through
// the planner seam (PathChecker::CheckConfigs), so it runs in process or against adccd alike.
//
//   auto svc = std::make_shared<adcc::ompl::StateValidityChecker>(si, adcc::ompl::LocalCheckers(scene));
//   si->setStateValidityChecker(svc);
//
// clearance() is a certified lower bound on the distance between the closest pair: with a
// local compiled scene, the minimum over all candidate pairs of ApproxDistance's lower bound
// (relative error `clearance_rel_err`); without one (remote only), epsilon + mu for a valid
// state (what the check certified) and 0 otherwise.
#pragma once

#include <memory>
#include <ompl/base/StateValidityChecker.h>

#include "adcc/checker/check_types.h"
#include "adcc/ompl/state_space.h"  // MakeStateSpace, ToConfig, CopyToState
#include "adcc/ompl/thread_checkers.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc::ompl {

struct StateValidityOptions {
  CheckOptions check = [] {
    CheckOptions o;
    o.use_cache = false;  // a state is checked once
    return o;
  }();
  /// For clearance(): a local copy of the scene (the remote scene's blob, or the local one).
  std::shared_ptr<const CompiledScene> scene;
  double clearance_rel_err = 0.05;
};

class StateValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  StateValidityChecker(const ::ompl::base::SpaceInformationPtr& si, PathCheckerFactory checkers,
                       StateValidityOptions options = {});

  /// False for a non-finite or out-of-bounds state, or one adcc does not certify.
  bool isValid(const ::ompl::base::State* state) const override;
  /// A certified lower bound on the smallest pair distance (workspace units); 0 when in
  /// collision or for a hostile state.
  double clearance(const ::ompl::base::State* state) const override;

  const CheckOptions& options() const { return options_.check; }

 private:
  ThreadCheckers checkers_;
  StateValidityOptions options_;
};

}  // namespace adcc::ompl
