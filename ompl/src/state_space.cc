#include "adcc/ompl/state_space.h"

#include <cmath>

namespace adcc::ompl {

namespace ob = ::ompl::base;

std::shared_ptr<ob::RealVectorStateSpace> MakeStateSpace(const PlanningSpace& space) {
  const size_t n = space.dof();
  auto s = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned int>(n));
  for (size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    bounds.setLow(static_cast<unsigned int>(i), space.lower[k]);
    bounds.setHigh(static_cast<unsigned int>(i), space.upper[k]);
    s->setDimensionName(static_cast<unsigned int>(i), space.joint_names[i]);
  }
  s->setBounds(bounds);
  return s;
}

Config ToConfig(const ob::State* state, size_t dof) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Config>(v, static_cast<Eigen::Index>(dof));
}

void CopyToState(const Config& q, ob::State* state) {
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (Eigen::Index i = 0; i < q.size(); ++i) v[i] = q[i];
}

std::string StateProblem(const PlanningSpace& space, const Config& q) {
  if (static_cast<size_t>(q.size()) != space.dof())
    return "expected " + std::to_string(space.dof()) + " values, got " + std::to_string(q.size());
  for (size_t i = 0; i < space.dof(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!std::isfinite(q[k])) return "joint '" + space.joint_names[i] + "' is not finite";
    // Continuous joints too: OMPL's box for them is the sampling turn, and a state outside the
    // space's bounds is not one OMPL should have produced.
    if (q[k] < space.lower[k] || q[k] > space.upper[k]) return "joint '" + space.joint_names[i] + "' is out of bounds";
  }
  return {};
}

}  // namespace adcc::ompl
