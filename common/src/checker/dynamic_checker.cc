#include "adcc/checker/dynamic_checker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "adcc/core/errors.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "internal/fixed_resolution.h"
#include "internal/path_queue.h"
#include "internal/refined_checker.h"
#include "internal/segment_bounds.h"

namespace adcc {

// ---------------------------------------------------------------------------------------
// Workspace

size_t CheckerWorkspace::KeyHash::operator()(const Key& k) const noexcept {
  uint64_t bits;
  std::memcpy(&bits, &k.t, sizeof bits);
  return std::hash<uint64_t>()(bits * 0x9E3779B97F4A7C15ull ^ k.segment);
}

void CheckerWorkspace::Interpolate(const Config& q_a, const Config& q_b, double t, Config& q) {
  if (t == 0.0) {
    q = q_a;
  } else if (t == 1.0) {
    q = q_b;
  } else {
    q = q_a + t * (q_b - q_a);
  }
}

const std::vector<Pose>& CheckerWorkspace::Poses(const CompiledScene& scene, uint32_t segment, double t,
                                                 const Config& q_a, const Config& q_b, CheckStats& stats) {
  const Key key{segment, t};
  auto it = index_.find(key);
  if (it != index_.end()) return poses_[it->second];
  if (poses_.size() >= max_cached_configs) ClearPoses();
  Interpolate(q_a, q_b, t, q_);
  poses_.emplace_back();
  ForwardKinematics(scene, q_.data(), poses_.back());
  ++stats.fk_configs;
  index_.emplace(key, static_cast<uint32_t>(poses_.size() - 1));
  return poses_.back();
}

void CheckerWorkspace::ClearPoses() {
  index_.clear();
  poses_.clear();
}

// ---------------------------------------------------------------------------------------
// ADAPTIVE-BISECTION on one segment (Fig. 2)

namespace {

using Clock = std::chrono::steady_clock;

class AdaptiveSearch {
 public:
  using Status = internal::StepStatus;

  AdaptiveSearch(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, SegmentState& st,
                 uint32_t id)
      : scene_(scene), o_(o), ws_(ws), st_(st), id_(id), pairs_(scene.pairs_for(o.epsilon + o.clearance)) {}

  void ComputeLambdas() {
    internal::SegmentBounds b = internal::ComputeSegmentBounds(scene_, pairs_.size(), st_.q_a, st_.q_b);
    st_.pair_lambda = std::move(b.along);
    st_.pair_rounding = std::move(b.rounding);
  }
  // Lemma 2 on [t1, t2], rounded configurations included (segment_bounds.h).
  double SubLambda(uint32_t p, double t1, double t2) const {
    return (t2 - t1) * st_.pair_lambda[p] + st_.pair_rounding[p];
  }

  // eta_ij(q(t)) by GREEDY-DIST with threshold epsilon + clearance; the clearance is then
  // taken off (objects grown by mu / 2 each, METHOD.md 8). 0 means "collides or too close".
  double Eta(double t, uint32_t p) {
    return internal::PairEta(scene_, o_, ws_.Poses(scene_, id_, t, st_.q_a, st_.q_b, work), p, ws_.distance, work);
  }

  void Push(double t1, double t2, uint32_t p, double e1, double e2) {
    const double lambda = SubLambda(p, t1, t2);
    st_.heap.push_back({t1, t2, e1, e2, lambda - e1 - e2, p, 0});  // II-C ordering
    std::push_heap(st_.heap.begin(), st_.heap.end());
  }

  // Seeds the queue from the endpoint etas (all pairs); false if an endpoint collides.
  bool Start(const std::vector<double>& eta_a, const std::vector<double>& eta_b) {
    ComputeLambdas();
    st_.started = true;
    // Seed first: with a colliding q_b the free prefix still comes from this queue.
    st_.heap.clear();
    for (uint32_t p = 0; p < pairs_.size(); ++p) Push(0.0, 1.0, p, eta_a[p], eta_b[p]);
    for (uint32_t p = 0; p < pairs_.size(); ++p) {
      if (eta_a[p] == 0.0 || eta_b[p] == 0.0) {
        Collide(eta_a[p] == 0.0 ? 0.0 : 1.0, p);
        return false;
      }
    }
    return true;
  }

  double TopPriority() const { return st_.heap.empty() ? -std::numeric_limits<double>::infinity() : st_.heap[0].priority; }

