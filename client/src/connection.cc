// The client's connection: its DDS entities (in its answer partition, wire::AnswerPartition),
// discovery of servers and scenes from their durable status, and the receive thread, which
// hands every sample to its handler and survives whatever a handler throws.
#include <unistd.h>

#include <random>

#include "adcc/base/errors.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/scene_info.h"
#include "detail/client_impl.h"

namespace adcc {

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
  i.id = wire::FromBounded(s.server_id);  // valid UTF-8: OnServerStatus checked
  i.host = wire::PeerText(s.host);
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
  i.max_sample_bytes = s.max_sample_bytes;
  for (uint32_t k = 0; k < s.scenes._length; ++k)
    if (auto id = SceneId::FromHex(wire::FromBounded(s.scenes._buffer[k]))) i.scenes.push_back(*id);
  return i;
}

}  // namespace

Client::Impl::Impl(ClientOptions o) : opt(std::move(o)), id(opt.client_id.empty() ? DefaultClientId() : opt.client_id) {
  const wire::SecuritySettings& sec = opt.dds.security;
  if (sec.enabled()) {
    // The server answers only ids in the sender's identity namespace ("<identity>/..."), so
    // that one identity cannot pose as another identity's client.
    if (sec.identity.empty())
      throw ClientError(ErrorCode::kInvalidArgument, "DDS Security is on but no identity is given");
    if (wire::IdentityOfClient(id) != sec.identity) id = sec.identity + "/" + id;
    id = id.substr(0, 64);
  }
  if (id.size() > 64) throw ClientError(ErrorCode::kInvalidArgument, "client id longer than 64 characters");
  {
    std::random_device rd;  // below 2^52: ids stay exact as JSON and Python numbers
    auto first = [&rd] { return ((uint64_t{rd()} << 32 | rd()) & ((uint64_t{1} << 52) - 1)) | 1; };
    next_request = first();
    next_upload = first();
  }
  participant = wire::CreateParticipant(opt.dds);
  dds_topic_filter result_filter{}, reply_filter{};
  result_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
  result_filter.f.sample_arg = &IsMyResult;
  result_filter.arg = &id;
  reply_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
  reply_filter.f.sample_arg = &IsMyReply;
  reply_filter.arg = &id;
  topics = wire::CreateTopics(participant, &result_filter, &reply_filter);
  using wire::QosKind;
  // With security, the command topics live in this identity's partition (dds.h), which its
  // permissions grant and no other identity's do.
  if (sec.enabled()) {
    publisher = wire::CreatePublisher(participant, wire::ClientPartition(sec.identity));
    subscriber = wire::CreateSubscriber(participant, wire::ClientPartition(sec.identity));
  } else {
    // Answers come on writers of this client's own (a stalled neighbour cannot hold them
    // back); the default partition carries answers to peers the server has no writers for.
    subscriber = wire::CreateSubscriber(participant, std::vector<std::string>{wire::AnswerPartition(id, false), ""});
  }
  const wire::Entity& pub = sec.enabled() ? publisher : participant;
  const wire::Entity& sub = subscriber;
  // The client id in USER_DATA: the server opens this client's answer partition as soon as it
  // discovers the writer, so the first answer need not wait for a new writer to match.
  w_request = wire::CreateWriterWithUserData(pub, topics.request, QosKind::kCommand, id);
  w_cancel = wire::CreateWriter(pub, topics.cancel, QosKind::kCommand);
  w_upload = wire::CreateWriter(pub, topics.upload, QosKind::kUpload);
  r_result = wire::CreateReader(sub, topics.result, QosKind::kCommand);
  r_reply = wire::CreateReader(sub, topics.reply, QosKind::kCommand);
  r_scene_status = wire::CreateReader(participant, topics.scene_status, QosKind::kDurable);
  r_server_status = wire::CreateReader(participant, topics.server_status, QosKind::kDurable);
  waitset = std::make_unique<wire::Waitset>(
      participant, std::initializer_list<const wire::Entity*>{&r_result, &r_reply, &r_scene_status, &r_server_status});
  writer = std::thread([this] { WriteLoop(); });
  receiver = std::thread([this] { ReceiveLoop(); });
}

Client::Impl::~Impl() {
  stop.store(true);
  waitset->Wake();
  if (receiver.joinable()) receiver.join();
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop_writing = true;  // what is queued (cancels too) still goes out
  }
  outbox_cv.notify_one();
  if (writer.joinable()) writer.join();
  std::lock_guard<std::mutex> lock(mutex);
  for (auto& [rid, call] : calls) FailShareLocked(*call, ErrorCode::kUnavailable, "the client closed");
  for (auto& [uid, up] : upload_calls)
    up->promise.set_exception(std::make_exception_ptr(ClientError(ErrorCode::kUnavailable, "the client closed")));
}

