#include "adcc/server/server.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/queue_cache.h"
#include "adcc/core/errors.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/load_options.h"
#include "adcc/server/request_intake.h"
#include "adcc/scene/scene_bundle.h"
#include "adcc/scene/scene_file.h"
#include "adcc/wire/convert.h"
#include "result_writer.h"
#include "adcc/wire/scene_info.h"

namespace adcc::server {

using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

std::string DefaultServerId() {
  char host[128] = "host";
  gethostname(host, sizeof host - 1);
  return std::string(host).substr(0, 40) + "-" + std::to_string(getpid());
}

/// One upload copied out of its DDS sample, waiting for the compile thread.
struct Upload {
  std::string client_id;
  uint64_t upload_id = 0;
  SceneBundle bundle;
  SceneId bundle_hash;  ///< SHA-256 over the whole bundle: the same bundle compiles once
};

SceneId HashUpload(const Upload& u) {
  std::string all;
  auto add = [&](const std::string& s) {
    const uint64_t n = s.size();
    all.append(reinterpret_cast<const char*>(&n), sizeof n);
    all += s;
  };
  const SceneBundle& b = u.bundle;
  for (const std::string* s : {&b.entry, &b.srdf, &b.source, &b.models_dir}) add(*s);
  for (const auto* list : {&b.package_paths, &b.fallback_package_paths}) {
    add(std::to_string(list->size()));
    for (const auto& p : *list) add(p);
  }
  for (const auto& f : b.files) {
    add(f.path);
    add(f.bytes);
  }
  return SceneId::Of({reinterpret_cast<const std::byte*>(all.data()), all.size()});
}

}  // namespace

/// A held scene with what the wire needs of it.
struct SceneEntry {
  StoredScene stored;
  std::vector<std::string> object_names;
};

struct Server::Impl {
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
  const bool secure;        ///< DDS Security on: per-client partitions (partition_writers.h)
  wire::Entity subscriber;  ///< with security: the readers, in every client partition
  wire::Entity r_request, r_cancel, r_upload;
  wire::Entity w_result, w_reply, w_scene_status, w_server_status;
  std::unique_ptr<wire::Waitset> waitset;
  std::unique_ptr<PartitionWriters> partitions;  ///< with security: each client partition's writers
  std::unique_ptr<ResultWriter> results;         ///< owns every write of check results

  std::mutex mutex;  // guards the maps below
  std::unordered_map<SceneId, std::shared_ptr<const SceneEntry>, SceneIdHash> scenes;
  std::map<std::pair<std::string, uint64_t>, std::shared_ptr<std::atomic<bool>>> in_flight;
  struct Job;
  std::map<std::pair<std::string, uint64_t>, std::shared_ptr<const Job>> finished;  ///< recently answered
  std::deque<std::pair<std::string, uint64_t>> finished_order;                      ///< oldest first
  size_t finished_paths = 0;
  std::unordered_map<SceneId, SceneId, SceneIdHash> bundle_to_scene;
  std::atomic<uint64_t> requests_done{0}, paths_done{0};
  std::atomic<uint64_t> queued_values{0};  ///< configuration values of accepted, unfinished requests
  std::atomic<bool> status_changed{false};  ///< a request admitted or answered since the last ServerStatus

  std::mutex upload_mutex;
  std::condition_variable upload_cv;
  std::deque<Upload> uploads;
  bool stopping_uploads = false;
  std::thread compiler;

  std::atomic<bool> stop{false};