  // One iteration of Fig. 2's loop.
  Status Step() {
    if (st_.heap.empty()) return Status::kFree;
    std::pop_heap(st_.heap.begin(), st_.heap.end());
    const QueueEntry e = st_.heap.back();
    st_.heap.pop_back();
    ++work.queue_pops;
    if (CertifiedSeparated(SubLambda(e.pair, e.t1, e.t2), e.eta1, e.eta2))  // inequality (1)
      return st_.heap.empty() ? Status::kFree : Status::kOpen;
    const double tm = 0.5 * (e.t1 + e.t2);
    if (!(e.t1 < tm && tm < e.t2)) {  // floating-point resolution reached: keep the entry
      st_.heap.push_back(e);
      std::push_heap(st_.heap.begin(), st_.heap.end());
      return Status::kStuck;
    }
    const double em = Eta(tm, e.pair);
    if (em == 0.0) {
      st_.heap.push_back(e);  // still uncertified: the free prefix must see it
      std::push_heap(st_.heap.begin(), st_.heap.end());
      Collide(tm, e.pair);
      return Status::kColliding;
    }
    Push(e.t1, tm, e.pair, e.eta1, em);
    Push(tm, e.t2, e.pair, em, e.eta2);
    return Status::kOpen;
  }

  // The certified-free prefix (METHOD.md 8): every sub-segment not in the queue is certified
  // for every pair, so the prefix is the smallest t1 left in the queue. To extend it, the
  // entries are worked in order of t1 for at most `budget` pops; a collision caps it.
  // Works on a copy of the queue: the cached state keeps the priority order.
  double FreePrefix(double cap, uint64_t budget, bool* proved_free) {
    std::vector<QueueEntry> q = st_.heap;
    auto later = [](const QueueEntry& a, const QueueEntry& b) { return a.t1 > b.t1; };
    std::make_heap(q.begin(), q.end(), later);
    for (uint64_t n = 0; n < budget && !q.empty() && q.front().t1 < cap; ++n) {
      std::pop_heap(q.begin(), q.end(), later);
      const QueueEntry e = q.back();
      q.pop_back();
      ++work.queue_pops;
      if (CertifiedSeparated(SubLambda(e.pair, e.t1, e.t2), e.eta1, e.eta2)) continue;
      const double tm = 0.5 * (e.t1 + e.t2);
      if (!(e.t1 < tm && tm < e.t2)) {
        cap = std::min(cap, e.t1);
        break;
      }
      const double em = Eta(tm, e.pair);
      for (const QueueEntry& half : {QueueEntry{e.t1, tm, e.eta1, em, 0, e.pair, 0},
                                     QueueEntry{tm, e.t2, em, e.eta2, 0, e.pair, 0}}) {
        if (half.t1 == tm && em == 0.0) continue;  // starts at a collision: cannot extend
        q.push_back(half);
        std::push_heap(q.begin(), q.end(), later);
      }
      if (em == 0.0) cap = std::min(cap, tm);
    }
    double prefix = cap;
    for (const QueueEntry& e : q) prefix = std::min(prefix, e.t1);
    if (proved_free != nullptr) *proved_free = q.empty() && cap >= 1.0;
    return prefix;
  }

  void Collide(double t, uint32_t p) {
    st_.verdict = Verdict::kColliding;
    st_.witness.t = t;
    st_.witness.a = pairs_[p].a;
    st_.witness.b = pairs_[p].b;
    CheckerWorkspace::Interpolate(st_.q_a, st_.q_b, t, st_.witness.q);
  }

  CheckStats work;  // spent in this query on this segment

