// CompileWorld (world_compiler.h): a compiled robot's sections copied as they are, the world's
// obstacles added as CompileScene's stage 2 adds them, and the robot-world pairs selected as
// its stage 3 does; the robot's own pairs keep their order, classification and certificates.
#include "adcc/scene/world_compiler.h"

#include <algorithm>
#include <limits>
#include <set>

#include "adcc/base/errors.h"
#include "scene/detail/scene_build.h"

namespace adcc {
namespace {

template <typename T>
std::vector<T> Copy(std::span<const T> s) {
  return std::vector<T>(s.begin(), s.end());
}

}  // namespace

CompiledScene CompileWorld(const CompiledScene& robot, const WorldDescription& world,
                           const WorldCompileOptions& options) {
  const std::string source = world.source.empty() ? std::string(robot.source()) : world.source;
  const std::string name = world.name.empty() ? std::string(robot.name()) : world.name;
  for (const flat::ObjectRecord& o : robot.objects())
    if (o.kind == static_cast<int32_t>(flat::ObjectKind::kFixedObstacle))
      throw InputError(source, "object '" + std::string(robot.str(o.name)) + "'",
                       "CompileWorld takes a compiled robot: a scene without fixed obstacles");

  // The robot as compiled: every section, its strings with them (the Names stay valid).
  internal::SceneBuild b;
  internal::SceneSections& s = b.out;
  const std::span<const char> strings = robot.raw_section<char>(flat::kStrings);
  s.strings = internal::StringTable(std::string(strings.begin(), strings.end()));
  s.frames = Copy(robot.frames());
  s.dofs = Copy(robot.dofs());
  s.objects = Copy(robot.objects());
  s.vertices = Copy(robot.raw_section<flat::Vertex>(flat::kVertices));
  s.triangles = Copy(robot.raw_section<flat::Triangle>(flat::kTriangles));
  s.rss = Copy(robot.raw_section<flat::RssNode>(flat::kRssNodes));
  s.obb = Copy(robot.raw_section<flat::ObbNode>(flat::kObbNodes));
  s.shapes = Copy(robot.raw_section<flat::ShapeRecord>(flat::kShapes));
  s.motion = Copy(robot.raw_section<flat::MotionTerm>(flat::kMotionTerms));
  s.node_alpha = Copy(robot.raw_section<double>(flat::kNodeAlphas));
  s.cell_dims = Copy(robot.raw_section<flat::CellDim>(flat::kCellDims));
  s.cell_nodes = Copy(robot.raw_section<flat::CellNode>(flat::kCellNodes));
  const flat::Header& h = robot.header();
  s.pair_counts = h.pair_counts;
  s.cell_thresholds[0] = h.cell_thresholds[0];
  s.cell_thresholds[1] = h.cell_thresholds[1];
  s.cell_margin = h.cell_margin;
  s.cell_max_boxes_per_pair = h.cell_max_boxes_per_pair;
  s.cell_max_dims = h.cell_max_dims;
  s.cell_max_boxes = h.cell_max_boxes;
  s.cell_boxes = h.cell_boxes;

  // Stage 2 for the world: fixed obstacles in the world frame, as CompileScene adds them.
  std::set<std::string> names;
  for (size_t i = 0; i < s.objects.size(); ++i) names.insert(std::string(robot.object_name(i)));
  const auto first_obstacle = static_cast<uint32_t>(s.objects.size());
  for (const ObstacleDescription& ob : world.obstacles) {
    if (!names.insert(ob.name).second) throw InputError(source, "obstacle '" + ob.name + "'", "duplicate object name");
    internal::AddFixedObstacle(b, ob, source);
  }
  std::set<std::pair<uint32_t, uint32_t>> disabled;
  internal::DisablePairsByName(s, world.disabled_pairs, source, disabled);

  // Stage 3 for the pairs with an obstacle (CompileScene's SelectPairs, with the world frame as
  // the common ancestor): obstacle-obstacle pairs are rigid; a robot object that no joint moves
  // is rigid with the world too.
  flat::PairCounts& counts = s.pair_counts;
  std::vector<flat::PairRecord> active;
  std::vector<std::pair<flat::PairRecord, double>> culled;
  const auto n = static_cast<uint32_t>(s.objects.size());
  for (uint32_t j = first_obstacle; j < n; ++j) {
    for (uint32_t i = 0; i < j; ++i) {
      ++counts.all;
      if (i >= first_obstacle || !internal::MovesBelow(s.frames, s.objects[i].frame, 0)) {
        ++counts.rigid;
        continue;
      }
      if (disabled.count({i, j})) {
        ++counts.disabled;
        continue;
      }
      const flat::ObjectRecord &a = s.objects[i], &o = s.objects[j];
      const double gap =
          (AsVec3(a.swept_center) - AsVec3(o.swept_center)).norm() - (a.swept_radius + o.swept_radius);
      if (options.cull_by_swept_spheres && gap > 0.0)
        culled.push_back({{i, j, 0, 1}, gap});
      else
        active.push_back({i, j, 0, 0});
    }
  }

  // The pair order the blob requires: active pairs first (the robot's, whose cell trees are
  // indexed by their position, then the world's), then every pair certified never within
  // prune_threshold. A culled world pair joins them only when its swept-sphere gap exceeds the
  // robot's threshold; with no robot pair there, the threshold is the smallest culled gap.
  // (The gap is computed in double from the stored spheres, whose radii are conservative, as in
  // CompileScene's stage 5.)
  const std::span<const flat::PairRecord> robot_pairs = robot.pairs();
  const size_t robot_active = h.active_pairs;
  const bool robot_beyond = robot_pairs.size() > robot_active;
  double threshold = robot_beyond ? h.prune_threshold : std::numeric_limits<double>::infinity();
  if (!robot_beyond)
    for (const auto& [r, gap] : culled) threshold = std::min(threshold, gap);
  std::vector<flat::PairRecord> beyond;
  for (const auto& [r, gap] : culled) {
    if (!robot_beyond || gap > threshold) {  // without robot pairs there, threshold is the smallest gap
      beyond.push_back(r);
    } else {
      active.push_back({r.a, r.b, r.common_frame, 0});
    }
  }
  s.pairs.assign(robot_pairs.begin(), robot_pairs.begin() + long(robot_active));
  s.pairs.insert(s.pairs.end(), active.begin(), active.end());
  s.pairs.insert(s.pairs.end(), robot_pairs.begin() + long(robot_active), robot_pairs.end());
  s.pairs.insert(s.pairs.end(), beyond.begin(), beyond.end());
  counts.candidates += active.size();
  counts.culled += beyond.size();
  s.prune_threshold = robot_beyond || !beyond.empty() ? threshold : 0.0;

  const std::span<const flat::CellTreeRecord> trees = robot.raw_section<flat::CellTreeRecord>(flat::kCellTrees);
  if (!trees.empty()) {
    s.cell_trees.assign(trees.begin(), trees.begin() + long(robot_active));
    s.cell_trees.resize(s.cell_trees.size() + active.size(), flat::CellTreeRecord{});
    s.cell_trees.insert(s.cell_trees.end(), trees.begin() + long(robot_active), trees.end());
    s.cell_trees.resize(s.pairs.size(), flat::CellTreeRecord{});
  }
  // The robot's sections that come out byte for byte as they were keep their digests in the id.
  return internal::WriteCompiledScene(s, name, source, robot.reference_length(), uint32_t(robot.num_robots()), &robot);
}

std::pair<SceneDescription, WorldDescription> SplitWorld(SceneDescription scene) {
  WorldDescription world;
  world.name = scene.name;
  world.source = scene.source;
  world.obstacles = std::move(scene.obstacles);
  scene.obstacles.clear();
  std::set<std::string> obstacles;
  for (const ObstacleDescription& o : world.obstacles) obstacles.insert(o.name);
  std::vector<std::pair<std::string, std::string>> robot_pairs;
  for (auto& p : scene.disabled_pairs)
    (obstacles.count(p.first) || obstacles.count(p.second) ? world.disabled_pairs : robot_pairs).push_back(std::move(p));
  scene.disabled_pairs = std::move(robot_pairs);
  return {std::move(scene), std::move(world)};
}

}  // namespace adcc
