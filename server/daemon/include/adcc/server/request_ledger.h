// The daemon's request ledger: every accepted request, by (client id, request id), from
// admission to its one final message, and the answers remembered for re-sends. Pure (no DDS,
// no threads of its own), unit-tested in tests/service/request_ledger_test.cc.
//
// The rules it keeps:
//   - Exactly one final per accepted request: a re-send of a request in flight is a duplicate
//     (its final is still coming); a re-send of an answered one gets the remembered answer.
//   - A request cancelled because its client looked lost (its lease ran out: a pause or a
//     partition, not necessarily a departure) is not an answer: it is never remembered, and a
//     re-send of it while it still runs supersedes it (a new generation; the old one's final is
//     not written), so that the client gets real verdicts, never the cancelled run's
//     `undecided` ones.
//   - Bounded whatever a peer sends: at most `max_in_flight_per_client` requests in flight per
//     client and `max_in_flight` in all (more are refused: busy); the answered memory holds at
//     most `max_answered` requests and `max_answered_paths` paths (a request counts as at least
//     one path, so requests with no paths cannot grow it either), oldest forgotten first.
//   - Lanes: each client with work in flight has a lane id of its own (never shared by two
//     clients, unlike a hash of the id), released when its last request is settled.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace adcc::server {

struct LedgerLimits {
  size_t max_in_flight_per_client = 4096;
  size_t max_in_flight = 65'536;
  size_t max_answered = 20'000;
  size_t max_answered_paths = 200'000;
};

/// `Answer` is what a re-send is answered from; `Answer::paths()` is its weight.
template <typename Answer>
class RequestLedger {
 public:
  using Key = std::pair<std::string, uint64_t>;
  enum class Outcome {
    kNew,         ///< registered: check it
    kSuperseded,  ///< registered again: the earlier run was cancelled for client loss
    kDuplicate,   ///< in flight already: its final is coming
    kAnswered,    ///< answered already: `answer` is the remembered final
    kTooMany,     ///< over a bound: refuse (busy)
  };
  struct Begun {
    Outcome outcome = Outcome::kNew;
    uint64_t generation = 0;                   ///< with kNew / kSuperseded
    std::shared_ptr<std::atomic<bool>> cancel;  ///< with kNew / kSuperseded: the job's cancel flag
    uint64_t lane = 0;                          ///< with kNew / kSuperseded: the client's lane
    std::shared_ptr<const Answer> answer;       ///< with kAnswered
    std::string why;                            ///< with kTooMany
  };

  explicit RequestLedger(LedgerLimits limits = {}) : limits_(limits) {}

  Begun Begin(const Key& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    Begun b;
    auto it = in_flight_.find(key);
    if (it != in_flight_.end()) {
      if (!it->second.client_lost) {
        b.outcome = Outcome::kDuplicate;
        return b;
      }
      // The client is back: a new run replaces the cancelled one (whose final is not written).
      it->second.generation = ++generation_;
      it->second.cancel = std::make_shared<std::atomic<bool>>(false);
      it->second.client_lost = false;
      b.outcome = Outcome::kSuperseded;
      b.generation = it->second.generation;
      b.cancel = it->second.cancel;
      b.lane = clients_[key.first].lane;
      return b;
    }
    if (auto done = answered_.find(key); done != answered_.end()) {
      b.outcome = Outcome::kAnswered;
      b.answer = done->second;
      return b;
    }
    auto c = clients_.find(key.first);
    const size_t mine = c == clients_.end() ? 0 : c->second.in_flight;
    if (mine >= limits_.max_in_flight_per_client || in_flight_.size() >= limits_.max_in_flight) {
      b.outcome = Outcome::kTooMany;
      b.why = mine >= limits_.max_in_flight_per_client
                  ? "client has " + std::to_string(mine) + " requests in flight (limit " +
                        std::to_string(limits_.max_in_flight_per_client) + ")"
                  : std::to_string(in_flight_.size()) + " requests in flight (limit " +
                        std::to_string(limits_.max_in_flight) + ")";
      return b;
    }
    if (c == clients_.end()) c = clients_.emplace(key.first, Client{++next_lane_, 0}).first;
    ++c->second.in_flight;
    Entry e;
    e.generation = ++generation_;
    e.cancel = std::make_shared<std::atomic<bool>>(false);
    in_flight_.emplace(key, e);
    b.generation = e.generation;
    b.cancel = e.cancel;
    b.lane = c->second.lane;
    return b;
  }

