#include "adcc/planner/plan_types.h"

namespace adcc {

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kTimeLimit: return "time_limit";
    case PlanStatus::kCancelled: return "cancelled";
    case PlanStatus::kIterationLimit: return "iteration_limit";
    case PlanStatus::kInvalidQuery: return "invalid_query";
    case PlanStatus::kCheckerFailed: return "checker_failed";
  }
  return "unknown";
}

double PathLength(const std::vector<Config>& path) {
  double length = 0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace adcc
