#include "adcc/client/client.h"

#include <unistd.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/scene_info.h"

namespace adcc {

using Clock = std::chrono::steady_clock;

namespace {

std::string DefaultClientId() {
  char host[128] = "host";
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "%08x", rd());
  return std::string(host).substr(0, 32) + "-" + std::to_string(getpid()) + "-" + suffix;
}

// Reader-side content filters: this client's results and replies only.
bool IsMyResult(const void* sample, void* arg) {
  return wire::FromBounded(static_cast<const adcc_wire_CheckResult*>(sample)->client_id) ==
         *static_cast<const std::string*>(arg);
}
bool IsMyReply(const void* sample, void* arg) {
  return wire::FromBounded(static_cast<const adcc_wire_SceneReply*>(sample)->client_id) ==
         *static_cast<const std::string*>(arg);
}

ServerInfo FromWire(const adcc_wire_ServerStatus& s) {
  ServerInfo i;
  i.id = wire::FromBounded(s.server_id);
  i.host = wire::FromBounded(s.host);
  i.pid = s.pid;
  i.protocol_version = s.protocol_version;
  i.workers = s.workers;
  i.queued_paths = s.queued_paths;
  i.running_paths = s.running_paths;
  i.requests_in_flight = s.requests_in_flight;
  i.max_queued_paths = s.max_queued_paths;
  i.max_paths_per_request = s.max_paths_per_request;
  i.requests_done = s.requests_done;
  i.paths_done = s.paths_done;
  i.cache_bytes = s.cache_bytes;
  i.cache_budget = s.cache_budget;
  i.scene_bytes = s.scene_bytes;
  i.cache_hit_rate = s.cache_hit_rate;
  i.uptime_s = s.uptime_s;
  for (uint32_t k = 0; k < s.scenes._length; ++k)
    if (auto id = SceneId::FromHex(wire::FromBounded(s.scenes._buffer[k]))) i.scenes.push_back(*id);
  return i;
}

}  // namespace

struct Client::Impl {
  ClientOptions opt;
  std::string id;

  wire::Entity participant;
  wire::Entity t_request, t_result, t_cancel, t_upload, t_reply, t_scene_status, t_server_status;
  wire::Entity w_request, w_cancel, w_upload;
  wire::Entity r_result, r_reply, r_scene_status, r_server_status;
  wire::Entity waitset, guard;

  struct Call {
    CheckRequest request;  ///< kept to re-send after a lost server
    CallOptions options;
    std::promise<BatchResult> promise;
    std::string server;  ///< "" while no live server has it
    Clock::time_point give_up;
    bool sent = false;
  };
  struct UploadCall {
    std::promise<RemoteScene> promise;
  };

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::map<uint64_t, std::shared_ptr<Call>> calls;
  std::map<uint64_t, std::shared_ptr<UploadCall>> upload_calls;
  std::map<std::string, ServerInfo> servers;
  std::map<std::string, std::map<std::string, RemoteScene>> scenes;  // server -> scene hex -> info
  std::atomic<uint64_t> next_request{1}, next_upload{1};
  std::atomic<bool> stop{false};
  std::thread receiver;

