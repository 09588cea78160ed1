// With DDS Security on, each client identity's results and scene replies are written in the
// identity's own partition (wire::ClientPartition), so that access control can keep every
// other identity from reading them (docs/service.md, "DDS Security"). This holds one
// publisher (with its result and reply writers) per partition in use: opened when a client
// request writer in that partition is discovered, closed when the last one is gone (the
// client left or its lease ran out), at most `max` at once.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "adcc/server/event_log.h"
#include "adcc/wire/dds.h"

namespace adcc::server {

class PartitionWriters {
 public:
  struct Endpoints {
    wire::Entity publisher;  ///< owns the two writers
    dds_entity_t result = 0, reply = 0;
    std::string partition;
    /// A VOLATILE sample written before the new writer matched the client's reader is lost:
    /// the first write waits (bounded) for a match.
    void WaitFirstMatch(bool reply_writer);

   private:
    std::mutex mutex_;
    bool matched_[2] = {false, false};
  };

  PartitionWriters(const wire::Entity& participant, const wire::Topics& topics, size_t max, const EventLog& log);

  /// The writers of partition `p`, or null when none is open (the client is gone). The
  /// endpoints stay valid while the returned pointer is held, even if the partition closes.
  std::shared_ptr<Endpoints> Find(const std::string& p) const;
  /// Opens writers for the partitions in `wanted` (each "adcc.c.<identity>"; others are
  /// ignored) and closes those not in it.
  void Sync(const std::set<std::string>& wanted);
  size_t size() const;

 private:
  const wire::Entity& participant_;
  const wire::Topics& topics_;
  size_t max_;
  const EventLog& log_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Endpoints>> open_;
};

}  // namespace adcc::server
