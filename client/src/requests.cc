// Request tracking: a batch is split into shares (placement.h), each a wire request to one
// server, queued on the outbox and written outside the state lock; results fill the batch,
// and a share whose server is lost, refuses it or takes this client for gone is re-sent.
#include <algorithm>

#include "adcc/wire/convert.h"
#include "adcc/wire/fault_hook.h"
#include "detail/client_impl.h"
#include "adcc/client/detail/placement.h"
#include "adcc/client/detail/answer_check.h"

namespace adcc {

using client_detail::kFixedSampleBytes;

namespace {
uint64_t PathSampleBytes(const std::vector<Config>& path) {
  uint64_t values = 0;
  for (const Config& q : path) values += static_cast<uint64_t>(q.size());
  return 8 + 8 * values;
}

}  // namespace

/// Live servers that hold `scene` (all live servers when none does), with their free
/// capacity (placement.h).
std::vector<std::pair<std::string, double>> Client::Impl::CandidatesLocked(
    const SceneId& scene, const std::vector<std::string>& refused) const {
  std::vector<client_detail::ServerLoad> loads;
  for (const auto& [sid, s] : servers) {
    auto held = scenes.find(sid);
    loads.push_back({sid, s.alive, s.workers, s.queued_paths, s.running_paths,
                     held != scenes.end() && held->second.count(scene.hex()) != 0});
  }
  return client_detail::Candidates(loads, refused);
}

/// The server for a share: `wanted` if alive, else the candidate with the most free capacity.
std::string Client::Impl::PickServerLocked(const std::string& wanted, const SceneId& scene,
                                           const std::vector<std::string>& refused) const {
  if (!wanted.empty()) {
    auto it = servers.find(wanted);
    return it != servers.end() && it->second.alive ? wanted : "";
  }
  return client_detail::Best(CandidatesLocked(scene, refused));
}

/// The largest sample `server` and this participant both accept (0 = no limit known).
uint64_t Client::Impl::SampleLimitLocked(const std::string& server) const {
  uint64_t limit = opt.dds.max_sample_bytes;  // Cyclone drops larger samples in either direction
  auto it = servers.find(server);
  if (it != servers.end() && it->second.max_sample_bytes >= client_detail::kMinSampleBytes)
    limit = limit == 0 ? it->second.max_sample_bytes : std::min(limit, it->second.max_sample_bytes);
  return limit;
}

std::string Client::Impl::TooLargeMessage(const std::string& what, uint64_t bytes, const std::string& server) const {
  return what + " would be a DDS sample of up to " + std::to_string(bytes) + " bytes; " +
         (server.empty() ? std::string("this client") : "server " + server) + " accepts samples up to " +
         std::to_string(SampleLimitLocked(server)) + " bytes (Cyclone MaxSampleSize; adccd --max-sample-mb)";
}

/// Queues the share's write to call->server (made by Flush). False, queueing nothing, when
/// the share is larger than that server accepts.
bool Client::Impl::SendLocked(uint64_t rid, const std::shared_ptr<Call>& call) {
  const uint64_t limit = SampleLimitLocked(call->server);
  if (limit > 0 && call->sample_bytes > limit) return false;
  call->sent = true;  // now, so that nothing re-sends it meanwhile; Flush undoes it if the write fails
  if (std::find(call->sent_to.begin(), call->sent_to.end(), call->server) == call->sent_to.end())
    call->sent_to.push_back(call->server);
  outbox.push_back({false, rid, call, call->server});
  return true;
}

void Client::Impl::CancelLocked(uint64_t rid, const std::string& server) {
  outbox.push_back({true, rid, nullptr, server});
}

/// Releases `state` (a lock of `mutex`), then makes the queued writes (see Write).
void Client::Impl::Flush(std::unique_lock<std::mutex>& state) {
  const bool idle = outbox.empty();
  state.unlock();
  if (!idle) outbox_cv.notify_one();
}

void Client::Impl::WriteLoop() {
  std::unique_lock<std::mutex> lock(mutex);
  for (;;) {
    outbox_cv.wait(lock, [&] { return !outbox.empty() || stop_writing; });
    if (outbox.empty()) return;  // stopping, and everything written
    Write x = std::move(outbox.front());
    outbox.pop_front();
    lock.unlock();
    bool written = true;
    try {
      if (x.cancel) {
        adcc_wire_Cancel c{};
        wire::CopyBounded(c.client_id, id);
        c.request_id = x.rid;
        c.protocol_version = wire::kProtocolVersion;
        wire::CopyBounded(c.server_id, x.server);
        dds_write(w_cancel.get(), &c);
      } else {
        const Call& call = *x.call;
        // Without a deadline of its own, the server stops when this client would give up anyway.
        const double deadline = call.options.deadline.count() != 0  // a negative one is the server's to refuse
                                    ? call.options.deadline.count()
                                    : std::chrono::duration<double>(opt.default_timeout).count();
        wire::RequestMessage m(id, x.rid, x.server, call.request, deadline, static_cast<bool>(call.options.on_path));
        written = dds_write(w_request.get(), m.get()) >= 0;
      }
    } catch (const std::exception&) {  // no exception ends this thread: Housekeeping tries again
      ++receive_errors;
      written = false;
    }
    lock.lock();
    if (!written && !x.cancel && x.call->server == x.server) x.call->sent = false;  // Housekeeping tries again
  }
}

// Spreads a batch over the live servers that hold its scene, in proportion to their free
// capacity (smooth weighted round-robin, so heavy stretches of a batch are interleaved),
// one share per server; a single server, a chosen server or a one-path batch is one share.
Client::Pending Client::Impl::Submit(const CheckRequest& request, CallOptions options) {
  auto batch = std::make_shared<Batch>();
  batch->on_path = options.on_path;
  batch->result.paths.resize(request.paths.size());
  if (batch->on_path) batch->streamed.assign(request.paths.size(), false);
  const auto budget = options.deadline.count() > 0 ? std::chrono::duration_cast<Clock::duration>(options.deadline)
                                                   : std::chrono::duration_cast<Clock::duration>(opt.default_timeout);
  const auto give_up = Clock::now() + budget + opt.grace;
  std::unique_lock<std::mutex> lock(mutex);
  std::vector<std::pair<std::string, double>> targets;
  if (options.server_id.empty() && request.paths.size() > 1) targets = CandidatesLocked(request.scene, {});
  if (targets.size() < 2) targets = {{PickServerLocked(options.server_id, request.scene), 1.0}};
  std::vector<double> capacity;
  for (const auto& t : targets) capacity.push_back(t.second);
  const std::vector<std::vector<size_t>> assigned = client_detail::Spread(request.paths.size(), capacity);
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
    if (batch_id == 0) batch_id = rid;                   // the caller's id is its first share's wire id
    if (!share->server.empty()) SendLocked(rid, share);  // fits: split by this server's limit
    calls.emplace(rid, share);                           // unsent shares go out when a server appears (or time out)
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
void Client::Impl::FailShareLocked(Call& c, ErrorCode code, const std::string& message, double retry_after_s) {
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

void Client::Impl::FinishShareLocked(Call& c) {
  Batch& b = *c.batch;
  // Each path reaches on_path once: one the server did not stream (it sheds streamed paths it
  // cannot deliver, a failed share streams none) is reported from the final answer, before the
  // batch's result (PostFinal runs after these).
  if (b.on_path)
    for (const size_t index : c.index)
      if (!b.streamed[index]) {
        b.streamed[index] = true;
        dispatcher.Post([batch = c.batch, index, r = b.result.paths[index]] { batch->on_path(index, r); });
      }
  if (!c.server.empty() && std::find(b.servers.begin(), b.servers.end(), c.server) == b.servers.end())
    b.servers.push_back(c.server);
  if (--b.shares_left > 0) return;
  for (size_t i = 0; i < b.servers.size(); ++i) b.result.server_id += (i ? "," : "") + b.servers[i];
  batches.erase(b.result.request_id);
  if (b.on_path) {
    // After the streamed paths already queued for the caller's callback.
    dispatcher.PostFinal([batch = c.batch] { batch->promise.set_value(std::move(batch->result)); });
  } else {
    b.promise.set_value(std::move(b.result));
  }
}

void Client::Impl::OnResult(const adcc_wire_CheckResult& m) {
  wire::FaultPoint("client_receive");
  std::shared_ptr<Call> call;
  std::vector<std::pair<size_t, uint32_t>> fresh;  // streamed: (share path, message path) not yet seen
  const std::string server = wire::FromBounded(m.server_id);  // compared byte for byte
  {
    std::unique_lock<std::mutex> lock(mutex);
    auto it = calls.find(m.request_id);
    if (it == calls.end()) return;  // a late duplicate, or another life of this id
    call = it->second;
    // Only a server this share was written to answers it (a peer posing as another server
    // still can: DDS Security's identities are what stop that, docs/service.md).
    if (std::find(call->sent_to.begin(), call->sent_to.end(), server) == call->sent_to.end()) return;
    if (m.final) {
      const ErrorCode code = wire::ErrorFromWire(m.error);
      const std::string message = wire::PeerString(m.message);
      if (code == ErrorCode::kUnavailable && call->resends < 3) {
        // The server took this client for gone (a pause or a partition outlasted a lease) and
        // dropped the request unanswered: Housekeeping re-sends it (same request id) once a
        // server is alive, perhaps before this client sees that one alive again.
        ++call->resends;
        call->server.clear();
        call->sent = false;
        return;
      }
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
      if (m.paths_total != call->index.size()) {  // not an answer to this share
        FailShareLocked(*call, ErrorCode::kInternal,
                        "server " + server + " answered with " + std::to_string(m.paths_total) + " paths, " +
                            std::to_string(call->index.size()) + " were sent");
        return;
      }
      Batch& b = *call->batch;
      std::vector<char> answered(call->index.size(), 0);
      for (uint32_t i = 0; i < m.paths._length; ++i) {
        const auto& p = m.paths._buffer[i];
        if (p.index >= call->index.size()) continue;
        b.result.paths[call->index[p.index]] =
            client_detail::CheckedAnswer(wire::FromWire(p), call->request.paths[p.index], server);
        answered[p.index] = 1;
      }
      // A final answer that leaves a path out (a faulty or hostile server) must not leave that
      // path as it was built: it reads undecided, never free.
      for (size_t k = 0; k < answered.size(); ++k)
        if (!answered[k]) {
          CheckResult& r = b.result.paths[call->index[k]];
          r = CheckResult{};  // undecided, kInternal
          r.message = "server " + server + "'s final answer left out this path";
        }
      b.result.stats += wire::FromWire(m.stats);
      call->server = server;
      FinishShareLocked(*call);
      return;
    }
    if (!call->batch->on_path) return;
    Batch& b = *call->batch;
    for (uint32_t i = 0; i < m.paths._length; ++i) {
      const uint32_t k = m.paths._buffer[i].index;
      if (k >= call->index.size() || b.streamed[call->index[k]]) continue;  // streamed before a re-send
      b.streamed[call->index[k]] = true;
      fresh.emplace_back(k, i);
    }
  }
  // A streamed path: the caller's callback runs on the dispatcher thread, in order.
  for (const auto& [k, i] : fresh)
    dispatcher.Post([batch = call->batch, index = call->index[k],
                     r = client_detail::CheckedAnswer(wire::FromWire(m.paths._buffer[i]), call->request.paths[k],
                                                      server)] { batch->on_path(index, r); });
}

// Re-sends shares whose server was lost (same request id, to a live server holding the
// scene), and ends shares nobody answered in time.
void Client::Impl::Housekeeping() {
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
        FailShareLocked(*call, ErrorCode::kTooLarge, TooLargeMessage("the request", call->sample_bytes, call->server));
        continue;
      }
    }
    ++it;
  }
  Flush(lock);
}

}  // namespace adcc
