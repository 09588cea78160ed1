#include "adcc/checker/batch_checker.h"

namespace adcc {

BatchChecker::BatchChecker(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache, int threads)
    : checker_(std::move(scene), std::move(cache)) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < threads; ++i) workspaces_.push_back(std::make_unique<CheckerWorkspace>());
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { WorkerLoop(static_cast<size_t>(i)); });
}

BatchChecker::~BatchChecker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void BatchChecker::Drain(size_t worker) {
  for (size_t i = next_.fetch_add(1); i < job_size_; i = next_.fetch_add(1)) (*job_)(i, *workspaces_[worker]);
}

// Every worker takes part in every generation and reports back; Run returns only after all
// have, so no worker can still be looking at a finished job when the next one is set up.
void BatchChecker::WorkerLoop(size_t worker) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Drain(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++busy_;  // counts workers done with this generation
    }
    done_.notify_all();
  }
}

void BatchChecker::Run(size_t n, const std::function<void(size_t, CheckerWorkspace&)>& fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_size_ = n;
    busy_ = 0;
    next_.store(0);
    ++generation_;
  }
  wake_.notify_all();
  Drain(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == workers_.size(); });
  job_ = nullptr;
}

std::vector<CheckResult> BatchChecker::CheckSegments(const std::vector<std::pair<Config, Config>>& segments,
                                                     const CheckOptions& options) {
  std::vector<CheckResult> out(segments.size());
  Run(segments.size(), [&](size_t i, CheckerWorkspace& ws) {
    out[i] = checker_.CheckSegment(segments[i].first, segments[i].second, options, ws);
  });
  return out;
}

std::vector<CheckResult> BatchChecker::CheckPaths(const std::vector<std::vector<Config>>& paths,
                                                  const CheckOptions& options) {
  std::vector<CheckResult> out(paths.size());
  Run(paths.size(), [&](size_t i, CheckerWorkspace& ws) { out[i] = checker_.CheckPath(paths[i], options, ws); });
  return out;
}

}  // namespace adcc
