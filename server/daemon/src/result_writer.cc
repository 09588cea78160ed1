#include "detail/result_writer.h"

#include "adcc/wire/fault_hook.h"

namespace adcc::server {

ResultWriter::ResultWriter(const PartitionWriters& partitions, const EventLog& log, size_t max_backlog)
    : partitions_(partitions), log_(log), max_backlog_(max_backlog), thread_([this] { Loop(); }) {}

ResultWriter::~ResultWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    stop_deadline_ = Clock::now() + std::chrono::seconds(10);  // a stalled reader does not hold up shutdown
  }
  cv_.notify_all();
  thread_.join();
}

void ResultWriter::Post(const std::string& partition, Answer a) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Lane& lane = lanes_[partition];
    // A reader that takes nothing cannot make its partition's queue grow without limit:
    // streamed paths are shed past max_backlog, finals past twice that.
    const bool full = lane.queue.size() >= (a.final ? 2 * max_backlog_ : max_backlog_);
    if (!full) {
      lane.queue.push_back({std::move(a)});
      ++queued_;
    } else {
      ++shed_;
      if (!a.final) return;
    }
    if (!full) {
      cv_.notify_one();
      return;
    }
  }
  log_.Warn("result_dropped", {{"client", a.client}, {"id", a.id}, {"final", true}, {"reason", "answer queue full"}});
  if (a.written) a.written(false);
}

bool ResultWriter::Pending(const std::string& partition) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lanes_.count(partition) != 0;
}

size_t ResultWriter::backlog() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queued_;
}

uint64_t ResultWriter::shed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shed_;
}

void ResultWriter::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (lanes_.empty()) {
      if (stop_) return;
      cv_.wait(lock, [&] { return stop_ || !lanes_.empty(); });
      continue;
    }
    // The next partition after the last one served whose head may be tried now.
    const auto now = Clock::now();
    auto next = lanes_.upper_bound(last_);
    Clock::time_point earliest = Clock::time_point::max();
    std::map<std::string, Lane>::iterator pick = lanes_.end();
    for (size_t n = 0; n < lanes_.size(); ++n, ++next) {
      if (next == lanes_.end()) next = lanes_.begin();
      if (next->second.not_before <= now || (stop_ && now > stop_deadline_)) {
        pick = next;
        break;
      }
      earliest = std::min(earliest, next->second.not_before);
    }
    if (pick == lanes_.end()) {
      cv_.wait_until(lock, earliest);  // a Post may add a partition that is ready now
      continue;
    }
    const std::string partition = pick->first;
    last_ = partition;
    Item item = std::move(pick->second.queue.front());
    pick->second.queue.pop_front();
    --queued_;
    lock.unlock();
    Clock::time_point retry_at{};
    const bool done = TryOne(partition, item, retry_at);
    lock.lock();
    Lane& lane = lanes_[partition];  // may have been emptied and erased meanwhile: never, only this thread erases
    if (!done) {
      lane.queue.push_front(std::move(item));
      ++queued_;
      lane.not_before = retry_at;
    } else if (lane.queue.empty()) {
      lanes_.erase(partition);
    }
  }
}

bool ResultWriter::TryOne(const std::string& partition, Item& item, Clock::time_point& retry_at) {
  const Answer& a = item.answer;
  const auto now = Clock::now();
  if (item.first_try == Clock::time_point{}) item.first_try = now;
  bool stopping;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping = stop_ && now > stop_deadline_;
  }
  const auto endpoints = partitions_.Find(partition);  // held: the writers outlive this write
  if (endpoints == nullptr) {
    log_.Info(a.reply ? "reply_dropped" : "result_dropped",
              {{"client", a.client}, {"id", a.id}, {"final", a.final}, {"reason", "client gone"}});
    Done(item, false, 0, nullptr);
    return true;
  }
  const dds_entity_t writer = a.reply ? endpoints->reply : endpoints->result;
  try {
    if (!endpoints->Matched(a.reply)) {
      if (now - endpoints->opened < kMatchGrace && !stopping) {
        retry_at = now + std::chrono::milliseconds(5);
        return false;
      }
      log_.Info(a.reply ? "reply_dropped" : "result_dropped",
                {{"client", a.client}, {"id", a.id}, {"final", a.final}, {"reason", "no reader matched"}});
      Done(item, false, 0, nullptr);
      return true;
    }
    wire::FaultPoint("result_write");
    const void* sample = a.sample();
    const dds_return_t rc = dds_write(writer, sample);
    if (rc == DDS_RETCODE_TIMEOUT && a.final && now - item.first_try < kFinalPatience && !stopping) {
      retry_at = now + std::chrono::milliseconds(kWriteBlockMs);  // the others first
      return false;
    }
    if (rc < 0) {
      if (!a.final) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++shed_;  // a streamed path not delivered: its final still carries it
      }
      log_.Error(a.final ? "final_dropped" : "dds_write_failed",
                 {{"topic", a.reply ? wire::topics::kSceneReply : wire::topics::kCheckResult},
                  {"client", a.client},
                  {"id", a.id},
                  {"rc", dds_strretcode(-rc)}});
    }
    if (a.final) Done(item, rc >= 0, writer, sample);
    return true;
  } catch (const std::exception& e) {
    log_.Error("result_writer_error", {{"client", a.client}, {"id", a.id}, {"error", e.what()}});
    if (++item.faults < kMaxFaults && a.final) {
      retry_at = now + std::chrono::milliseconds(10);
      return false;
    }
    try {
      Done(item, false, 0, nullptr);
    } catch (const std::exception& e2) {
      log_.Error("result_writer_error", {{"client", a.client}, {"id", a.id}, {"error", e2.what()}});
    }
    return true;
  }
}

void ResultWriter::Done(Item& item, bool delivered, dds_entity_t writer, const void* sample) {
  if (item.answer.written && item.answer.written(delivered) && writer > 0 && sample != nullptr)
    dds_unregister_instance(writer, sample);
}

}  // namespace adcc::server
