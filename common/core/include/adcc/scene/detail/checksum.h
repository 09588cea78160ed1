// The blob checksum: catches truncated or corrupted scene blobs (not an identity: that is the
// scene id of scene_id.h). FNV-1a's step over 8-byte little-endian words in four interleaved lanes,
// the lanes and the length folded together at the end, the last bytes one at a time. Four
// independent multiply chains over words instead of one over bytes: about 30x the byte-wise
// FNV-1a of format version 5 (measured 0.1 ms instead of 3.8 ms for a Panda's 2.9 MB blob), which
// the blob's writer and its validator each paid on every world compile.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace adcc::internal {

inline uint64_t BlobChecksum(std::span<const std::byte> bytes) {
  constexpr uint64_t kPrime = 1099511628211ull;
  uint64_t lane[4] = {1469598103934665603ull, 0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full, 0x165667b19e3779f9ull};
  const std::byte* p = bytes.data();
  size_t n = bytes.size();
  while (n >= 32) {
    for (int i = 0; i < 4; ++i) {
      uint64_t w;
      std::memcpy(&w, p + 8 * i, 8);  // unaligned-safe load; x86 and aarch64 are little-endian
      lane[i] = (lane[i] ^ w) * kPrime;
    }
    p += 32;
    n -= 32;
  }
  uint64_t h = 1469598103934665603ull;
  for (uint64_t l : lane) h = (h ^ l) * kPrime;
  h = (h ^ uint64_t(bytes.size())) * kPrime;
  for (; n > 0; --n, ++p) h = (h ^ uint64_t(*p)) * kPrime;
  return h;
}

}  // namespace adcc::internal
