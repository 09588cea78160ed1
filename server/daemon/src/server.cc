// adccd's lifecycle (server_impl.h lists the other rooms): the DDS entities, the intake loop
// that hands each command to its handler, and the orderly shutdown.
#include <unistd.h>

#include <cctype>
#include <chrono>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/wire/fault_hook.h"
#include "detail/server_impl.h"

namespace adcc::server {

namespace {

std::string DefaultServerId() {
  char host[128] = "host";
  gethostname(host, sizeof host - 1);
  std::string id = std::string(host).substr(0, 40);
  // An id is a key the clients compare byte for byte, and they drop one that is not valid UTF-8.
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_') c = '_';
  return id + "-" + std::to_string(getpid());
}

}  // namespace

Server::Impl::Impl(ServerConfig c)
    : cfg(std::move(c)),
      limits{cfg.max_paths_per_request, cfg.max_waypoints_per_path, cfg.max_values_per_request, cfg.max_deadline_s},
      log(cfg.log_level),
      id(cfg.server_id.empty() ? DefaultServerId() : cfg.server_id),
      store(cfg.store),
      secure(cfg.dds.security.enabled()),
      ledger(LedgerLimits{cfg.max_in_flight_per_client, cfg.max_in_flight, cfg.max_answered_requests,
                          cfg.max_answered_paths}),
      admission(AdmissionLimits{cfg.max_queued_paths, cfg.max_queued_values}) {
  if (id.size() > 64) throw InputError("--server-id", "", "at most 64 characters, got " + std::to_string(id.size()));
  if (!IsValidUtf8(id)) throw InputError("--server-id", "", "not valid UTF-8 (clients drop such ids)");
  cache = std::make_shared<QueueCache>(cfg.cache_bytes);
  pool = std::make_unique<CheckerPool>(CheckerPoolOptions{
      .threads = cfg.threads,
      .cache = cache,
      .split_after = std::chrono::nanoseconds(static_cast<int64_t>(cfg.split_after_us * 1e3))});
  CreateEntities();
  for (const std::string& bad : store.AttachExisting()) log.Warn("segment_rejected", {{"segment", bad}});
  for (const StoredScene& s : store.All()) {
    AddScene(s);
    log.Info("scene_attached",
             {{"scene", s.scene->id().hex()}, {"name", s.scene->name()}, {"bytes", s.scene->bytes().size()}});
  }
  for (const std::string& arg : cfg.preload) Preload(arg);
  if (wire::FaultsArmed()) log.Warn("faults_armed", {{"ADCC_TEST_FAULTS", std::getenv("ADCC_TEST_FAULTS")}});
  compiler = std::thread([this] { CompileLoop(uploads); });
  world_compiler = std::thread([this] { CompileLoop(world_updates); });
  status = std::thread([this] { StatusLoop(); });
}

Server::Impl::~Impl() {
  {
    std::lock_guard<std::mutex> lock(upload_mutex);
    stopping_uploads = true;
  }
  upload_cv.notify_all();
  if (compiler.joinable()) compiler.join();
  if (world_compiler.joinable()) world_compiler.join();
  stop.store(true);
  status_cv.notify_all();
  if (status.joinable()) status.join();
  pool.reset();     // answers what is queued ...
  results.reset();  // ... and writes it, before the DDS writers go
  DropWorlds(0, 0);  // world scenes are made again in milliseconds: their segments go with us
  RetireServerStatus();
}

void Server::Impl::CreateEntities() {
  // Nothing larger than the largest upload or request may even be deserialised.
  wire::DomainSettings dds = cfg.dds;
  if (dds.max_sample_bytes == 0)
    dds.max_sample_bytes =
        std::max<uint64_t>(cfg.max_upload_bytes, cfg.max_values_per_request * sizeof(double)) + (uint64_t{16} << 20);
  max_sample_bytes = dds.max_sample_bytes;  // advertised: clients refuse larger samples up front
  participant = wire::CreateParticipant(dds);
  topics = wire::CreateTopics(participant);
  using wire::QosKind;
  // With security, commands are read in every client partition; without, in the default one.
  // Answers go to each client's answer partition either way (partition_writers.h).
  if (secure) subscriber = wire::CreateSubscriber(participant, wire::kClientPartitions);
  const wire::Entity& sub = secure ? subscriber : participant;
  r_request = wire::CreateReader(sub, topics.request, QosKind::kCommand);
  r_cancel = wire::CreateReader(sub, topics.cancel, QosKind::kCommand);
  r_upload = wire::CreateReader(sub, topics.upload, QosKind::kUpload);
  partitions = std::make_unique<PartitionWriters>(participant, topics, cfg.max_client_partitions, log, !secure);
  w_scene_status = wire::CreateWriter(participant, topics.scene_status, QosKind::kDurable);
  w_server_status = wire::CreateWriter(participant, topics.server_status, QosKind::kDurable);
  results = std::make_unique<ResultWriter>(*partitions, log);
  waitset = std::make_unique<wire::Waitset>(participant,
                                            std::initializer_list<const wire::Entity*>{&r_request, &r_cancel, &r_upload});
  // A client's partition opens when its request writer is discovered, before its first request.
  waitset->AttachStatus(r_request, DDS_SUBSCRIPTION_MATCHED_STATUS);
}

/// With security: writers for exactly the partitions of the client request writers matched
/// now (a client that left or lost its lease is no longer matched). Without: the answer
/// partition of each newly matched client request writer (its client id in USER_DATA) is
/// opened before its first request; Sweep closes those whose client has gone.
void Server::Impl::SyncPartitions(bool force) {
  dds_subscription_matched_status_t st;
  if (dds_get_subscription_matched_status(r_request.get(), &st) < 0) return;  // also resets the status
  if (!force && st.total_count_change == 0 && st.current_count_change == 0) return;
  std::vector<dds_instance_handle_t> handles(std::max<uint32_t>(st.current_count, 16) + 16);
  const dds_return_t n = dds_get_matched_publications(r_request.get(), handles.data(), handles.size());
  if (n < 0) return;
  std::set<std::string> wanted;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, handles.size()); ++i) {
    if (secure) {
      if (auto p = wire::PartitionOfPublication(r_request.get(), handles[i])) wanted.insert(*p);
    } else if (auto client = wire::UserDataOfPublication(r_request.get(), handles[i])) {
      wanted.insert(wire::AnswerPartition(*client, false));
    }
  }
  if (secure) {
    partitions->Sync(wanted);
  } else {
    for (const std::string& p : wanted) partitions->Open(p);  // idempotent; bounded by --max-client-partitions
  }
}

