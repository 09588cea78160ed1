#include "checker/detail/fixed_resolution.h"

#include <chrono>
#include <deque>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/cell_certificate.h"
#include "adcc/proximity/static_check.h"
#include "checker/detail/path_queue.h"

namespace adcc::internal {
namespace {

// All candidate pairs at q by OBB collision; the first colliding pair, or -1.
// Pairs whose cell certificate holds q (motion/cell_certificate.h) are proven apart there and
// skipped, when `use_cells`.
int CollidingPair(const CompiledScene& scene, const Config& q, bool use_cells, CheckerWorkspace& ws,
                  std::vector<Pose>& X, CheckStats& stats) {
  ForwardKinematics(scene, q.data(), X);
  ++stats.fk_configs;
  CheckStats c;
  int hit = -1;
  const auto pairs = scene.pairs_for(0.0);  // overlap tests: pruned pairs never overlap
  for (size_t p = 0; p < pairs.size() && hit < 0; ++p) {
    if (use_cells && CellLevelAt(scene, static_cast<uint32_t>(p), q.data()) > 0.0) continue;
    const Pose X_AB = X[scene.objects()[pairs[p].a].frame].inverse() * X[scene.objects()[pairs[p].b].frame];
    ++stats.distance_queries;
    if (ObbCollide(scene, pairs[p].a, pairs[p].b, X_AB, c, ws.stack)) hit = static_cast<int>(p);
  }
  stats.bv_tests += c.bv_tests;
  stats.tri_tests += c.tri_tests;
  return hit;
}

}  // namespace

CheckResult FixedResolutionPath(const CompiledScene& scene, const std::vector<Config>& waypoints,
                                const CheckOptions& o, const CheckControl& control, CheckerWorkspace& ws) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckResult r;
  std::vector<Pose> X;
  Config q;
  auto collide_at = [&](size_t seg, double t, int pair) {
    r.verdict = Verdict::kColliding;
    r.error = ErrorCode::kOk;
    Witness& w = r.witness.emplace();
    w.segment = static_cast<int32_t>(seg);
    w.t = t;
    CheckerWorkspace::Interpolate(waypoints[seg], waypoints[seg + 1], t, w.q);
    w.a = scene.pairs()[pair].a;
    w.b = scene.pairs()[pair].b;
    r.free_prefix = 0.0;  // sampling certifies nothing
  };
  // Endpoints first.
  for (size_t w = 0; w < waypoints.size(); ++w) {
    const int hit = CollidingPair(scene, waypoints[w], o.use_cells, ws, X, r.stats);
    if (hit >= 0) {
      const size_t seg = w == 0 ? 0 : w - 1;
      collide_at(seg, w == 0 ? 0.0 : 1.0, hit);
      return r;
    }
  }
  uint64_t steps = 0;
  for (size_t seg = 0; seg + 1 < waypoints.size(); ++seg) {
    const Config& q_a = waypoints[seg];
    const Config& q_b = waypoints[seg + 1];
    const double length = (q_b - q_a).norm();
    std::deque<std::pair<double, double>> fifo{{0.0, 1.0}};  // breadth-first: longest first
    while (!fifo.empty()) {
      const auto [t1, t2] = fifo.front();
      fifo.pop_front();
      if ((t2 - t1) * length <= o.delta) continue;  // resolution reached
      const double tm = 0.5 * (t1 + t2);
      if (!(t1 < tm && tm < t2)) continue;
      if ((++steps & 255) == 0) {
        if (BudgetSpent(o, t0, r.stats.bv_tests)) {
          r.verdict = Verdict::kUndecided;
          r.error = ErrorCode::kBudgetExhausted;
          r.message = "work or time budget exhausted before the resolution was reached";
          r.free_prefix = 0.0;
          return r;
        }
        if (control.stop_requested()) {
          PathRun stopped;
          stopped.stopped = true;
          SetUndecided(stopped, control, r);
          return r;
        }
      }
      CheckerWorkspace::Interpolate(q_a, q_b, tm, q);
      const int hit = CollidingPair(scene, q, o.use_cells, ws, X, r.stats);
      if (hit >= 0) {
        collide_at(seg, tm, hit);
        return r;
      }
      fifo.emplace_back(t1, tm);
      fifo.emplace_back(tm, t2);
    }
  }
  r.verdict = Verdict::kFree;  // at resolution delta only: not a certificate
  r.error = ErrorCode::kOk;
  r.free_prefix = static_cast<double>(waypoints.size() - 1);
  if (waypoints.size() == 2) r.free_prefix = 1.0;
  return r;
}

}  // namespace adcc::internal
