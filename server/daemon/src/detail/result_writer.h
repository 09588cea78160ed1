// The daemon's answer writer: one thread that owns every dds_write of check results and scene
// replies, so that neither the workers, the intake nor the compile thread ever block on DDS.
// Answers queue per answer partition (one per client, partition_writers.h) and the thread
// serves the partitions in turn. A write blocks at most kWriteBlockMs on a reader that does
// not acknowledge; the partition is then set aside for a moment and the others are served,
// so a client whose reader stalls or vanishes delays nobody else's answers.
//   - Final messages are never dropped while their client is there: a write that times out is
//     retried, for up to kFinalPatience (by then a stalled reader has lost its lease and the
//     writers of its partition have no reader left), or until the partition closes.
//   - A new partition's writers wait (without blocking anyone) for their reader to match: a
//     VOLATILE sample written before would be lost. Without a match within kMatchGrace the
//     client is taken for gone.
//   - Streamed (per-path) messages beyond `max_backlog` queued in one partition are shed: the
//     final message still carries every path. Finals beyond 2 x `max_backlog` queued in one
//     partition (a peer that sends and never reads) are dropped and logged: no peer can grow
//     this queue without limit.
//   - An exception while writing (e.g. out of memory) is logged and the answer retried, at
//     most kMaxFaults times: it never ends the thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "adcc/server/event_log.h"
#include "detail/partition_writers.h"

namespace adcc::server {

class ResultWriter {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kFinalPatience{60};
  static constexpr std::chrono::seconds kMatchGrace{5};
  static constexpr int kMaxFaults = 3;

  /// One answer. `sample` returns the sample to write (built once, on first use); after a
  /// final was written or given up on, `written(delivered)` runs, and when it returns true
  /// the sample's instance is unregistered (its client has nothing else in flight).
  struct Answer {
    bool reply = false;  ///< a scene reply (else a check result)
    bool final = true;
    std::string client;
    uint64_t id = 0;  ///< request / upload id (logs)
    std::function<const void*()> sample;
    std::function<bool(bool delivered)> written;
  };

  ResultWriter(const PartitionWriters& partitions, const EventLog& log, size_t max_backlog = 10'000);
  ~ResultWriter();  ///< writes what is queued (giving up on stalled readers after a while), then stops
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// Queues `a` for partition `partition`; never blocks.
  void Post(const std::string& partition, Answer a);
  /// Whether answers for `partition` are queued (PartitionWriters::Sweep keeps it open).
  bool Pending(const std::string& partition) const;
  size_t backlog() const;
  /// Answers not delivered on purpose: streamed paths shed from a full queue or whose write
  /// timed out (their finals carry them), and finals dropped from an overfull queue (logged).
  uint64_t shed() const;

 private:
  struct Item {
    Answer answer;
    Clock::time_point first_try{};
    int faults = 0;
  };
  struct Lane {
    std::deque<Item> queue;
    Clock::time_point not_before{};  ///< set aside after a timed-out write or while unmatched
  };
  void Loop();
  /// Tries the head of `lane`; true when it is done with (written or given up on).
  bool TryOne(const std::string& partition, Item& item, Clock::time_point& retry_at);
  void Done(Item& item, bool delivered, dds_entity_t writer, const void* sample);

  const PartitionWriters& partitions_;
  const EventLog& log_;
  size_t max_backlog_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Lane> lanes_;  ///< only partitions with queued answers
  std::string last_;                   ///< the partition served last (round-robin)
  size_t queued_ = 0;
  bool stop_ = false;
  Clock::time_point stop_deadline_{};
  uint64_t shed_ = 0;
  std::thread thread_;
};

}  // namespace adcc::server
