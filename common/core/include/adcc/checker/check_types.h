// Requests and results of the dynamic checkers: the types that the service's IDL mirrors.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adcc/base/check_stats.h"
#include "adcc/base/types.h"
#include "adcc/checker/idle_workers.h"
#include "adcc/scene/scene_id.h"

namespace adcc {

enum class CheckMethod : int32_t {
  kAdaptive = 0,  ///< ADAPTIVE-BISECTION (Fig. 2), per object pair, GREEDY-DIST
  kRefined = 1,   ///< REFINED-ADAPTIVE-BISECTION (Section VI), per BV pair
  kFixed = 2,     ///< FIXED-RES-BISECTION, the baseline (may miss collisions)
};
const char* CheckMethodName(CheckMethod m);
/// The method named "adaptive", "refined" or "fixed" (CheckMethodName's names), or nullopt.
std::optional<CheckMethod> ParseCheckMethod(std::string_view name);
/// The names ParseCheckMethod takes, default first: {"refined", "adaptive", "fixed"}.
std::vector<std::string> CheckMethodNames();

enum class Verdict : int32_t {
  kFree = 0,       ///< certified collision-free along the whole segment (path)
  kColliding = 1,  ///< a configuration on it collides, or is closer than epsilon (witness)
  kUndecided = 2,  ///< the work or time budget ran out first (never reported as free)
  kInvalid = 3,    ///< bad input (message says which)
};
const char* VerdictName(Verdict v);

/// Options of one query (request-level; every segment of a batch shares them).
struct CheckOptions {
  /// Refined by default: it does less work than adaptive on every robot cell and builtin
  /// scene measured but fig1a (bench/results/table11.md, peer_ompl.md) and stays cheap at
  /// grazing contacts.
  CheckMethod method = CheckMethod::kRefined;
  /// Clearance threshold epsilon (II-F), workspace units: pairs closer than this count as
  /// colliding. Bounds the work near grazing contacts; 0 demands exactness.
  double epsilon = 1e-3;
  /// Clearance guarantee mu (METHOD.md 8): certify no two objects come closer than mu.
  double clearance = 0.0;
  /// FIXED-RES-BISECTION resolution in c-space (Euclidean norm of the sub-segment).
  double delta = 0.01;
  /// Work budget: BV tests per query (segment or path). 0 = unlimited.
  uint64_t max_bv_tests = 200'000'000;
  /// Time budget per query in seconds. 0 = unlimited.
  double max_seconds = 30.0;
  /// Compute the certified-free prefix of colliding segments (CheckResult::free_prefix).
  /// Opt-in: certifying the stretch before a collision costs 6-13x the time of finding the
  /// collision on the robot cells (bench/results/breakdown.md); without it a colliding
  /// result's free_prefix is 0. Its work counts against max_bv_tests and max_seconds: cut short
  /// by them, the prefix is smaller (still certified) and the result's message says so.
  bool free_prefix = false;
  /// Use (and fill) the partial-queue cache.
  bool use_cache = true;
  /// Skip a pair on sub-segments the scene's cell certificates prove it separated over
  /// (motion/cell_certificate.h; only when epsilon + clearance is within their level). Off
  /// only to measure what they save: the verdict is certified either way.
  bool use_cells = true;
};

/// Why a result is not a decided verdict (or why it failed). kOk for free and colliding.
/// The values are part of the wire contract (idl/adcc.idl): append, never renumber.
enum class ErrorCode : int32_t {
  kOk = 0,
  kInvalidArgument = 1,   ///< bad configuration, path or option (message names which)
  kUnknownScene = 2,      ///< no scene with that id
  kProtocolMismatch = 3,  ///< the client speaks another protocol version
  kTooLarge = 4,          ///< a batch, path, upload or scene over a limit
  kBusy = 5,              ///< admission queue full; retry later
  kCancelled = 6,         ///< the request was cancelled before this path was decided
  kDeadlineExceeded = 7,  ///< the request's deadline passed before this path was decided
  kBudgetExhausted = 8,   ///< the work or time budget of the query ran out (undecided)
  kResolutionLimit = 9,   ///< bisection reached floating-point resolution (grazing contact)
  kSceneInvalid = 10,     ///< an uploaded scene failed to load or compile
  kInternal = 11,         ///< an unexpected failure (e.g. out of memory) while checking
  kUnavailable = 12,      ///< no server answered (client side)
};
const char* ErrorCodeName(ErrorCode c);

struct Witness {
  double t = 0;           ///< along the colliding segment, in [0, 1]
  int32_t segment = 0;    ///< for paths: which segment
  Config q;               ///< the colliding configuration (distance <= epsilon + clearance)
  uint32_t a = 0, b = 0;  ///< object indices of the pair (CompiledScene::object_name)
};

/// The answer for one path (a segment is a two-waypoint path). A result nobody filled in is
/// undecided (kInternal), never free: a checker states kFree, and kOk with it, when it certifies.
struct CheckResult {
  Verdict verdict = Verdict::kUndecided;
  ErrorCode error = ErrorCode::kInternal;  ///< kOk for free and colliding; why, otherwise
  std::string message;               ///< human-readable reason for undecided / invalid
  std::optional<Witness> witness;    ///< set iff verdict == kColliding
  /// Certified-free prefix of the path, in segment units: s in [0, segments], where
  /// s = k + f means segments 0..k-1 and fraction f of segment k (from its first waypoint)
  /// are certified free. `segments` for free results; 0 for undecided and invalid ones.
  double free_prefix = 0.0;
  CheckStats stats;
};

/// A batch of paths against one compiled scene, all sharing one set of options. Maps one to
/// one onto the wire's CheckRequest (the service adds client and request ids).
struct CheckRequest {
  SceneId scene;  ///< the scene the waypoints are for; empty = whatever scene is given
  std::vector<std::vector<Config>> paths;
  CheckOptions options;
};

/// A request of two-waypoint paths, one per segment.
inline CheckRequest SegmentRequest(const std::vector<std::pair<Config, Config>>& segments, const CheckOptions& options,
                                   const SceneId& scene = {}) {
  CheckRequest r{scene, {}, options};
  r.paths.reserve(segments.size());
  for (const auto& [q_a, q_b] : segments) r.paths.push_back({q_a, q_b});
  return r;
}

/// Run-time control of a query: a cancel flag and an absolute deadline, polled between
/// queue pops (every 256). Both stop a query with an undecided result whose queues stay in
/// the cache, so a later query resumes them.
struct CheckControl {
  const std::atomic<bool>* cancel = nullptr;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Set by the split run (checker/detail/split_run.h) when another piece of the same segment
  /// has decided it (a collision): the others stop. Not a caller's cancel; callers leave it null.
  const std::atomic<bool>* sibling_decided = nullptr;
  /// Workers a one-segment path may lend half of its queue to while it runs (CheckerPool and
  /// CheckSegmentOnThreads set it; null: the segment runs on the calling thread alone), once it
  /// has run `split_after`, and never into pieces shorter than 1/`split_parts` of the segment
  /// (a power of two). The verdict does not depend on it; a colliding segment may report
  /// another witness and free prefix.
  IdleWorkers* idle_workers = nullptr;
  std::chrono::nanoseconds split_after{200'000};
  int split_parts = 64;
  bool stop_requested() const {
    return (cancel != nullptr && cancel->load(std::memory_order_relaxed)) ||
           (sibling_decided != nullptr && sibling_decided->load(std::memory_order_relaxed)) ||
           (deadline != std::chrono::steady_clock::time_point::max() && std::chrono::steady_clock::now() > deadline);
  }
  /// Which of the two stopped it (cancel wins).
  ErrorCode stop_reason() const {
    return cancel != nullptr && cancel->load(std::memory_order_relaxed) ? ErrorCode::kCancelled
                                                                        : ErrorCode::kDeadlineExceeded;
  }
};

}  // namespace adcc
