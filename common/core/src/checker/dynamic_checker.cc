#include "adcc/checker/dynamic_checker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "adcc/base/errors.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/proximity/detail/pair_view.h"
#include "checker/detail/fixed_resolution.h"
#include "checker/detail/path_queue.h"
#include "checker/detail/adaptive_search.h"
#include "checker/detail/refined_search.h"
#include "checker/detail/segment_bounds.h"
#include "checker/detail/spin_wait.h"
#include "checker/detail/split_run.h"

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

uint32_t CheckerWorkspace::PoseIndex(const CompiledScene& scene, uint32_t segment, double t, const Config& q_a,
                                     const Config& q_b, CheckStats& stats) {
  const Key key{segment, t};
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  if (poses_.size() >= max_cached_configs) ClearPoses();
  Interpolate(q_a, q_b, t, q_);
  poses_.emplace_back();
  axis_distances_.emplace_back();
  ForwardKinematics(scene, q_.data(), poses_.back());
  ++stats.fk_configs;
  const auto index = static_cast<uint32_t>(poses_.size() - 1);
  index_.emplace(key, index);
  return index;
}

const std::vector<Pose>& CheckerWorkspace::Poses(const CompiledScene& scene, uint32_t segment, double t,
                                                 const Config& q_a, const Config& q_b, CheckStats& stats) {
  return poses_[PoseIndex(scene, segment, t, q_a, q_b, stats)];
}

std::pair<const double*, const double*> CheckerWorkspace::AxisDistances(const CompiledScene& scene, uint32_t segment,
                                                                        double t, const Config& q_a, const Config& q_b,
                                                                        uint32_t a, uint32_t b, CheckStats& stats) {
  const uint32_t index = PoseIndex(scene, segment, t, q_a, q_b, stats);
  std::vector<double>& d = axis_distances_[index];
  if (d.empty()) d.assign(scene.motion_term_count(), -1.0);
  auto of = [&](uint32_t object) {
    const flat::ObjectRecord& o = scene.objects()[object];
    double* out = d.data() + o.motion_begin;
    if (o.motion_count > 0 && out[0] < 0.0) adcc::AxisDistances(scene, object, poses_[index], out);
    return static_cast<const double*>(out);
  };
  return {of(a), of(b)};
}

void CheckerWorkspace::ClearPoses() {
  index_.clear();
  poses_.clear();
  axis_distances_.clear();
}