// Connects: a live server, and request writer / result reader matched with it.
void Client::Impl::WaitConnected() {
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
    throw ClientError(ErrorCode::kUnavailable, "a server is announced but its request/result endpoints did not match");
  // Without security, the server opens writers in this client's answer partition when it
  // discovers the request writer: waiting (briefly, never failing) for them to match here
  // spares the first answer that wait.
  if (!opt.dds.security.enabled())
    wire::WaitMatched(r_result.get(), false, 2, std::min(left(), std::chrono::milliseconds(2000)));
}

bool Client::Impl::AnyAliveLocked() const {
  for (const auto& [sid, s] : servers)
    if (s.alive) return true;
  return false;
}

void Client::Impl::OnServerStatus(const adcc_wire_ServerStatus& m, bool alive, dds_time_t written) {
  std::lock_guard<std::mutex> lock(mutex);
  const std::optional<std::string> id = wire::PeerId(m.server_id);
  if (!id) {
    ++receive_errors;
    return;
  }
  const std::string& sid = *id;
  // Its unanswered requests wait for a live server (the same one restarted, or another).
  auto resend = [&] {
    for (auto& [rid, call] : calls)
      if (call->server == sid) {
        call->server.clear();
        call->sent = false;
      }
  };
  if (alive) {
    ServerInfo& s = servers[sid];
    const uint64_t updates = s.updates + 1;
    const int32_t was_pid = s.pid;
    const std::string was_host = s.host;
    s = FromWire(m);
    s.updates = updates;
    // The DDS source timestamp: when the server wrote it, on the server's clock.
    s.published = std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(written)));
    // The same server id from another process: a daemon restarted under its --server-id (as a
    // supervisor does) within the old one's lease. That status instance never went NOT_ALIVE (a
    // writer of it lives), and the new process never saw what was sent to the old one.
    if (updates > 1 && (s.pid != was_pid || s.host != was_host)) resend();
  } else if (auto it = servers.find(sid); it != servers.end()) {
    it->second.alive = false;
    resend();
    scenes.erase(sid);
  }
  changed.notify_all();
}

void Client::Impl::OnSceneGone(const adcc_wire_SceneStatus& m) {
  std::lock_guard<std::mutex> lock(mutex);
  // Keyed as OnSceneStatus stores it: the id parsed (any hex case reads as one scene).
  const auto id = SceneId::FromHex(wire::FromBounded(m.scene_id));
  const auto server = wire::PeerId(m.server_id);
  if (!id || !server) return;
  auto it = scenes.find(*server);
  if (it != scenes.end()) it->second.erase(id->hex());
}

void Client::Impl::OnSceneStatus(const adcc_wire_SceneStatus& m) {
  const auto server = wire::PeerId(m.server_id);
  if (!server) {
    ++receive_errors;
    return;
  }
  RemoteScene s;
  try {
    s = wire::FromWire(m.info, *server);
  } catch (const InputError&) {  // malformed: not a scene any request goes to
    ++receive_errors;
    return;
  }
  // The sample's key must name the scene it describes, or its disposal (OnSceneGone, by key)
  // would never remove it.
  const auto key = SceneId::FromHex(wire::FromBounded(m.scene_id));
  if (!key || *key != s.id) {
    ++receive_errors;
    return;
  }
  std::lock_guard<std::mutex> lock(mutex);
  scenes[s.server_id][s.id.hex()] = std::move(s);
  changed.notify_all();
}

void Client::Impl::ReceiveLoop() {
  while (!stop.load()) {
    try {
      waitset->Wait(DDS_MSECS(100));
    } catch (const wire::DdsError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // keep serving timeouts
    }
    if (stop.load()) break;
    // No exception ends this thread (a handler that throws, e.g. out of memory, costs that
    // sample; its call ends by its own timeout): counted, and the loop goes on.
    try {
      wire::TakeAll<adcc_wire_ServerStatus>(
          r_server_status.get(),
          [&](const adcc_wire_ServerStatus& m, const dds_sample_info_t& i) {
            OnServerStatus(m, true, i.source_timestamp);
          },
          [&](const adcc_wire_ServerStatus& m) { OnServerStatus(m, false); });
      wire::TakeAll<adcc_wire_SceneStatus>(
          r_scene_status.get(), [&](const adcc_wire_SceneStatus& m) { OnSceneStatus(m); },
          [&](const adcc_wire_SceneStatus& m) { OnSceneGone(m); });
      wire::TakeAll<adcc_wire_CheckResult>(
          r_result.get(), [&](const adcc_wire_CheckResult& m) { OnResult(m); }, [](const adcc_wire_CheckResult&) {});
      wire::TakeAll<adcc_wire_SceneReply>(
          r_reply.get(), [&](const adcc_wire_SceneReply& m) { OnReply(m); }, [](const adcc_wire_SceneReply&) {});
      Housekeeping();
    } catch (const std::exception&) {
      ++receive_errors;
    }
  }
}

}  // namespace adcc