/// With security: whether `client` belongs to the identity whose partition the sample came
/// from. Access control lets an identity write only in its own partition, so the partition
/// authenticates the sender; a client id claiming another identity is not answered.
bool Server::Impl::FromOwnPartition(dds_entity_t reader, const dds_sample_info_t& info, const std::string& client) {
  if (!secure) return true;
  const std::string identity = wire::IdentityOfClient(client);
  const auto p = wire::PartitionOfPublication(reader, info.publication_handle);
  if (!identity.empty() && p && *p == wire::ClientPartition(identity)) return true;
  log.Warn("command_dropped", {{"client", client},
                               {"partition", p.value_or("?")},
                               {"reason", "the client id is not in the sending identity's namespace"}});
  return false;
}

std::string Server::Impl::PartitionFor(const std::string& client) {
  const std::string p = wire::AnswerPartition(client, secure);
  if (secure) return p;  // opened on discovery (SyncPartitions); answers to a closed one are dropped
  // Past the partition limit, the client is answered in the default partition (it reads both).
  return partitions->Open(p) != nullptr ? p : "";
}

void Server::Impl::Run() {
  log.Info("server_started", {{"server", id},
                              {"domain", cfg.dds.domain},
                              {"interface", cfg.dds.interface},
                              {"security", secure},
                              {"workers", pool->threads()},
                              {"scenes", store.All().size()},
                              {"protocol", wire::kProtocolVersion},
                              {"bv_kernel", BvKernelName()},
                              {"compile_worker", cfg.compile_worker.empty() ? "none (in the daemon)" : cfg.compile_worker}});
  SyncPartitions(true);
  // A handler that logs instead of throwing: one bad sample must not stop the intake.
  auto guarded = [this](auto fn) {
    return [this, fn](const auto&... args) -> void {
      try {
        fn(args...);
      } catch (const std::exception& e) {
        log.Error("intake_error", {{"error", e.what()}});
      }
    };
  };
  using Request = adcc_wire_CheckRequest;
  using Cancel = adcc_wire_Cancel;
  using SceneUpload = adcc_wire_SceneUpload;
  using Info = dds_sample_info_t;
  while (!stop.load()) {
    try {
      waitset->Wait(DDS_MSECS(250));
      SyncPartitions(false);  // before the requests: a new client's partition opens first
      wire::TakeAll<Request>(
          r_request.get(), guarded([&](const Request& m, const Info& i) { HandleRequest(m, i); }),
          guarded([&](const Request& m) { CancelLostClient(wire::FromBounded(m.client_id)); }));
      wire::TakeAll<Cancel>(r_cancel.get(), guarded([&](const Cancel& m, const Info& i) { HandleCancel(m, i); }),
                            [](const Cancel&) {});
      wire::TakeAll<SceneUpload>(
          r_upload.get(), guarded([&](const SceneUpload& m, const Info& i) { HandleUpload(m, i); }),
          [](const SceneUpload&) {});
    } catch (const wire::DdsError& e) {
      log.Error("intake_failed", {{"error", e.what()}});
      break;
    } catch (const std::exception& e) {  // e.g. out of memory taking samples: keep serving
      log.Error("intake_error", {{"error", e.what()}});
    }
  }
  // Shutdown: everything in flight is cancelled, so its final messages go out now.
  const size_t cancelled = ledger.CancelAll();
  PublishServerStatus();
  pool.reset();
  // Streamed paths (and finals, logged one by one) not delivered (result_writer.h): a warning
  // once, at the end. The client reports such streamed paths from their finals.
  if (const uint64_t shed = results ? results->shed() : 0; shed > 0)
    log.Warn("answers_shed", {{"server", id}, {"count", shed}, {"reason", "answer queue full or write timed out"}});
  log.Info("server_stopped", {{"server", id}, {"cancelled_requests", cancelled}, {"requests_done", requests_done.load()}});
}

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Server::~Server() = default;

void Server::Run() { impl_->Run(); }

void Server::Stop() {
  impl_->stop.store(true);
  impl_->waitset->Wake();
  impl_->status_cv.notify_all();
}

const std::string& Server::id() const { return impl_->id; }

}  // namespace adcc::server
