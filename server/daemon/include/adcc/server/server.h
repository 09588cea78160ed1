// adccd, the batch checking daemon: intake -> fair scheduler -> worker pool -> result writer,
// with the scene store in shared memory and one partial-queue cache for every client.
//
//   intake     reads requests, cancels and uploads from DDS; validates each (protocol
//              version, server id, scene id, sizes, dof); answers errors at once; never
//              blocks on a check
//   scheduler  the CheckerPool's lanes, one per client: round-robin between clients;
//              admission gives each client a share of the queue (busy past it, with a
//              retry hint), so a flooding client cannot lock out the others
//   workers    CheckerPool threads (default: one per core), sharing the QueueCache
//   results    streams each path's result when asked, then exactly one final message per
//              accepted request (also across cancel, deadline, client loss and shutdown),
//              on writers of each client's own, so a stalled client delays nobody else
//   scenes     uploads compile on their own thread, each in a worker process of its own
//              (adcc-compile-worker, with time and memory limits), into SceneStore (POSIX shm)
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "adcc/server/event_log.h"
#include "adcc/server/scene_store.h"
#include "adcc/wire/dds.h"

namespace adcc::server {

struct ServerConfig {
  wire::DomainSettings dds;                ///< domain id, interface (loopback by default), peers
  std::string server_id;                   ///< "" = "<host>-<pid>"
  int threads = 0;                         ///< worker threads; <= 0: one per core
  /// A one-segment path that has run this long shares its queue with an idle worker
  /// (CheckerPoolOptions::split_after); negative: never, so that every answer, work counts and
  /// witnesses included, is the one a single thread gives.
  double split_after_us = 200;
  size_t cache_bytes = size_t{512} << 20;  ///< partial-queue cache budget
  SceneStoreOptions store;
  size_t max_paths_per_request = 100'000;
  size_t max_waypoints_per_path = 10'000;
  size_t max_values_per_request = 20'000'000;  ///< doubles over all paths of one request
  size_t max_queued_paths = 1'000'000;         ///< admission limit (busy past it)
  size_t max_queued_values = 100'000'000;      ///< ... and on their configuration values (800 MB)
  /// Requests in flight (accepted, final not yet written) per client and in all: busy past them.
  size_t max_in_flight_per_client = 4096;
  size_t max_in_flight = 65'536;
  /// The memory of answered requests (re-sends are answered from it): at most this many
  /// requests and paths (a request with no paths counts as one).
  size_t max_answered_requests = 20'000;
  size_t max_answered_paths = 200'000;
  size_t max_upload_bytes = size_t{256} << 20;
  size_t max_pending_uploads = 8;  ///< each of bundle uploads and world updates
  /// Scenes made by world updates held at once (one robot in many worlds): past it, or past
  /// the store's byte limit, the least recently used one is dropped (its segment unlinked,
  /// its cached queues erased), so that a client sending world after world never fills the
  /// host; a check naming a dropped world is answered unknown_scene. Uploaded and preloaded
  /// scenes are never dropped.
  size_t max_world_scenes = 64;
  /// Uploads compile in a process of `compile_worker` (the adcc-compile-worker executable)
  /// within these limits, so a hostile bundle's crash, hang, leak or memory use ends the worker
  /// and not the daemon; past a limit the upload is refused as too_large. "" compiles inside
  /// the daemon with no limits (an embedder that trusts its uploads). Preloads always compile
  /// inside (the operator's own files).
  std::string compile_worker;
  double compile_seconds = 300;
  size_t compile_memory_bytes = size_t{4} << 30;
  /// Answer partitions with open writers at once (one per client; with DDS Security one per
  /// identity). Without security, further clients are answered in the default partition;
  /// with it, a client of a further identity cannot connect until one closes.
  size_t max_client_partitions = 256;
  double max_deadline_s = 3600;        ///< cap on a request's deadline (and the default)
  std::vector<std::string> preload;    ///< scene arguments compiled at start (e.g. builtin:demo)
  std::string models_dir;              ///< shared robot models for builtin scenes ("" = none)
  bool allow_remote_shutdown = false;  ///< (reserved) scene removal/shutdown over the wire
  LogLevel log_level = LogLevel::kInfo;
};

class Server {
 public:
  /// Creates the DDS entities, the pool and the store, and attaches the scenes already in
  /// shared memory. Throws wire::DdsError / std::runtime_error when it cannot start.
  explicit Server(ServerConfig config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Serves until Stop(); then cancels what is in flight, answers it, and returns.
  void Run();
  /// Thread-safe; may be called from a signal-handling thread.
  void Stop();

  const std::string& id() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adcc::server
