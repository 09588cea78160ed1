#include "detail/partition_writers.h"

#include <vector>

namespace adcc::server {

namespace {
wire::Qos WriterQos() {
  wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(kWriteBlockMs));
  return q;
}
}  // namespace

bool PartitionWriters::Endpoints::Matched(bool reply_writer) const {
  dds_publication_matched_status_t st;
  return dds_get_publication_matched_status(reply_writer ? reply : result, &st) == DDS_RETCODE_OK &&
         st.current_count > 0;
}

PartitionWriters::PartitionWriters(const wire::Entity& participant, const wire::Topics& topics, size_t max,
                                   const EventLog& log, bool with_default)
    : participant_(participant), topics_(topics), max_(max), log_(log) {
  if (with_default) default_ = Make("");
}

std::shared_ptr<PartitionWriters::Endpoints> PartitionWriters::Make(const std::string& p) const {
  auto e = std::make_shared<Endpoints>();
  e->partition = p;
  const wire::Qos q = WriterQos();
  const dds_entity_t parent = p.empty() ? participant_.get() : (e->publisher = wire::CreatePublisher(participant_, p)).get();
  e->own_result = wire::Entity(
      wire::Check(dds_create_writer(parent, topics_.result.get(), q.get(), nullptr), "dds_create_writer"));
  e->own_reply = wire::Entity(
      wire::Check(dds_create_writer(parent, topics_.reply.get(), q.get(), nullptr), "dds_create_writer"));
  e->result = e->own_result.get();
  e->reply = e->own_reply.get();
  return e;
}

std::shared_ptr<PartitionWriters::Endpoints> PartitionWriters::Find(const std::string& p) const {
  if (p.empty()) return default_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = open_.find(p);
  return it == open_.end() ? nullptr : it->second;
}

std::shared_ptr<PartitionWriters::Endpoints> PartitionWriters::Open(const std::string& p) {
  if (p.empty()) return default_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = open_.find(p);
    if (it != open_.end()) return it->second;
    if (open_.size() >= max_) {
      log_.Warn("partition_refused", {{"partition", p}, {"open", open_.size()}, {"limit", max_}});
      return nullptr;
    }
  }
  std::shared_ptr<Endpoints> e;
  try {
    e = Make(p);  // DDS calls: outside the lock, which the result writer takes on every write
  } catch (const wire::DdsError& ex) {
    log_.Error("partition_failed", {{"partition", p}, {"error", ex.what()}});
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, added] = open_.emplace(p, e);  // another thread may have opened it meanwhile
  if (added) log_.Info("partition_opened", {{"partition", p}, {"open", open_.size()}});
  return it->second;
}

size_t PartitionWriters::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return open_.size();
}

void PartitionWriters::Sync(const std::set<std::string>& wanted) {
  std::vector<std::shared_ptr<Endpoints>> closed;  // deleted outside the lock
  std::vector<std::string> to_open;
  {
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
      to_open.push_back(p);
    }
  }
  for (const std::string& p : to_open) Open(p);  // e.g. refused by access control: logged there
}

}  // namespace adcc::server
