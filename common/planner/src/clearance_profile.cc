#include "adcc/planner/clearance_profile.h"

#include <algorithm>
#include <limits>
#include <string>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"

namespace adcc {

std::vector<ClearanceSample> ClearanceProfile(const CompiledScene& scene, const std::vector<Config>& path,
                                              int samples) {
  for (size_t i = 0; i < path.size(); ++i) scene.ValidateConfig(path[i], "waypoint " + std::to_string(i));
  std::vector<ClearanceSample> out;
  if (path.empty()) return out;
  std::vector<double> cum(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) cum[i] = cum[i - 1] + (path[i] - path[i - 1]).norm();
  samples = std::max(samples, 2);
  std::vector<Pose> X_WF;
  DistanceWorkspace ws;
  for (int k = 0; k < samples; ++k) {
    const double s = cum.back() * k / (samples - 1);
    size_t seg = 0;
    while (seg + 2 < path.size() && cum[seg + 1] < s) ++seg;
    const double len = path.size() > 1 ? cum[seg + 1] - cum[seg] : 0.0;
    const double t = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    const Config q = path.size() > 1 ? Config(path[seg] + t * (path[seg + 1] - path[seg])) : path[0];
    ForwardKinematics(scene, q.data(), X_WF);
    ClearanceSample c{s, static_cast<double>(seg) + t, std::numeric_limits<double>::infinity(), -1, -1};
    for (const auto& p : scene.pairs()) {
      const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
      CheckStats counters;
      const double d = ApproxDistance(scene, p.a, p.b, X_AB, 0.2, counters, ws);
      if (d < c.lower_bound) c.lower_bound = d, c.a = static_cast<int>(p.a), c.b = static_cast<int>(p.b);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace adcc
