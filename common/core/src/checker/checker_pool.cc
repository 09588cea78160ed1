#include "adcc/checker/checker_pool.h"

#include <exception>
#include <future>
#include <new>

#include "checker/detail/spin_wait.h"

namespace adcc {

struct CheckerPool::Job {
  std::shared_ptr<const CompiledScene> scene;
  CheckRequest request;
  JobControl control;
  PathCallback on_path;
  DoneCallback on_done;
  DynamicChecker checker;
  std::vector<CheckResult> results;
  size_t next = 0;                ///< next path to hand out (under the pool's mutex)
  std::atomic<size_t> remaining;  ///< paths not yet finished

  Job(std::shared_ptr<const CompiledScene> s, CheckRequest r, JobControl c, PathCallback p, DoneCallback d,
      std::shared_ptr<QueueCache> cache)
      : scene(s),
        request(std::move(r)),
        control(std::move(c)),
        on_path(std::move(p)),
        on_done(std::move(d)),
        checker(std::move(s), std::move(cache)),
        results(request.paths.size()),
        remaining(request.paths.size()) {}
};

namespace {

CheckResult ErrorResult(ErrorCode code, std::string message) {
  CheckResult r;
  r.verdict =
      code == ErrorCode::kInvalidArgument || code == ErrorCode::kUnknownScene ? Verdict::kInvalid : Verdict::kUndecided;
  r.error = code;
  r.message = std::move(message);
  r.free_prefix = 0.0;
  return r;
}

}  // namespace

CheckerPool::CheckerPool(CheckerPoolOptions options)
    : cache_(std::move(options.cache)),
      split_after_(options.split_after),
      split_parts_(options.split_parts),
      spin_(options.spin) {
  int n = options.threads;
  if (n <= 0) n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < n; ++i) workers_.emplace_back([this, i] { WorkerLoop(static_cast<size_t>(i)); });
}

CheckerPool::~CheckerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  // Workers are gone: whatever is still queued is answered as cancelled, so that every job
  // still gets its one on_done.
  std::vector<std::pair<std::shared_ptr<Job>, size_t>> left;
  for (auto& [id, lane] : lanes_)
    for (auto& job : lane.jobs)
      for (size_t i = job->next; i < job->request.paths.size(); ++i) left.emplace_back(job, i);
  lanes_.clear();
  ring_.clear();
  for (auto& [job, i] : left) Finish(*job, i, ErrorResult(ErrorCode::kCancelled, "the checker pool shut down"));
}

void CheckerPool::Submit(std::shared_ptr<const CompiledScene> scene, CheckRequest request, JobControl control,
                         PathCallback on_path, DoneCallback on_done) {
  const size_t n = request.paths.size();
  std::optional<CheckResult> reject;
  if (scene == nullptr || !scene->valid()) {
    reject = ErrorResult(ErrorCode::kUnknownScene, "no compiled scene for this request");
  } else if (!request.scene.empty() && !(request.scene == scene->id())) {
    reject = ErrorResult(ErrorCode::kUnknownScene,
                         "request names scene " + request.scene.hex() + ", the pool was given " + scene->id().hex());
  }
  if (reject || n == 0) {
    std::vector<CheckResult> results(n, reject.value_or(CheckResult{}));
    for (size_t i = 0; i < n; ++i)
      if (on_path) on_path(i, results[i]);
    if (on_done) on_done(std::move(results));
    return;
  }
  auto job = std::make_shared<Job>(std::move(scene), std::move(request), std::move(control), std::move(on_path),
                                   std::move(on_done), cache_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Lane& lane = lanes_[job->control.lane];
    lane.jobs.push_back(job);
    if (!lane.in_ring) {
      lane.in_ring = true;
      ring_.push_back(job->control.lane);
    }
    ++stats_.jobs_submitted;
    stats_.queued_paths += n;
    queued_.store(stats_.queued_paths, std::memory_order_relaxed);
  }
  wake_.notify_all();
}

std::vector<CheckResult> CheckerPool::Check(std::shared_ptr<const CompiledScene> scene, CheckRequest request,
                                            JobControl control) {
  std::promise<std::vector<CheckResult>> done;
  auto future = done.get_future();
  Submit(std::move(scene), std::move(request), std::move(control), nullptr,
         [&done](std::vector<CheckResult> r) { done.set_value(std::move(r)); });
  return future.get();
}

CheckerPoolStats CheckerPool::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  CheckerPoolStats s = stats_;
  s.lanes_waiting = ring_.size();
  return s;
}

