// One PathChecker per planner thread (PLANNING.md: a PathChecker is used by one thread at a
// time, it may own a workspace). OMPL calls validators from every thread a planner runs
// (parallel planners, PlannerTerminationCondition threads), so the OMPL bindings take a
// factory and make each thread's checker on its first call.
//
//   auto checkers = adcc::ompl::LocalCheckers(scene);                  // in process
//   auto checkers = [&] { return std::make_unique<adcc::RemotePathChecker>(client, remote); };
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/path_checker.h"

namespace adcc::ompl {

/// Makes a new PathChecker for one thread. Must be callable from any thread.
using PathCheckerFactory = std::function<std::unique_ptr<PathChecker>()>;

/// LocalPathChecker per thread over one compiled scene. `cache` is shared by all of them when
/// given (QueueCache is thread-safe); null gives each its own private cache.
PathCheckerFactory LocalCheckers(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache = nullptr);

class ThreadCheckers {
 public:
  explicit ThreadCheckers(PathCheckerFactory factory);

  /// This thread's checker (made on first use). The reference stays valid until Reset().
  PathChecker& Get() const;
  /// The planning space (of the first checker made; made here when none is yet).
  const PlanningSpace& space() const;
  /// Drops every thread's checker (their caches with them); the next Get() makes new ones.
  /// Not while another thread uses one.
  void Reset();

 private:
  PathCheckerFactory factory_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::thread::id, std::unique_ptr<PathChecker>> checkers_;
  mutable std::unique_ptr<PlanningSpace> space_;
};

}  // namespace adcc::ompl
