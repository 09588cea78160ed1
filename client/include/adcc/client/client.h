// adcc::Client: a planner's handle on one or more adccd daemons over DDS.
//
//   adcc::Client client({.dds = {.domain = 17}});        // waits for a server
//   adcc::RemoteScene scene = client.UploadScene("cell.yaml");  // once; compiles once per server
//   adcc::CheckRequest request{scene.id, {{q_a, q_b}, {q_c, q_d, q_e}}, {}};
//   adcc::BatchResult r = client.Check(request);          // blocking
//   auto pending = client.CheckAsync(request, {.on_path = [](size_t i, const adcc::CheckResult&) {...}});
//   client.Cancel(pending.request_id);                    // e.g. a collision found elsewhere
//
// Thread-safe: many threads may call one Client at once. Results reach only this client
// (a content filter on its client id; with DDS Security, also its identity's own partition,
// which access control keeps other identities out of: docs/service.md). A request that a server cannot take gets an
// error (ErrorCode), never silence: the client's own timeout (deadline + grace) ends a call whose server vanished. The
// core library (adcc::core) never sees DDS; this library does.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "adcc/checker/check_types.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_bundle.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/wire/domain.h"
#include "adcc/wire/remote_scene.h"

namespace adcc {

/// A call the service could not carry out (no server, upload rejected, ...).
class ClientError : public std::runtime_error {
 public:
  ClientError(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

struct ClientOptions {
  /// Every Client (and raw participant) of one process on one domain must use the same
  /// settings: a process configures each DDS domain once (DdsError otherwise).
  wire::DomainSettings dds;  ///< dds.security: the DDS Security profile (SecurityFromDir)
  /// "" = "<host>-<pid>-<random>"; with security, "<identity>/" is put in front (at most 64).
  std::string client_id;
  /// How long the constructor waits for a server to appear.
  std::chrono::milliseconds connect_timeout{10'000};
  /// Extra time past a request's deadline (or past `default_timeout` without one) before the
  /// client gives up on a server's answer.
  std::chrono::milliseconds grace{5'000};
  std::chrono::milliseconds default_timeout{600'000};
  /// How long an upload may take to compile on the server.
  std::chrono::milliseconds upload_timeout{300'000};
};

/// What a server says about itself (ServerStatus in the IDL).
struct ServerInfo {
  std::string id, host;
  int32_t pid = 0, protocol_version = 0;
  uint32_t workers = 0, queued_paths = 0, running_paths = 0, requests_in_flight = 0;
  uint32_t max_queued_paths = 0, max_paths_per_request = 0;
  uint64_t requests_done = 0, paths_done = 0, cache_bytes = 0, cache_budget = 0, scene_bytes = 0;
  uint64_t max_sample_bytes = 0;  ///< largest request/upload sample it accepts (0 = not said)
  double cache_hit_rate = 0, uptime_s = 0;
  std::vector<SceneId> scenes;
  bool alive = true;
  /// When the server wrote this status (the DDS source timestamp: the server's clock).
  std::chrono::system_clock::time_point published{};
  /// Status samples received from it by this client: the first may be the server's durable
  /// last sample, of any age; every later one was written after this client joined.
  uint64_t updates = 0;
};

/// The answer to one request: a result per path (request order), or a request-level error.
struct BatchResult {
  ErrorCode error = ErrorCode::kOk;
  std::string message;
  double retry_after_s = 0;  ///< with kBusy
  std::string server_id;
  uint64_t request_id = 0;
  std::vector<CheckResult> paths;
  CheckStats stats;  ///< summed over the paths, server side
};

struct UploadOptions {
  std::string srdf;       ///< SRDF for a bare URDF scene argument
  LoadOptions load;       ///< how the files are found here (models_dir, package paths)
  std::string server_id;  ///< "" = every live server (so that batches can spread over them)
};

struct CallOptions {
  /// Past it the server answers with what is decided (the rest undecided, their queues
  /// cached). 0 = ClientOptions::default_timeout.
  std::chrono::duration<double> deadline{0};
  /// Each path's result as soon as it is decided (streamed), in order on the client's callback
  /// thread (not the receive thread: a slow callback delays only this client's callbacks).
  /// Every path is reported exactly once, before the batch's result is ready: a path the server
  /// did not stream (it sheds streamed paths under load; a failed share streams none) is
  /// reported from the final answer, and a share re-sent after a lost server does not report
  /// its paths again.
  std::function<void(size_t path, const CheckResult& result)> on_path;
  /// A specific server; "" = spread the batch over the live servers that hold its scene, in
  /// proportion to their free capacity (and fail over between them).
  std::string server_id;
};

class Client {
 public:
  /// Joins the DDS domain and waits up to `connect_timeout` for a server; throws
  /// ClientError(kUnavailable) when none appears.
  explicit Client(ClientOptions options = {});
  ~Client();  ///< pending calls end with kUnavailable
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  const std::string& id() const;

  /// Uploads `scene_arg` (builtin:NAME, a scene file or a URDF) as a bundle with every file it
  /// references (scene_bundle.h), and waits until the server has compiled it, or found it
  /// already compiled. Throws ClientError (kSceneInvalid with the server's message, kTooLarge,
  /// kBusy, ...) or the local loader's InputError when a file is missing here.
  RemoteScene UploadScene(const std::string& scene_arg, const UploadOptions& options = {});
  /// Uploads a bundle made elsewhere (BundleScene).
  RemoteScene UploadBundle(const SceneBundle& bundle, const std::string& server_id = "");
  /// Puts `world` into `robot`, a scene the server already holds that has no fixed obstacles
  /// (one robot, many worlds: adcc/scene/world_compiler.h), and waits for the new scene. It
  /// costs what the world's obstacles cost (milliseconds), not a robot compile. Primitives
  /// travel tessellated, as the scene loaders tessellate them. A server keeps its most
  /// recently used worlds (adccd --max-worlds, 64 by default): a check naming one it dropped
  /// fails with kUnknownScene, and sending the world again makes it again, with the same id.
  /// Throws ClientError: kUnknownScene (the server lacks `robot`), kSceneInvalid (the robot
  /// has fixed obstacles, an obstacle's name is taken or its mesh is malformed), kTooLarge, kBusy.
  RemoteScene UploadWorld(const SceneId& robot, const WorldDescription& world, const std::string& server_id = "");
  /// A scene some server announced (durable scene status), or nullopt.
  std::optional<RemoteScene> FindScene(const SceneId& id) const;

  /// Sends `request` and returns at once: its id (for Cancel) and the final answer to come.
  struct Pending {
    uint64_t request_id = 0;
    std::future<BatchResult> result;
  };
  Pending CheckAsync(const CheckRequest& request, CallOptions options = {});
  /// Sends `request` and waits for its final answer.
  BatchResult Check(const CheckRequest& request, CallOptions options = {});
  /// Asks the server to drop the rest of request `request_id` (answered paths stay).
  void Cancel(uint64_t request_id);

  /// The servers currently alive in the domain.
  std::vector<ServerInfo> Servers() const;
  /// Waits until a server is alive; false on timeout.
  bool WaitForServer(std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adcc
