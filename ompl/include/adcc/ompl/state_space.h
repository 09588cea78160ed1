// OMPL's view of an adcc PlanningSpace: a RealVectorStateSpace whose dimensions are the scene's
// configuration in its order (PlanningSpace::joint_names), bounded by its sampling box.
// Straight interpolation in that space is adcc's straight segment q(t) = q_a + t (q_b - q_a),
// so an OMPL motion and the segment adcc certifies are the same curve. Continuous joints get
// their one-turn box (-pi..pi): a motion that wraps is two segments, as in adcc.
#pragma once

#include <memory>
#include <ompl/base/State.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <string>

#include "adcc/base/types.h"
#include "adcc/planner/path_checker.h"

namespace adcc::ompl {

/// A RealVectorStateSpace of space.dof() dimensions, named after the joints, with the box.
std::shared_ptr<::ompl::base::RealVectorStateSpace> MakeStateSpace(const PlanningSpace& space);

/// The state's values as a configuration of `dof` entries (a RealVectorStateSpace state).
Config ToConfig(const ::ompl::base::State* state, size_t dof);
/// Writes q into a RealVectorStateSpace state of q.size() dimensions.
void CopyToState(const Config& q, ::ompl::base::State* state);

/// Why `q` is not a configuration of `space` ("" when it is): wrong length, a non-finite value,
/// or a value outside the box of a bounded joint. Planner-facing checks call this before any
/// checking, so hostile states are invalid (never a throw through OMPL, never a crash).
std::string StateProblem(const PlanningSpace& space, const Config& q);

}  // namespace adcc::ompl
