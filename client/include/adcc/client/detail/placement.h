// Placement: which servers take a batch, and which paths each takes. Pure functions over what
// the servers announce (unit-tested in tests/service/placement_test.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace adcc::client_detail {

/// Peers announce their capacity and sample limit; past these bounds an announcement is not
/// believed (a real adccd is far inside them).
inline constexpr uint32_t kMaxWorkers = 4096;
inline constexpr uint64_t kMinSampleBytes = 64 * 1024;

struct ServerLoad {
  std::string id;
  bool alive = true;
  uint32_t workers = 0, queued_paths = 0, running_paths = 0;
  bool holds_scene = false;
};

/// Live servers not in `refused` that hold the scene (all live ones when none does), each
/// with its free capacity: workers / (1 + queued work per worker).
std::vector<std::pair<std::string, double>> Candidates(const std::vector<ServerLoad>& servers,
                                                       const std::vector<std::string>& refused);
/// The candidate with the most free capacity ("" when none).
std::string Best(const std::vector<std::pair<std::string, double>>& candidates);
/// Assigns paths 0..n-1 to the targets in proportion to their capacities, by smooth weighted
/// round-robin (so heavy stretches of a batch are interleaved): result[k] lists target k's
/// paths in order.
std::vector<std::vector<size_t>> Spread(size_t n, const std::vector<double>& capacity);

}  // namespace adcc::client_detail
