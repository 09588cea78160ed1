// The id of a compiled blob (SceneId, scene_id.h): a SHA-256 over the SHA-256s of the blob's
// pieces, so that a world put into a compiled robot (CompileWorld) need not hash the robot's
// megabytes again. The blob is cut at the header's end and at every section's offset into
// regions (a section and the padding after it), each region into chunks of kBlobIdChunk bytes
// from its start (the last one shorter). The id hashes a tag, the blob's size, the number of
// regions, and each region's begin and end followed by its chunks' digests:
//   id = SHA-256(tag | size | n | (begin_i | end_i | SHA-256(chunk_i0) | SHA-256(chunk_i1) ...)_i)
// The chunks partition the blob whatever its header says, and their number and lengths follow
// from begin and end, so two blobs with one id have equal chunks everywhere or a SHA-256
// collision: the id is as collision-proof as a SHA-256 of the whole blob. It has to be, since
// the partial-queue cache keys on it: a hostile upload must not be able to name another scene's
// queues.
//
// A world's sections begin with the robot's records (CompileWorld appends the world's nodes to
// them), so whole chunks of the robot recur in the world's blob at the same place in their
// section. A chunk's digest is reused from another blob only when its bytes are equal, compared
// with memcmp (about 10x faster than hashing them), never assumed from how the blob was built.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "adcc/scene/flat_layout.h"
#include "adcc/scene/scene_id.h"

namespace adcc::internal {

inline constexpr uint64_t kBlobIdChunk = 64 * 1024;

/// The chunk digests of a blob's regions, by the section whose offset begins the region.
struct BlobDigests {
  std::array<std::vector<SceneId>, flat::kNumSections> chunks;
  std::array<uint64_t, flat::kNumSections> length{};  ///< bytes of that region
};

/// Another blob whose chunk digests may be reused: its bytes and their digests.
struct BlobDigestSource {
  std::span<const std::byte> blob;
  const BlobDigests* digests = nullptr;
};

/// The id of `blob` (at least a header long; section offsets beyond its end are clamped to it).
/// Fills `digests` (when given) for later reuse.
SceneId BlobId(std::span<const std::byte> blob, BlobDigests* digests, const BlobDigestSource& reuse = {});

}  // namespace adcc::internal
