#include "adcc/scene/scene_id.h"

#include <openssl/evp.h>

#include <cstring>
#include <stdexcept>

namespace adcc {

SceneId SceneId::Of(std::span<const std::byte> data) {
  SceneId id;
  unsigned int len = 0;
  if (EVP_Digest(data.data(), data.size(), id.bytes.data(), &len, EVP_sha256(), nullptr) != 1 || len != 32)
    throw std::runtime_error("SHA-256 failed (libcrypto)");
  return id;
}

std::optional<SceneId> SceneId::FromHex(std::string_view hex) {
  if (hex.size() != 64) return std::nullopt;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  SceneId id;
  for (size_t i = 0; i < 32; ++i) {
    const int hi = nibble(hex[2 * i]), lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    id.bytes[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  return id;
}

std::string SceneId::hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(64, '0');
  for (size_t i = 0; i < 32; ++i) {
    s[2 * i] = kDigits[bytes[i] >> 4];
    s[2 * i + 1] = kDigits[bytes[i] & 15];
  }
  return s;
}

bool SceneId::empty() const {
  for (uint8_t b : bytes)
    if (b != 0) return false;
  return true;
}

size_t SceneId::Hash() const {
  uint64_t h;
  std::memcpy(&h, bytes.data(), sizeof h);
  return static_cast<size_t>(h);
}

}  // namespace adcc