  /// Whether run `generation` is still the request's own (its final is to be written), and
  /// whether that run was cancelled for client loss (its final is then an error, not an answer).
  struct Current {
    bool current = false;
    bool client_lost = false;
  };
  Current Check(const Key& key, uint64_t generation) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = in_flight_.find(key);
    if (it == in_flight_.end() || it->second.generation != generation) return {};
    return {true, it->second.client_lost};
  }

  /// Ends run `generation` (after its final was written, or when it could not be queued):
  /// the request leaves the ledger's in-flight set; `answer` (may be null) is remembered for
  /// re-sends unless the run was cancelled for client loss. False when `generation` is not the
  /// request's current run (nothing changes).
  bool Settle(const Key& key, uint64_t generation, std::shared_ptr<const Answer> answer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = in_flight_.find(key);
    if (it == in_flight_.end() || it->second.generation != generation) return false;
    const bool lost = it->second.client_lost;
    in_flight_.erase(it);
    auto c = clients_.find(key.first);
    if (c != clients_.end() && --c->second.in_flight == 0) clients_.erase(c);
    if (answer != nullptr && !lost) RememberLocked(key, std::move(answer));
    return true;
  }

  /// Cancels one request in flight; false when there is none.
  bool Cancel(const Key& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = in_flight_.find(key);
    if (it == in_flight_.end()) return false;
    it->second.cancel->store(true);
    return true;
  }
  /// Cancels every request of `client`, whose lease ran out; returns how many.
  size_t CancelLostClient(const std::string& client) {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t n = 0;
    for (auto it = in_flight_.lower_bound({client, 0}); it != in_flight_.end() && it->first.first == client; ++it) {
      it->second.cancel->store(true);
      it->second.client_lost = true;
      ++n;
    }
    return n;
  }
  size_t CancelAll() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [key, e] : in_flight_) e.cancel->store(true);
    return in_flight_.size();
  }

  bool HasInFlight(const std::string& client) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return clients_.count(client) != 0;
  }
  size_t in_flight() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return in_flight_.size();
  }
  size_t clients() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return clients_.size();
  }
  size_t answered() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered_.size();
  }
  size_t answered_paths() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered_paths_;
  }

 private:
  struct Entry {
    uint64_t generation = 0;
    std::shared_ptr<std::atomic<bool>> cancel;
    bool client_lost = false;
  };
  struct Client {
    uint64_t lane = 0;
    size_t in_flight = 0;
  };
  static size_t Weight(const Answer& a) { return std::max<size_t>(1, a.paths()); }

  void RememberLocked(const Key& key, std::shared_ptr<const Answer> answer) {
    if (auto old = answered_.find(key); old != answered_.end()) {  // cannot happen (Begin): kept exact anyway
      answered_paths_ -= Weight(*old->second);
      answered_.erase(old);
    }
    answered_paths_ += Weight(*answer);
    answered_.emplace(key, std::move(answer));
    order_.push_back(key);
    while ((answered_paths_ > limits_.max_answered_paths || answered_.size() > limits_.max_answered) &&
           !order_.empty()) {
      auto it = answered_.find(order_.front());
      if (it != answered_.end()) {
        answered_paths_ -= Weight(*it->second);
        answered_.erase(it);
      }
      order_.pop_front();
    }
    // order_ may hold keys forgotten out of turn (none today): keep it from outgrowing the map.
    if (order_.size() > 2 * answered_.size() + 16) {
      std::deque<Key> kept;
      for (const Key& k : order_)
        if (answered_.count(k) != 0) kept.push_back(k);
      order_.swap(kept);
    }
  }

  const LedgerLimits limits_;
  mutable std::mutex mutex_;
  std::map<Key, Entry> in_flight_;
  std::map<std::string, Client> clients_;  ///< clients with requests in flight
  std::map<Key, std::shared_ptr<const Answer>> answered_;
  std::deque<Key> order_;  ///< answered_, oldest first
  size_t answered_paths_ = 0;
  uint64_t generation_ = 0, next_lane_ = 0;
};

}  // namespace adcc::server
