#include "result_writer.h"

namespace adcc::server {

ResultWriter::ResultWriter(dds_entity_t writer, const EventLog& log, size_t max_backlog,
                           const PartitionWriters* partitions)
    : writer_(writer), partitions_(partitions), log_(log), max_backlog_(max_backlog), thread_([this] { Loop(); }) {}

ResultWriter::~ResultWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void ResultWriter::Post(std::unique_ptr<wire::ResultMessage> m, bool final, Written written) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!final && queue_.size() >= max_backlog_) {
      ++shed_;
      return;
    }
    queue_.push_back({std::move(m), final, std::move(written)});
  }
  cv_.notify_one();
}

size_t ResultWriter::backlog() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

uint64_t ResultWriter::shed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shed_;
}

void ResultWriter::Loop() {
  for (;;) {
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop_ and drained
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    WriteOne(item);
  }
}

void ResultWriter::WriteOne(Item& item) {
  const adcc_wire_CheckResult* sample = item.message->Finish();
  dds_entity_t writer = writer_;
  std::shared_ptr<PartitionWriters::Endpoints> endpoints;  // held: the writer outlives this write
  if (partitions_ != nullptr) {
    const std::string client = wire::FromBounded(sample->client_id);
    endpoints = partitions_->Find(wire::ClientPartition(wire::IdentityOfClient(client)));
    if (endpoints == nullptr) {
      log_.Info("result_dropped", {{"client", client}, {"request", sample->request_id}, {"reason", "client gone"}});
      if (item.written) item.written();
      return;
    }
    endpoints->WaitFirstMatch(false);
    writer = endpoints->result;
  }
  // A reliable write blocks up to max_blocking_time (1 s) while a reader has not acknowledged;
  // a final message is retried for up to a minute (by then a stalled reader has lost its lease).
  constexpr int kFinalAttempts = 60;
  dds_return_t rc = DDS_RETCODE_OK;
  for (int attempt = 0; attempt < (item.final ? kFinalAttempts : 1); ++attempt) {
    rc = dds_write(writer, sample);
    if (rc != DDS_RETCODE_TIMEOUT) break;
  }
  if (rc < 0)
    log_.Error(item.final ? "final_dropped" : "dds_write_failed", {{"topic", wire::topics::kCheckResult},
                                                                   {"client", wire::FromBounded(sample->client_id)},
                                                                   {"request", sample->request_id},
                                                                   {"rc", dds_strretcode(-rc)}});
  if (item.written && item.written()) dds_unregister_instance(writer, sample);
}

}  // namespace adcc::server
