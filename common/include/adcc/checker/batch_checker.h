// Parallel batches: many independent segments (or paths) over a pool of worker threads that
// share one compiled scene and one partial-queue cache, each worker owning its workspace.
//
// Scheduling is self-scheduling from one shared atomic index, one item at a time: the items
// are independent and their costs are heavy-tailed (a free segment near a grazing contact can
// cost 1000x a colliding one), so static partitioning would leave threads idle, while one
// atomic increment per item (>= microseconds of work each) costs nothing measurable. Work
// stealing inside one segment's queue is not needed while a batch has more items than
// threads. Answers do not depend on the thread count: each item is computed independently.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "adcc/checker/dynamic_checker.h"

namespace adcc {

class BatchChecker {
 public:
  /// `threads` <= 0 means std::thread::hardware_concurrency().
  BatchChecker(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache, int threads);
  ~BatchChecker();
  BatchChecker(const BatchChecker&) = delete;
  BatchChecker& operator=(const BatchChecker&) = delete;

  std::vector<CheckResult> CheckSegments(const std::vector<std::pair<Config, Config>>& segments,
                                         const CheckOptions& options);
  std::vector<CheckResult> CheckPaths(const std::vector<std::vector<Config>>& paths, const CheckOptions& options);

  int threads() const { return static_cast<int>(workspaces_.size()); }
  const DynamicChecker& checker() const { return checker_; }

 private:
  /// Runs fn(i, workspace) for i in [0, n) on all threads (the caller's included).
  void Run(size_t n, const std::function<void(size_t, CheckerWorkspace&)>& fn);
  void WorkerLoop(size_t worker);
  void Drain(size_t worker);

  DynamicChecker checker_;
  std::vector<std::unique_ptr<CheckerWorkspace>> workspaces_;  // [0] is the caller's
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t, CheckerWorkspace&)>* job_ = nullptr;
  size_t job_size_ = 0;
  uint64_t generation_ = 0;
  size_t busy_ = 0;  ///< workers finished with the current generation
  bool stop_ = false;
  std::atomic<size_t> next_{0};
};

}  // namespace adcc
