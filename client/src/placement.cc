#include "adcc/client/detail/placement.h"

#include <algorithm>

namespace adcc::client_detail {

std::vector<std::pair<std::string, double>> Candidates(const std::vector<ServerLoad>& servers,
                                                       const std::vector<std::string>& refused) {
  std::vector<std::pair<std::string, double>> holders, live;
  for (const ServerLoad& s : servers) {
    if (!s.alive || std::find(refused.begin(), refused.end(), s.id) != refused.end()) continue;
    // Announced by the peer: capped, so that one status sample cannot draw every batch.
    const double w = std::clamp(s.workers, 1u, kMaxWorkers);
    const double capacity = w / (1.0 + (double(s.queued_paths) + double(s.running_paths)) / w);
    live.emplace_back(s.id, capacity);
    if (s.holds_scene) holders.emplace_back(s.id, capacity);
  }
  return holders.empty() ? live : holders;
}

std::string Best(const std::vector<std::pair<std::string, double>>& candidates) {
  std::string best;
  double capacity = -1;
  for (const auto& [sid, c] : candidates)
    if (c > capacity) {
      best = sid;
      capacity = c;
    }
  return best;
}

std::vector<std::vector<size_t>> Spread(size_t n, const std::vector<double>& capacity) {
  std::vector<std::vector<size_t>> assigned(capacity.size());
  if (capacity.empty()) return assigned;
  std::vector<double> credit(capacity.size(), 0.0);
  double total = 0;
  for (double c : capacity) total += c;
  for (size_t i = 0; i < n; ++i) {
    size_t best = 0;
    for (size_t k = 0; k < capacity.size(); ++k) {
      credit[k] += capacity[k];
      if (credit[k] > credit[best]) best = k;
    }
    credit[best] -= total;
    assigned[best].push_back(i);
  }
  return assigned;
}

}  // namespace adcc::client_detail
