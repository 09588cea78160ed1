// The remote PathChecker (PLANNING.md): the planner seam answered by adccd through an
// adcc::Client. One call is one request (a candidate path is one multi-segment path, its
// segments' queues interleaved on the server), results stream back per path, and with
// PathCheckControl::stop_at_first_collision the rest of the request is cancelled at the first
// colliding path. The daemon's partial-queue cache keeps the other segments' work between
// calls, as the in-process checker's cache does; a lost daemon fails over as the client does.
//
//   adcc::Client client({.dds = {.domain = 42}});
//   adcc::RemoteScene scene = client.UploadScene("builtin:fig11a");
//   adcc::RemotePathChecker checker(client, scene);
//   adcc::SblPlanner(checker, ...)   // any planner over PathChecker
//
// Milestones (CheckConfigs) go to the server as zero-length segments in one request, unless a
// local copy of the compiled scene is given: when its SHA-256 id is the remote scene's id the
// two are the same blob byte for byte, so checking them here gives the server's answers
// without a round trip per milestone.
#pragma once

#include <memory>

#include "adcc/client/client.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/path_checker.h"
#include "adcc/wire/remote_scene.h"

namespace adcc {

struct RemotePathCheckerOptions {
  /// The compiled scene the server holds, for milestone checks here (null: ask the server).
  /// Must have the remote scene's id (checked: InputError otherwise).
  std::shared_ptr<const CompiledScene> local_scene;
  std::string server_id;  ///< "" = any live server holding the scene
};

class RemotePathChecker final : public PathChecker {
 public:
  RemotePathChecker(Client& client, const RemoteScene& scene, RemotePathCheckerOptions options = {});
  ~RemotePathChecker() override;

  const PlanningSpace& space() const override { return space_; }
  std::vector<CheckResult> Check(const std::vector<std::vector<Config>>& paths, const CheckOptions& options,
                                 const PathCheckControl& control = {}) override;
  std::vector<CheckResult> CheckConfigs(const std::vector<Config>& configs, const CheckOptions& options,
                                        const PathCheckControl& control = {}) override;

  /// Requests sent so far (one per Check call with paths) and the cache hits they reported.
  uint64_t requests() const { return requests_; }

 private:
  Client& client_;
  RemoteScene scene_;
  PlanningSpace space_;
  std::string server_id_;
  std::unique_ptr<LocalPathChecker> local_;  ///< milestone checks on the same blob
  uint64_t requests_ = 0;
};

}  // namespace adcc
