// One pool of checker threads for many callers and many scenes: jobs are (compiled scene,
// CheckRequest) pairs submitted from any thread; each path of a job is one work item.
//
//   CheckerPool pool({.threads = 2, .cache = cache});
//   std::vector<CheckResult> r = pool.Check(scene, request);          // blocking
//   pool.Submit(scene, request, {.lane = client}, on_path, on_done);  // streamed
//
// Fairness: jobs queue per *lane* (the service uses one lane per client) and workers take
// items round-robin across the lanes that have work, one path at a time. A one-segment job
// arriving behind another lane's 10,000-path batch therefore waits for at most one item per
// worker, not for the batch. Within a lane, jobs run in arrival order.
//
// Idle workers help (when `split_after` >= 0; adccd's pool does): when no item is queued, a
// one-segment path that has run longer than `split_after` hands part of its queue to an idle worker, and cuts again while one is idle
// (checker/detail/split_run.h), so the tail of a batch - one long segment - runs on every
// worker. New items still go first: a lent piece waits for a worker with nothing else to do, a
// helper hands its piece back (within 64 pops) as soon as an item is queued, and the lending
// worker works what no helper took or gave back.
//
// Each worker owns its CheckerWorkspace (Model/Data split: scenes are shared and immutable).
// Verdicts do not depend on the thread count: each path is computed independently, and a
// shared segment certifies what one thread would (a colliding one may name another witness
// and free prefix). An
// exception on a worker (e.g. std::bad_alloc) becomes that path's error result
// (ErrorCode::kInternal); it never reaches std::terminate.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/checker/dynamic_checker.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

struct CheckerPoolOptions {
  int threads = 0;                    ///< <= 0: std::thread::hardware_concurrency()
  std::shared_ptr<QueueCache> cache;  ///< shared by every scene and lane (keyed by scene id); may be null
  /// A one-segment path that has run this long hands part of its queue to an idle worker when
  /// nothing else is queued (issue 32; negative: never, the default in process, so that a
  /// batch's answers - work counts and witnesses too - are the single-threaded checker's).
  /// adccd turns it on at 200 us (`--split-after-us`; bench/results/pool_split.md).
  std::chrono::nanoseconds split_after{-1};
  int split_parts = 64;  ///< pieces are never shorter than 1/split_parts of the segment
  /// A worker out of work spins this long before it sleeps, so that the next item or a lent
  /// piece starts at once instead of after a wake-up (~80 us here). 0: sleep at once.
  std::chrono::nanoseconds spin{100'000};
};

/// How one job runs: its lane, a cancel flag the submitter may set, an absolute deadline.
struct JobControl {
  uint64_t lane = 0;
  std::shared_ptr<std::atomic<bool>> cancel;  ///< null: cannot be cancelled
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct CheckerPoolStats {
  uint64_t jobs_submitted = 0, jobs_done = 0;
  uint64_t paths_done = 0;
  uint64_t tasks_lent = 0;  ///< parts of running segments (pieces, endpoint seeds) offered to idle workers
  size_t queued_paths = 0;   ///< items waiting for a worker
  size_t running_paths = 0;  ///< items on a worker now
  size_t lanes_waiting = 0;  ///< lanes with queued items
};

class CheckerPool {
 public:
  /// Called once per path as soon as it is decided, on a worker thread (must not block long).
  using PathCallback = std::function<void(size_t path, const CheckResult& result)>;
  /// Called once per job after its last path's callback, on a worker thread, with every
  /// path's result in request order.
  using DoneCallback = std::function<void(std::vector<CheckResult> results)>;

  explicit CheckerPool(CheckerPoolOptions options = {});
  ~CheckerPool();  ///< finishes the items already running, answers the queued ones as cancelled
  CheckerPool(const CheckerPool&) = delete;
  CheckerPool& operator=(const CheckerPool&) = delete;

  /// Queues a job; thread-safe; returns at once. Every job gets exactly one `on_done` (also
  /// when cancelled, past its deadline, or when the pool shuts down). A request naming
  /// another scene than `scene` (request.scene not empty and != scene->id()), or a null
  /// scene, answers every path kInvalid / kUnknownScene.
  void Submit(std::shared_ptr<const CompiledScene> scene, CheckRequest request, JobControl control,
              PathCallback on_path, DoneCallback on_done);
  /// Submit and wait.
  std::vector<CheckResult> Check(std::shared_ptr<const CompiledScene> scene, CheckRequest request,
                                 JobControl control = {});

  int threads() const { return static_cast<int>(workers_.size()); }
  CheckerPoolStats stats() const;
  const std::shared_ptr<QueueCache>& cache() const { return cache_; }

 private:
  struct Job;
  struct Lane {
    std::deque<std::shared_ptr<Job>> jobs;  ///< front job has items left to hand out
    bool in_ring = false;
  };
  // The pool's idle workers, as a running segment sees them.
  class Lender final : public IdleWorkers {
   public:
    explicit Lender(CheckerPool& pool) : pool_(pool) {}
    bool Available() const override;
    bool WorkWaiting() const override;
    void Lend(std::function<void(CheckerWorkspace&)> task) override;

   private:
    CheckerPool& pool_;
  };
  void WorkerLoop(size_t worker);
  void RunItem(Job& job, size_t path, CheckerWorkspace& ws);
  void Finish(Job& job, size_t path, CheckResult result);

  std::shared_ptr<QueueCache> cache_;
  std::chrono::nanoseconds split_after_;
  int split_parts_;
  std::chrono::nanoseconds spin_;
  Lender lender_{*this};
  std::vector<std::thread> workers_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::unordered_map<uint64_t, Lane> lanes_;
  std::deque<uint64_t> ring_;  ///< lanes with queued items, in round-robin order
  std::deque<std::function<void(CheckerWorkspace&)>> lent_;  ///< pieces of running segments, for idle workers
  bool stop_ = false;
  CheckerPoolStats stats_;
  // Mirrors for Lender::Available, read without the mutex.
  std::atomic<int> idle_{0};
  std::atomic<size_t> queued_{0}, lent_queued_{0};
};

}  // namespace adcc
