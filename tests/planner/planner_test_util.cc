#include "planner/planner_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"

namespace adcc::test {

std::shared_ptr<const CompiledScene> CompileShared(const SceneDescription& d) {
  return std::make_shared<const CompiledScene>(CompileScene(d));
}

std::vector<std::pair<Config, Config>> HardQueries(const std::shared_ptr<const CompiledScene>& scene, size_t n,
                                                   uint64_t seed) {
  DynamicChecker checker(scene);
  SegmentSamplerOptions o;
  o.seed = seed;
  o.reach = 1.0;
  o.kind = SegmentKind::kColliding;
  auto segments = SampleSegments(checker, n * 4, o);
  // Keep ends that are free at the planners' default clearance threshold too.
  std::vector<std::pair<Config, Config>> out;
  CheckerWorkspace ws;
  CheckOptions c;
  for (const auto& [a, b] : segments) {
    if (checker.CheckSegment(a, a, c, ws).verdict != Verdict::kFree) continue;
    if (checker.CheckSegment(b, b, c, ws).verdict != Verdict::kFree) continue;
    out.emplace_back(a, b);
    if (out.size() == n) break;
  }
  EXPECT_EQ(out.size(), n) << "too few hard queries with free ends";
  return out;
}

Config CollidingConfig(const std::shared_ptr<const CompiledScene>& scene, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto dofs = scene->dofs();
  for (int attempt = 0; attempt < 100000; ++attempt) {
    Config q(static_cast<Eigen::Index>(dofs.size()));
    for (size_t j = 0; j < dofs.size(); ++j)
      q[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(dofs[j].lower, dofs[j].upper)(rng);
    if (StaticCheck(*scene, q, false).collides) return q;
  }
  ADD_FAILURE() << "no colliding configuration found";
  return Config::Zero(static_cast<Eigen::Index>(dofs.size()));
}

void ExpectDenseFree(const CompiledScene& scene, const std::vector<Config>& path, double epsilon) {
  constexpr double kStep = 1e-3;
  for (size_t s = 0; s + 1 < path.size(); ++s) {
    const double length = (path[s + 1] - path[s]).norm();
    const int n = std::clamp(static_cast<int>(std::ceil(length / kStep)), 64, 4000);
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Config q = path[s] + t * (path[s + 1] - path[s]);
      if (StaticCheck(scene, q, false).collides) {
        ADD_FAILURE() << "COLLIDING PATH: segment " << s << " of " << path.size() - 1 << " collides at t = " << t
                      << " (" << n << " samples; planner epsilon " << epsilon << ")";
        return;
      }
    }
  }
}

}  // namespace adcc::test
