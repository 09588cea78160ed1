// A small lazy planner on the core alone (no OMPL, no DDS), through the planner seam: guess a
// path through random waypoints, let LocalPathChecker certify it, replace the rejected segment
// by a detour through a random certified-free waypoint, until the path is certified.
#include <cstdio>
#include <memory>
#include <random>

#include "adcc/planner/local_path_checker.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"

int main() {
  auto scene = std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::MakeBuiltinScene("demo")));
  adcc::LocalPathChecker checker(scene);
  const adcc::PlanningSpace& space = checker.space();
  std::mt19937 rng(1);
  auto random_free = [&] {
    for (;;) {
      adcc::Config q(space.dof());
      for (size_t i = 0; i < space.dof(); ++i)
        q[i] = std::uniform_real_distribution<double>(space.lower[i], space.upper[i])(rng);
      if (checker.IsFree(q, {})) return q;
    }
  };
  std::vector<adcc::Config> path = {random_free(), random_free()};
  for (int round = 0; round < 2000; ++round) {
    const adcc::CheckResult r = checker.CheckPath(path, {});
    if (r.verdict == adcc::Verdict::kFree) {
      std::printf("certified path of %zu waypoints after %d rounds\n", path.size(), round);
      return 0;
    }
    if (r.verdict != adcc::Verdict::kColliding) break;
    const auto k = static_cast<size_t>(r.witness->segment);
    if (path.size() > 8) path.erase(path.begin() + 1, path.end() - 1);  // start over from the straight line
    else path.insert(path.begin() + static_cast<long>(k) + 1, random_free());
  }
  std::printf("no certified path\n");
  return 1;
}