  explicit Impl(ServerConfig c)
      : cfg(std::move(c)),
        limits{cfg.max_paths_per_request, cfg.max_waypoints_per_path, cfg.max_values_per_request, cfg.max_deadline_s},
        log(cfg.log_level),
        id(cfg.server_id.empty() ? DefaultServerId() : cfg.server_id),
        store(cfg.store),
        secure(cfg.dds.security.enabled()) {
    if (id.size() > 64) throw InputError("--server-id", "", "at most 64 characters, got " + std::to_string(id.size()));
    cache = std::make_shared<QueueCache>(cfg.cache_bytes);
    pool = std::make_unique<CheckerPool>(CheckerPoolOptions{cfg.threads, cache});
    CreateEntities();
    for (const std::string& bad : store.AttachExisting()) log.Warn("segment_rejected", {{"segment", bad}});
    for (const StoredScene& s : store.All()) {
      AddScene(s);
      log.Info("scene_attached",
               {{"scene", s.scene->id().hex()}, {"name", s.scene->name()}, {"bytes", s.scene->bytes().size()}});
    }
    for (const std::string& arg : cfg.preload) Preload(arg);
    compiler = std::thread([this] { CompileLoop(); });
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(upload_mutex);
      stopping_uploads = true;
    }
    upload_cv.notify_all();
    if (compiler.joinable()) compiler.join();
    pool.reset();     // answers what is queued ...
    results.reset();  // ... and writes it, before the DDS writers go
  }

  uint64_t max_sample_bytes = 0;  // Cyclone's MaxSampleSize of this participant

  void CreateEntities() {
    // Nothing larger than the largest upload or request may even be deserialised.
    wire::DomainSettings dds = cfg.dds;
    if (dds.max_sample_bytes == 0)
      dds.max_sample_bytes =
          std::max<uint64_t>(cfg.max_upload_bytes, cfg.max_values_per_request * sizeof(double)) + (uint64_t{16} << 20);
    max_sample_bytes = dds.max_sample_bytes;  // advertised: clients refuse larger samples up front
    participant = wire::CreateParticipant(dds);
    topics = wire::CreateTopics(participant);
    using wire::QosKind;
    // With security, commands are read in every client partition and answered in the
    // sender's own (partition_writers.h); without, everything is in the default partition.
    if (secure) subscriber = wire::CreateSubscriber(participant, wire::kClientPartitions);
    const wire::Entity& sub = secure ? subscriber : participant;
    r_request = wire::CreateReader(sub, topics.request, QosKind::kCommand);
    r_cancel = wire::CreateReader(sub, topics.cancel, QosKind::kCommand);
    r_upload = wire::CreateReader(sub, topics.upload, QosKind::kUpload);
    if (secure) {
      partitions = std::make_unique<PartitionWriters>(participant, topics, cfg.max_client_partitions, log);
    } else {
      w_result = wire::CreateWriter(participant, topics.result, QosKind::kCommand);
      w_reply = wire::CreateWriter(participant, topics.reply, QosKind::kCommand);
    }
    w_scene_status = wire::CreateWriter(participant, topics.scene_status, QosKind::kDurable);
    w_server_status = wire::CreateWriter(participant, topics.server_status, QosKind::kDurable);
    results = std::make_unique<ResultWriter>(w_result.get(), log, 100'000, partitions.get());
    waitset = std::make_unique<wire::Waitset>(
        participant, std::initializer_list<const wire::Entity*>{&r_request, &r_cancel, &r_upload});
    // A client's partition opens when its request writer is discovered, before its first request.
    if (secure) waitset->AttachStatus(r_request, DDS_SUBSCRIPTION_MATCHED_STATUS);
  }

  /// With security: writers for exactly the partitions of the client request writers matched
  /// now (a client that left or lost its lease is no longer matched).
  void SyncPartitions(bool force) {
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(r_request.get(), &st) < 0) return;  // also resets the status
    if (!force && st.total_count_change == 0 && st.current_count_change == 0) return;
    std::vector<dds_instance_handle_t> handles(std::max<uint32_t>(st.current_count, 16) + 16);
    const dds_return_t n = dds_get_matched_publications(r_request.get(), handles.data(), handles.size());
    if (n < 0) return;
    std::set<std::string> wanted;
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, handles.size()); ++i)
      if (auto p = wire::PartitionOfPublication(r_request.get(), handles[i])) wanted.insert(*p);
    partitions->Sync(wanted);
  }

  /// With security: whether `client` belongs to the identity whose partition the sample came
  /// from. Access control lets an identity write only in its own partition, so the partition
  /// authenticates the sender; a client id claiming another identity is not answered.
  bool FromOwnPartition(dds_entity_t reader, const dds_sample_info_t& info, const std::string& client) {
    if (!secure) return true;
    const std::string identity = wire::IdentityOfClient(client);
    const auto p = wire::PartitionOfPublication(reader, info.publication_handle);
    if (!identity.empty() && p && *p == wire::ClientPartition(identity)) return true;
    log.Warn("command_dropped", {{"client", client},
                                 {"partition", p.value_or("?")},
                                 {"reason", "the client id is not in the sending identity's namespace"}});
    return false;
  }

  // -- scenes --------------------------------------------------------------------------

  std::shared_ptr<const SceneEntry> AddScene(const StoredScene& s) {
    auto e = std::make_shared<SceneEntry>();
    e->stored = s;
    for (size_t i = 0; i < s.scene->objects().size(); ++i) e->object_names.emplace_back(s.scene->object_name(i));
    {
      std::lock_guard<std::mutex> lock(mutex);
      scenes[s.scene->id()] = e;
    }
    PublishSceneStatus(*e);
    return e;
  }

  std::shared_ptr<const SceneEntry> FindScene(const SceneId& sid) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = scenes.find(sid);
    return it == scenes.end() ? nullptr : it->second;
  }

  void PublishSceneStatus(const SceneEntry& e) {
    wire::SceneInfoMessage info(*e.stored.scene, e.stored.attached ? 1 : 0);
    adcc_wire_SceneStatus st{};
    wire::CopyBounded(st.server_id, id);
    wire::CopyBounded(st.scene_id, e.stored.scene->id().hex());
    st.info = *info.get();
    const dds_return_t rc = dds_write(w_scene_status.get(), &st);
    if (rc < 0) log.Error("dds_write_failed", {{"topic", wire::topics::kSceneStatus}, {"rc", dds_strretcode(-rc)}});
  }

  void Preload(const std::string& arg) {
    const auto t0 = Clock::now();
    LoadOptions o;
    o.logger = &log;
    o.models_dir = cfg.models_dir;
    const CompiledScene compiled = CompileScene(LoadSceneArgument(arg, "", o));
    const StoredScene s = store.Publish(compiled);
    AddScene(s);
    log.Info("scene_preloaded", {{"scene", s.scene->id().hex()},
                                 {"argument", arg},
                                 {"name", s.scene->name()},
                                 {"bytes", s.scene->bytes().size()},
                                 {"ms", std::chrono::duration<double, std::milli>(Clock::now() - t0).count()}});
  }

  void Reply(const Upload& u, ErrorCode error, const std::string& message, const SceneEntry* e) {
    std::optional<wire::SceneInfoMessage> info;
    adcc_wire_SceneReply r{};
    wire::CopyBounded(r.client_id, u.client_id);
    r.upload_id = u.upload_id;
    r.protocol_version = wire::kProtocolVersion;
    wire::CopyBounded(r.server_id, id);
    r.error = static_cast<int32_t>(error);
    r.message = const_cast<char*>(message.c_str());
    if (e != nullptr) {
      info.emplace(*e->stored.scene, e->stored.attached ? 1 : 0);
      r.info = *info->get();
    } else {
      r.info.state = 2;  // failed
    }
    dds_entity_t writer = w_reply.get();
    std::shared_ptr<PartitionWriters::Endpoints> endpoints;  // held while writing
    if (secure) {
      endpoints = partitions->Find(wire::ClientPartition(wire::IdentityOfClient(u.client_id)));
      if (endpoints == nullptr) {
        log.Info("reply_dropped", {{"client", u.client_id}, {"upload", u.upload_id}, {"reason", "client gone"}});
        return;
      }
      endpoints->WaitFirstMatch(true);
      writer = endpoints->reply;
    }
    const dds_return_t rc = dds_write(writer, &r);
    if (rc < 0) log.Error("dds_write_failed", {{"topic", wire::topics::kSceneReply}, {"rc", dds_strretcode(-rc)}});
  }

  void CompileLoop() {
    for (;;) {
      Upload u;
      {
        std::unique_lock<std::mutex> lock(upload_mutex);
        upload_cv.wait(lock, [&] { return stopping_uploads || !uploads.empty(); });
        if (stopping_uploads) {
          // Shutting down: every upload still waiting gets its answer.
          for (const Upload& left : uploads)
            Reply(left, ErrorCode::kUnavailable, "server " + id + " shut down", nullptr);
          uploads.clear();
          return;
        }
        u = std::move(uploads.front());
        uploads.pop_front();
      }
      u.bundle_hash = HashUpload(u);
      Compile(u);
    }
  }

  void Compile(const Upload& u) {
    const auto t0 = Clock::now();
    json fields = {
        {"client", u.client_id}, {"upload", u.upload_id}, {"entry", u.bundle.entry}, {"files", u.bundle.files.size()}};
    {
      std::unique_lock<std::mutex> lock(mutex);
      auto it = bundle_to_scene.find(u.bundle_hash);
      if (it != bundle_to_scene.end()) {
        auto s = scenes.find(it->second);
        if (s != scenes.end()) {
          auto e = s->second;
          lock.unlock();
          fields["scene"] = e->stored.scene->id().hex();
          log.Info("upload_known", fields);
          Reply(u, ErrorCode::kOk, "", e.get());
          return;
        }
      }
    }
    try {
      SceneDescription d = LoadUpload(u);
      const CompiledScene compiled = CompileScene(d);
      if (auto known = FindScene(compiled.id())) {
        RememberBundle(u, compiled.id());
        fields["scene"] = compiled.id().hex();
        log.Info("upload_known", fields);
        Reply(u, ErrorCode::kOk, "", known.get());
        return;
      }
      const StoredScene s = store.Publish(compiled);
      auto e = AddScene(s);
      RememberBundle(u, compiled.id());
      fields["scene"] = compiled.id().hex();
      fields["bytes"] = compiled.bytes().size();
      fields["ms"] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      log.Info("scene_compiled", fields);
      Reply(u, ErrorCode::kOk, "", e.get());
    } catch (const SceneTooLarge& ex) {
      fields["error"] = ex.what();
      log.Warn("upload_rejected", fields);
      Reply(u, ErrorCode::kTooLarge, ex.what(), nullptr);
    } catch (const InputError& ex) {
      fields["error"] = ex.what();
      log.Warn("upload_rejected", fields);
      Reply(u, ErrorCode::kSceneInvalid, ex.what(), nullptr);
    } catch (const std::exception& ex) {
      fields["error"] = ex.what();
      log.Error("upload_failed", fields);
      Reply(u, ErrorCode::kInternal, std::string("compiling the scene failed: ") + ex.what(), nullptr);
    }
  }

  void RememberBundle(const Upload& u, const SceneId& sid) {
    std::lock_guard<std::mutex> lock(mutex);
    if (bundle_to_scene.size() > 4096) bundle_to_scene.clear();  // bounded memo
    bundle_to_scene[u.bundle_hash] = sid;
  }

  SceneDescription LoadUpload(const Upload& u);

  // -- intake --------------------------------------------------------------------------

  void WriteFinalError(const std::string& client, uint64_t request, ErrorCode code, const std::string& message,
                       double retry_after_s, uint32_t paths_total) {
    auto m = std::make_unique<wire::ResultMessage>(client, request, id, true);
    m->SetError(code, message, retry_after_s);
    m->SetTotals(paths_total, {});
    results->Post(std::move(m), true, [this, client] { return !HasInFlight(client); });
    log.Warn("request_rejected",
             {{"client", client}, {"request", request}, {"error", ErrorCodeName(code)}, {"message", message}});
  }

  bool HasInFlight(const std::string& client) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = in_flight.lower_bound({client, 0});
    return it != in_flight.end() && it->first.first == client;
  }

  void HandleRequest(const adcc_wire_CheckRequest& m, const dds_sample_info_t& info) {
    const std::string target = wire::FromBounded(m.server_id);
    if (!target.empty() && target != id) return;  // addressed to another server
    const std::string client = wire::FromBounded(m.client_id);
    if (!FromOwnPartition(r_request.get(), info, client)) return;
    const uint64_t request = m.request_id;
    const uint32_t n = m.paths._length;
    if (client.empty()) {
      log.Warn("request_dropped", {{"reason", "empty client_id: nowhere to answer"}});
      return;
    }
    auto reject = [&](const RequestError& e, double retry = 0) {
      WriteFinalError(client, request, e.code, e.message, retry, n);
    };
    auto header = ParseHeader(m, id);
    if (auto* e = std::get_if<RequestError>(&header)) return reject(*e);
    const RequestHeader& h = std::get<RequestHeader>(header);
    const auto key = std::make_pair(client, request);
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (in_flight.count(key) != 0) {
        log.Info("request_duplicate", {{"client", client}, {"request", request}});
        return;  // a re-send of a request in flight: its one final message is still coming
      }
      auto done = finished.find(key);
      if (done != finished.end()) {
        // Answered already: the same final again, not the work again.
        log.Info("request_duplicate", {{"client", client}, {"request", request}, {"answered", true}});
        results->Post(FinalMessage(*done->second), true);
        return;
      }
    }
    const auto entry = FindScene(h.scene);
    if (entry == nullptr)
      return reject(
          {ErrorCode::kUnknownScene, "server " + id + " holds no scene " + h.scene.hex() + " (upload it first)"});
    auto decoded = DecodeRequest(m, h, *entry->stored.scene, limits);
    if (auto* e = std::get_if<RequestError>(&decoded)) return reject(*e);
    DecodedRequest& d = std::get<DecodedRequest>(decoded);
    const CheckerPoolStats ps = pool->stats();
    uint64_t values = 0;
    const uint64_t dof = entry->stored.scene->dof();
    for (const auto& path : d.request.paths) values += path.size() * dof;
    if (ps.queued_paths + d.request.paths.size() > cfg.max_queued_paths ||
        queued_values.load() + values > cfg.max_queued_values) {
      // Retry hint: the time the queue ahead needs at the rate paths have been finishing.
      const double up = std::chrono::duration<double>(Clock::now() - started).count();
      const double rate = ps.paths_done > 0 ? ps.paths_done / std::max(up, 1e-3) : 100.0;
      return reject({ErrorCode::kBusy, "server " + id + " has " + std::to_string(ps.queued_paths) +
                                           " paths queued (limit " + std::to_string(cfg.max_queued_paths) + ") with " +
                                           std::to_string(queued_values.load()) + " configuration values (limit " +
                                           std::to_string(cfg.max_queued_values) + ")"},
                    std::clamp(ps.queued_paths / rate, 0.05, 60.0));
    }
    auto job = std::make_shared<Job>();
    job->client = client;
    job->request = request;
    job->stream = d.stream;
    job->entry = entry;
    job->results = std::move(d.results);
    job->index = std::move(d.index);
    job->values = values;
    JobControl control;
    control.lane = std::hash<std::string>()(client);
    control.cancel = std::make_shared<std::atomic<bool>>(false);
    control.deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d.deadline_s));
    {
      std::lock_guard<std::mutex> lock(mutex);
      in_flight[key] = control.cancel;
    }
    StatusChanged();
    queued_values += values;
    log.Debug("request_accepted", {{"client", client}, {"request", request}, {"paths", n}, {"scene", h.scene.hex()}});
    job->t0 = Clock::now();
    try {
      pool->Submit(
          entry->stored.scene, std::move(d.request), control,
          [this, job](size_t k, const CheckResult& r) {
            if (!job->stream) return;
            auto msg = std::make_unique<wire::ResultMessage>(job->client, job->request, id, false);
            msg->AddPath(job->index[k], r, &job->entry->object_names);
            msg->SetTotals(static_cast<uint32_t>(job->results.size()), r.stats);
            results->Post(std::move(msg), false);
          },
          [this, job, key](std::vector<CheckResult> done) {
            try {
              for (size_t k = 0; k < done.size(); ++k) job->results[job->index[k]] = std::move(done[k]);
              FinishJob(job, key);
            } catch (const std::exception& e) {  // e.g. out of memory building the final
              {
                std::lock_guard<std::mutex> lock(mutex);
                in_flight.erase(key);
              }
              StatusChanged();
              WriteFinalError(job->client, job->request, ErrorCode::kInternal,
                              std::string("cannot answer the request: ") + e.what(), 0,
                              static_cast<uint32_t>(job->results.size()));
            }
          });
    } catch (const std::exception& e) {
      // Accepted but not queued (e.g. out of memory): still exactly one final message.
      {
        std::lock_guard<std::mutex> lock(mutex);
        in_flight.erase(key);
      }
      StatusChanged();
      queued_values -= values;
      WriteFinalError(client, request, ErrorCode::kInternal, std::string("cannot queue the request: ") + e.what(), 0,
                      n);
    }
  }

  struct Job {
    std::string client;
    uint64_t request = 0;
    bool stream = false;
    std::shared_ptr<const SceneEntry> entry;
    std::vector<CheckResult> results;  ///< every path of the request, in order
    std::vector<uint32_t> index;       ///< pool path k -> request path index
    uint64_t values = 0;               ///< configuration values queued (admission)
    Clock::time_point t0;
  };

  // Runs on a worker (the job's last path). The final message goes to the result writer; the
  // request stays in flight (a re-send is a duplicate) until the final is written.
  std::unique_ptr<wire::ResultMessage> FinalMessage(const Job& job) const {
    auto msg = std::make_unique<wire::ResultMessage>(job.client, job.request, id, true);
    CheckStats total;
    for (uint32_t i = 0; i < job.results.size(); ++i) {
      msg->AddPath(i, job.results[i], &job.entry->object_names);
      total += job.results[i].stats;
    }
    msg->SetTotals(static_cast<uint32_t>(job.results.size()), total);
    return msg;
  }

  /// Remembers answered requests (bounded: kFinishedPaths paths in all), so that a re-sent id
  /// is answered with the same final message instead of being checked again.
  void RememberFinishedLocked(const std::pair<std::string, uint64_t>& key, std::shared_ptr<const Job> job) {
    static constexpr size_t kFinishedPaths = 200'000;
    finished_paths += job->results.size();
    finished[key] = std::move(job);
    finished_order.push_back(key);
    while (finished_paths > kFinishedPaths && !finished_order.empty()) {
      auto it = finished.find(finished_order.front());
      if (it != finished.end()) {
        finished_paths -= it->second->results.size();
        finished.erase(it);
      }
      finished_order.pop_front();
    }
  }

  void FinishJob(const std::shared_ptr<Job>& job_ptr, const std::pair<std::string, uint64_t>& key) {
    const Job& job = *job_ptr;
    queued_values -= job.values;
    CheckStats total;
    size_t counts[4] = {0, 0, 0, 0};
    for (const CheckResult& r : job.results) {
      total += r.stats;
      ++counts[static_cast<int>(r.verdict)];
    }
    results->Post(FinalMessage(job), true, [this, key, job_ptr] {
      {
        std::lock_guard<std::mutex> lock(mutex);
        in_flight.erase(key);
        RememberFinishedLocked(key, job_ptr);
      }
      StatusChanged();
      return !HasInFlight(key.first);
    });
    ++requests_done;
    paths_done += job.results.size();
    log.Info("request_done", {{"client", job.client},
                              {"request", job.request},
                              {"paths", job.results.size()},
                              {"free", counts[0]},
                              {"colliding", counts[1]},
                              {"undecided", counts[2]},
                              {"invalid", counts[3]},
                              {"bv_tests", total.bv_tests},
                              {"cache_hits", total.cache_hits},
                              {"ms", std::chrono::duration<double, std::milli>(Clock::now() - job.t0).count()}});
  }

  void CancelClient(const std::string& client, const char* why) {
    size_t n = 0;
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [key, flag] : in_flight)
      if (key.first == client) {
        flag->store(true);
        ++n;
      }
    if (n > 0) log.Info("client_requests_cancelled", {{"client", client}, {"requests", n}, {"reason", why}});
  }

  void HandleCancel(const adcc_wire_Cancel& c, const dds_sample_info_t& info) {
    const std::string target = wire::FromBounded(c.server_id);
    if (!target.empty() && target != id) return;
    const std::string client = wire::FromBounded(c.client_id);
    if (!FromOwnPartition(r_cancel.get(), info, client)) return;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = in_flight.find({client, c.request_id});
    if (it != in_flight.end()) {
      it->second->store(true);
      log.Info("request_cancelled", {{"client", client}, {"request", c.request_id}});
    }
  }

  void HandleUpload(const adcc_wire_SceneUpload& m, const dds_sample_info_t& info) {
    Upload u;
    u.client_id = wire::FromBounded(m.client_id);
    u.upload_id = m.upload_id;
    const std::string target = wire::FromBounded(m.server_id);
    if (u.client_id.empty() || (!target.empty() && target != id)) return;
    if (!FromOwnPartition(r_upload.get(), info, u.client_id)) return;
    if (m.protocol_version != wire::kProtocolVersion)
      return Reply(u, ErrorCode::kProtocolMismatch,
                   "the client speaks protocol version " + std::to_string(m.protocol_version) + ", server " + id +
                       " speaks version " + std::to_string(wire::kProtocolVersion),
                   nullptr);
    {
      // Before copying anything: a full queue costs no copy and no hash.
      std::lock_guard<std::mutex> lock(upload_mutex);
      if (uploads.size() >= cfg.max_pending_uploads)
        return Reply(u, ErrorCode::kBusy, std::to_string(uploads.size()) + " uploads are waiting to compile", nullptr);
    }
    uint64_t bytes = (m.source ? std::strlen(m.source) : 0) + (m.models_dir ? std::strlen(m.models_dir) : 0);
    for (uint32_t i = 0; i < m.package_paths._length; ++i) bytes += std::strlen(m.package_paths._buffer[i]);
    for (uint32_t i = 0; i < m.fallback_package_paths._length; ++i)
      bytes += std::strlen(m.fallback_package_paths._buffer[i]);
    for (uint32_t i = 0; i < m.files._length; ++i) bytes += m.files._buffer[i].bytes._length + sizeof(adcc_wire_File);
    if (bytes > cfg.max_upload_bytes)
      return Reply(u, ErrorCode::kTooLarge,
                   "the upload carries " + std::to_string(bytes) + " bytes, the limit is " +
                       std::to_string(cfg.max_upload_bytes),
                   nullptr);
    SceneBundle& b = u.bundle;
    b.entry = wire::FromBounded(m.entry);
    b.srdf = wire::FromBounded(m.srdf);
    b.source = m.source != nullptr ? m.source : "";
    b.models_dir = m.models_dir != nullptr ? m.models_dir : "";
    for (uint32_t i = 0; i < m.package_paths._length; ++i) b.package_paths.emplace_back(m.package_paths._buffer[i]);
    for (uint32_t i = 0; i < m.fallback_package_paths._length; ++i)
      b.fallback_package_paths.emplace_back(m.fallback_package_paths._buffer[i]);
    for (uint32_t i = 0; i < m.files._length; ++i) {
      const auto& f = m.files._buffer[i];
      b.files.push_back(
          {wire::FromBounded(f.path), std::string(reinterpret_cast<const char*>(f.bytes._buffer), f.bytes._length)});
    }
    std::lock_guard<std::mutex> lock(upload_mutex);
    uploads.push_back(std::move(u));  // hashed and compiled on the compile thread
    upload_cv.notify_one();
  }

  /// A handler that logs instead of throwing: one bad sample must not stop the intake.
  template <typename T, typename Fn>
  auto Guarded(Fn fn) {
    return [this, fn](const T& sample) {
      try {
        fn(sample);
      } catch (const std::exception& e) {
        log.Error("intake_error", {{"error", e.what()}});
      }
    };
  }
  template <typename T, typename Fn>
  auto GuardedInfo(Fn fn) {
    return [this, fn](const T& sample, const dds_sample_info_t& info) {
      try {
        fn(sample, info);
      } catch (const std::exception& e) {
        log.Error("intake_error", {{"error", e.what()}});
      }
    };
  }

  // A request was admitted or answered (its final written): Run publishes the ServerStatus
  // soon (at most every kStatusGap) instead of at the next period, so that `adcc status` right
  // after a batch does not show it still queued or in flight. Any thread.
  void StatusChanged() {
    status_changed.store(true);
    waitset->Wake();
  }

  void PublishServerStatus() {
    const CheckerPoolStats ps = pool->stats();
    const QueueCacheStats cs = cache->stats();
    adcc_wire_ServerStatus st{};
    wire::CopyBounded(st.server_id, id);
    st.protocol_version = wire::kProtocolVersion;
    char host[128] = "";
    gethostname(host, sizeof host - 1);
    wire::CopyBounded(st.host, host);
    st.pid = getpid();
    st.workers = static_cast<uint32_t>(pool->threads());
    st.queued_paths = static_cast<uint32_t>(ps.queued_paths);
    st.running_paths = static_cast<uint32_t>(ps.running_paths);
    st.max_queued_paths = static_cast<uint32_t>(cfg.max_queued_paths);
    st.max_paths_per_request = static_cast<uint32_t>(cfg.max_paths_per_request);
    st.requests_done = requests_done.load();
    st.paths_done = paths_done.load();
    st.cache_bytes = cs.bytes;
    st.cache_budget = cache->byte_budget();
    st.cache_hit_rate = cs.hits + cs.misses > 0 ? double(cs.hits) / double(cs.hits + cs.misses) : 0.0;
    st.scene_bytes = store.total_bytes();
    st.uptime_s = std::chrono::duration<double>(Clock::now() - started).count();
    st.max_sample_bytes = max_sample_bytes;
    std::vector<std::array<char, 65>> ids;
    {
      std::lock_guard<std::mutex> lock(mutex);
      st.requests_in_flight = static_cast<uint32_t>(in_flight.size());
      for (const auto& [sid, e] : scenes) {
        ids.emplace_back();
        wire::CopyBounded(ids.back().data(), 65, sid.hex());
      }
    }
    st.scenes._buffer = reinterpret_cast<char(*)[65]>(ids.data());
    st.scenes._length = st.scenes._maximum = static_cast<uint32_t>(ids.size());
    st.scenes._release = false;
    const dds_return_t rc = dds_write(w_server_status.get(), &st);
    if (rc < 0) log.Error("dds_write_failed", {{"topic", wire::topics::kServerStatus}, {"rc", dds_strretcode(-rc)}});
  }

  void Run() {
    log.Info("server_started", {{"server", id},
                                {"domain", cfg.dds.domain},
                                {"interface", cfg.dds.interface},
                                {"security", secure},
                                {"workers", pool->threads()},
                                {"scenes", store.All().size()},
                                {"protocol", wire::kProtocolVersion}});
    // ServerStatus: every second, and within kStatusGap of a change (StatusChanged).
    constexpr auto kStatusPeriod = std::chrono::seconds(1);
    constexpr auto kStatusGap = std::chrono::milliseconds(20);
    auto last_status = Clock::now() - kStatusPeriod;
    if (secure) SyncPartitions(true);
    while (!stop.load()) {
      auto now = Clock::now();
      if (now - last_status >= kStatusPeriod || (status_changed.load() && now - last_status >= kStatusGap)) {
        status_changed.store(false);  // before: a change while publishing is published next
        PublishServerStatus();
        last_status = now;
      }
      const auto due = last_status + (status_changed.load() ? Clock::duration(kStatusGap) : Clock::duration(kStatusPeriod));
      const auto wait_ms = std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now()).count() + 1;
      try {
        waitset->Wait(DDS_MSECS(std::clamp<int64_t>(wait_ms, 1, 250)));
      } catch (const wire::DdsError& e) {
        log.Error("waitset_failed", {{"error", e.what()}});
        break;
      }
      if (secure) SyncPartitions(false);  // before the requests: a new client's partition opens first
      using Request = adcc_wire_CheckRequest;
      using Info = dds_sample_info_t;
      wire::TakeAll<Request>(
          r_request.get(), GuardedInfo<Request>([&](const Request& m, const Info& i) { HandleRequest(m, i); }),
          Guarded<Request>([&](const Request& m) { CancelClient(wire::FromBounded(m.client_id), "client gone"); }));
      using Cancel = adcc_wire_Cancel;
      using SceneUpload = adcc_wire_SceneUpload;
      wire::TakeAll<Cancel>(r_cancel.get(),
                            GuardedInfo<Cancel>([&](const Cancel& m, const Info& i) { HandleCancel(m, i); }),
                            [](const Cancel&) {});
      wire::TakeAll<SceneUpload>(
          r_upload.get(), GuardedInfo<SceneUpload>([&](const SceneUpload& m, const Info& i) { HandleUpload(m, i); }),
          [](const SceneUpload&) {});
    }
    // Shutdown: everything in flight is cancelled, so its final messages go out now.
    size_t cancelled = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [key, flag] : in_flight) {
        flag->store(true);
        ++cancelled;
      }
    }
    PublishServerStatus();
    pool.reset();
    log.Info("server_stopped",
             {{"server", id}, {"cancelled_requests", cancelled}, {"requests_done", requests_done.load()}});
  }
};

// Untrusted: LoadSceneBundle reads only the bundle's bytes (never the disk) and rejects
// absolute, '..' and duplicate paths.
SceneDescription Server::Impl::LoadUpload(const Upload& u) {
  LoadOptions o;
  o.logger = &log;
  return LoadSceneBundle(u.bundle, o);
}

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Server::~Server() = default;

void Server::Run() { impl_->Run(); }

void Server::Stop() {
  impl_->stop.store(true);
  impl_->waitset->Wake();
}

const std::string& Server::id() const { return impl_->id; }

}  // namespace adcc::server
