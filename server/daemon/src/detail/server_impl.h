// adccd's inside (server.h): one Impl, its parts defined in a file each:
//   server.cc          lifecycle: DDS entities, the intake loop (Run), shutdown
//   check_requests.cc  a CheckRequest from intake to its one final: ledger, admission, pool
//   scene_uploads.cc   the scene registry and the compile thread (uploads, preloads, replies);
//                      each upload compiles in a worker process (compile_sandbox.h)
//   status_publisher.cc the status thread: ServerStatus once a second, closing idle partitions
// with the pure rooms they use: request_intake.h (decoding, fuzzed), request_ledger.h
// (exactly one final, the bounded answered memory), admission.h (per-client shares),
// partition_writers.h (writers per client) and result_writer.h (the one writing thread).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <list>
#include <optional>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/scene/scene_bundle.h"
#include "adcc/scene/scene_file.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/server/request_intake.h"
#include "adcc/server/server.h"
#include "adcc/wire/convert.h"
#include "adcc/server/admission.h"
#include "detail/partition_writers.h"
#include "adcc/server/request_ledger.h"
#include "detail/result_writer.h"

namespace adcc::server {

using Clock = std::chrono::steady_clock;

/// A held scene with what the wire needs of it.
struct SceneEntry {
  StoredScene stored;
  /// Shared with the answered requests that name objects by them, which outlive their scene's
  /// mapping in the ledger (a dropped world is unmapped once its last check is answered).
  std::shared_ptr<const std::vector<std::string>> object_names;
};

/// One upload copied out of its DDS sample, waiting for the compile thread; or a world update
/// (`world` set, the bundle empty), waiting for the world thread.
struct Upload {
  std::string client_id;
  uint64_t upload_id = 0;
  SceneBundle bundle;
  SceneId bundle_hash;  ///< SHA-256 over the whole bundle: the same bundle compiles once
  std::optional<WorldDescription> world;
  SceneId robot;  ///< the held scene the world goes into
};

/// Uploads waiting for one compile thread (under Server::Impl::upload_mutex).
using UploadQueue = std::deque<Upload>;

/// An accepted request on its way through the pool (check_requests.cc); once answered, also
/// what the ledger remembers to answer a re-send.
struct Job {
  std::string client;
  uint64_t request = 0;
  uint64_t generation = 0;  ///< the ledger's run
  bool stream = false;
  std::string partition;  ///< where its answers go
  std::shared_ptr<const SceneEntry> entry;  ///< while it runs; released once answered
  std::shared_ptr<const std::vector<std::string>> object_names;  ///< witnesses' names, also after
  std::vector<CheckResult> results;  ///< every path of the request, in order
  std::vector<uint32_t> index;       ///< pool path k -> request path index
  Load load;                         ///< charged by admission
  Clock::time_point t0;
  size_t paths() const { return results.size(); }
};

struct Server::Impl {
  using Key = std::pair<std::string, uint64_t>;
  ServerConfig cfg;
  IntakeLimits limits;
  EventLog log;
  std::string id;
  Clock::time_point started = Clock::now();
  SceneStore store;
  std::shared_ptr<QueueCache> cache;
  std::unique_ptr<CheckerPool> pool;

  wire::Entity participant;
  wire::Topics topics;
  const bool secure;        ///< DDS Security on: commands in per-identity partitions
  wire::Entity subscriber;  ///< with security: the readers, in every client partition
  wire::Entity r_request, r_cancel, r_upload;
  wire::Entity w_scene_status, w_server_status;
  std::unique_ptr<wire::Waitset> waitset;
  std::unique_ptr<PartitionWriters> partitions;  ///< each answer partition's writers
  std::unique_ptr<ResultWriter> results;         ///< owns every write of answers
  uint64_t max_sample_bytes = 0;                 ///< Cyclone's MaxSampleSize of this participant

  RequestLedger<Job> ledger;
  Admission admission;
  std::atomic<uint64_t> requests_done{0}, paths_done{0};