namespace {

using Clock = std::chrono::steady_clock;

std::optional<std::string> ValidateOptions(const CheckOptions& o) {
  auto bad = [](double v) { return !(v >= 0.0) || !std::isfinite(v); };
  if (bad(o.epsilon)) return "epsilon must be a finite number >= 0";
  if (bad(o.clearance)) return "clearance must be a finite number >= 0";
  if (bad(o.delta)) return "delta must be a finite number >= 0";
  if (bad(o.max_seconds)) return "max_seconds must be a finite number >= 0";
  return std::nullopt;
}

// Bad options or configurations: fills `r` (invalid, with a message naming the field) and
// returns true.
bool InvalidRequest(const CompiledScene& scene, const std::vector<Config>& waypoints, const CheckOptions& o,
                    CheckResult& r) {
  r.verdict = Verdict::kInvalid;
  if (auto msg = ValidateOptions(o)) {
    r.message = *msg;
    return true;
  }
  if (waypoints.size() < 2) {
    r.message = "a path needs at least 2 waypoints, got " + std::to_string(waypoints.size());
    return true;
  }
  try {
    for (size_t i = 0; i < waypoints.size(); ++i)
      scene.ValidateConfig(waypoints[i],
                           waypoints.size() == 2 ? (i == 0 ? "q_a" : "q_b") : "waypoint " + std::to_string(i));
  } catch (const ConfigurationError& e) {
    r.message = e.what();
    return true;
  }
  r.verdict = Verdict::kUndecided;  // valid: the checker decides
  return false;
}

CheckResult& Finish(CheckResult& r, Clock::time_point t0) {
  r.stats.time_ns =
      static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
  if (r.verdict == Verdict::kInvalid) {
    r.error = ErrorCode::kInvalidArgument;
    r.free_prefix = 0.0;
  }
  return r;
}

// Whether every waypoint is the first one, bit for bit (a state check: a planner's milestone,
// OMPL's isValid, a zero-length segment).
bool Stationary(const std::vector<Config>& waypoints) {
  for (size_t i = 1; i < waypoints.size(); ++i)
    if (std::memcmp(waypoints[i].data(), waypoints[0].data(), sizeof(double) * size_t(waypoints[0].size())) != 0)
      return false;
  return true;
}

// The enclosing sphere of an object's root RSS (PairView::SphereLower's sphere) in the world
// frame, and the magnitude of the coordinates it was computed from.
struct RootSphere {
  Vec3 centre;
  double radius;
  double magnitude;
};

RootSphere RootSphereAt(const CompiledScene& scene, const std::vector<Pose>& X, uint32_t object) {
  const flat::ObjectRecord& ob = scene.objects()[object];
  const flat::RssNode& root = scene.rss_nodes(ob)[0];
  const Pose& X_WO = X[ob.frame];
  const Vec3 local = internal::PairView::RectCentre(root);
  const double radius = internal::PairView::EnclosingRadius(root);
  return {X_WO * local, radius, X_WO.translation().norm() + local.norm() + 2.0 * radius};
}

// Whether two objects are farther apart than `threshold` by their root spheres alone: the first
// sphere test SeparatedBeyond would make, without the relative pose. Rounding: the centres are
// within a few ulps of the coordinates' magnitude (one rotation, one translation), the gap
// within a few more: far below DistanceSlack of the sum of both magnitudes, which the gap must
// clear besides the threshold (world coordinates may be much larger than the pair's relative
// ones, so the slack is taken of these, not of the pair's).
bool RootSpheresApart(const RootSphere& a, const RootSphere& b, double threshold) {
  const double gap = (a.centre - b.centre).norm() - (a.radius + b.radius);
  return gap > threshold + DistanceSlack(a.magnitude + b.magnitude);
}

// A path that does not move: certified free iff every candidate pair is farther apart than
// epsilon + mu at that one configuration, which both searches' seeds decide alike (the pair's
// cell certificate where it holds q, else GREEDY-DIST's verdict with threshold epsilon + mu:
// PairSeparated, the verdict of PairEta without its value, so that enclosing spheres may
// decide a separated BV pair).
// Nothing moves, so there is no motion bound to meet and no bisection: the configuration
// checked is q itself (no interpolated, rounded configuration), and the only rounding is the
// distance arithmetic's, which DistanceSlack already takes off every lower bound. One pass over
// the pairs, stopping at the first in contact (the bisection seeded both ends and every pair,
// and a zero-length queue entry then needed its rounding allowance below eta, so that at
// epsilon = 0 a state a hair's breadth clear could come out undecided; it is free here).
CheckResult CheckState(const CompiledScene& scene, const std::vector<Config>& waypoints, const CheckOptions& o,
                       const CheckControl& control, CheckerWorkspace& ws) {
  CheckResult result;
  result.free_prefix = 0.0;
  if (control.stop_requested()) {
    internal::PathRun run;
    run.stopped = true;
    internal::SetUndecided(run, control, result);
    return result;
  }
  const Config& q = waypoints[0];
  std::vector<Pose> X;
  ForwardKinematics(scene, q.data(), X);
  ++result.stats.fk_configs;
  const uint32_t npairs = static_cast<uint32_t>(scene.pairs_for(o.epsilon + o.clearance).size());
  // Root spheres once per object: a pair they separate needs neither its relative pose nor a
  // distance query.
  static thread_local std::vector<RootSphere> spheres;
  spheres.resize(scene.objects().size());
  for (uint32_t object = 0; object < spheres.size(); ++object) spheres[object] = RootSphereAt(scene, X, object);
  for (uint32_t p = 0; p < npairs; ++p) {
    if (internal::SeedLevel(scene, o, q, p) > 0.0) continue;  // a cell certificate holds q
    const flat::PairRecord& pr = scene.pairs()[p];
    if (RootSpheresApart(spheres[pr.a], spheres[pr.b], o.epsilon + o.clearance)) {
      ++result.stats.bv_tests;
      continue;
    }
    if (internal::PairSeparated(scene, o, X, p, ws.distance, result.stats)) continue;
    result.verdict = Verdict::kColliding;
    result.error = ErrorCode::kOk;
    result.witness = Witness{0.0, 0, q, pr.a, pr.b};
    return result;
  }
  result.verdict = Verdict::kFree;
  result.error = ErrorCode::kOk;
  result.free_prefix = static_cast<double>(waypoints.size() - 1);
  return result;
}

// The path driver shared by ADAPTIVE- and REFINED-ADAPTIVE-BISECTION (II-D): segment states
// from the partial-queue cache (a segment seen in either direction), endpoints checked first,
// then the path queue over the open segments, then the certified-free prefix, and the states
// back into the cache. `Search` is internal::AdaptiveSearch or internal::RefinedSearch.
template <typename Search>
CheckResult BisectPath(const CompiledScene& scene, const std::vector<Config>& waypoints, const CheckOptions& o,
                       const CheckControl& control, CheckerWorkspace& ws, QueueCache* cache, Clock::time_point t0) {
  CheckResult result;
  const size_t nseg = waypoints.size() - 1;
  ws.ClearPoses();  // segment ids below are local to this query
  std::vector<std::shared_ptr<SegmentState>> states(nseg);
  std::vector<QueueCacheKey> keys(nseg);
  std::vector<char> reversed(nseg, 0);     // cached the other way round (QueueCache::MakeKey)
  std::vector<double> suffix(nseg, -1.0);  // a collision's free prefix from the other end, if known
  const bool caching = o.use_cache && cache != nullptr;
  for (size_t s = 0; s < nseg; ++s) {
    if (caching) {
      bool rev = false;
      keys[s] = QueueCache::MakeKey(scene.id(), waypoints[s], waypoints[s + 1], o, &rev);
      reversed[s] = rev;
      states[s] = cache->Take(keys[s]);
      if (states[s] != nullptr && rev) states[s]->Reverse();
      // A collision known only from the other end has no free prefix from this one: work it
      // afresh when the caller wants the prefix, keeping what is known from the other end.
      if (states[s] != nullptr && states[s]->verdict == Verdict::kColliding && o.free_prefix &&
          states[s]->free_prefix < 0) {
        suffix[s] = states[s]->free_suffix;
        states[s] = nullptr;
      }
      if (states[s] != nullptr) {
        ++result.stats.cache_hits;
        result.stats.resumed_entries += states[s]->queue_size();
      }
    }
    if (states[s] == nullptr) {
      states[s] = std::make_shared<SegmentState>();
      states[s]->q_a = waypoints[s];
      states[s]->q_b = waypoints[s + 1];
      states[s]->free_suffix = suffix[s];
    }
  }
  std::vector<Search> search;
  search.reserve(nseg);
  for (size_t s = 0; s < nseg; ++s) search.emplace_back(scene, o, ws, *states[s], static_cast<uint32_t>(s));

  int colliding = -1;
  auto put_back = [&] {
    for (size_t s = 0; s < nseg; ++s) {
      states[s]->work += search[s].work;
      result.stats += search[s].work;
      if (!caching || !states[s]->started) continue;
      if (reversed[s]) states[s]->Reverse();  // stored in the key's direction
      cache->Put(keys[s], states[s]);
    }
  };
  // A segment already known to collide answers at once (with its stored prefix).
  bool known_collision = false;
  for (size_t s = 0; s < nseg && colliding < 0; ++s)
    if (states[s]->verdict == Verdict::kColliding) {
      colliding = static_cast<int>(s);
      known_collision = true;
    }

  // Endpoints first (Fig. 2 assumes free endpoints): what every pair needs at every waypoint
  // that an unstarted segment needs, shared by the two segments that meet there.
  std::vector<std::optional<typename Search::Seed>> seed_at(waypoints.size());
  if (nseg == 1 && colliding < 0 && !states[0]->started && control.idle_workers != nullptr) {
    // One segment and a worker idle: its two endpoints' seeds at once (split_run.h).
    CheckStats seeding[2];
    internal::ShareIndices(2, control.idle_workers, ws, [&](size_t w, CheckerWorkspace& on) {
      seed_at[w] = Search::SeedAt(scene, o, on, waypoints[w], seeding[w]);
    });
    result.stats += seeding[0];
    result.stats += seeding[1];
  }
  for (size_t s = 0; s < nseg && colliding < 0; ++s) {
    if (states[s]->started) continue;
    for (size_t w : {s, s + 1})
      if (!seed_at[w]) seed_at[w] = Search::SeedAt(scene, o, ws, waypoints[w], result.stats);
    if (!search[s].Start(*seed_at[s], *seed_at[s + 1])) colliding = static_cast<int>(s);
  }
  seed_at.clear();

  auto spent_bv = [&] {
    uint64_t b = result.stats.bv_tests;
    for (const auto& s : search) b += s.work.bv_tests;
    return b;
  };
  // The path queue (II-D) over the segments still open.
  internal::PathRun run;
  if (colliding < 0) {
    std::vector<char> open(nseg, 0);
    for (size_t s = 0; s < nseg; ++s)
      if (!states[s]->finished()) {
        if (states[s]->queue_empty()) {
          states[s]->verdict = Verdict::kFree;  // a resumed segment whose queue had emptied
          states[s]->free_prefix = 1.0;
        } else {
          open[s] = 1;
        }
      }
    auto on_free = [&](uint32_t s) {
      states[s]->verdict = Verdict::kFree;
      states[s]->free_prefix = 1.0;
      states[s]->ReleaseQueue();
    };
    if (nseg == 1 && open[0] && control.idle_workers != nullptr) {
      // One segment, and workers to share it with (split_run.h): the same search, its queue
      // halved by time whenever a worker is idle, and merged back into states[0] at the end.
      auto split = std::make_shared<internal::SplitRun<Search>>(scene, o, control, t0, spent_bv());
      run = split->Run(search[0], *states[0], ws);
      if (run.decided() && run.colliding < 0) on_free(0);
    } else {
      run = internal::RunPathQueue(search, open, o, control, t0, spent_bv, on_free);
    }
    colliding = run.colliding;
  }

  if (colliding >= 0) {
    SegmentState& st = *states[colliding];
    result.verdict = Verdict::kColliding;
    result.error = ErrorCode::kOk;
    result.witness = st.witness;
    result.witness->segment = colliding;
    if (o.free_prefix) {
      // Certified prefix in segment units: segments before the colliding one are worked in
      // order (bounded) until one is not certified in full. Its work counts against the query's
      // budgets and it ends at a cancel or deadline, like the search: cut short, the prefix is
      // only smaller (what is left queued bounds it), never past what is certified.
      const uint64_t budget = std::max<uint64_t>(4096, 4 * (result.stats.queue_pops + 1));
      bool cut = false;
      uint32_t polls = 0;
      auto stop = [&] {
        if (!cut && (++polls & 15) == 0)
          cut = internal::BudgetSpent(o, t0, spent_bv()) || control.stop_requested();
        return cut;
      };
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
                                                           : search[s].FreePrefix(cap, budget, stop, &proved_free);
        // A prefix cut short is not cached: a later query with more budget works it afresh.
        if (s == colliding) ss.free_prefix = cut ? -1.0 : p;
        if (s < colliding && proved_free) {
          ss.verdict = Verdict::kFree;
          ss.free_prefix = 1.0;
          ss.ReleaseQueue();
          prefix += 1.0;
          continue;
        }
        prefix += p;
        break;
      }
      result.free_prefix = prefix;
      if (cut)
        result.message = "the free prefix stopped at the work or time budget, a cancel or the deadline: "
                         "the stretch before the contact may be longer";
    } else {
      result.free_prefix = 0.0;
      if (!known_collision) st.free_prefix = -1.0;  // not computed: a later query asking for it works it afresh
    }
    // A colliding segment's answer is final: its queue is not needed any more.
    st.ReleaseQueue();
  } else if (!run.decided()) {
    internal::SetUndecided(run, control, result);
  } else {
    result.verdict = Verdict::kFree;
    result.error = ErrorCode::kOk;
    result.free_prefix = static_cast<double>(nseg);
  }
  if (nseg == 1 && result.verdict != Verdict::kFree) result.free_prefix = std::min(result.free_prefix, 1.0);
  if (nseg == 1 && result.verdict == Verdict::kFree) result.free_prefix = 1.0;
  put_back();
  return result;
}

