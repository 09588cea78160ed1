// The budget, cancel flag and progress reports every planner of planner/ shares.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "adcc/base/format.h"
#include "adcc/planner/path_checker.h"
#include "adcc/planner/plan_types.h"

namespace adcc::internal {

class PlanClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PlanClock(const PlanControl& control) : control_(control), t0_(Clock::now()), last_report_(t0_) {
    if (control.max_seconds > 0)
      deadline_ = t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(control.max_seconds));
  }

  /// What the checker is given: the run's cancel flag and deadline.
  PathCheckControl check_control() const {
    PathCheckControl c;
    c.cancel = control_.cancel;
    c.deadline = deadline_;
    return c;
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  /// Why the run must stop now, if it must (cancel wins over the time limit).
  std::optional<PlanStatus> Stopped() const {
    if (control_.cancel != nullptr && control_.cancel->load(std::memory_order_relaxed)) return PlanStatus::kCancelled;
    if (Clock::now() > deadline_) return PlanStatus::kTimeLimit;
    return std::nullopt;
  }
  std::string StopMessage() const {
    if (control_.cancel != nullptr && control_.cancel->load(std::memory_order_relaxed)) return "cancelled";
    return "no path within the time limit of " + FormatNumber(control_.max_seconds) + " s";
  }

  /// Updates progress.seconds; calls the progress callback when its period has passed (always
  /// when `final`).
  void Report(PlanProgress& progress, bool final) {
    const Clock::time_point now = Clock::now();
    progress.seconds = std::chrono::duration<double>(now - t0_).count();
    if (!control_.on_progress) return;
    if (final || now - last_report_ >= std::chrono::duration<double>(control_.progress_period_s)) {
      last_report_ = now;
      control_.on_progress(progress);
    }
  }

 private:
  const PlanControl& control_;
  Clock::time_point t0_, last_report_;
  Clock::time_point deadline_ = Clock::time_point::max();
};

}  // namespace adcc::internal
