#include "partition_writers.h"

#include <chrono>
#include <vector>

namespace adcc::server {

void PartitionWriters::Endpoints::WaitFirstMatch(bool reply_writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool& done = matched_[reply_writer ? 1 : 0];
  if (done) return;
  // The client's reader existed before its request writer, which is what opened this
  // partition, so the match is normally moments away; 2 s bounds a reader that never comes.
  wire::WaitMatched(reply_writer ? reply : result, true, 1, std::chrono::milliseconds(2000));
  done = true;
}

PartitionWriters::PartitionWriters(const wire::Entity& participant, const wire::Topics& topics, size_t max,
                                   const EventLog& log)
    : participant_(participant), topics_(topics), max_(max), log_(log) {}

std::shared_ptr<PartitionWriters::Endpoints> PartitionWriters::Find(const std::string& p) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = open_.find(p);
  return it == open_.end() ? nullptr : it->second;
}

size_t PartitionWriters::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return open_.size();
}

void PartitionWriters::Sync(const std::set<std::string>& wanted) {
  std::vector<std::shared_ptr<Endpoints>> closed;  // deleted outside the lock
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = open_.begin(); it != open_.end();) {
    if (wanted.count(it->first) != 0) {
      ++it;
      continue;
    }
    log_.Info("partition_closed", {{"partition", it->first}});
    closed.push_back(std::move(it->second));
    it = open_.erase(it);
  }
  for (const std::string& p : wanted) {
    if (open_.count(p) != 0) continue;
    const std::string identity = p.rfind("adcc.c.", 0) == 0 ? p.substr(7) : "";
    if (identity.empty() || identity.find_first_of("*?/") != std::string::npos) continue;  // not a client's
    if (open_.size() >= max_) {
      log_.Warn("partition_refused", {{"partition", p}, {"open", open_.size()}, {"limit", max_}});
      continue;
    }
    try {
      auto e = std::make_shared<Endpoints>();
      e->partition = p;
      e->publisher = wire::CreatePublisher(participant_, p);
      const wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
      e->result = wire::Check(dds_create_writer(e->publisher.get(), topics_.result.get(), q.get(), nullptr),
                              "dds_create_writer");
      e->reply = wire::Check(dds_create_writer(e->publisher.get(), topics_.reply.get(), q.get(), nullptr),
                             "dds_create_writer");
      open_.emplace(p, std::move(e));
      log_.Info("partition_opened", {{"partition", p}, {"open", open_.size()}});
    } catch (const wire::DdsError& ex) {  // e.g. refused by access control
      log_.Error("partition_failed", {{"partition", p}, {"error", ex.what()}});
    }
  }
}

}  // namespace adcc::server
