// Threads a running segment may hand half of its queue to (issue 32: long segments shared with
// idle workers). CheckerPool lends its idle workers through this; CheckSegmentOnThreads lends
// threads of its own. The checker asks `Available()` between queue pops and, when
// a worker is idle and the segment has run longer than CheckControl::split_after, moves the
// right half of its queue to a piece that `Lend` hands to that worker (checker/detail/
// split_run.h says why the split is sound).
#pragma once

#include <functional>

namespace adcc {

class CheckerWorkspace;

class IdleWorkers {
 public:
  virtual ~IdleWorkers() = default;
  /// Whether a worker would start a lent task now: one is idle and no other work waits for it.
  /// Called often (after every queue pop of a splittable segment): must be cheap and lock-free.
  virtual bool Available() const = 0;
  /// Whether other work (a queued item) waits for a worker: a helper then hands its piece back
  /// to the lending thread and returns to it. Lock-free, like Available.
  virtual bool WorkWaiting() const { return false; }
  /// Runs `task` on some worker, with that worker's own workspace, soon or never: a lent task
  /// is help, not a duty (the lending thread works whatever no helper took), so a lender that
  /// is shutting down may drop it. Thread-safe.
  virtual void Lend(std::function<void(CheckerWorkspace& ws)> task) = 0;
};

}  // namespace adcc
