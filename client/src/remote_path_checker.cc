#include "adcc/client/remote_path_checker.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <chrono>
#include <cmath>
#include <future>
#include <numbers>
#include <utility>

#include "adcc/base/errors.h"

namespace adcc {
namespace {

PlanningSpace SpaceOf(const RemoteScene& scene) {
  PlanningSpace s;
  s.scene = scene.id;
  s.name = scene.name;
  s.joint_names = scene.joint_names;
  s.lower = scene.lower;
  s.upper = scene.upper;
  s.object_names = scene.object_names;
  for (size_t i = 0; i < scene.dof(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const bool continuous = !std::isfinite(s.lower[k]) || !std::isfinite(s.upper[k]);
    s.continuous.push_back(continuous);
    if (continuous) {  // as PlanningSpace::FromScene: one turn is the sampling box
      s.lower[k] = -std::numbers::pi;
      s.upper[k] = std::numbers::pi;
    }
  }
  return s;
}

CheckResult Unanswered(ErrorCode code, const std::string& message) {
  CheckResult r;
  r.verdict = code == ErrorCode::kInvalidArgument || code == ErrorCode::kTooLarge ? Verdict::kInvalid
                                                                                     : Verdict::kUndecided;
  r.error = code;
  r.message = message;
  r.free_prefix = 0;
  return r;
}

}  // namespace

RemotePathChecker::RemotePathChecker(Client& client, const RemoteScene& scene, RemotePathCheckerOptions options)
    : client_(client), scene_(scene), space_(SpaceOf(scene)), server_id_(std::move(options.server_id)) {
  if (options.local_scene) {
    if (!(options.local_scene->id() == scene.id))
      throw InputError("<local scene>", "id",
                       "the local compiled scene " + options.local_scene->id().hex() +
                           " is not the remote scene " + scene.id.hex() + " (compile the same scene file)");
    local_ = std::make_unique<LocalPathChecker>(options.local_scene);
  }
}

RemotePathChecker::~RemotePathChecker() = default;

std::vector<CheckResult> RemotePathChecker::Check(const std::vector<std::vector<Config>>& paths,
                                                  const CheckOptions& options, const PathCheckControl& control) {
  if (paths.empty()) return {};
  CheckRequest request{scene_.id, paths, options};
  CallOptions call;
  call.server_id = server_id_;
  const auto now = std::chrono::steady_clock::now();
  if (control.deadline != std::chrono::steady_clock::time_point::max())
    call.deadline = std::max(std::chrono::duration<double>(control.deadline - now), std::chrono::duration<double>(1e-3));
  // Streamed results arrive on the client's callback thread; it only records them and wakes
  // this thread, which sends the cancel (no call back into the client from its callback) and,
  // once every path is reported, blocks on the final answer (no polling delay per request).
  struct Stream {
    std::mutex mutex;
    std::condition_variable wake;
    std::vector<bool> seen;
    size_t reported = 0;
    bool collided = false;
  };
  auto stream = std::make_shared<Stream>();
  stream->seen.assign(paths.size(), false);
  call.on_path = [stream, &control](size_t i, const CheckResult& r) {
    bool first = false;
    {
      std::lock_guard<std::mutex> lock(stream->mutex);
      if (i < stream->seen.size() && !stream->seen[i]) stream->seen[i] = first = true, ++stream->reported;
      stream->collided |= r.verdict == Verdict::kColliding;
    }
    stream->wake.notify_one();
    // A path re-sent after a failover is reported once (before the final answer, so `control`
    // is still alive).
    if (first && control.on_path) control.on_path(i, r);
  };
  Client::Pending pending = client_.CheckAsync(request, std::move(call));
  ++requests_;
  bool cancelled = false;
  for (;;) {
    std::unique_lock<std::mutex> lock(stream->mutex);
    if (stream->reported == paths.size()) break;
    const bool stop = (control.stop_at_first_collision && stream->collided) ||
                      (control.cancel != nullptr && control.cancel->load(std::memory_order_relaxed));
    if (stop && !cancelled) {
      lock.unlock();
      client_.Cancel(pending.request_id);
      cancelled = true;
      continue;
    }
    // Woken by a streamed result; the timeout serves the caller's cancel flag and answers
    // that end a request without streaming (busy, unknown scene, a lost server).
    stream->wake.wait_for(lock, std::chrono::milliseconds(2));
    lock.unlock();
    if (pending.result.wait_for(std::chrono::seconds(0)) == std::future_status::ready) break;
  }
  BatchResult batch = pending.result.get();
  if (batch.error != ErrorCode::kOk && batch.paths.size() != paths.size())
    return std::vector<CheckResult>(paths.size(), Unanswered(batch.error, batch.message));
  if (batch.paths.size() != paths.size())
    return std::vector<CheckResult>(paths.size(),
                                    Unanswered(ErrorCode::kInternal, "the server answered " +
                                                                         std::to_string(batch.paths.size()) +
                                                                         " paths of " + std::to_string(paths.size())));
  return std::move(batch.paths);
}

std::vector<CheckResult> RemotePathChecker::CheckConfigs(const std::vector<Config>& configs,
                                                         const CheckOptions& options,
                                                         const PathCheckControl& control) {
  if (local_) return local_->CheckConfigs(configs, options, control);
  return PathChecker::CheckConfigs(configs, options, control);
}

}  // namespace adcc
