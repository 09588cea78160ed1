#include "adcc/client/client.h"

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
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
// Upper bounds of the serialised (CDR) size of request and upload samples, to refuse up front
// what a participant's MaxSampleSize would drop silently on the way (the caller would wait
// until its deadline). Each sequence element or string costs at most its payload + 8 bytes
// (length + alignment); the fixed fields, headers and bounded strings fit in kFixedSampleBytes.
constexpr uint64_t kFixedSampleBytes = 1024;
uint64_t PathSampleBytes(const std::vector<Config>& path) {
  uint64_t values = 0;
  for (const Config& q : path) values += static_cast<uint64_t>(q.size());
  return 8 + 8 * values;
}
uint64_t UploadSampleBytes(const SceneBundle& b) {
  uint64_t bytes = kFixedSampleBytes + 2 * 4104 + b.source.size() + b.models_dir.size() + 16;
  for (const auto& p : b.package_paths) bytes += p.size() + 8;
  for (const auto& p : b.fallback_package_paths) bytes += p.size() + 8;
  for (const auto& f : b.files) bytes += 4104 + f.bytes.size() + 8;
  return bytes;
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
  i.max_sample_bytes = s.max_sample_bytes;
  for (uint32_t k = 0; k < s.scenes._length; ++k)
    if (auto id = SceneId::FromHex(wire::FromBounded(s.scenes._buffer[k]))) i.scenes.push_back(*id);
  return i;
}

// Runs the callers' callbacks (streamed paths, then the final answer of a streamed batch) in
// order on a thread of their own: a slow or throwing callback must not stall the receive
// thread, whose reader would then fill and hold back the server's writer for every client.
class Dispatcher {
 public:
  Dispatcher() : thread_([this] { Loop(); }) {}
  ~Dispatcher() {  // runs what is queued, then stops
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void Post(std::function<void()> fn) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(fn));
    }
    cv_.notify_one();
  }

 private:
  void Loop() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;
        fn = std::move(queue_.front());
        queue_.pop_front();
      }
      try {
        fn();
      } catch (...) {
        // A caller's callback threw: theirs to handle; this thread keeps serving the others.
      }
    }
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

struct Client::Impl {
  ClientOptions opt;
  std::string id;

  wire::Entity participant;
  wire::Topics topics;
  wire::Entity publisher, subscriber;  ///< this identity's partition (with DDS Security only)
  wire::Entity w_request, w_cancel, w_upload;
  wire::Entity r_result, r_reply, r_scene_status, r_server_status;
  std::unique_ptr<wire::Waitset> waitset;

  /// What the caller waits for: one batch, answered by one or more shares (one per server).
  struct Batch {
    std::promise<BatchResult> promise;
    std::function<void(size_t, const CheckResult&)> on_path;
    BatchResult result;  ///< paths sized to the request; filled as shares finish
    size_t shares_left = 0;
    std::vector<uint64_t> shares;      ///< wire request ids
    std::vector<std::string> servers;  ///< that answered
  };
  /// One wire request: a share of a batch for one server.
  struct Call {
    CheckRequest request;       ///< the share's paths; kept to re-send after a lost server
    std::vector<size_t> index;  ///< share path k -> batch path
    std::shared_ptr<Batch> batch;
    CallOptions options;
    std::string server;                ///< "" while no live server has it
    std::vector<std::string> refused;  ///< servers that answered busy / unknown scene
    Clock::time_point give_up;
    uint64_t sample_bytes = kFixedSampleBytes;  ///< bound of its serialised size
    bool sent = false;  ///< set when its write is queued (see Write), cleared when it fails or the server is lost
  };
  /// A DDS write decided under `mutex` (queued on `outbox`) and made by Flush after `mutex` is
  /// released, so a blocking dds_write never stalls the receive thread or other callers while
  /// they hold the state. Whoever holds `write_mutex` drains `outbox` in FIFO order, so writes
  /// leave in the order they were decided (a cancel never overtakes its request, a re-send
  /// keeps its request id). Lock order: write_mutex, then mutex (briefly); nobody waits for
  /// write_mutex while holding mutex.
  struct Write {
    bool cancel = false;
    uint64_t rid = 0;
    std::shared_ptr<Call> call;  ///< requests: Call::request and options are immutable once sent
    std::string server;
  };
  struct UploadCall {
    std::promise<RemoteScene> promise;
  };

