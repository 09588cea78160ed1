// Runs the callers' callbacks (streamed paths, then the final answer of a streamed batch) in
// order on a thread of their own: a slow or throwing callback must not stall the receive
// thread, whose reader would then fill and hold back the server's writer for this client.
// Bounded: streamed paths wait (Post blocks the receive thread, up to a second per sample,
// which the server's writer for this client then feels, and no other client: it has writers
// of its own) once `max_queued` are queued; finals
// (one per batch) are always taken, so that a Post under the client's state lock never waits.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace adcc::client_detail {

class Dispatcher {
 public:
  explicit Dispatcher(size_t max_queued = 100'000);
  ~Dispatcher();  ///< runs what is queued, then stops
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  /// Queues a streamed path's callback; waits (at most 1 s) while `max_queued` are queued.
  void Post(std::function<void()> fn);
  /// Queues a batch's final; never waits.
  void PostFinal(std::function<void()> fn);
  /// Whether the calling thread is the dispatcher's (a callback calling the client again).
  bool OnThisThread() const { return std::this_thread::get_id() == thread_.get_id(); }
  size_t queued() const;

 private:
  void Loop();
  const size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable cv_, room_;
  std::deque<std::function<void()>> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace adcc::client_detail
