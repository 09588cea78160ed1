// Admission: whether the daemon queues one more request, per client. Pure bookkeeping (no
// DDS), unit-tested in tests/service/admission_test.cc.
//
// Two limits, on queued paths and on their configuration values:
//   - the global limit bounds the daemon's memory (max_queued_paths / max_queued_values);
//   - each client may hold at most a share of it, limit / (k + 1) where k is the number of
//     clients with queued work, this one included. The "+ 1" keeps a share free for a client
//     that has nothing queued yet, so a flooding client is refused (busy) while a newcomer is
//     still admitted, and the pool's lanes (one per client) serve the newcomer's paths between
//     the flooder's. One exception: when no client has work queued, a request is admitted
//     whenever it fits the global limit (a lone client is not capped below the request size
//     it may send).
// Accounting is by what was admitted and not yet released, not by the pool's counters, so
// that a request is charged to its client from admission to its final.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace adcc::server {

struct AdmissionLimits {
  uint64_t max_queued_paths = 1'000'000;
  uint64_t max_queued_values = 100'000'000;
};

struct Load {
  uint64_t paths = 0, values = 0;
};

class Admission {
 public:
  explicit Admission(AdmissionLimits limits) : limits_(limits) {}

  /// Charges `load` to `client` and returns nullopt, or charges nothing and returns why not
  /// (a sentence for the `busy` answer).
  std::optional<std::string> Admit(const std::string& client, Load load);
  /// Returns what Admit charged, when the request is answered.
  void Release(const std::string& client, Load load);

  Load total() const;
  Load of(const std::string& client) const;
  size_t clients() const;  ///< with queued work
  /// A client's share now (were it to queue work).
  Load ShareFor(const std::string& client) const;

 private:
  Load ShareLocked(bool counted) const;
  const AdmissionLimits limits_;
  mutable std::mutex mutex_;
  std::map<std::string, Load> queued_;
  Load total_;
};

}  // namespace adcc::server
