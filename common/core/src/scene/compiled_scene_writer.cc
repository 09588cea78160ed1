#include "scene/detail/compiled_scene_writer.h"

#include <cstring>

#include "adcc/scene/detail/checksum.h"

namespace adcc::internal {
namespace {

template <typename T>
void Place(std::vector<std::byte>& blob, flat::Header& h, flat::Section s, const std::vector<T>& v) {
  size_t offset = (blob.size() + flat::kSectionAlign - 1) / flat::kSectionAlign * flat::kSectionAlign;
  blob.resize(offset + v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(blob.data() + offset, v.data(), v.size() * sizeof(T));
  h.sections[s] = {offset, v.size()};
}

}  // namespace

CompiledScene WriteCompiledScene(const SceneSections& b, std::string_view name, std::string_view source,
                                 double reference_length, uint32_t num_robots) {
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
  std::vector<std::byte> blob(sizeof(flat::Header));
  Place(blob, h, flat::kFrames, b.frames);
  Place(blob, h, flat::kDofs, b.dofs);
  Place(blob, h, flat::kObjects, b.objects);
  Place(blob, h, flat::kVertices, b.vertices);
  Place(blob, h, flat::kTriangles, b.triangles);
  Place(blob, h, flat::kRssNodes, b.rss);
  Place(blob, h, flat::kObbNodes, b.obb);
  Place(blob, h, flat::kMotionTerms, b.motion);
  Place(blob, h, flat::kPairs, b.pairs);
  Place(blob, h, flat::kNodeAlphas, b.node_alpha);
  // Without certificates every pair still gets an (empty) tree record, so that the checkers
  // index one array by pair.
  std::vector<flat::CellTreeRecord> trees = b.cell_trees;
  if (trees.empty()) trees.resize(b.pairs.size(), flat::CellTreeRecord{});
  Place(blob, h, flat::kCellTrees, trees);
  Place(blob, h, flat::kCellDims, b.cell_dims);
  Place(blob, h, flat::kCellNodes, b.cell_nodes);
  Place(blob, h, flat::kStrings, std::vector<char>(strings.data().begin(), strings.data().end()));
  h.total_size = blob.size();
  h.checksum = Fnv1a(std::span<const std::byte>(blob).subspan(sizeof(flat::Header)));
  std::memcpy(blob.data(), &h, sizeof h);
  return CompiledScene::FromBytes(blob);
}

}  // namespace adcc::internal
