#include "adcc/planner/local_path_checker.h"

#include <future>
#include <string>
#include <utility>

namespace adcc {
namespace {

CheckResult Stopped(ErrorCode why, const std::string& message) {
  CheckResult r;
  r.verdict = Verdict::kUndecided;
  r.error = why;
  r.message = message;
  r.free_prefix = 0;
  return r;
}

}  // namespace

LocalPathChecker::LocalPathChecker(std::shared_ptr<const CompiledScene> scene, LocalPathCheckerOptions options)
    : scene_(std::move(scene)),
      space_(PlanningSpace::FromScene(*scene_)),
      checker_(scene_, options.cache ? options.cache : std::make_shared<QueueCache>()),
      threads_(options.threads) {}

LocalPathChecker::~LocalPathChecker() = default;

std::vector<CheckResult> LocalPathChecker::Check(const std::vector<std::vector<Config>>& paths,
                                                 const CheckOptions& options, const PathCheckControl& control) {
  std::vector<CheckResult> results;
  results.reserve(paths.size());
  if (threads_ <= 1 || paths.size() < 2) {
    const CheckControl check_control{control.cancel, control.deadline};
    bool stopped = false;
    for (size_t i = 0; i < paths.size(); ++i) {
      if (stopped) {
        results.push_back(Stopped(ErrorCode::kCancelled, "not checked: an earlier path of the batch collides"));
      } else {
        results.push_back(checker_.CheckPath(paths[i], options, ws_, check_control));
        stopped = control.stop_at_first_collision && results.back().verdict == Verdict::kColliding;
      }
      if (control.on_path) control.on_path(i, results.back());
    }
    return results;
  }

  // A batch on the pool: the first collision (when asked) and the caller's cancel flag set the
  // job's own cancel flag, which the workers poll between queue pops.
  if (!pool_) pool_ = std::make_unique<CheckerPool>(CheckerPoolOptions{.threads = threads_, .cache = checker_.cache()});
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  std::promise<std::vector<CheckResult>> done;
  std::future<std::vector<CheckResult>> answer = done.get_future();
  CheckRequest request{scene_->id(), paths, options};
  pool_->Submit(
      scene_, std::move(request), JobControl{.lane = 0, .cancel = cancel, .deadline = control.deadline},
      [&control, cancel](size_t path, const CheckResult& r) {
        if (control.stop_at_first_collision && r.verdict == Verdict::kColliding) cancel->store(true);
        if (control.on_path) control.on_path(path, r);
      },
      [&done](std::vector<CheckResult> all) { done.set_value(std::move(all)); });
  while (answer.wait_for(std::chrono::milliseconds(2)) != std::future_status::ready)
    if (control.cancel != nullptr && control.cancel->load(std::memory_order_relaxed)) cancel->store(true);
  return answer.get();
}

}  // namespace adcc