  explicit Impl(ClientOptions o) : opt(std::move(o)), id(opt.client_id.empty() ? DefaultClientId() : opt.client_id) {
    if (id.size() > 64) throw ClientError(ErrorCode::kInvalidArgument, "client id longer than 64 characters");
    participant = wire::CreateParticipant(opt.dds);
    dds_topic_filter result_filter{}, reply_filter{};
    result_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    result_filter.f.sample_arg = &IsMyResult;
    result_filter.arg = &id;
    reply_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
    reply_filter.f.sample_arg = &IsMyReply;
    reply_filter.arg = &id;
    t_request = wire::CreateTopic(participant, &adcc_wire_CheckRequest_desc, wire::topics::kCheckRequest);
    t_result = wire::CreateTopic(participant, &adcc_wire_CheckResult_desc, wire::topics::kCheckResult, &result_filter);
    t_cancel = wire::CreateTopic(participant, &adcc_wire_Cancel_desc, wire::topics::kCancel);
    t_upload = wire::CreateTopic(participant, &adcc_wire_SceneUpload_desc, wire::topics::kSceneUpload);
    t_reply = wire::CreateTopic(participant, &adcc_wire_SceneReply_desc, wire::topics::kSceneReply, &reply_filter);
    t_scene_status = wire::CreateTopic(participant, &adcc_wire_SceneStatus_desc, wire::topics::kSceneStatus);
    t_server_status = wire::CreateTopic(participant, &adcc_wire_ServerStatus_desc, wire::topics::kServerStatus);
    const wire::Qos command = wire::MakeQos(wire::QosKind::kCommand);
    const wire::Qos durable = wire::MakeQos(wire::QosKind::kDurable);
    auto reader = [&](const wire::Entity& t, const wire::Qos& q) {
      return wire::Entity(
          wire::Check(dds_create_reader(participant.get(), t.get(), q.get(), nullptr), "dds_create_reader"));
    };
    auto writer = [&](const wire::Entity& t, const wire::Qos& q) {
      return wire::Entity(
          wire::Check(dds_create_writer(participant.get(), t.get(), q.get(), nullptr), "dds_create_writer"));
    };
    w_request = writer(t_request, command);
    w_cancel = writer(t_cancel, command);
    w_upload = writer(t_upload, command);
    r_result = reader(t_result, command);
    r_reply = reader(t_reply, command);
    r_scene_status = reader(t_scene_status, durable);
    r_server_status = reader(t_server_status, durable);
    waitset = wire::Entity(wire::Check(dds_create_waitset(participant.get()), "dds_create_waitset"));
    guard = wire::Entity(wire::Check(dds_create_guardcondition(participant.get()), "dds_create_guardcondition"));
    wire::Check(dds_waitset_attach(waitset.get(), guard.get(), 0), "dds_waitset_attach");
    for (const wire::Entity* r : {&r_result, &r_reply, &r_scene_status, &r_server_status}) {
      const dds_entity_t rc =
          wire::Check(dds_create_readcondition(r->get(), DDS_ANY_STATE), "dds_create_readcondition");
      wire::Check(dds_waitset_attach(waitset.get(), rc, r->get()), "dds_waitset_attach");
    }
    receiver = std::thread([this] { ReceiveLoop(); });
  }

