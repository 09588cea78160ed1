// The blob writer: lays the sections a compiler produced out into one validated CompiledScene
// (flat_layout.h). It sits beside CompiledScene::Validate (scene/compiled_scene.cc), which
// checks exactly what this writes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "adcc/scene/compiled_scene.h"

namespace adcc::internal {

class StringTable {
 public:
  StringTable() = default;
  /// A table holding `data` already (a compiled scene's strings, whose Names stay valid).
  explicit StringTable(std::string data) : data_(std::move(data)) {}
  flat::Name Add(std::string_view s) {
    flat::Name n{static_cast<uint32_t>(data_.size()), static_cast<uint32_t>(s.size())};
    data_.append(s);
    return n;
  }
  const std::string& data() const { return data_; }
  std::string_view str(flat::Name n) const { return std::string_view(data_).substr(n.offset, n.length); }

 private:
  std::string data_;
};

/// Every section of a compiled scene, as plain vectors.
struct SceneSections {
  StringTable strings;
  std::vector<flat::FrameRecord> frames;
  std::vector<flat::DofRecord> dofs;
  std::vector<flat::ObjectRecord> objects;
  std::vector<flat::Vertex> vertices;
  std::vector<flat::Triangle> triangles;
  std::vector<flat::RssNode> rss;
  std::vector<flat::ObbNode> obb;
  std::vector<flat::ShapeRecord> shapes;
  std::vector<flat::MotionTerm> motion;
  std::vector<flat::PairRecord> pairs;
  std::vector<double> node_alpha;  ///< per RSS node of moving objects, per motion term
  flat::PairCounts pair_counts{};
  double prune_threshold = 0.0;  ///< see flat::Header; pairs with pruned = 1 must come last
  /// Cell certificates (motion/cell_certificate.h): empty, or one tree record per pair.
  std::vector<flat::CellTreeRecord> cell_trees;
  std::vector<flat::CellDim> cell_dims;
  std::vector<flat::CellNode> cell_nodes;
  double cell_thresholds[2] = {0.0, 0.0};
  double cell_margin = 0.0;
  uint32_t cell_max_boxes_per_pair = 0;
  uint32_t cell_max_dims = 0;
  uint64_t cell_max_boxes = 0;
  uint64_t cell_boxes = 0;
};

/// Writes header and sections, the scene's name and source appended to the strings, and validates
/// the result (CompiledScene::Adopt; `like` as there: the robot a world was put into).
CompiledScene WriteCompiledScene(const SceneSections& sections, std::string_view name, std::string_view source,
                                 double reference_length, uint32_t num_robots, const CompiledScene* like = nullptr);

}  // namespace adcc::internal
