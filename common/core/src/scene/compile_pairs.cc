// Stage 3 of the scene compiler (internal/scene_build.h): the candidate pairs, after
// exclusions (rigid, adjacent, SRDF / scene file) and swept-sphere culling (METHOD.md section 5).
#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include "adcc/base/errors.h"
#include "scene/detail/scene_build.h"

namespace adcc::internal {
namespace {

using flat::FrameRecord;

int32_t CommonAncestor(const std::vector<FrameRecord>& frames, int32_t a, int32_t b) {
  while (frames[a].depth > frames[b].depth) a = frames[a].parent;
  while (frames[b].depth > frames[a].depth) b = frames[b].parent;
  while (a != b) {
    a = frames[a].parent;
    b = frames[b].parent;
  }
  return a;
}

// Nearest ancestor frame carrying an object (skipping geometry-less links), or -1.
int32_t GeometricParent(const SceneBuild& b, int32_t f) {
  for (f = b.out.frames[f].parent; f > 0; f = b.out.frames[f].parent)
    if (b.object_of_frame[f] >= 0) return f;
  return -1;
}

}  // namespace

bool MovesBelow(const std::vector<FrameRecord>& frames, int32_t f, int32_t ancestor) {
  for (; f != ancestor; f = frames[f].parent)
    if (frames[f].dof >= 0) return true;
  return false;
}

void DisablePairsByName(const SceneSections& sections, const std::vector<std::pair<std::string, std::string>>& pairs,
                        const std::string& source, std::set<std::pair<uint32_t, uint32_t>>& out) {
  auto find_object = [&](const std::string& n) {
    for (size_t i = 0; i < sections.objects.size(); ++i)
      if (sections.strings.str(sections.objects[i].name) == n) return static_cast<int>(i);
    return -1;
  };
  for (const auto& [n1, n2] : pairs) {
    const int i1 = find_object(n1), i2 = find_object(n2);
    if (i1 < 0 || i2 < 0) throw InputError(source, "disabled_pairs", "unknown object '" + (i1 < 0 ? n1 : n2) + "'");
    if (i1 != i2) out.insert({uint32_t(std::min(i1, i2)), uint32_t(std::max(i1, i2))});
  }
}

void SelectPairs(SceneBuild& b, const SceneDescription& scene, const std::vector<FrameIndex>& frame_of,
                 const CompileOptions& options) {
  const std::vector<FrameRecord>& frames = b.out.frames;
  const std::vector<flat::ObjectRecord>& objects = b.out.objects;
  // Exclusions by object index pair.
  std::set<std::pair<uint32_t, uint32_t>> disabled;
  auto disable = [&](int a, int c) {
    if (a >= 0 && c >= 0 && a != c) disabled.insert({std::min<uint32_t>(a, c), std::max<uint32_t>(a, c)});
  };
  for (size_t r = 0; r < scene.robots.size(); ++r)
    for (const auto& [l1, l2] : scene.robots[r].robot.disabled_pairs) {
      auto i1 = frame_of[r].find(l1), i2 = frame_of[r].find(l2);
      if (i1 != frame_of[r].end() && i2 != frame_of[r].end())
        disable(b.object_of_frame[i1->second], b.object_of_frame[i2->second]);
    }
  DisablePairsByName(b.out, scene.disabled_pairs, scene.source, disabled);

  flat::PairCounts& counts = b.out.pair_counts;
  counts = {};
  const auto n = static_cast<uint32_t>(objects.size());
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = i + 1; j < n; ++j) {
      ++counts.all;
      const int32_t fi = objects[i].frame, fj = objects[j].frame;
      const int32_t c = CommonAncestor(frames, fi, fj);
      if (!MovesBelow(frames, fi, c) && !MovesBelow(frames, fj, c)) {
        ++counts.rigid;  // their relative pose never changes (fixed-fixed, bolted links)
        continue;
      }
      const bool same_robot = frames[fi].robot >= 0 && frames[fi].robot == frames[fj].robot;
      if (scene.exclude_adjacent && same_robot && (GeometricParent(b, fi) == fj || GeometricParent(b, fj) == fi)) {
        ++counts.adjacent;
        continue;
      }
      if (disabled.count({i, j})) {
        ++counts.disabled;
        continue;
      }
      // The swept spheres as stored in the object records (COMPUTE-SPHERE's world spheres).
      const double gap = (AsVec3(objects[i].swept_center) - AsVec3(objects[j].swept_center)).norm() -
                         (objects[i].swept_radius + objects[j].swept_radius);
      if (options.cull_by_swept_spheres && gap > 0.0) {
        b.culled.push_back({{i, j, c, 0}, gap});  // counted (and kept) by CompileScene's stage 5
        continue;
      }
      b.out.pairs.push_back({i, j, c, 0});
    }
  }
#ifdef ADCC_MUTATION_DROP_PAIR
  // Mutation check of the tests (issue 19, tests/oracle/mutation_check.cmake): a build with
  // -DADCC_MUTATION=drop_pair loses the last candidate pair, as an off-by-one would; the
  // independent oracle must catch it. Never defined otherwise.
  if (!b.out.pairs.empty()) b.out.pairs.pop_back();
#endif
  counts.candidates = b.out.pairs.size();
}

}  // namespace adcc::internal
