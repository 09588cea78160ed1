// The daemon's result writer: one thread that owns every dds_write of check results, so that
// neither the workers nor the intake ever block on DDS. A reliable writer waits for every
// matched reader; when a client's reader falls behind, only this thread waits (at most the
// client's lease, after which DDS drops the reader), and the queue absorbs the rest.
//   - Final messages are never dropped: a write that times out is retried.
//   - Streamed (per-path) messages beyond `max_backlog` queued are shed: the final message
//     still carries every path.
//   - With DDS Security, each result goes to its client's partition writer (PartitionWriters);
//     a client whose partition has closed (it is gone) gets nothing.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "adcc/server/event_log.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "partition_writers.h"

namespace adcc::server {

class ResultWriter {
 public:
  /// After a final message went out (or was given up on): return true to unregister its
  /// client's instance (the client has nothing else in flight), bounding the writer's memory.
  using Written = std::function<bool()>;

  /// `writer`: the shared result writer; or, with `partitions` set, one per client partition.
  ResultWriter(dds_entity_t writer, const EventLog& log, size_t max_backlog = 100'000,
               const PartitionWriters* partitions = nullptr);
  ~ResultWriter();  ///< writes what is queued, then stops
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// Queues `m`; never blocks.
  void Post(std::unique_ptr<wire::ResultMessage> m, bool final, Written written = {});
  size_t backlog() const;
  uint64_t shed() const;

 private:
  struct Item {
    std::unique_ptr<wire::ResultMessage> message;
    bool final;
    Written written;
  };
  void Loop();
  void WriteOne(Item& item);

  dds_entity_t writer_;
  const PartitionWriters* partitions_;
  const EventLog& log_;
  size_t max_backlog_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool stop_ = false;
  uint64_t shed_ = 0;
  std::thread thread_;
};

}  // namespace adcc::server
