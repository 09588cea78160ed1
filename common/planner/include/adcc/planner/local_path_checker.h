// The in-process PathChecker: DynamicChecker on the calling thread for one path (the paper's
// candidate path: one multi-segment path, its segments' queues interleaved), CheckerPool for
// batches of several paths when threads > 1. Queues are kept in a QueueCache that may be
// shared with other checkers (a planner's re-checks resume them).
#pragma once

#include <memory>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/planner/path_checker.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

struct LocalPathCheckerOptions {
  std::shared_ptr<QueueCache> cache;  ///< null: a private cache of the default budget
  int threads = 1;                    ///< > 1: batches of several paths go to a CheckerPool
};

class LocalPathChecker final : public PathChecker {
 public:
  explicit LocalPathChecker(std::shared_ptr<const CompiledScene> scene, LocalPathCheckerOptions options = {});
  ~LocalPathChecker() override;

  const PlanningSpace& space() const override { return space_; }
  std::vector<CheckResult> Check(const std::vector<std::vector<Config>>& paths, const CheckOptions& options,
                                 const PathCheckControl& control = {}) override;

  const DynamicChecker& checker() const { return checker_; }
  const std::shared_ptr<QueueCache>& cache() const { return checker_.cache(); }

 private:
  std::shared_ptr<const CompiledScene> scene_;
  PlanningSpace space_;
  DynamicChecker checker_;
  CheckerWorkspace ws_;
  std::unique_ptr<CheckerPool> pool_;  ///< made on the first batch that can use it
  int threads_;
};

}  // namespace adcc
