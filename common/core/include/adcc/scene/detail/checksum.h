// FNV-1a 64-bit: a cheap checksum that catches truncated or corrupted scene blobs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace adcc::internal {

inline uint64_t Fnv1a(std::span<const std::byte> bytes) {
  uint64_t h = 1469598103934665603ull;
  for (std::byte b : bytes) {
    h ^= static_cast<uint64_t>(b);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace adcc::internal