  mutable std::mutex mutex;
  std::mutex write_mutex;    // see Write
  std::deque<Write> outbox;  // under mutex
  mutable std::condition_variable changed;
  std::map<uint64_t, std::shared_ptr<Call>> calls;     // by wire request id
  std::map<uint64_t, std::shared_ptr<Batch>> batches;  // by the id Pending gives the caller
  std::map<uint64_t, std::shared_ptr<UploadCall>> upload_calls;
  std::map<std::string, ServerInfo> servers;
  std::map<std::string, std::map<std::string, RemoteScene>> scenes;  // server -> scene hex -> info
  std::atomic<uint64_t> next_request{1}, next_upload{1};
  std::atomic<bool> stop{false};
  Dispatcher dispatcher;
  std::thread receiver;

  explicit Impl(ClientOptions o) : opt(std::move(o)), id(opt.client_id.empty() ? DefaultClientId() : opt.client_id) {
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
    }
    const wire::Entity& pub = sec.enabled() ? publisher : participant;
    const wire::Entity& sub = sec.enabled() ? subscriber : participant;
    w_request = wire::CreateWriter(pub, topics.request, QosKind::kCommand);
    w_cancel = wire::CreateWriter(pub, topics.cancel, QosKind::kCommand);
    w_upload = wire::CreateWriter(pub, topics.upload, QosKind::kUpload);
    r_result = wire::CreateReader(sub, topics.result, QosKind::kCommand);
    r_reply = wire::CreateReader(sub, topics.reply, QosKind::kCommand);
    r_scene_status = wire::CreateReader(participant, topics.scene_status, QosKind::kDurable);
    r_server_status = wire::CreateReader(participant, topics.server_status, QosKind::kDurable);
    waitset = std::make_unique<wire::Waitset>(participant, std::initializer_list<const wire::Entity*>{
                                                               &r_result, &r_reply, &r_scene_status, &r_server_status});
    receiver = std::thread([this] { ReceiveLoop(); });
  }

  ~Impl() {
    stop.store(true);
    waitset->Wake();
    if (receiver.joinable()) receiver.join();
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [rid, call] : calls) FailShareLocked(*call, ErrorCode::kUnavailable, "the client closed");
    for (auto& [uid, up] : upload_calls)
      up->promise.set_exception(std::make_exception_ptr(ClientError(ErrorCode::kUnavailable, "the client closed")));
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

  /// Live servers that hold `scene` (all live servers when none does), with their free
  /// capacity: workers / (1 + queued work per worker).
  std::vector<std::pair<std::string, double>> CandidatesLocked(const SceneId& scene,
                                                               const std::vector<std::string>& refused) const {
    std::vector<std::pair<std::string, double>> holders, live;
    for (const auto& [sid, s] : servers) {
      if (!s.alive || std::find(refused.begin(), refused.end(), sid) != refused.end()) continue;
      const double w = std::max(1u, s.workers);
      const double capacity = w / (1.0 + double(s.queued_paths + s.running_paths) / w);
      live.emplace_back(sid, capacity);
      auto held = scenes.find(sid);
      if (held != scenes.end() && held->second.count(scene.hex()) != 0) holders.emplace_back(sid, capacity);
    }
    return holders.empty() ? live : holders;
  }

  /// The server for a share: `wanted` if alive, else the candidate with the most free capacity.
  std::string PickServerLocked(const std::string& wanted, const SceneId& scene,
                               const std::vector<std::string>& refused = {}) const {
    if (!wanted.empty()) {
      auto it = servers.find(wanted);
      return it != servers.end() && it->second.alive ? wanted : "";
    }
    std::string best;
    double capacity = -1;
    for (const auto& [sid, c] : CandidatesLocked(scene, refused))
      if (c > capacity) {
        best = sid;
        capacity = c;
      }
    return best;
  }

  /// The largest sample `server` and this participant both accept (0 = no limit known).
  uint64_t SampleLimitLocked(const std::string& server) const {
    uint64_t limit = opt.dds.max_sample_bytes;  // Cyclone drops larger samples in either direction
    auto it = servers.find(server);
    if (it != servers.end() && it->second.max_sample_bytes > 0)
      limit = limit == 0 ? it->second.max_sample_bytes : std::min(limit, it->second.max_sample_bytes);
    return limit;
  }

  std::string TooLargeMessage(const std::string& what, uint64_t bytes, const std::string& server) const {
    return what + " would be a DDS sample of up to " + std::to_string(bytes) + " bytes; " +
           (server.empty() ? std::string("this client") : "server " + server) + " accepts samples up to " +
           std::to_string(SampleLimitLocked(server)) + " bytes (Cyclone MaxSampleSize; adccd --max-sample-mb)";
  }

  /// Queues the share's write to call->server (made by Flush). False, queueing nothing, when
  /// the share is larger than that server accepts.
  bool SendLocked(uint64_t rid, const std::shared_ptr<Call>& call) {
    const uint64_t limit = SampleLimitLocked(call->server);
    if (limit > 0 && call->sample_bytes > limit) return false;
    call->sent = true;  // now, so that nothing re-sends it meanwhile; Flush undoes it if the write fails
    outbox.push_back({false, rid, call, call->server});
    return true;
  }

  void CancelLocked(uint64_t rid, const std::string& server) { outbox.push_back({true, rid, nullptr, server}); }

  /// Releases `state` (a lock of `mutex`), then makes the queued writes (see Write).
  void Flush(std::unique_lock<std::mutex>& state) {
    const bool idle = outbox.empty();
    state.unlock();
    if (idle) return;
    std::lock_guard<std::mutex> w(write_mutex);
    for (;;) {
      Write x;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (outbox.empty()) return;
        x = std::move(outbox.front());
        outbox.pop_front();
      }
      if (x.cancel) {
        adcc_wire_Cancel c{};
        wire::CopyBounded(c.client_id, id);
        c.request_id = x.rid;
        c.protocol_version = wire::kProtocolVersion;
        wire::CopyBounded(c.server_id, x.server);
        dds_write(w_cancel.get(), &c);
        continue;
      }
      const Call& call = *x.call;
      // Without a deadline of its own, the server stops when this client would give up anyway.
      const double deadline = call.options.deadline.count() != 0  // a negative one is the server's to refuse
                                  ? call.options.deadline.count()
                                  : std::chrono::duration<double>(opt.default_timeout).count();
      wire::RequestMessage m(id, x.rid, x.server, call.request, deadline, static_cast<bool>(call.options.on_path));
      if (dds_write(w_request.get(), m.get()) < 0) {
        std::lock_guard<std::mutex> lock(mutex);
        if (x.call->server == x.server) x.call->sent = false;  // Housekeeping tries again
      }
    }
  }

  // Spreads a batch over the live servers that hold its scene, in proportion to their free
  // capacity (smooth weighted round-robin, so heavy stretches of a batch are interleaved),
  // one share per server; a single server, a chosen server or a one-path batch is one share.
  Pending Submit(const CheckRequest& request, CallOptions options) {
    auto batch = std::make_shared<Batch>();
    batch->on_path = options.on_path;
    batch->result.paths.resize(request.paths.size());
    const auto budget = options.deadline.count() > 0 ? std::chrono::duration_cast<Clock::duration>(options.deadline)
                                                     : std::chrono::duration_cast<Clock::duration>(opt.default_timeout);
    const auto give_up = Clock::now() + budget + opt.grace;
    std::unique_lock<std::mutex> lock(mutex);
    std::vector<std::pair<std::string, double>> targets;
    if (options.server_id.empty() && request.paths.size() > 1) targets = CandidatesLocked(request.scene, {});
    if (targets.size() < 2) targets = {{PickServerLocked(options.server_id, request.scene), 1.0}};
    std::vector<std::vector<size_t>> assigned(targets.size());
    std::vector<double> credit(targets.size(), 0.0);
    double total = 0;
    for (const auto& t : targets) total += t.second;
    for (size_t i = 0; i < request.paths.size(); ++i) {
      size_t best = 0;
      for (size_t k = 0; k < targets.size(); ++k) {
        credit[k] += targets[k].second;
        if (credit[k] > credit[best]) best = k;
      }
      credit[best] -= total;
      assigned[best].push_back(i);
    }
    // A target's paths go out in as many shares as its sample limit needs; a path that alone
    // exceeds it is answered here (kTooLarge), never sent to be dropped on the way.
    std::vector<std::shared_ptr<Call>> shares;
    auto new_share = [&](const std::string& server) {
      auto c = std::make_shared<Call>();
      c->request.scene = request.scene;
      c->request.options = request.options;
      c->batch = batch;
      c->options = options;
      c->give_up = give_up;
      c->server = server;
      shares.push_back(c);
      return c.get();
    };
    for (size_t k = 0; k < targets.size(); ++k) {
      const uint64_t limit = SampleLimitLocked(targets[k].first);
      Call* share = nullptr;
      for (size_t i : assigned[k]) {
        const uint64_t bytes = PathSampleBytes(request.paths[i]);
        if (limit > 0 && kFixedSampleBytes + bytes > limit) {
          CheckResult& r = batch->result.paths[i];
          r.verdict = Verdict::kInvalid;
          r.error = ErrorCode::kTooLarge;
          r.message = TooLargeMessage("path " + std::to_string(i), kFixedSampleBytes + bytes, targets[k].first) +
                      "; split the path";
          r.free_prefix = 0.0;
          continue;
        }
        if (share == nullptr || (limit > 0 && share->sample_bytes + bytes > limit)) share = new_share(targets[k].first);
        share->request.paths.push_back(request.paths[i]);
        share->index.push_back(i);
        share->sample_bytes += bytes;
      }
    }
    if (request.paths.empty()) new_share(targets[0].first);  // the server answers the empty batch
    uint64_t batch_id = 0;
    for (const auto& share : shares) {
      const uint64_t rid = next_request++;
      if (batch_id == 0) batch_id = rid;  // the caller's id is its first share's wire id
      if (!share->server.empty()) SendLocked(rid, share);  // fits: split by this server's limit
      calls.emplace(rid, share);  // unsent shares go out when a server appears (or time out)
      batch->shares.push_back(rid);
      ++batch->shares_left;
    }
    auto future = batch->promise.get_future();
    if (shares.empty()) {  // every path refused here: answered at once
      const uint64_t rid = next_request++;
      batch->result.request_id = rid;
      batch->promise.set_value(std::move(batch->result));
      return Pending{rid, std::move(future)};
    }
    batch->result.request_id = batch_id;
    batches.emplace(batch_id, batch);
    Flush(lock);
    return Pending{batch_id, std::move(future)};
  }

  /// Ends a share with a request-level error: its paths are undecided, never free.
  void FailShareLocked(Call& c, ErrorCode code, const std::string& message, double retry_after_s = 0) {
    Batch& b = *c.batch;
    for (size_t k = 0; k < c.index.size(); ++k) {
      CheckResult& r = b.result.paths[c.index[k]];
      r.verdict = Verdict::kUndecided;
      r.error = code;
      r.message = message;
      r.free_prefix = 0.0;
    }
    if (b.result.error == ErrorCode::kOk) {
      b.result.error = code;
      b.result.message = message;
      b.result.retry_after_s = retry_after_s;
    }
    FinishShareLocked(c);
  }

  void FinishShareLocked(Call& c) {
    Batch& b = *c.batch;
    if (!c.server.empty() && std::find(b.servers.begin(), b.servers.end(), c.server) == b.servers.end())
      b.servers.push_back(c.server);
    if (--b.shares_left > 0) return;
    for (size_t i = 0; i < b.servers.size(); ++i) b.result.server_id += (i ? "," : "") + b.servers[i];
    batches.erase(b.result.request_id);
    if (b.on_path) {
      // After the streamed paths already queued for the caller's callback.
      dispatcher.Post([batch = c.batch] { batch->promise.set_value(std::move(batch->result)); });
    } else {
      b.promise.set_value(std::move(b.result));
    }
  }

  void OnResult(const adcc_wire_CheckResult& m) {
    std::shared_ptr<Call> call;
    {
      std::unique_lock<std::mutex> lock(mutex);
      auto it = calls.find(m.request_id);
      if (it == calls.end()) return;  // a late duplicate, or another life of this id
      call = it->second;
      if (m.final) {
        const ErrorCode code = wire::ErrorFromWire(m.error);
        const std::string server = wire::FromBounded(m.server_id);
        const std::string message = m.message != nullptr ? m.message : "";
        if (code == ErrorCode::kBusy || code == ErrorCode::kUnknownScene) {
          // Another server may take it (same request id: a server answers an id once).
          call->refused.push_back(server);
          const std::string other =
              call->options.server_id.empty() ? PickServerLocked("", call->request.scene, call->refused) : "";
          if (!other.empty()) {
            const std::string was = call->server;
            call->server = other;
            if (SendLocked(m.request_id, call)) {
              Flush(lock);
              return;
            }
            call->server = was;  // too large for the other one: the refusal stands
          }
        }
        calls.erase(it);
        if (code != ErrorCode::kOk) {
          call->server = server;
          FailShareLocked(*call, code, message, m.retry_after_s);
          return;
        }
        Batch& b = *call->batch;
        for (uint32_t i = 0; i < m.paths._length; ++i) {
          const auto& p = m.paths._buffer[i];
          if (p.index < call->index.size()) b.result.paths[call->index[p.index]] = wire::FromWire(p);
        }
        b.result.stats += wire::FromWire(m.stats);
        call->server = server;
        FinishShareLocked(*call);
        return;
      }
    }
    // A streamed path: the caller's callback runs on the dispatcher thread, in order.
    if (call->batch->on_path)
      for (uint32_t i = 0; i < m.paths._length; ++i) {
        const auto& p = m.paths._buffer[i];
        if (p.index >= call->index.size()) continue;
        dispatcher.Post(
            [batch = call->batch, index = call->index[p.index], r = wire::FromWire(p)] { batch->on_path(index, r); });
      }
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

  void OnServerStatus(const adcc_wire_ServerStatus& m, bool alive, dds_time_t written = 0) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string sid = wire::FromBounded(m.server_id);
    if (alive) {
      ServerInfo& s = servers[sid];
      const uint64_t updates = s.updates + 1;
      s = FromWire(m);
      s.updates = updates;
      s.published = std::chrono::system_clock::time_point(
          std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(written)));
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

  void OnSceneGone(const adcc_wire_SceneStatus& m) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = scenes.find(wire::FromBounded(m.server_id));
    if (it != scenes.end()) it->second.erase(wire::FromBounded(m.scene_id));
  }

  void OnSceneStatus(const adcc_wire_SceneStatus& m) {
    RemoteScene s = wire::FromWire(m.info, wire::FromBounded(m.server_id));
    std::lock_guard<std::mutex> lock(mutex);
    scenes[s.server_id][s.id.hex()] = std::move(s);
    changed.notify_all();
  }

  void ReceiveLoop() {
    while (!stop.load()) {
      try {
        waitset->Wait(DDS_MSECS(100));
      } catch (const wire::DdsError&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // keep serving timeouts
      }
      if (stop.load()) break;
      wire::TakeAll<adcc_wire_ServerStatus>(
          r_server_status.get(),
          [&](const adcc_wire_ServerStatus& m, const dds_sample_info_t& i) { OnServerStatus(m, true, i.source_timestamp); },
          [&](const adcc_wire_ServerStatus& m) { OnServerStatus(m, false); });
      wire::TakeAll<adcc_wire_SceneStatus>(
          r_scene_status.get(), [&](const adcc_wire_SceneStatus& m) { OnSceneStatus(m); },
          [&](const adcc_wire_SceneStatus& m) { OnSceneGone(m); });
      wire::TakeAll<adcc_wire_CheckResult>(
          r_result.get(), [&](const adcc_wire_CheckResult& m) { OnResult(m); }, [](const adcc_wire_CheckResult&) {});
      wire::TakeAll<adcc_wire_SceneReply>(
          r_reply.get(), [&](const adcc_wire_SceneReply& m) { OnReply(m); }, [](const adcc_wire_SceneReply&) {});
      Housekeeping();
    }
  }

  // Re-sends shares whose server was lost (same request id, to a live server holding the
  // scene), and ends shares nobody answered in time.
  void Housekeeping() {
    std::unique_lock<std::mutex> lock(mutex);
    const auto now = Clock::now();
    for (auto it = calls.begin(); it != calls.end();) {
      Call& c = *it->second;
      if (now > c.give_up) {
        auto call = it->second;
        if (c.sent) CancelLocked(it->first, c.server);  // the server need not go on for nobody
        it = calls.erase(it);
        if (c.server.empty())
          FailShareLocked(*call, ErrorCode::kUnavailable, "no live server took the request before its deadline");
        else
          FailShareLocked(*call, ErrorCode::kDeadlineExceeded, "server " + c.server + " did not answer in time");
        continue;
      }
      if (c.server.empty() || !c.sent) {
        c.server = PickServerLocked(c.options.server_id, c.request.scene, c.refused);
        if (!c.server.empty() && !SendLocked(it->first, it->second)) {
          // Split for another server's (or no known) limit; this one takes less.
          auto call = it->second;
          it = calls.erase(it);
          FailShareLocked(*call, ErrorCode::kTooLarge,
                          TooLargeMessage("the request", call->sample_bytes, call->server));
          continue;
        }
      }
      ++it;
    }
    Flush(lock);
  }

  RemoteScene Upload(const SceneBundle& bundle, const std::string& server_id) {
    const uint64_t uid = next_upload++;
    auto up = std::make_shared<UploadCall>();
    auto future = up->promise.get_future();
    std::string target;
    {
      std::lock_guard<std::mutex> lock(mutex);
      target = PickServerLocked(server_id, SceneId{});
      if (target.empty()) throw ClientError(ErrorCode::kUnavailable, "no live server to upload the scene to");
      // A larger sample would be dropped on the way and the caller would wait for nothing.
      const uint64_t bytes = UploadSampleBytes(bundle), limit = SampleLimitLocked(target);
      if (limit > 0 && bytes > limit)
        throw ClientError(ErrorCode::kTooLarge, TooLargeMessage("the upload of '" + bundle.entry + "'", bytes, target));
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
    // Wait for the reply, but not for a server that went away meanwhile.
    const auto until = Clock::now() + opt.upload_timeout;
    while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      std::lock_guard<std::mutex> lock(mutex);
      auto it = servers.find(target);
      const bool alive = it != servers.end() && it->second.alive;
      if (!alive || Clock::now() > until) {
        upload_calls.erase(uid);
        throw ClientError(alive ? ErrorCode::kDeadlineExceeded : ErrorCode::kUnavailable,
                          "server " + target + (alive ? " did not answer" : " went away before answering") +
                              " the upload of '" + bundle.entry + "'");
      }
    }
    return future.get();
  }
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) { impl_->WaitConnected(); }
Client::~Client() = default;

