// A compiled scene's identity: a SHA-256 over the SHA-256s of its blob's 64 KiB chunks
// (scene/detail/blob_id.h; CompiledScene computes it), as collision-proof as a SHA-256 of the
// whole blob, and cheap for a world put into a robot whose chunks are already hashed. It names
// the scene on the wire, in shared memory and in the partial-queue cache. A cryptographic hash,
// because blobs arrive from remote clients: with a 64-bit checksum a crafted collision could
// resume another scene's cached queues and turn their answer into a wrong `free`.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace adcc {

struct SceneId {
  std::array<uint8_t, 32> bytes{};

  /// SHA-256 of `data` (the digest of descriptions and chunks; a blob's id is CompiledScene::id()).
  static SceneId Of(std::span<const std::byte> data);
  /// Parses 64 hex digits (either case); nullopt for anything else.
  static std::optional<SceneId> FromHex(std::string_view hex);

  std::string hex() const;  ///< 64 lowercase hex digits
  bool empty() const;       ///< all zero: "no scene"
  bool operator==(const SceneId& o) const = default;
  /// A hash for unordered containers (the first 8 bytes: already uniformly distributed).
  size_t Hash() const;
};

struct SceneIdHash {
  size_t operator()(const SceneId& id) const noexcept { return id.Hash(); }
};

}  // namespace adcc
