#include "adcc/server/admission.h"

namespace adcc::server {

Load Admission::ShareLocked(bool counted) const {
  const uint64_t k = queued_.size() + (counted ? 0 : 1);  // clients with work, this one included
  return {limits_.max_queued_paths / (k + 1), limits_.max_queued_values / (k + 1)};
}

std::optional<std::string> Admission::Admit(const std::string& client, Load load) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = queued_.find(client);
  const Load mine = it == queued_.end() ? Load{} : it->second;
  const Load share = ShareLocked(it != queued_.end());
  auto over = [](uint64_t have, uint64_t add, uint64_t limit) { return add > limit || have > limit - add; };
  if (over(total_.paths, load.paths, limits_.max_queued_paths) ||
      over(total_.values, load.values, limits_.max_queued_values))
    return std::to_string(total_.paths) + " paths queued (limit " + std::to_string(limits_.max_queued_paths) +
           ") with " + std::to_string(total_.values) + " configuration values (limit " +
           std::to_string(limits_.max_queued_values) + ")";
  // Within its share, except a lone client's first request (which may exceed a share: a lone
  // client is not capped below the request size it may send).
  const bool lone = queued_.empty();
  if (!lone &&
      (over(mine.paths, load.paths, share.paths) || over(mine.values, load.values, share.values)))
    return "this client has " + std::to_string(mine.paths) + " paths (" + std::to_string(mine.values) +
           " configuration values) queued; its share is " + std::to_string(share.paths) + " paths (" +
           std::to_string(share.values) + " values) while " + std::to_string(queued_.size()) +
           " clients have queued work";
  Load& q = queued_[client];
  q.paths += load.paths;
  q.values += load.values;
  total_.paths += load.paths;
  total_.values += load.values;
  return std::nullopt;
}

void Admission::Release(const std::string& client, Load load) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = queued_.find(client);
  if (it == queued_.end()) return;
  Load& q = it->second;
  const Load give{std::min(q.paths, load.paths), std::min(q.values, load.values)};
  q.paths -= give.paths;
  q.values -= give.values;
  total_.paths -= give.paths;
  total_.values -= give.values;
  if (q.paths == 0 && q.values == 0) queued_.erase(it);
}

Load Admission::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

Load Admission::of(const std::string& client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = queued_.find(client);
  return it == queued_.end() ? Load{} : it->second;
}

size_t Admission::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queued_.size();
}

Load Admission::ShareFor(const std::string& client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ShareLocked(queued_.count(client) != 0);
}

}  // namespace adcc::server
