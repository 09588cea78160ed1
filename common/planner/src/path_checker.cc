#include "adcc/planner/path_checker.h"

#include <cmath>
#include <string>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

PlanningSpace PlanningSpace::FromScene(const CompiledScene& scene) {
  PlanningSpace s;
  s.scene = scene.id();
  s.name = std::string(scene.name());
  const auto dofs = scene.dofs();
  s.lower.resize(static_cast<Eigen::Index>(dofs.size()));
  s.upper.resize(static_cast<Eigen::Index>(dofs.size()));
  for (size_t i = 0; i < dofs.size(); ++i) {
    s.joint_names.emplace_back(scene.dof_name(i));
    // Continuous joints carry -pi..pi in the blob (sampling range only).
    s.lower[static_cast<Eigen::Index>(i)] = dofs[i].lower;
    s.upper[static_cast<Eigen::Index>(i)] = dofs[i].upper;
    s.continuous.push_back(dofs[i].continuous != 0);
  }
  for (size_t i = 0; i < scene.objects().size(); ++i) s.object_names.emplace_back(scene.object_name(i));
  return s;
}

void PlanningSpace::Validate(const Config& q, const std::string& what) const {
  if (static_cast<size_t>(q.size()) != dof())
    throw ConfigurationError(what, "", "expected " + std::to_string(dof()) + " values, got " + std::to_string(q.size()));
  auto where = [&](size_t i) { return "entry " + std::to_string(i) + " (joint '" + joint_names[i] + "')"; };
  for (size_t i = 0; i < dof(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!std::isfinite(q[k])) throw ConfigurationError(what, where(i), "value is not finite");
    if (!continuous[i] && (q[k] < lower[k] || q[k] > upper[k]))
      throw ConfigurationError(what, where(i),
                               FormatNumber(q[k]) + " is outside the joint limits [" + FormatNumber(lower[k]) + ", " +
                                   FormatNumber(upper[k]) + "]");
  }
}

std::vector<CheckResult> PathChecker::CheckConfigs(const std::vector<Config>& configs, const CheckOptions& options,
                                                   const PathCheckControl& control) {
  std::vector<std::vector<Config>> paths;
  paths.reserve(configs.size());
  for (const Config& q : configs) paths.push_back({q, q});
  CheckOptions o = options;
  o.use_cache = false;  // a milestone is checked once; it would only crowd the queues out
  o.free_prefix = false;
  return Check(paths, o, control);
}

CheckResult PathChecker::CheckPath(const std::vector<Config>& waypoints, const CheckOptions& options,
                                   const PathCheckControl& control) {
  std::vector<CheckResult> r = Check({waypoints}, options, control);
  if (r.empty()) {  // an implementation that lost the path: never read as free
    CheckResult lost;
    lost.verdict = Verdict::kUndecided;
    lost.error = ErrorCode::kInternal;
    lost.message = "the path checker returned no result";
    lost.free_prefix = 0;
    return lost;
  }
  return std::move(r.front());
}

bool PathChecker::IsFree(const Config& q, const CheckOptions& options) {
  std::vector<CheckResult> r = CheckConfigs({q}, options);
  return !r.empty() && r.front().verdict == Verdict::kFree;
}

}  // namespace adcc