const std::string& Client::id() const { return impl_->id; }

RemoteScene Client::UploadScene(const std::string& scene_arg, const UploadOptions& options) {
  return UploadBundle(BundleScene(scene_arg, options.srdf, options.load), options.server_id);
}

RemoteScene Client::UploadBundle(const SceneBundle& bundle, const std::string& server_id) {
  if (!server_id.empty()) return impl_->Upload(bundle, server_id);
  // To every live server, so that batches can spread over all of them.
  std::vector<std::string> live;
  for (const ServerInfo& s : Servers()) live.push_back(s.id);
  if (live.empty()) throw ClientError(ErrorCode::kUnavailable, "no live server to upload the scene to");
  std::optional<RemoteScene> first;
  std::exception_ptr error;
  for (const std::string& sid : live) {
    try {
      RemoteScene s = impl_->Upload(bundle, sid);
      if (!first) first = std::move(s);
    } catch (const ClientError&) {
      if (!error) error = std::current_exception();
    }
  }
  if (!first) std::rethrow_exception(error);
  return *first;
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
  std::unique_lock<std::mutex> lock(impl_->mutex);
  auto b = impl_->batches.find(request_id);
  if (b == impl_->batches.end()) return;
  const std::vector<uint64_t> shares = b->second->shares;  // a share may finish the batch below
  for (uint64_t rid : shares) {
    auto c = impl_->calls.find(rid);
    if (c == impl_->calls.end()) continue;
    if (c->second->sent) {
      impl_->CancelLocked(rid, c->second->server);  // the server answers what is decided
    } else {
      // Never sent (no live server yet): nothing to stop but here.
      auto call = c->second;
      impl_->calls.erase(c);
      impl_->FailShareLocked(*call, ErrorCode::kCancelled, "cancelled before any server took it");
    }
  }
  impl_->Flush(lock);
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