  ~Impl() {
    stop.store(true);
    dds_set_guardcondition(guard.get(), true);
    if (receiver.joinable()) receiver.join();
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [rid, call] : calls) call->promise.set_value(Failed(rid, ErrorCode::kUnavailable, "the client closed"));
    for (auto& [uid, up] : upload_calls)
      up->promise.set_exception(std::make_exception_ptr(ClientError(ErrorCode::kUnavailable, "the client closed")));
  }

  static BatchResult Failed(uint64_t rid, ErrorCode code, std::string message) {
    BatchResult r;
    r.request_id = rid;
    r.error = code;
    r.message = std::move(message);
    return r;
  }

  // Connects: a live server, and request writer / result reader matched with it.
  void WaitConnected() {
    const auto until = Clock::now() + opt.connect_timeout;
    {
      std::unique_lock<std::mutex> lock(mutex);
      if (!changed.wait_until(lock, until, [&] { return AnyAliveLocked(); }))
        throw ClientError(ErrorCode::kUnavailable,
                          "no adccd server answered on DDS domain " + std::to_string(opt.dds.domain) + " (interface " +
                              opt.dds.interface + ") within " + std::to_string(opt.connect_timeout.count()) + " ms");
    }
    auto left = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()) + std::chrono::milliseconds(1);
    };
    if (!wire::WaitMatched(w_request.get(), true, 1, left()) || !wire::WaitMatched(r_result.get(), false, 1, left()) ||
        !wire::WaitMatched(w_upload.get(), true, 1, left()) || !wire::WaitMatched(r_reply.get(), false, 1, left()))
      throw ClientError(ErrorCode::kUnavailable,
                        "a server is announced but its request/result endpoints did not match");
  }

  bool AnyAliveLocked() const {
    for (const auto& [sid, s] : servers)
      if (s.alive) return true;
    return false;
  }

  /// The least loaded live server (queued work per worker), or "" when none is alive.
  std::string PickServerLocked(const std::string& wanted) const {
    if (!wanted.empty()) {
      auto it = servers.find(wanted);
      return it != servers.end() && it->second.alive ? wanted : "";
    }
    std::string best;
    double load = 0;
    for (const auto& [sid, s] : servers) {
      if (!s.alive) continue;
      const double l = double(s.queued_paths + s.running_paths) / std::max(1u, s.workers);
      if (best.empty() || l < load) {
        best = sid;
        load = l;
      }
    }
    return best;
  }

  void SendLocked(uint64_t rid, Call& call) {
    const double deadline = call.options.deadline.count();
    wire::RequestMessage m(id, rid, call.server, call.request, deadline, static_cast<bool>(call.options.on_path));
    const dds_return_t rc = dds_write(w_request.get(), m.get());
    call.sent = rc >= 0;
  }

  Pending Submit(const CheckRequest& request, CallOptions options) {
    auto call = std::make_shared<Call>();
    call->request = request;
    call->options = std::move(options);
    const auto budget = call->options.deadline.count() > 0
                            ? std::chrono::duration_cast<Clock::duration>(call->options.deadline)
                            : std::chrono::duration_cast<Clock::duration>(opt.default_timeout);
    call->give_up = Clock::now() + budget + opt.grace;
    const uint64_t rid = next_request++;
    Pending p{rid, call->promise.get_future()};
    std::lock_guard<std::mutex> lock(mutex);
    call->server = PickServerLocked(call->options.server_id);
    if (!call->server.empty()) SendLocked(rid, *call);
    calls.emplace(rid, call);  // unsent calls go out when a server appears (or time out)
    return p;
  }

  void OnResult(const adcc_wire_CheckResult& m) {
    std::shared_ptr<Call> call;
    {
      std::lock_guard<std::mutex> lock(mutex);
      auto it = calls.find(m.request_id);
      if (it == calls.end()) return;  // a late duplicate, or another life of this id
      call = it->second;
      if (m.final) calls.erase(it);
    }
    if (!m.final) {
      if (call->options.on_path)
        for (uint32_t i = 0; i < m.paths._length; ++i)
          call->options.on_path(m.paths._buffer[i].index, wire::FromWire(m.paths._buffer[i]));
      return;
    }
    BatchResult r;
    r.request_id = m.request_id;
    r.error = wire::ErrorFromWire(m.error);
    r.message = m.message != nullptr ? m.message : "";
    r.retry_after_s = m.retry_after_s;
    r.server_id = wire::FromBounded(m.server_id);
    r.stats = wire::FromWire(m.stats);
    r.paths.resize(m.paths._length);
    for (uint32_t i = 0; i < m.paths._length; ++i) {
      const auto& p = m.paths._buffer[i];
      if (p.index < r.paths.size()) r.paths[p.index] = wire::FromWire(p);
    }
    call->promise.set_value(std::move(r));
  }

  void OnReply(const adcc_wire_SceneReply& m) {
    std::shared_ptr<UploadCall> up;
    {
      std::lock_guard<std::mutex> lock(mutex);
      auto it = upload_calls.find(m.upload_id);
      if (it == upload_calls.end()) return;
      up = it->second;
      upload_calls.erase(it);
    }
    const ErrorCode code = wire::ErrorFromWire(m.error);
    if (code != ErrorCode::kOk) {
      up->promise.set_exception(std::make_exception_ptr(
          ClientError(code, std::string("server ") + wire::FromBounded(m.server_id) +
                                " rejected the scene: " + (m.message != nullptr ? m.message : ""))));
      return;
    }
    RemoteScene s = wire::FromWire(m.info, wire::FromBounded(m.server_id));
    {
      std::lock_guard<std::mutex> lock(mutex);
      scenes[s.server_id][s.id.hex()] = s;
    }
    up->promise.set_value(std::move(s));
  }

  void OnServerStatus(const adcc_wire_ServerStatus& m, bool alive) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string sid = wire::FromBounded(m.server_id);
    if (alive) {
      servers[sid] = FromWire(m);
    } else if (auto it = servers.find(sid); it != servers.end()) {
      it->second.alive = false;
      // Its unanswered requests wait for a live server (the same one restarted, or another).
      for (auto& [rid, call] : calls)
        if (call->server == sid) {
          call->server.clear();
          call->sent = false;
        }
      scenes.erase(sid);
    }
    changed.notify_all();
  }

  void OnSceneStatus(const adcc_wire_SceneStatus& m) {
    RemoteScene s = wire::FromWire(m.info, wire::FromBounded(m.server_id));
    std::lock_guard<std::mutex> lock(mutex);
    scenes[s.server_id][s.id.hex()] = std::move(s);
    changed.notify_all();
  }

  template <typename T, typename OnData, typename OnGone>
  void Drain(dds_entity_t reader, OnData on_data, OnGone on_gone) {
    constexpr int kMax = 16;
    for (;;) {
      void* buf[kMax] = {nullptr};
      dds_sample_info_t info[kMax];
      const int n = dds_take(reader, buf, info, kMax, kMax);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i) {
        const T& s = *static_cast<const T*>(buf[i]);
        if (info[i].valid_data) {
          on_data(s);
        } else if (info[i].instance_state != DDS_IST_ALIVE) {
          on_gone(s);
        }
      }
      dds_return_loan(reader, buf, n);
    }
  }

  void ReceiveLoop() {
    dds_attach_t triggered[8];
    while (!stop.load()) {
      dds_waitset_wait(waitset.get(), triggered, 8, DDS_MSECS(100));
      if (stop.load()) break;
      Drain<adcc_wire_ServerStatus>(
          r_server_status.get(), [&](const adcc_wire_ServerStatus& m) { OnServerStatus(m, true); },
          [&](const adcc_wire_ServerStatus& m) { OnServerStatus(m, false); });
      Drain<adcc_wire_SceneStatus>(
          r_scene_status.get(), [&](const adcc_wire_SceneStatus& m) { OnSceneStatus(m); },
          [](const adcc_wire_SceneStatus&) {});
      Drain<adcc_wire_CheckResult>(
          r_result.get(), [&](const adcc_wire_CheckResult& m) { OnResult(m); }, [](const adcc_wire_CheckResult&) {});
      Drain<adcc_wire_SceneReply>(
          r_reply.get(), [&](const adcc_wire_SceneReply& m) { OnReply(m); }, [](const adcc_wire_SceneReply&) {});
      Housekeeping();
    }
  }

  // Re-sends requests whose server was lost, and ends calls nobody answered in time.
  void Housekeeping() {
    std::vector<std::pair<uint64_t, std::shared_ptr<Call>>> expired;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto now = Clock::now();
      for (auto it = calls.begin(); it != calls.end();) {
        Call& c = *it->second;
        if (now > c.give_up) {
          expired.emplace_back(it->first, it->second);
          it = calls.erase(it);
          continue;
        }
        if (c.server.empty() || !c.sent) {
          c.server = PickServerLocked(c.options.server_id);
          if (!c.server.empty()) SendLocked(it->first, c);  // same request id: idempotent
        }
        ++it;
      }
    }
    for (auto& [rid, call] : expired)
      call->promise.set_value(Failed(rid, call->server.empty() ? ErrorCode::kUnavailable : ErrorCode::kDeadlineExceeded,
                                     call->server.empty() ? "no live server took the request before its deadline"
                                                          : "server " + call->server + " did not answer in time"));
  }

  RemoteScene Upload(const SceneBundle& bundle, const std::string& server_id) {
    const uint64_t uid = next_upload++;
    auto up = std::make_shared<UploadCall>();
    auto future = up->promise.get_future();
    std::string target;
    {
      std::lock_guard<std::mutex> lock(mutex);
      target = PickServerLocked(server_id);
      if (target.empty()) throw ClientError(ErrorCode::kUnavailable, "no live server to upload the scene to");
      upload_calls.emplace(uid, up);
    }
    adcc_wire_SceneUpload m{};
    wire::CopyBounded(m.client_id, id);
    m.upload_id = uid;
    m.protocol_version = wire::kProtocolVersion;
    wire::CopyBounded(m.server_id, target);
    wire::CopyBounded(m.entry, bundle.entry);
    wire::CopyBounded(m.srdf, bundle.srdf);
    m.source = const_cast<char*>(bundle.source.c_str());
    m.models_dir = const_cast<char*>(bundle.models_dir.c_str());
    std::vector<char*> packages, fallbacks;
    for (const auto& p : bundle.package_paths) packages.push_back(const_cast<char*>(p.c_str()));
    for (const auto& p : bundle.fallback_package_paths) fallbacks.push_back(const_cast<char*>(p.c_str()));
    m.package_paths = {static_cast<uint32_t>(packages.size()), static_cast<uint32_t>(packages.size()), packages.data(),
                       false};
    m.fallback_package_paths = {static_cast<uint32_t>(fallbacks.size()), static_cast<uint32_t>(fallbacks.size()),
                                fallbacks.data(), false};
    std::vector<adcc_wire_File> files(bundle.files.size());
    for (size_t i = 0; i < files.size(); ++i) {
      wire::CopyBounded(files[i].path, bundle.files[i].path);
      files[i].bytes._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(bundle.files[i].bytes.data()));
      files[i].bytes._length = files[i].bytes._maximum = static_cast<uint32_t>(bundle.files[i].bytes.size());
      files[i].bytes._release = false;
    }
    m.files._buffer = files.data();
    m.files._length = m.files._maximum = static_cast<uint32_t>(files.size());
    m.files._release = false;
    wire::Check(dds_write(w_upload.get(), &m), "dds_write (scene upload)");
    if (future.wait_for(opt.upload_timeout) != std::future_status::ready) {
      std::lock_guard<std::mutex> lock(mutex);
      upload_calls.erase(uid);
      throw ClientError(ErrorCode::kDeadlineExceeded, "server " + target + " did not answer the upload of '" +
                                                          bundle.entry + "' within " +
                                                          std::to_string(opt.upload_timeout.count()) + " ms");
    }
    return future.get();
  }
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) { impl_->WaitConnected(); }
Client::~Client() = default;

