#include "scene/detail/compiled_scene_writer.h"

#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

#include "adcc/scene/detail/checksum.h"

namespace adcc::internal {
namespace {

// Lays a section out at the next aligned offset: first to size the blob (`blob` null), then to
// copy it into the blob's one allocation.
template <typename T>
void Place(std::byte* blob, size_t& size, flat::Header& h, flat::Section s, const std::vector<T>& v) {
  const size_t offset = (size + flat::kSectionAlign - 1) / flat::kSectionAlign * flat::kSectionAlign;
  if (blob != nullptr) {
    std::memset(blob + size, 0, offset - size);  // padding: the checksum reads it
    if (!v.empty()) std::memcpy(blob + offset, v.data(), v.size() * sizeof(T));
  }
  size = offset + v.size() * sizeof(T);
  h.sections[s] = {offset, v.size()};
}

}  // namespace

CompiledScene WriteCompiledScene(const SceneSections& b, std::string_view name, std::string_view source,
                                 double reference_length, uint32_t num_robots, const CompiledScene* like) {
  flat::Header h{};
  std::memcpy(h.magic, flat::kMagic, sizeof h.magic);
  h.version = flat::kVersion;
  h.header_size = sizeof(flat::Header);
  h.pair_counts = b.pair_counts;
  h.prune_threshold = b.prune_threshold;
  h.active_pairs = 0;
  for (const flat::PairRecord& p : b.pairs) h.active_pairs += p.pruned == 0;
  h.reference_length = reference_length;
  h.cell_thresholds[0] = b.cell_thresholds[0];
  h.cell_thresholds[1] = b.cell_thresholds[1];
  h.cell_margin = b.cell_margin;
  h.cell_max_boxes_per_pair = b.cell_max_boxes_per_pair;
  h.cell_max_dims = b.cell_max_dims;
  h.cell_max_boxes = b.cell_max_boxes;
  h.cell_boxes = b.cell_boxes;
  StringTable strings = b.strings;
  h.scene_name = strings.Add(name);
  h.scene_source = strings.Add(source);
  h.num_robots = num_robots;
  // Without certificates every pair still gets an (empty) tree record, so that the checkers
  // index one array by pair.
  std::vector<flat::CellTreeRecord> trees = b.cell_trees;
  if (trees.empty()) trees.resize(b.pairs.size(), flat::CellTreeRecord{});
  const std::vector<char> string_bytes(strings.data().begin(), strings.data().end());
  auto place_all = [&](std::byte* blob) {
    size_t size = sizeof(flat::Header);
    Place(blob, size, h, flat::kFrames, b.frames);
    Place(blob, size, h, flat::kDofs, b.dofs);
    Place(blob, size, h, flat::kObjects, b.objects);
    Place(blob, size, h, flat::kVertices, b.vertices);
    Place(blob, size, h, flat::kTriangles, b.triangles);
    Place(blob, size, h, flat::kRssNodes, b.rss);
    Place(blob, size, h, flat::kObbNodes, b.obb);
    Place(blob, size, h, flat::kShapes, b.shapes);
    Place(blob, size, h, flat::kMotionTerms, b.motion);
    Place(blob, size, h, flat::kPairs, b.pairs);
    Place(blob, size, h, flat::kNodeAlphas, b.node_alpha);
    Place(blob, size, h, flat::kCellTrees, trees);
    Place(blob, size, h, flat::kCellDims, b.cell_dims);
    Place(blob, size, h, flat::kCellNodes, b.cell_nodes);
    Place(blob, size, h, flat::kStrings, string_bytes);
    return size;
  };
  // One 64-byte aligned allocation, written in place and adopted (validated, not copied again).
  const size_t total = place_all(nullptr);
  auto* raw = static_cast<std::byte*>(std::aligned_alloc(64, (total + 63) / 64 * 64));
  if (raw == nullptr) throw std::bad_alloc();
  std::shared_ptr<std::byte[]> storage(raw, [](std::byte* p) { std::free(p); });
  place_all(raw);
  h.total_size = total;
  h.checksum = BlobChecksum(std::span<const std::byte>(raw, total).subspan(sizeof(flat::Header)));
  std::memcpy(raw, &h, sizeof h);
  return CompiledScene::Adopt(std::move(storage), total, like);
}

}  // namespace adcc::internal
