// The path queue of II-D, shared by the adaptive and refined checkers: one entry per open
// segment, keyed by the priority of that segment's top queue entry, so that the entry most
// likely to collide anywhere on the path is worked first.
#pragma once

#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "adcc/checker/check_types.h"

namespace adcc::internal {

struct PathRun {
  int colliding = -1;          ///< segment found colliding, or -1
  bool stuck = false;          ///< some segment hit floating-point resolution
  bool out_of_budget = false;  ///< work or time budget exhausted
  bool stopped = false;        ///< cancelled or past the deadline (CheckControl)
  bool decided() const { return colliding >= 0 || !(stuck || out_of_budget || stopped); }
};

/// Fills an undecided result's verdict, error code and message from how the run ended.
inline void SetUndecided(const PathRun& run, const CheckControl& control, CheckResult& r) {
  r.verdict = Verdict::kUndecided;
  r.free_prefix = 0.0;
  if (run.stopped) {
    r.error = control.stop_reason();
    r.message = r.error == ErrorCode::kCancelled ? "cancelled before the path was decided"
                                                 : "the request's deadline passed before the path was decided";
  } else if (run.out_of_budget) {
    r.error = ErrorCode::kBudgetExhausted;
    r.message = "work or time budget exhausted (raise max_bv_tests / max_seconds, or epsilon)";
  } else {
    r.error = ErrorCode::kResolutionLimit;
    r.message = "bisection reached floating-point resolution near a grazing contact (use epsilon > 0)";
  }
}

enum class StepStatus { kOpen, kFree, kColliding, kStuck };

/// Whether a query that started at `t0` and has spent `spent_bv` BV tests is past its work or
/// time budget (CheckOptions::max_bv_tests, max_seconds; 0 = none).
inline bool BudgetSpent(const CheckOptions& o, std::chrono::steady_clock::time_point t0, uint64_t spent_bv) {
  if (o.max_bv_tests > 0 && spent_bv > o.max_bv_tests) return true;
  return o.max_seconds > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.max_seconds;
}

/// Works the open segments (`open[s]`) of `search` until one collides, all are decided, or
/// the budget runs out or `control` asks to stop. `Search` has `StepStatus Step()` and `double TopPriority()`;
/// `spent_bv()` returns the BV tests spent so far; `on_free(s)` marks segment s free.
template <typename Search, typename SpentBv, typename OnFree>
PathRun RunPathQueue(std::vector<Search>& search, const std::vector<char>& open, const CheckOptions& o,
                     const CheckControl& control, std::chrono::steady_clock::time_point t0, SpentBv spent_bv,
                     OnFree on_free) {
  PathRun run;
  std::vector<std::pair<double, uint32_t>> queue;
  for (uint32_t s = 0; s < search.size(); ++s)
    if (open[s]) queue.emplace_back(search[s].TopPriority(), s);
  std::make_heap(queue.begin(), queue.end());
  uint64_t steps = 0;
  while (!queue.empty()) {
    if ((++steps & 255) == 0) {
      if (BudgetSpent(o, t0, spent_bv())) {
        run.out_of_budget = true;
        return run;
      }
      if (control.stop_requested()) {
        run.stopped = true;
        return run;
      }
    }
    std::pop_heap(queue.begin(), queue.end());
    const uint32_t s = queue.back().second;
    queue.pop_back();
    switch (search[s].Step()) {
      case StepStatus::kColliding:
        run.colliding = static_cast<int>(s);
        return run;
      case StepStatus::kStuck:
        run.stuck = true;  // this segment cannot be decided; others may still collide
        break;
      case StepStatus::kFree:
        on_free(s);
        break;
      case StepStatus::kOpen:
        queue.emplace_back(search[s].TopPriority(), s);
        std::push_heap(queue.begin(), queue.end());
        break;
    }
  }
  return run;
}

}  // namespace adcc::internal
