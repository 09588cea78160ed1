#include "adcc/planner/path_smoothing.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "adcc/base/errors.h"
#include "detail/plan_clock.h"

namespace adcc {
namespace {

// A point along a path by length: segment `seg` at fraction t (t = 0 and 1 are the waypoints
// themselves, bit for bit).
struct PathPoint {
  size_t seg = 0;
  double t = 0;
  Config q;
};

class PathByLength {
 public:
  explicit PathByLength(const std::vector<Config>& path) : path_(path), cum_(path.size(), 0.0) {
    for (size_t i = 1; i < path.size(); ++i) cum_[i] = cum_[i - 1] + (path[i] - path[i - 1]).norm();
  }
  double length() const { return cum_.back(); }
  PathPoint At(double s) const {
    s = std::clamp(s, 0.0, length());
    // The segment holding s: the last i with cum_[i] <= s (zero-length segments are skipped).
    size_t seg = static_cast<size_t>(std::upper_bound(cum_.begin(), cum_.end(), s) - cum_.begin());
    seg = std::min(seg == 0 ? 0 : seg - 1, path_.size() - 2);
    const double len = cum_[seg + 1] - cum_[seg];
    const double t = len > 0 ? std::clamp((s - cum_[seg]) / len, 0.0, 1.0) : 0.0;
    PathPoint p{seg, t, {}};
    p.q = t == 0.0 ? path_[seg] : t == 1.0 ? path_[seg + 1] : Config(path_[seg] + t * (path_[seg + 1] - path_[seg]));
    return p;
  }

 private:
  const std::vector<Config>& path_;
  std::vector<double> cum_;
};

// The path with the section between a and b (a before b, on different segments) replaced by
// the straight segment a -> b.
std::vector<Config> Shortcut(const std::vector<Config>& path, const PathPoint& a, const PathPoint& b) {
  std::vector<Config> out(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(a.seg) + 1);
  if (a.t > 0) out.push_back(a.q);
  if (b.t < 1) out.push_back(b.q);
  out.insert(out.end(), path.begin() + static_cast<std::ptrdiff_t>(b.seg) + 1, path.end());
  return out;
}

}  // namespace

SmoothingResult ShortcutSmoothing(PathChecker& checker, const std::vector<Config>& path,
                                  const SmoothingOptions& options, const PlanControl& control) {
  internal::PlanClock clock(control);
  SmoothingResult result;
  result.path = path;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.final_length = PathLength(result.path);
    clock.Report(result.progress, true);
    return result;
  };
  if (path.size() < 2) return finish(PlanStatus::kInvalidQuery, "a path needs at least 2 waypoints, got " +
                                                                      std::to_string(path.size()));
  try {
    for (size_t i = 0; i < path.size(); ++i) checker.space().Validate(path[i], "waypoint " + std::to_string(i));
  } catch (const InputError& e) {
    return finish(PlanStatus::kInvalidQuery, e.what());
  }
  result.initial_length = PathLength(path);
  std::mt19937_64 rng(options.seed);
  PlanStatus status = PlanStatus::kSolved;
  std::string message;

  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    if (auto stop = clock.Stopped()) {
      status = *stop;
      message = clock.StopMessage();
      break;
    }
    clock.Report(result.progress, false);
    ++result.progress.iterations;
    const PathByLength by_length(result.path);
    const double length = by_length.length();
    if (!(length > 0)) break;
    const double s_p = std::uniform_real_distribution<double>(0, length)(rng);
    double s_a = 0.5 * s_p, s_b = 0.5 * (s_p + length);
    // The recursion of V-E: halve towards p until a shortcut passes or a and b meet.
    while (s_b - s_a >= options.min_span_fraction * length) {
      const PathPoint a = by_length.At(s_a), b = by_length.At(s_b);
      if (a.seg == b.seg) break;  // already one straight piece between them
      ++result.progress.candidates;
      // The replacement whole: the pieces of the two cut segments that stay ([w, a] and
      // [b, w']) are certified with the shortcut. They lie on certified segments, but a and b
      // are rounded points of them, and a checker with a clearance threshold may call a piece
      // "colliding" that its whole segment passed (epsilon is conservative: a bisection point
      // of the piece can fall where the whole segment's never did). Checked here, every
      // segment of the smoothed path has been certified as it stands.
      std::vector<Config> replacement;
      if (a.t > 0) replacement.push_back(result.path[a.seg]);
      replacement.push_back(a.q);
      replacement.push_back(b.q);
      if (b.t < 1) replacement.push_back(result.path[b.seg + 1]);
      result.progress.segments_checked += replacement.size() - 1;
      const CheckResult r = checker.CheckPath(replacement, options.check, clock.check_control());
      result.check_stats += r.stats;
      if (r.verdict == Verdict::kFree) {
        result.path = Shortcut(result.path, a, b);
        ++result.shortcuts;
        break;
      }
      if (r.verdict == Verdict::kInvalid) return finish(PlanStatus::kCheckerFailed, "a shortcut was refused: " + r.message);
      if (r.verdict == Verdict::kUndecided && (r.error == ErrorCode::kCancelled || r.error == ErrorCode::kDeadlineExceeded))
        break;  // the loop's stop check says which
      if (r.verdict == Verdict::kUndecided && r.error == ErrorCode::kUnavailable)
        return finish(PlanStatus::kCheckerFailed, "the checker is unavailable: " + r.message);
      s_a = 0.5 * (s_a + s_p);
      s_b = 0.5 * (s_b + s_p);
    }
  }

  // Every segment was certified as it stands when it was made; the whole is checked once more
  // (the same segments, so it passes unless the checker is not deterministic).
  if (options.certify_result && result.shortcuts > 0 && status == PlanStatus::kSolved) {
    const CheckResult r = checker.CheckPath(result.path, options.check, clock.check_control());
    result.check_stats += r.stats;
    ++result.progress.candidates;
    if (r.verdict != Verdict::kFree) {
      std::string why = VerdictName(r.verdict);
      result.path = path;
      return finish(PlanStatus::kCheckerFailed,
                    "the smoothed path did not certify whole (" + why + "); the input path is returned");
    }
  }
  return finish(status, message);
}

