// The partial-queue cache (II-D): segment states kept between queries, keyed by the compiled
// scene's SHA-256 id (one cache may serve many scenes and clients), the exact bits of the
// segment's endpoints (either direction), epsilon, clearance and method. Finished
// segments keep their answer; unfinished ones their queue, so a later query resumes them.
// Bounded by a byte budget, least recently used first out. Safe to share between threads.
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "adcc/checker/segment_state.h"
#include "adcc/scene/scene_id.h"

namespace adcc {

struct QueueCacheKey {
  SceneId scene;               ///< the compiled scene's id
  std::vector<uint64_t> bits;  ///< q_a, q_b, epsilon, clearance, method, as raw bits
  bool operator==(const QueueCacheKey& o) const { return scene == o.scene && bits == o.bits; }
};

struct QueueCacheStats {
  uint64_t hits = 0, misses = 0, insertions = 0, evictions = 0;
  size_t bytes = 0, entries = 0;
};

class QueueCache {
 public:
  explicit QueueCache(size_t byte_budget = size_t{256} << 20) : budget_(byte_budget) {}

  /// The key of segment q_a -> q_b. With `reversed` given, the key is the segment's undirected
  /// one (endpoints in a canonical order) and *reversed tells whether q_a -> q_b runs the other
  /// way: a state stored under it is then SegmentState::Reverse()d before and after use.
  static QueueCacheKey MakeKey(const SceneId& scene, const Config& q_a, const Config& q_b, const CheckOptions& options,
                               bool* reversed = nullptr);

  /// A finished segment: a copy of its state (queue empty). An unfinished one is *removed*
  /// and handed over, so that only one query at a time works on it. nullptr on a miss.
  std::shared_ptr<SegmentState> Take(const QueueCacheKey& key);
  /// Stores a segment's state (finished, or with its open queue). States larger than the
  /// whole budget are not kept.
  void Put(const QueueCacheKey& key, std::shared_ptr<SegmentState> state);

  QueueCacheStats stats() const;
  size_t byte_budget() const { return budget_; }
  void Clear();
  /// Drops every state of scene `scene` (a scene the server no longer holds); returns how many.
  size_t EraseScene(const SceneId& scene);

 private:
  struct KeyHash {
    size_t operator()(const QueueCacheKey& k) const noexcept;
  };
  using Lru = std::list<QueueCacheKey>;
  struct Slot {
    std::shared_ptr<SegmentState> state;
    size_t bytes;
    Lru::iterator lru;
  };
  void EvictLocked();

  mutable std::mutex mutex_;
  size_t budget_;
  Lru lru_;  ///< most recent first
  std::unordered_map<QueueCacheKey, Slot, KeyHash> map_;
  QueueCacheStats stats_;
};

}  // namespace adcc