 private:
  const CompiledScene& scene_;
  const CheckOptions& o_;
  CheckerWorkspace& ws_;
  SegmentState& st_;
  uint32_t id_;
  std::span<const flat::PairRecord> pairs_;
};

// eta of every candidate pair at one configuration (a waypoint).
std::vector<double> EtaAll(const CompiledScene& scene, const CheckOptions& o, CheckerWorkspace& ws, const Config& q,
                           CheckStats& stats) {
  std::vector<Pose> X;
  ForwardKinematics(scene, q.data(), X);
  ++stats.fk_configs;
  std::vector<double> eta(scene.pairs_for(o.epsilon + o.clearance).size());
  for (uint32_t p = 0; p < eta.size(); ++p) eta[p] = internal::PairEta(scene, o, X, p, ws.distance, stats);
  return eta;
}

std::optional<std::string> ValidateOptions(const CheckOptions& o) {
  auto bad = [](double v) { return !(v >= 0.0) || !std::isfinite(v); };
  if (bad(o.epsilon)) return "epsilon must be a finite number >= 0";
  if (bad(o.clearance)) return "clearance must be a finite number >= 0";
  if (bad(o.delta)) return "delta must be a finite number >= 0";
  if (bad(o.max_seconds)) return "max_seconds must be a finite number >= 0";
  return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------------------------------

DynamicChecker::DynamicChecker(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache)
    : scene_(std::move(scene)), cache_(std::move(cache)) {
  ADCC_DEMAND(scene_ != nullptr && scene_->valid());
}

CheckResult DynamicChecker::CheckSegment(const Config& q_a, const Config& q_b, const CheckOptions& options,
                                         CheckerWorkspace& ws, const CheckControl& control) const {
  return CheckPath({q_a, q_b}, options, ws, control);
}

bool DynamicChecker::CheckMotion(const Config& q_a, const Config& q_b, const CheckOptions& options,
                                 CheckerWorkspace& ws, Config& last_valid, double& last_fraction) const {
  const CheckResult r = CheckSegment(q_a, q_b, options, ws);
  last_fraction = r.verdict == Verdict::kFree ? 1.0 : r.verdict == Verdict::kColliding ? r.free_prefix : 0.0;
  if (r.verdict == Verdict::kInvalid) {
    last_valid = q_a;
  } else {
    CheckerWorkspace::Interpolate(q_a, q_b, last_fraction, last_valid);
  }
  return r.verdict == Verdict::kFree;
}

CheckResult DynamicChecker::CheckPath(const std::vector<Config>& waypoints, const CheckOptions& o,
                                      CheckerWorkspace& ws, const CheckControl& control) const {
  const auto t0 = Clock::now();
  const CompiledScene& scene = *scene_;
  CheckResult result;
  auto finish = [&](CheckResult& r) -> CheckResult& {
    r.stats.time_ns = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
    if (r.verdict == Verdict::kInvalid) {
      r.error = ErrorCode::kInvalidArgument;
      r.free_prefix = 0.0;
    }
    return r;
  };
  if (auto msg = ValidateOptions(o)) {
    result.verdict = Verdict::kInvalid;
    result.message = *msg;
    return finish(result);
  }
  if (waypoints.size() < 2) {
    result.verdict = Verdict::kInvalid;
    result.message = "a path needs at least 2 waypoints, got " + std::to_string(waypoints.size());
    return finish(result);
  }
  try {
    for (size_t i = 0; i < waypoints.size(); ++i)
      scene.ValidateConfig(waypoints[i], waypoints.size() == 2 ? (i == 0 ? "q_a" : "q_b") : "waypoint " + std::to_string(i));
  } catch (const ConfigurationError& e) {
    result.verdict = Verdict::kInvalid;
    result.message = e.what();
    return finish(result);
  }
  if (o.method == CheckMethod::kFixed) {
    result = internal::FixedResolutionPath(scene, waypoints, o, control, ws);
    return finish(result);
  }
  if (o.method == CheckMethod::kRefined) {
    result = internal::RefinedPath(scene, waypoints, o, control, ws);
    return finish(result);
  }

  const size_t nseg = waypoints.size() - 1;
  ws.ClearPoses();  // segment ids below are local to this query
  std::vector<std::shared_ptr<SegmentState>> states(nseg);
  std::vector<QueueCacheKey> keys(nseg);
  const bool caching = o.use_cache && cache_ != nullptr;
  const SceneId& scene_id = scene.id();
  for (size_t s = 0; s < nseg; ++s) {
    if (caching) {
      keys[s] = QueueCache::MakeKey(scene_id, waypoints[s], waypoints[s + 1], o);
      states[s] = cache_->Take(keys[s]);
      if (states[s] != nullptr) {
        ++result.stats.cache_hits;
        result.stats.resumed_entries += states[s]->heap.size();
      }
    }
    if (states[s] == nullptr) {
      states[s] = std::make_shared<SegmentState>();
      states[s]->q_a = waypoints[s];
      states[s]->q_b = waypoints[s + 1];
    }
  }
  std::vector<AdaptiveSearch> search;
  search.reserve(nseg);
  for (size_t s = 0; s < nseg; ++s) search.emplace_back(scene, o, ws, *states[s], static_cast<uint32_t>(s));

  int colliding = -1;
  auto put_back = [&] {
    for (size_t s = 0; s < nseg; ++s) {
      states[s]->work += search[s].work;
      result.stats += search[s].work;
      if (caching && states[s]->started) cache_->Put(keys[s], states[s]);
    }
  };
  // A segment already known to collide answers at once (with its stored prefix).
  bool known_collision = false;
  for (size_t s = 0; s < nseg && colliding < 0; ++s)
    if (states[s]->verdict == Verdict::kColliding) {
      colliding = static_cast<int>(s);
      known_collision = true;
    }

  // Endpoints first (Fig. 2 assumes free endpoints): eta of every pair at every waypoint that
  // an unstarted segment needs, shared by the two segments that meet there.
  std::vector<std::vector<double>> eta_at(waypoints.size());
  for (size_t s = 0; s < nseg && colliding < 0; ++s) {
    if (states[s]->started) continue;
    for (size_t w : {s, s + 1})
      if (eta_at[w].empty()) eta_at[w] = EtaAll(scene, o, ws, waypoints[w], result.stats);
    if (!search[s].Start(eta_at[s], eta_at[s + 1])) colliding = static_cast<int>(s);
  }

  // The path queue (II-D) over the segments still open.
  internal::PathRun run;
  if (colliding < 0) {
    std::vector<char> open(nseg, 0);
    for (size_t s = 0; s < nseg; ++s)
      if (!states[s]->finished()) {
        if (states[s]->heap.empty()) {
          states[s]->verdict = Verdict::kFree;  // a resumed segment whose queue had emptied
          states[s]->free_prefix = 1.0;
        } else {
          open[s] = 1;
        }
      }
    auto spent_bv = [&] {
      uint64_t b = result.stats.bv_tests;
      for (const auto& s : search) b += s.work.bv_tests;
      return b;
    };
    auto on_free = [&](uint32_t s) {
      states[s]->verdict = Verdict::kFree;
      states[s]->free_prefix = 1.0;
    };
    run = internal::RunPathQueue(search, open, o, control, t0, spent_bv, on_free);
    colliding = run.colliding;
  }

  if (colliding >= 0) {
    SegmentState& st = *states[colliding];
    result.verdict = Verdict::kColliding;
    result.witness = st.witness;
    result.witness->segment = colliding;
    if (o.free_prefix) {
      // Certified prefix in segment units: segments before the colliding one are worked in
      // order (bounded) until one is not certified in full.
      const uint64_t budget = std::max<uint64_t>(4096, 4 * (result.stats.queue_pops + 1));
      double prefix = 0.0;
      for (int s = 0; s <= colliding; ++s) {
        SegmentState& ss = *states[s];
        if (s < colliding && ss.verdict == Verdict::kFree) {
          prefix += 1.0;
          continue;
        }
        if (!ss.started) break;
        bool proved_free = false;
        const double cap = s == colliding ? ss.witness.t : 1.0;
        const double p = s == colliding && known_collision ? ss.free_prefix  // the cached answer
                                                           : search[s].FreePrefix(cap, budget, &proved_free);
        if (s == colliding) ss.free_prefix = p;
        if (s < colliding && proved_free) {
          ss.verdict = Verdict::kFree;
          ss.free_prefix = 1.0;
          ss.heap.clear();
          prefix += 1.0;
          continue;
        }
        prefix += p;
        break;
      }
      result.free_prefix = prefix;
    } else {
      result.free_prefix = 0.0;
    }
    // A colliding segment's answer is final: its queue is not needed any more.
    st.heap.clear();
    st.heap.shrink_to_fit();
  } else if (!run.decided()) {
    internal::SetUndecided(run, control, result);
  } else {
    result.verdict = Verdict::kFree;
    result.free_prefix = static_cast<double>(nseg);
  }
  if (nseg == 1 && result.verdict != Verdict::kFree) result.free_prefix = std::min(result.free_prefix, 1.0);
  if (nseg == 1 && result.verdict == Verdict::kFree) result.free_prefix = 1.0;
  put_back();
  return finish(result);
}

}  // namespace adcc