// The threads of CheckSegmentOnThreads, lent to the one segment it checks: a worker each for
// workspaces 1.., idle until the segment's split run lends it a piece.
class OwnThreads final : public IdleWorkers {
 public:
  explicit OwnThreads(std::span<CheckerWorkspace> ws) {
    try {
      for (CheckerWorkspace& w : ws) threads_.emplace_back([this, &w] { Loop(w); });
    } catch (...) {  // no thread to be had: stop the started ones, and report it as any throw
      Stop();
      throw;
    }
  }
  ~OwnThreads() override { Stop(); }
  bool Available() const override {
    return idle_.load(std::memory_order_relaxed) > 0 && queued_.load(std::memory_order_relaxed) == 0;
  }
  void Lend(std::function<void(CheckerWorkspace&)> task) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(std::move(task));
      queued_.store(tasks_.size(), std::memory_order_relaxed);
    }
    wake_.notify_one();
  }

 private:
  void Loop(CheckerWorkspace& ws) {
    for (;;) {
      std::function<void(CheckerWorkspace&)> task;
      {
        idle_.fetch_add(1, std::memory_order_relaxed);
        internal::SpinWait(std::chrono::microseconds(100),
                           [&] { return queued_.load(std::memory_order_relaxed) > 0 || stopping_.load(); });
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || !tasks_.empty(); });
        idle_.fetch_sub(1, std::memory_order_relaxed);
        if (stop_) return;  // what is still queued, the lending thread works itself
        task = std::move(tasks_.front());
        tasks_.pop_front();
        queued_.store(tasks_.size(), std::memory_order_relaxed);
      }
      try {
        task(ws);  // the split run catches its own throws; this is the backstop
      } catch (...) {
        ws = CheckerWorkspace();
      }
    }
  }
  void Stop() {
    stopping_.store(true);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void(CheckerWorkspace&)>> tasks_;
  std::atomic<int> idle_{0};
  std::atomic<size_t> queued_{0};
  std::atomic<bool> stopping_{false};  // stop_, for the spin
  bool stop_ = false;
};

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
  CheckOptions o = options;
  o.free_prefix = true;  // last_valid is the end of the certified-free prefix
  const CheckResult r = CheckSegment(q_a, q_b, o, ws);
  last_fraction = r.verdict == Verdict::kFree ? 1.0 : r.verdict == Verdict::kColliding ? r.free_prefix : 0.0;
  if (r.verdict == Verdict::kInvalid) {
    last_valid = q_a;
  } else {
    CheckerWorkspace::Interpolate(q_a, q_b, last_fraction, last_valid);
  }
  return r.verdict == Verdict::kFree;
}