  std::mutex scenes_mutex;  // guards the maps and the world list below
  std::unordered_map<SceneId, std::shared_ptr<const SceneEntry>, SceneIdHash> scenes;
  std::unordered_map<SceneId, SceneId, SceneIdHash> bundle_to_scene;
  std::list<SceneId> worlds;  ///< scenes from world updates, most recently used first
  std::unordered_map<SceneId, std::list<SceneId>::iterator, SceneIdHash> world_at;

  std::mutex upload_mutex;
  std::condition_variable upload_cv;
  UploadQueue uploads;        ///< bundles, compiled in a worker process each
  UploadQueue world_updates;  ///< worlds, compiled here in milliseconds (never behind a bundle)
  bool stopping_uploads = false;
  std::thread compiler, world_compiler;

  std::mutex status_mutex;
  std::condition_variable status_cv;
  bool status_changed = false;  ///< under status_mutex: a request admitted or answered since the last ServerStatus
  std::thread status;

  std::atomic<bool> stop{false};

  explicit Impl(ServerConfig c);
  ~Impl();

  // server.cc
  void CreateEntities();
  void SyncPartitions(bool force);
  bool FromOwnPartition(dds_entity_t reader, const dds_sample_info_t& info, const std::string& client);
  std::string PartitionFor(const std::string& client);  ///< opens it (without security)
  void Run();

  // scene_uploads.cc
  /// `world`: made by a world update, dropped again past cfg.max_world_scenes.
  std::shared_ptr<const SceneEntry> AddScene(const StoredScene& s, bool world = false);
  /// A world scene found counts as used (the drop order is least recently used first).
  std::shared_ptr<const SceneEntry> FindScene(const SceneId& sid);
  void PublishSceneStatus(const SceneEntry& e);
  void Preload(const std::string& arg);
  void Reply(const Upload& u, ErrorCode error, const std::string& message, const SceneEntry* e);
  /// Takes uploads from `queue` until shutdown, each to CompileWorldUpdate or Compile.
  void CompileLoop(UploadQueue& queue);
  void Compile(const Upload& u, const std::string& encoded);  ///< encoded: EncodeBundle(u.bundle)
  void CompileWorldUpdate(const Upload& u);
  /// Drops least recently used world scenes until at most `keep` remain and `bytes` more fit
  /// the store.
  void DropWorlds(size_t keep, size_t bytes);
  /// Forgets a world scene: registry, segment, cached queues, its scene status.
  void DropScene(const SceneId& sid);
  void RememberBundle(const Upload& u, const SceneId& sid);
  void HandleUpload(const adcc_wire_SceneUpload& m, const dds_sample_info_t& info);
  void HandleWorldUpdate(Upload u, const adcc_wire_SceneUpload& m);  ///< from HandleUpload

  // check_requests.cc
  void HandleRequest(const adcc_wire_CheckRequest& m, const dds_sample_info_t& info);
  void HandleCancel(const adcc_wire_Cancel& c, const dds_sample_info_t& info);
  void CancelLostClient(const std::string& client);
  void WriteFinalError(const std::string& client, uint64_t request, ErrorCode code, const std::string& message,
                       double retry_after_s, uint32_t paths_total, const std::string& partition,
                       std::function<void()> after = {});
  std::unique_ptr<wire::ResultMessage> FinalMessage(const Job& job) const;
  void PostResult(const std::string& partition, const std::string& client, uint64_t request,
                  std::shared_ptr<wire::ResultMessage> m, bool final, std::function<bool(bool)> written);
  void FinishJob(const std::shared_ptr<Job>& job);

  // status_publisher.cc
  void StatusLoop();
  /// A request was admitted or answered: the status thread publishes within kStatusGap
  /// instead of at its next period. Any thread.
  void StatusChanged();
  void PublishServerStatus();
  /// At a clean shutdown: disposes this server's status and waits briefly for the readers to
  /// acknowledge it, so clients take it for gone now instead of after its lease.
  void RetireServerStatus();
};

}  // namespace adcc::server
