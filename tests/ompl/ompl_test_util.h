// Shared fixtures of the OMPL binding tests: a compiled builtin scene, its OMPL space
// information, seeded segments, and independent dense checks of returned paths.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>
#include <string>
#include <random>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/ompl/state_space.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "random_configs.h"

namespace adcc::test {

inline std::shared_ptr<const CompiledScene> OmplScene(const std::string& name = "demo") {
  return std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name)));
}

inline ::ompl::base::SpaceInformationPtr OmplSpaceInformation(const CompiledScene& scene) {
  auto si = std::make_shared<::ompl::base::SpaceInformation>(ompl::MakeStateSpace(PlanningSpace::FromScene(scene)));
  return si;
}

/// `n` seeded segments: random start, end within `step` per joint (a mix of free and colliding).
inline std::vector<std::pair<Config, Config>> OmplSegments(const CompiledScene& scene, size_t n, double step,
                                                           uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::pair<Config, Config>> out;
  while (out.size() < n) {
    const Config a = RandomConfig(scene, rng);
    out.emplace_back(a, NearbyConfig(scene, a, step, rng));
  }
  return out;
}

/// The first t in [0, 1] (on a grid of `samples`) where the static check finds a collision, or 2.
inline double FirstContact(const CompiledScene& scene, const Config& a, const Config& b, int samples) {
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    if (StaticCheck(scene, a + t * (b - a), false).collides) return t;
  }
  return 2;
}

/// Dense static checks along every segment of a path: true when none collides.
inline bool DenseFree(const CompiledScene& scene, const std::vector<Config>& path, double step) {
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const int samples = std::max(1, static_cast<int>(std::ceil((path[k + 1] - path[k]).norm() / step)));
    if (FirstContact(scene, path[k], path[k + 1], samples) <= 1) return false;
  }
  return true;
}

/// Plans a -> b with `ss` afresh (clear, start and goal) for `seconds`.
inline ::ompl::base::PlannerStatus Solve(::ompl::geometric::SimpleSetup& ss, const Config& a, const Config& b,
                                         double seconds) {
  ::ompl::base::ScopedState<> s(ss.getStateSpace()), g(ss.getStateSpace());
  ompl::CopyToState(a, s.get());
  ompl::CopyToState(b, g.get());
  ss.clear();
  ss.setStartAndGoalStates(s, g);
  return ss.solve(seconds);
}

/// The solution path's waypoints.
inline std::vector<Config> SolutionConfigs(::ompl::geometric::SimpleSetup& ss, size_t dof) {
  std::vector<Config> path;
  for (const ::ompl::base::State* st : ss.getSolutionPath().getStates()) path.push_back(ompl::ToConfig(st, dof));
  return path;
}

/// An independent check of a returned path: certified by a fresh core checker at epsilon 0
/// (refined, no cache, no budget) and free by static checks every 2e-3 of c-space.
inline void ExpectCertifiedAndFree(const std::shared_ptr<const CompiledScene>& scene, const std::vector<Config>& path,
                                   const std::string& what) {
  DynamicChecker verify(scene);
  CheckerWorkspace ws;
  CheckOptions exact;
  exact.epsilon = 0;
  exact.use_cache = false;
  exact.max_seconds = 0;
  EXPECT_EQ(verify.CheckPath(path, exact, ws).verdict, Verdict::kFree) << what << ": a returned path is not certified";
  EXPECT_TRUE(DenseFree(*scene, path, 2e-3)) << what << ": a returned path collides";
}

}  // namespace adcc::test