CheckResult DynamicChecker::CheckPath(const std::vector<Config>& waypoints, const CheckOptions& o, CheckerWorkspace& ws,
                                      const CheckControl& control) const {
  const auto t0 = Clock::now();
  const CompiledScene& scene = *scene_;
  CheckResult result;
  if (InvalidRequest(scene, waypoints, o, result)) return Finish(result, t0);
  if (o.method != CheckMethod::kFixed && Stationary(waypoints)) {
    result = CheckState(scene, waypoints, o, control, ws);
    return Finish(result, t0);
  }
  if (o.method == CheckMethod::kFixed) {
    result = internal::FixedResolutionPath(scene, waypoints, o, control, ws);
    return Finish(result, t0);
  }
  result = o.method == CheckMethod::kRefined
               ? BisectPath<internal::RefinedSearch>(scene, waypoints, o, control, ws, cache_.get(), t0)
               : BisectPath<internal::AdaptiveSearch>(scene, waypoints, o, control, ws, cache_.get(), t0);
  return Finish(result, t0);
}

CheckResult DynamicChecker::CheckSegmentOnThreads(const Config& q_a, const Config& q_b, const CheckOptions& options,
                                                  std::span<CheckerWorkspace> workspaces, int parts,
                                                  const CheckControl& control) const {
  if (workspaces.size() <= 1 || options.method == CheckMethod::kFixed) {
    CheckerWorkspace local;
    return CheckSegment(q_a, q_b, options, workspaces.empty() ? local : workspaces[0], control);
  }
  OwnThreads helpers(workspaces.subspan(1));
  CheckControl c = control;
  c.idle_workers = &helpers;
  c.split_after = std::chrono::nanoseconds(0);  // the threads are here for this segment alone
  c.split_parts = parts > 0 ? parts : 64;
  return CheckSegment(q_a, q_b, options, workspaces[0], c);
}

}  // namespace adcc
