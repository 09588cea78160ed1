#include "adcc/checker/queue_cache.h"

#include <cstring>

namespace adcc {
namespace {

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

}  // namespace

QueueCacheKey QueueCache::MakeKey(const SceneId& scene, const Config& q_a, const Config& q_b, const CheckOptions& o,
                                  bool* reversed) {
  // One entry per undirected segment: the endpoints in lexicographic order of their bits, so
  // q_b -> q_a finds what q_a -> q_b left (SegmentState::Reverse turns it around).
  bool flip = false;
  if (reversed != nullptr && q_a.size() == q_b.size()) {
    for (Eigen::Index i = 0; i < q_a.size(); ++i) {
      const uint64_t a = Bits(q_a[i]), b = Bits(q_b[i]);
      if (a != b) {
        flip = b < a;
        break;
      }
    }
    *reversed = flip;
  }
  const Config& first = flip ? q_b : q_a;
  const Config& second = flip ? q_a : q_b;
  QueueCacheKey k;
  k.scene = scene;
  k.bits.reserve(static_cast<size_t>(q_a.size() + q_b.size()) + 3);
  for (Eigen::Index i = 0; i < first.size(); ++i) k.bits.push_back(Bits(first[i]));
  for (Eigen::Index i = 0; i < second.size(); ++i) k.bits.push_back(Bits(second[i]));
  k.bits.push_back(Bits(o.epsilon));
  k.bits.push_back(Bits(o.clearance));
  k.bits.push_back(static_cast<uint64_t>(o.method));
  return k;
}

size_t QueueCache::KeyHash::operator()(const QueueCacheKey& k) const noexcept {
  uint64_t h = k.scene.Hash() ^ 0xcbf29ce484222325ull;
  for (uint64_t b : k.bits) h = (h ^ b) * 0x100000001b3ull;
  return static_cast<size_t>(h);
}

std::shared_ptr<SegmentState> QueueCache::Take(const QueueCacheKey& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(key);
  if (it == map_.end()) {
    ++stats_.misses;
    return nullptr;
  }
  ++stats_.hits;
  if (it->second.state->finished()) {
    lru_.splice(lru_.begin(), lru_, it->second.lru);
    return std::make_shared<SegmentState>(*it->second.state);
  }
  // An open queue is handed over: the query that resumes it owns it until it puts it back.
  std::shared_ptr<SegmentState> state = std::move(it->second.state);
  stats_.bytes -= it->second.bytes;
  lru_.erase(it->second.lru);
  map_.erase(it);
  return state;
}

void QueueCache::Put(const QueueCacheKey& key, std::shared_ptr<SegmentState> state) {
  const size_t bytes = state->bytes() + sizeof(uint64_t) * key.bits.size() + sizeof(Slot);
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes > budget_) return;
  auto it = map_.find(key);
  if (it != map_.end()) {
    stats_.bytes -= it->second.bytes;
    lru_.erase(it->second.lru);
    map_.erase(it);
  }
  lru_.push_front(key);
  map_.emplace(key, Slot{std::move(state), bytes, lru_.begin()});
  stats_.bytes += bytes;
  ++stats_.insertions;
  EvictLocked();
}

void QueueCache::EvictLocked() {
  while (stats_.bytes > budget_ && !lru_.empty()) {
    auto it = map_.find(lru_.back());
    stats_.bytes -= it->second.bytes;
    map_.erase(it);
    lru_.pop_back();
    ++stats_.evictions;
  }
}

QueueCacheStats QueueCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  QueueCacheStats s = stats_;
  s.entries = map_.size();
  return s;
}

void QueueCache::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  map_.clear();
  lru_.clear();
  stats_.bytes = 0;
}

size_t QueueCache::EraseScene(const SceneId& scene) {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t n = 0;
  for (auto it = lru_.begin(); it != lru_.end();) {
    if (!(it->scene == scene)) {
      ++it;
      continue;
    }
    auto slot = map_.find(*it);
    stats_.bytes -= slot->second.bytes;
    map_.erase(slot);
    it = lru_.erase(it);
    ++n;
  }
  return n;
}

}  // namespace adcc
