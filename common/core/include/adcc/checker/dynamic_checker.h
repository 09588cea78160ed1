// The dynamic checkers (METHOD.md sections 3, 6, 7, 8): is a straight c-space segment, or a
// path of them, collision-free along its whole length?
//
//   DynamicChecker checker(scene, cache);
//   CheckerWorkspace ws;                      // one per thread
//   CheckResult r = checker.CheckSegment(q_a, q_b, options, ws);
//
// The checker is immutable and thread-safe; all scratch lives in the workspace. With
// CheckMethod::kAdaptive or kRefined a result of kFree is a certificate: no configuration of
// the segment collides (nor comes closer than `clearance`). kFixed is the sampling baseline and
// can miss collisions.
#pragma once

#include <memory>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/checker/segment_state.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

/// Per-thread scratch: distance traversal stacks, and forward kinematics cached per
/// configuration (all pairs bisect at the same midpoints, so FK runs once per midpoint).
class CheckerWorkspace {
 public:
  DistanceWorkspace distance;
  std::vector<std::pair<int32_t, int32_t>> stack;

  /// X_WF of every frame at q(t) of segment `segment`, computing it on a miss.
  const std::vector<Pose>& Poses(const CompiledScene& scene, uint32_t segment, double t, const Config& q_a,
                                 const Config& q_b, CheckStats& stats);
  /// q(t) on the segment: exactly q_a at 0 and q_b at 1.
  /// AxisDistances (motion_bounds.h) of objects `a` and `b` at q(t) of segment `segment`:
  /// computed once per configuration and object, as every pair of an object asks for the same.
  std::pair<const double*, const double*> AxisDistances(const CompiledScene& scene, uint32_t segment, double t,
                                                        const Config& q_a, const Config& q_b, uint32_t a, uint32_t b,
                                                        CheckStats& stats);
  static void Interpolate(const Config& q_a, const Config& q_b, double t, Config& q);
  void ClearPoses();

  size_t max_cached_configs = 4096;  ///< bound on the FK cache; cleared wholesale when full
  /// Observation only (benchmarks): when set, queue pops are counted per pair index (sized by
  /// the caller to scene.pairs().size()).
  std::vector<uint64_t>* pops_per_pair = nullptr;

 private:
  struct Key {
    uint32_t segment;
    double t;
    bool operator==(const Key& o) const { return segment == o.segment && t == o.t; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const noexcept;
  };
  uint32_t PoseIndex(const CompiledScene& scene, uint32_t segment, double t, const Config& q_a, const Config& q_b,
                     CheckStats& stats);
  std::unordered_map<Key, uint32_t, KeyHash> index_;
  std::vector<std::vector<Pose>> poses_;
  /// Per cached configuration: every object's axis distances (by motion term index), -1 where
  /// not computed yet; empty until one is asked for.
  std::vector<std::vector<double>> axis_distances_;
  Config q_;
};

class DynamicChecker {
 public:
  /// `cache` may be null (no caching) and may be shared by many checkers and threads.
  explicit DynamicChecker(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache = nullptr);

  /// One straight segment q_a -> q_b. Invalid input yields Verdict::kInvalid, never a throw.
  /// `control` can stop it early (cancel flag, deadline): the result is then undecided with
  /// ErrorCode::kCancelled / kDeadlineExceeded and its queues stay in the cache.
  CheckResult CheckSegment(const Config& q_a, const Config& q_b, const CheckOptions& options,
                           CheckerWorkspace& ws, const CheckControl& control = {}) const;
  /// A path of straight segments through `waypoints` (II-D): one queue per segment under a
  /// path queue; stops at the first segment found colliding (witness.segment). free_prefix is
  /// then the certified prefix in segment units (2.5 = segments 0 and 1 and half of 2).
  CheckResult CheckPath(const std::vector<Config>& waypoints, const CheckOptions& options, CheckerWorkspace& ws,
                        const CheckControl& control = {}) const;

  /// One straight segment on `workspaces.size()` threads, for the latency of one long motion
  /// (a planner's single query; a batch is better served by CheckerPool, which shares a long
  /// segment the same way with its idle workers). The segment's queue is split by time on
  /// demand (checker/detail/split_run.h): a thread that sees another idle hands it the right
  /// half of its dyadic stretch (never finer than 1/parts of the segment, parts a power of two,
  /// default 64), each thread with its own workspace (the first is the caller's, the others'
  /// threads live for the call). The verdict is CheckSegment's; a colliding segment may report
  /// another witness and free prefix. Budgets, the partial-queue cache and the free prefix are
  /// CheckSegment's. kFixed runs single-threaded.
  CheckResult CheckSegmentOnThreads(const Config& q_a, const Config& q_b, const CheckOptions& options,
                                    std::span<CheckerWorkspace> workspaces, int parts = 0,
                                    const CheckControl& control = {}) const;

  /// OMPL's MotionValidator::checkMotion(s1, s2): true iff the segment is certified free.
  bool CheckMotion(const Config& q_a, const Config& q_b, const CheckOptions& options, CheckerWorkspace& ws) const {
    CheckOptions o = options;
    o.free_prefix = false;  // only the verdict is returned: the prefix would be work thrown away
    return CheckSegment(q_a, q_b, o, ws).verdict == Verdict::kFree;
  }
  /// checkMotion(s1, s2, lastValid): when not free, `last_valid` receives the end of the
  /// certified-free prefix (q_a itself when nothing is certified) and `last_fraction` its
  /// fraction of the way; both are q_b / 1 when free.
  bool CheckMotion(const Config& q_a, const Config& q_b, const CheckOptions& options, CheckerWorkspace& ws,
                   Config& last_valid, double& last_fraction) const;

  const CompiledScene& scene() const { return *scene_; }
  const std::shared_ptr<QueueCache>& cache() const { return cache_; }

 private:
  std::shared_ptr<const CompiledScene> scene_;
  std::shared_ptr<QueueCache> cache_;
};

}  // namespace adcc
