#include "adcc/scene/detail/blob_id.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace adcc::internal {
namespace {

constexpr char kTag[] = "adcc blob id 1, 64 KiB chunks";
constexpr int kSections = static_cast<int>(flat::kNumSections);

uint64_t SectionOffset(std::span<const std::byte> blob, int k) {
  flat::SectionRef r;
  std::memcpy(&r, blob.data() + offsetof(flat::Header, sections) + k * sizeof(flat::SectionRef), sizeof r);
  return std::min<uint64_t>(r.offset, blob.size());
}

void Require(bool ok) {
  if (!ok) throw std::runtime_error("SHA-256 failed (libcrypto)");
}

// The digest of chunk j of the region at `begin` (section k's, when k >= 0): `reuse`'s digest of
// the same chunk of its section k when the bytes are equal, else hashed.
SceneId ChunkDigest(std::span<const std::byte> chunk, int k, size_t j, const BlobDigestSource& reuse) {
  if (k >= 0 && reuse.digests != nullptr && j < reuse.digests->chunks[k].size()) {
    const uint64_t at = SectionOffset(reuse.blob, k) + j * kBlobIdChunk;
    const uint64_t region_end = SectionOffset(reuse.blob, k) + reuse.digests->length[k];
    if (region_end <= reuse.blob.size() && at + chunk.size() == std::min(region_end, at + kBlobIdChunk) &&
        std::memcmp(reuse.blob.data() + at, chunk.data(), chunk.size()) == 0)
      return reuse.digests->chunks[k][j];
  }
  return SceneId::Of(chunk);
}

}  // namespace

SceneId BlobId(std::span<const std::byte> blob, BlobDigests* digests, const BlobDigestSource& given_reuse) {
  if (blob.size() < sizeof(flat::Header)) throw std::invalid_argument("BlobId: blob shorter than its header");
  const BlobDigestSource reuse = given_reuse.blob.size() >= sizeof(flat::Header) ? given_reuse : BlobDigestSource{};
  std::vector<uint64_t> cuts = {0, sizeof(flat::Header), blob.size()};
  for (int k = 0; k < kSections; ++k) cuts.push_back(std::max<uint64_t>(SectionOffset(blob, k), sizeof(flat::Header)));
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  Require(ctx != nullptr);
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> owner(ctx, EVP_MD_CTX_free);
  Require(EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1);
  auto put = [&](const void* p, size_t n) { Require(EVP_DigestUpdate(ctx, p, n) == 1); };
  auto put_u64 = [&](uint64_t v) { put(&v, sizeof v); };  // little-endian hosts (flat_layout.h)
  put(kTag, sizeof kTag);
  put_u64(blob.size());
  put_u64(cuts.size() - 1);
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const uint64_t begin = cuts[i], end = cuts[i + 1];
    int section = -1;  // the first section that begins here (any other one begins the same region)
    for (int k = 0; k < kSections && section < 0; ++k)
      if (begin >= sizeof(flat::Header) && SectionOffset(blob, k) == begin) section = k;
    std::vector<SceneId> chunks;
    for (uint64_t at = begin, j = 0; at < end; at += kBlobIdChunk, ++j)
      chunks.push_back(ChunkDigest(blob.subspan(at, std::min(kBlobIdChunk, end - at)), section, j, reuse));
    put_u64(begin);
    put_u64(end);
    for (const SceneId& d : chunks) put(d.bytes.data(), d.bytes.size());
    if (digests != nullptr && section >= 0)
      for (int k = section; k < kSections; ++k)
        if (SectionOffset(blob, k) == begin) digests->chunks[k] = chunks, digests->length[k] = end - begin;
  }
  SceneId id;
  unsigned int len = 0;
  Require(EVP_DigestFinal_ex(ctx, id.bytes.data(), &len) == 1 && len == id.bytes.size());
  return id;
}

}  // namespace adcc::internal
