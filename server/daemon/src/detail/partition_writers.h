// Writers per answer partition (wire::AnswerPartition): each client's results and scene
// replies go out on writers of their own, so that a client whose reader stalls or vanishes
// blocks only its own writers (a reliable writer waits for its slowest matched reader), never
// another client's answers. One publisher (with its result and reply writers) per partition:
//   - with DDS Security, opened when a client request writer in the identity's partition is
//     discovered (Sync), closed when the last one is gone (the client left or lost its lease);
//   - without, opened on a client's first request or upload (Open), closed by Sweep once no
//     reader of it is left (the client left, or its lease ran out);
// at most `max` at once (a client beyond it is answered in the default partition). The
// partition "" is the default partition's pair of writers, always open (without security).
// The writers block at most kWriteBlockMs on a reader that does not acknowledge: the result
// writer (result_writer.h) then serves other partitions and comes back.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "adcc/server/event_log.h"
#include "adcc/wire/dds.h"

namespace adcc::server {

inline constexpr int kWriteBlockMs = 20;

class PartitionWriters {
 public:
  using Clock = std::chrono::steady_clock;
  struct Endpoints {
    wire::Entity publisher;  ///< owns the two writers (null for the default partition's)
    wire::Entity own_result, own_reply;
    dds_entity_t result = 0, reply = 0;
    std::string partition;
    Clock::time_point opened = Clock::now();
    /// Whether a reader is matched now (a VOLATILE sample written before its reader matched is
    /// lost). Non-blocking.
    bool Matched(bool reply_writer) const;
  };

  /// `with_default`: writers in the default partition too (not with security, whose
  /// permissions grant answers only in client partitions).
  PartitionWriters(const wire::Entity& participant, const wire::Topics& topics, size_t max, const EventLog& log,
                   bool with_default);

  /// The writers of partition `p` ("" = the default partition), or null when none is open
  /// (the client is gone). They stay valid while the pointer is held, even if `p` closes.
  std::shared_ptr<Endpoints> Find(const std::string& p) const;
  /// Find, opening `p` when it is not open (without security); null past `max`. The DDS
  /// entities are made outside the lock.
  std::shared_ptr<Endpoints> Open(const std::string& p);
  /// With security: opens writers for the partitions in `wanted` (each "adcc.c.<identity>";
  /// others are ignored) and closes those not in it.
  void Sync(const std::set<std::string>& wanted);
  /// Without security: closes partitions not held elsewhere and not `in_use` whose reader has
  /// gone (none matched, `linger` after opening). A matched reader is a live client, whose
  /// long request may still be running: its partition stays.
  template <typename InUse>
  void Sweep(InUse in_use, std::chrono::seconds linger);
  /// Partitions open (the default one not counted).
  size_t size() const;

 private:
  std::shared_ptr<Endpoints> Make(const std::string& p) const;  ///< throws wire::DdsError

  const wire::Entity& participant_;
  const wire::Topics& topics_;
  size_t max_;
  const EventLog& log_;
  std::shared_ptr<Endpoints> default_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Endpoints>> open_;
};

template <typename InUse>
void PartitionWriters::Sweep(InUse in_use, std::chrono::seconds linger) {
  std::vector<std::shared_ptr<Endpoints>> closed;  // deleted outside the lock
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = open_.begin(); it != open_.end();) {
    const std::shared_ptr<Endpoints>& e = it->second;
    const bool held = e.use_count() > 1;
    const bool gone = now - e->opened > linger && !e->Matched(false) && !e->Matched(true);
    if (held || !gone || in_use(it->first)) {
      ++it;
      continue;
    }
    log_.Info("partition_closed", {{"partition", it->first}, {"reason", "no reader"}});
    closed.push_back(std::move(it->second));
    it = open_.erase(it);
  }
}

}  // namespace adcc::server