RandomWalkResult RandomWalk(PathChecker& checker, const Config& start, const RandomWalkOptions& options,
                            const PlanControl& control) {
  internal::PlanClock clock(control);
  RandomWalkResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    clock.Report(result.progress, true);
    return result;
  };
  const PlanningSpace& space = checker.space();
  try {
    space.Validate(start, "start");
  } catch (const InputError& e) {
    return finish(PlanStatus::kInvalidQuery, e.what());
  }
  // The joint groups a step draws from (one of every joint by default), validated here so that
  // a bad index is an error naming it rather than an out-of-range write.
  std::vector<std::vector<size_t>> groups = options.joint_groups;
  if (groups.empty()) {
    groups.emplace_back(space.dof());
    std::iota(groups.front().begin(), groups.front().end(), size_t{0});
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty())
      return finish(PlanStatus::kInvalidQuery, "joint_groups[" + std::to_string(g) + "] is empty");
    for (size_t k = 0; k < groups[g].size(); ++k)
      if (groups[g][k] >= space.dof())
        return finish(PlanStatus::kInvalidQuery, "joint_groups[" + std::to_string(g) + "][" + std::to_string(k) +
                                                     "] = " + std::to_string(groups[g][k]) + " is not a joint (" +
                                                     std::to_string(space.dof()) + " joints)");
  }
  CheckOptions check = options.check;
  check.use_cache = false;  // each step is checked once
  check.free_prefix = false;
  {
    std::vector<CheckResult> r = checker.CheckConfigs({start}, check, clock.check_control());
    if (r.empty() || r.front().verdict != Verdict::kFree)
      return finish(PlanStatus::kInvalidQuery,
                    "start is not free (" + std::string(r.empty() ? "no answer" : VerdictName(r.front().verdict)) + ")");
  }
  result.path.push_back(start);
  if (options.done && options.done(start)) return finish(PlanStatus::kSolved, "");
  const VecX range = space.upper - space.lower;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1, 1), coin(0, 1);
  Config q = start;
  double u = options.potential ? options.potential(q) : 0.0;
  for (uint64_t step = 0; step < options.max_steps; ++step) {
    if (auto stop = clock.Stopped()) return finish(*stop, clock.StopMessage());
    clock.Report(result.progress, false);
    ++result.progress.iterations;
    Config next = q;
    std::vector<size_t>& group = groups[groups.size() == 1 ? 0 : std::uniform_int_distribution<size_t>(0, groups.size() - 1)(rng)];
    size_t moved = group.size();
    if (options.joints_per_step > 0 && options.joints_per_step < group.size()) {
      // A partial Fisher-Yates shuffle: the group's first `moved` entries become the sample.
      moved = options.joints_per_step;
      for (size_t k = 0; k < moved; ++k)
        std::swap(group[k], group[std::uniform_int_distribution<size_t>(k, group.size() - 1)(rng)]);
    }
    for (size_t k = 0; k < moved; ++k) {
      const auto j = static_cast<Eigen::Index>(group[k]);
      next[j] = std::clamp(q[j] + options.step * range[j] * unit(rng), space.lower[j], space.upper[j]);
    }
    double u_next = 0;
    if (options.potential) {
      u_next = options.potential(next);
      const double rise = u_next - u;
      if (rise > 0 && coin(rng) >= std::exp(-rise / options.temperature)) continue;  // not worth a check
    }
    ++result.segments_tested;
    ++result.progress.segments_checked;
    const CheckResult r = checker.CheckPath({q, next}, check, clock.check_control());
    result.check_stats += r.stats;
    if (r.verdict == Verdict::kInvalid) return finish(PlanStatus::kCheckerFailed, "a step was refused: " + r.message);
    if (r.verdict == Verdict::kUndecided && r.error == ErrorCode::kUnavailable)
      return finish(PlanStatus::kCheckerFailed, "the checker is unavailable: " + r.message);
    if (r.verdict != Verdict::kFree) {
      ++result.progress.segments_rejected;
      continue;
    }
    q = std::move(next);
    u = u_next;
    result.path.push_back(q);
    ++result.progress.milestones;
    if (options.done && options.done(q)) return finish(PlanStatus::kSolved, "");
  }
  return finish(PlanStatus::kIterationLimit, "the walk did not reach its goal within " +
                                                 std::to_string(options.max_steps) + " steps");
}

}  // namespace adcc
