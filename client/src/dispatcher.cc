#include "detail/dispatcher.h"

namespace adcc::client_detail {

Dispatcher::Dispatcher(size_t max_queued) : max_queued_(max_queued), thread_([this] { Loop(); }) {}

Dispatcher::~Dispatcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Dispatcher::Post(std::function<void()> fn) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // A callback posting (calling the client from on_path) must not wait for itself; and the
    // wait is bounded, should a callback wait for something only the receive thread delivers.
    if (!OnThisThread())
      room_.wait_for(lock, std::chrono::seconds(1), [&] { return stop_ || queue_.size() < max_queued_; });
    queue_.push_back(std::move(fn));
  }
  cv_.notify_one();
}

void Dispatcher::PostFinal(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(fn));
  }
  cv_.notify_one();
}

size_t Dispatcher::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

void Dispatcher::Loop() {
  for (;;) {
    std::function<void()> fn;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      fn = std::move(queue_.front());
      queue_.pop_front();
    }
    room_.notify_one();
    try {
      fn();
    } catch (...) {
      // A caller's callback threw: theirs to handle; this thread keeps serving the others.
    }
  }
}

}  // namespace adcc::client_detail
