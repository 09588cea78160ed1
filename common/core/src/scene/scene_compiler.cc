// CompileScene: runs the compiler's stages in order (internal/scene_build.h).
#include "adcc/scene/scene_compiler.h"

#include <algorithm>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "adcc/base/errors.h"
#include "adcc/checker/check_types.h"
#include "adcc/motion/cell_certificate.h"
#include "adcc/motion/pair_pruning.h"
#include "motion/detail/pair_box_proof.h"
#include "scene/detail/scene_build.h"

namespace adcc {

double PruneThreshold(const SceneDescription& scene, const CompileOptions& options) {
  if (options.prune_threshold >= 0.0) return options.prune_threshold;
  return scene.reference_length > 0.0 ? 0.01 * scene.reference_length : 0.01;
}

CompiledScene CompileScene(const SceneDescription& scene, const CompileOptions& options) {
  internal::SceneBuild b;

  // Stage 1: kinematics. Robot names prefix their links when there is more than one robot.
  internal::AddWorldFrame(b);
  const bool prefixed = scene.robots.size() > 1;
  std::set<std::string> robot_names;
  std::vector<internal::FrameIndex> frame_of(scene.robots.size());
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const auto& inst = scene.robots[r];
    std::string name = inst.robot.name.empty() ? "robot" + std::to_string(r) : inst.robot.name;
    if (prefixed && !robot_names.insert(name).second)
      throw InputError(scene.source, "robot '" + name + "'", "duplicate robot name");
    frame_of[r] = internal::AddRobot(b, inst, static_cast<int32_t>(r), prefixed ? name + "/" : "");
  }

  // Stage 2: objects. Links with geometry first (frame order), then the fixed obstacles.
  b.object_of_frame.assign(b.out.frames.size(), -1);
  std::set<std::string> object_names;
  for (size_t f = 1; f < b.out.frames.size(); ++f) {
    const LinkDescription* link = b.frame_link[f];
    if (link == nullptr || link->collision.empty()) continue;
    const int32_t robot = b.out.frames[f].robot;
    const auto kind =
        scene.robots[robot].moving_obstacle ? flat::ObjectKind::kMovingObstacle : flat::ObjectKind::kRobotLink;
    b.object_of_frame[f] = static_cast<int32_t>(b.out.objects.size());
    object_names.insert(b.frame_object_name[f]);
    internal::AddObject(b, b.frame_object_name[f], static_cast<int32_t>(f), kind, robot, link->collision,
                        scene.robots[robot].robot.source);
  }
  for (const auto& ob : scene.obstacles) {
    if (!object_names.insert(ob.name).second)
      throw InputError(scene.source, "obstacle '" + ob.name + "'", "duplicate object name");
    internal::AddFixedObstacle(b, ob, scene.source);
  }
  if (b.out.objects.empty()) throw InputError(scene.source, "", "the scene has no collision geometry");

  // Stage 3: candidate pairs.
  internal::SelectPairs(b, scene, frame_of, options);