const std::string& Client::id() const { return impl_->id; }

RemoteScene Client::UploadScene(const std::string& scene_arg, const UploadOptions& options) {
  return impl_->Upload(BundleScene(scene_arg, options.srdf, options.load), options.server_id);
}

RemoteScene Client::UploadBundle(const SceneBundle& bundle, const std::string& server_id) {
  return impl_->Upload(bundle, server_id);
}

std::optional<RemoteScene> Client::FindScene(const SceneId& id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [sid, held] : impl_->scenes) {
    auto it = held.find(id.hex());
    if (it != held.end()) return it->second;
  }
  return std::nullopt;
}

Client::Pending Client::CheckAsync(const CheckRequest& request, CallOptions options) {
  return impl_->Submit(request, std::move(options));
}

BatchResult Client::Check(const CheckRequest& request, CallOptions options) {
  return CheckAsync(request, std::move(options)).result.get();
}

void Client::Cancel(uint64_t request_id) {
  std::string server;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    auto it = impl_->calls.find(request_id);
    if (it == impl_->calls.end()) return;
    server = it->second->server;
  }
  adcc_wire_Cancel c{};
  wire::CopyBounded(c.client_id, impl_->id);
  c.request_id = request_id;
  c.protocol_version = wire::kProtocolVersion;
  wire::CopyBounded(c.server_id, server);
  dds_write(impl_->w_cancel.get(), &c);
}

std::vector<ServerInfo> Client::Servers() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<ServerInfo> v;
  for (const auto& [sid, s] : impl_->servers)
    if (s.alive) v.push_back(s);
  return v;
}

bool Client::WaitForServer(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->AnyAliveLocked(); });
}

}  // namespace adcc