bool CheckerPool::Lender::Available() const {
  return pool_.idle_.load(std::memory_order_relaxed) > 0 && pool_.queued_.load(std::memory_order_relaxed) == 0 &&
         pool_.lent_queued_.load(std::memory_order_relaxed) == 0;
}

bool CheckerPool::Lender::WorkWaiting() const { return pool_.queued_.load(std::memory_order_relaxed) > 0; }

void CheckerPool::Lender::Lend(std::function<void(CheckerWorkspace&)> task) {
  {
    std::lock_guard<std::mutex> lock(pool_.mutex_);
    if (pool_.stop_) return;  // help is optional: the lending worker takes the piece itself
    pool_.lent_.push_back(std::move(task));
    pool_.lent_queued_.store(pool_.lent_.size(), std::memory_order_relaxed);
    ++pool_.stats_.tasks_lent;
  }
  pool_.wake_.notify_one();
}

void CheckerPool::WorkerLoop(size_t /*worker*/) {
  CheckerWorkspace ws;
  for (;;) {
    std::shared_ptr<Job> job;
    size_t path = 0;
    std::function<void(CheckerWorkspace&)> help;
    {
      idle_.fetch_add(1, std::memory_order_relaxed);
      internal::SpinWait(spin_, [&] {
        return queued_.load(std::memory_order_relaxed) > 0 || lent_queued_.load(std::memory_order_relaxed) > 0;
      });
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || !ring_.empty() || !lent_.empty(); });
      idle_.fetch_sub(1, std::memory_order_relaxed);
      if (stop_) return;
      if (ring_.empty()) {  // queued items first: a lent piece is help, its lender works it too
        help = std::move(lent_.front());
        lent_.pop_front();
        lent_queued_.store(lent_.size(), std::memory_order_relaxed);
      } else {
        // Round-robin: the lane at the front gives one item, then goes to the back.
        const uint64_t id = ring_.front();
        ring_.pop_front();
        Lane& lane = lanes_[id];
        job = lane.jobs.front();
        path = job->next++;
        if (job->next == job->request.paths.size()) lane.jobs.pop_front();
        if (lane.jobs.empty()) {
          lanes_.erase(id);
        } else {
          ring_.push_back(id);
        }
        --stats_.queued_paths;
        queued_.store(stats_.queued_paths, std::memory_order_relaxed);
        ++stats_.running_paths;
      }
    }
    if (help) {
      try {
        help(ws);  // the split run catches its own throws; this is the backstop
      } catch (...) {
        ws = CheckerWorkspace();
      }
      continue;
    }
    RunItem(*job, path, ws);
    std::lock_guard<std::mutex> lock(mutex_);
    --stats_.running_paths;
  }
}

void CheckerPool::RunItem(Job& job, size_t path, CheckerWorkspace& ws) {
  CheckControl control;
  control.cancel = job.control.cancel.get();
  control.deadline = job.control.deadline;
  if (workers_.size() > 1 && split_after_.count() >= 0) {
    control.idle_workers = &lender_;
    control.split_after = split_after_;
    control.split_parts = split_parts_;
  }
  CheckResult result;
  if (control.stop_requested()) {
    const ErrorCode why = control.stop_reason();
    result =
        ErrorResult(why, why == ErrorCode::kCancelled ? "cancelled before the path was started"
                                                      : "the request's deadline passed before the path was started");
  } else {
    try {
      result = job.checker.CheckPath(job.request.paths[path], job.request.options, ws, control);
    } catch (const std::bad_alloc&) {
      ws = CheckerWorkspace();  // its state is unknown after a throw: start afresh
      result = ErrorResult(ErrorCode::kInternal, "out of memory while checking this path");
    } catch (const std::exception& e) {
      ws = CheckerWorkspace();
      result = ErrorResult(ErrorCode::kInternal, std::string("internal error while checking this path: ") + e.what());
    } catch (...) {
      ws = CheckerWorkspace();
      result = ErrorResult(ErrorCode::kInternal, "internal error while checking this path");
    }
  }
  Finish(job, path, std::move(result));
}

void CheckerPool::Finish(Job& job, size_t path, CheckResult result) {
  // Callbacks belong to the caller; one that throws must not take a worker down.
  if (job.on_path) {
    try {
      job.on_path(path, result);
    } catch (...) {
    }
  }
  job.results[path] = std::move(result);
  if (job.remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.jobs_done;
    }
    if (job.on_done) {
      try {
        job.on_done(std::move(job.results));
      } catch (...) {
      }
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.paths_done;
}

}  // namespace adcc