  // Stage 4: the blob.
  const auto num_robots = static_cast<uint32_t>(scene.robots.size());
  CompiledScene compiled =
      internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);

  // Stage 5: certified pair pruning, on the compiled scene (it needs the checker's distance
  // and motion bounds); certified pairs move to the end, in their order, and the blob is
  // rewritten. Deterministic: the same description gives the same bytes.
  //
  // Pairs culled by their swept spheres join the pruned pairs when the spheres' gap exceeds
  // the threshold (they are certified never within it, and stay in the blob for requests
  // asking for more: CompiledScene::pairs_for); a culled pair whose gap is below the
  // threshold is an ordinary candidate for the proof. Rounding: the gap is computed in double
  // from stored floats; it is compared with thresholds at least 1e-9 relative away in
  // practice, and the culling itself already rests on the spheres' own conservative radii.
  const double threshold = options.prune_pairs ? PruneThreshold(scene, options) : 0.0;
  std::vector<flat::PairRecord> kept = b.out.pairs, proven, culled;
  double culled_gap = std::numeric_limits<double>::infinity();  // smallest gap among `culled`
  for (const auto& [r, gap] : b.culled) {
    if (gap > threshold) {
      culled.push_back({r.a, r.b, r.common_frame, 1});
      culled_gap = std::min(culled_gap, gap);
    } else {
      kept.push_back(r);  // closer than the threshold allows: a candidate like any other
      ++b.out.pair_counts.candidates;
    }
  }
  if (options.prune_pairs && !kept.empty()) {
    if (kept.size() != b.out.pairs.size()) {  // culled pairs re-entered: the proof needs them in the blob
      b.out.pairs = kept;
      compiled = internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);
    }
    PairPruningOptions po;
    po.threshold = threshold;
    po.max_dims = options.prune_max_dims;
    uint64_t spent = 0;
    std::vector<flat::PairRecord> still;
    for (uint32_t p = 0; p < kept.size(); ++p) {
      flat::PairRecord r = kept[p];
      if (spent < options.prune_max_total_boxes) {
        po.max_boxes =
            static_cast<uint32_t>(std::min<uint64_t>(options.prune_max_boxes, options.prune_max_total_boxes - spent));
        const PairCertificate c = CertifyPairFar(compiled, p, po);
        spent += c.boxes;
        r.pruned = c.certified ? 1 : 0;
      }
      (r.pruned ? proven : still).push_back(r);
    }
    kept = std::move(still);
  }
  if (!proven.empty() || !culled.empty() || kept.size() != b.out.pairs.size()) {
    b.out.pair_counts.pruned = proven.size();
    b.out.pair_counts.culled = culled.size();
    b.out.pairs = std::move(kept);
    b.out.pairs.insert(b.out.pairs.end(), proven.begin(), proven.end());
    b.out.pairs.insert(b.out.pairs.end(), culled.begin(), culled.end());
    // Every pair past the active ones is never within this distance: the proof's threshold,
    // or (pruning off) the smallest swept-sphere gap.
    b.out.prune_threshold = proven.empty() && culled.empty() ? 0.0 : options.prune_pairs ? threshold : culled_gap;
    compiled = internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);
  }

  // Stage 6: cell certificates for the active pairs, on the final pair order (trees are
  // indexed by pair). Pairs with fewer joints between them first: their boxes are small and
  // their trees fine, and they are the self pairs that sweep close by.
  ADCC_ASSERT(compiled.pairs().size() == b.out.pairs.size());
  if (options.cell_certificates && compiled.header().active_pairs > 0) {
    CellCertificateOptions co;
    co.thresholds[0] = options.cell_fine_threshold >= 0.0 ? options.cell_fine_threshold : CheckOptions{}.epsilon;
    co.thresholds[1] = options.cell_coarse_threshold >= 0.0 ? options.cell_coarse_threshold
                                                            : (threshold > 0.0 ? threshold : PruneThreshold(scene, options));
    if (co.thresholds[1] < co.thresholds[0]) std::swap(co.thresholds[0], co.thresholds[1]);
    co.max_dims = options.cell_max_dims;
    if (co.thresholds[0] > 0.0) {
      const auto active = static_cast<uint32_t>(compiled.header().active_pairs);
      std::vector<std::pair<uint32_t, uint32_t>> order;  // (dims, pair)
      for (uint32_t p = 0; p < active; ++p)
        order.emplace_back(internal::PairBoxProof::Dims(compiled, p).size(), p);
      std::stable_sort(order.begin(), order.end());
      b.out.cell_trees.assign(b.out.pairs.size(), flat::CellTreeRecord{});
      uint64_t spent = 0;
      for (const auto& [ndims, p] : order) {
        if (ndims == 0 || ndims > co.max_dims || spent >= options.cell_max_boxes) continue;
        co.max_boxes = static_cast<uint32_t>(
            std::min<uint64_t>(options.cell_max_boxes_per_pair, options.cell_max_boxes - spent));
        CellTree t = BuildCellTree(compiled, p, co);
        spent += t.boxes;
        // A tree that certifies nothing only costs walks at check time.
        if (t.nodes.empty() || t.certified_volume[0] == 0.0) continue;
        flat::CellTreeRecord& r = b.out.cell_trees[p];
        r.node_begin = static_cast<uint32_t>(b.out.cell_nodes.size());
        r.node_count = static_cast<uint32_t>(t.nodes.size());
        r.dim_begin = static_cast<uint32_t>(b.out.cell_dims.size());
        r.dim_count = static_cast<uint32_t>(t.dims.size());
        r.boxes = t.boxes;
        r.certified_volume[0] = t.certified_volume[0];
        r.certified_volume[1] = t.certified_volume[1];
        b.out.cell_nodes.insert(b.out.cell_nodes.end(), t.nodes.begin(), t.nodes.end());
        b.out.cell_dims.insert(b.out.cell_dims.end(), t.dims.begin(), t.dims.end());
      }
      b.out.cell_thresholds[0] = co.thresholds[0];
      b.out.cell_thresholds[1] = co.thresholds[1] > co.thresholds[0] ? co.thresholds[1] : 0.0;
      b.out.cell_margin = co.margin;
      b.out.cell_max_boxes_per_pair = options.cell_max_boxes_per_pair;
      b.out.cell_max_dims = options.cell_max_dims;
      b.out.cell_max_boxes = options.cell_max_boxes;
      b.out.cell_boxes = spent;
      compiled = internal::WriteCompiledScene(b.out, scene.name, scene.source, scene.reference_length, num_robots);
    }
  }
  return compiled;
}

}  // namespace adcc
