// A CheckRequest from intake to its one final message: the ledger (duplicates, re-sends,
// bounds), admission (the client's share of the queue), the pool (one lane per client), and
// the final, written to the client's answer partition by the result writer.
#include "adcc/wire/fault_hook.h"
#include "detail/server_impl.h"

namespace adcc::server {

void Server::Impl::PostResult(const std::string& partition, const std::string& client, uint64_t request,
                              std::shared_ptr<wire::ResultMessage> m, bool final, std::function<bool(bool)> written) {
  ResultWriter::Answer a;
  a.final = final;
  a.client = client;
  a.id = request;
  a.sample = [m] { return static_cast<const void*>(m->Finish()); };
  a.written = std::move(written);
  results->Post(partition, std::move(a));
}

void Server::Impl::WriteFinalError(const std::string& client, uint64_t request, ErrorCode code,
                                   const std::string& message, double retry_after_s, uint32_t paths_total,
                                   const std::string& partition, std::function<void()> after) {
  auto m = std::make_shared<wire::ResultMessage>(client, request, id, true);
  m->SetError(code, message, retry_after_s);
  m->SetTotals(paths_total, {});
  PostResult(partition, client, request, std::move(m), true, [this, client, after = std::move(after)](bool) {
    if (after) after();
    return !ledger.HasInFlight(client);
  });
  log.Warn("request_rejected",
           {{"client", client}, {"request", request}, {"error", ErrorCodeName(code)}, {"message", message}});
}

void Server::Impl::HandleRequest(const adcc_wire_CheckRequest& m, const dds_sample_info_t& info) {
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
  auto header = ParseHeader(m, id);
  if (auto* e = std::get_if<RequestError>(&header)) {
    // A peer of another protocol version may not read its own partition: answered in the default.
    const bool other_protocol = e->code == ErrorCode::kProtocolMismatch;
    return WriteFinalError(client, request, e->code, e->message, 0, n, other_protocol ? "" : PartitionFor(client));
  }
  const RequestHeader& h = std::get<RequestHeader>(header);
  const std::string partition = PartitionFor(client);
  const Key key{client, request};
  const auto begun = ledger.Begin(key);
  using Outcome = RequestLedger<Job>::Outcome;
  switch (begun.outcome) {
    case Outcome::kDuplicate:
      log.Info("request_duplicate", {{"client", client}, {"request", request}});
      return;  // a re-send of a request in flight: its one final message is still coming
    case Outcome::kAnswered:
      // Answered already: the same final again, not the work again.
      log.Info("request_duplicate", {{"client", client}, {"request", request}, {"answered", true}});
      PostResult(partition, client, request, FinalMessage(*begun.answer), true, {});
      return;
    case Outcome::kTooMany:
      return WriteFinalError(client, request, ErrorCode::kBusy, "server " + id + ": " + begun.why, 1.0, n, partition);
    case Outcome::kSuperseded:
      log.Info("request_resumed", {{"client", client}, {"request", request}, {"reason", "re-sent after client loss"}});
      break;
    case Outcome::kNew:
      break;
  }
  // From here on the request is in the ledger: every way out settles it.
  auto reject = [&](const RequestError& e, double retry = 0) {
    ledger.Settle(key, begun.generation, nullptr);
    WriteFinalError(client, request, e.code, e.message, retry, n, partition);
  };
  const auto entry = FindScene(h.scene);
  if (entry == nullptr)
    return reject({ErrorCode::kUnknownScene, "server " + id + " holds no scene " + h.scene.hex() + " (upload it first)"});
  auto decoded = DecodeRequest(m, h, *entry->stored.scene, limits);
  if (auto* e = std::get_if<RequestError>(&decoded)) return reject(*e);
  DecodedRequest& d = std::get<DecodedRequest>(decoded);
  Load load{d.request.paths.size(), 0};
  const uint64_t dof = entry->stored.scene->dof();
  for (const auto& path : d.request.paths) load.values += path.size() * dof;
  if (auto refused = admission.Admit(client, load)) {
    // Retry hint: the time the queue ahead needs at the rate paths have been finishing.
    const CheckerPoolStats ps = pool->stats();
    const double up = std::chrono::duration<double>(Clock::now() - started).count();
    const double rate = ps.paths_done > 0 ? ps.paths_done / std::max(up, 1e-3) : 100.0;
    return reject({ErrorCode::kBusy, "server " + id + ": " + *refused},
                  std::clamp(double(admission.of(client).paths + ps.queued_paths) / rate, 0.05, 60.0));
  }
  auto job = std::make_shared<Job>();
  job->client = client;
  job->request = request;
  job->generation = begun.generation;
  job->stream = d.stream;
  job->partition = partition;
  job->entry = entry;
  job->object_names = entry->object_names;
  job->results = std::move(d.results);
  job->index = std::move(d.index);
  job->load = load;
  JobControl control;
  control.lane = begun.lane;  // one per client (the ledger's), never shared by two clients
  control.cancel = begun.cancel;
  control.deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d.deadline_s));
  log.Debug("request_accepted", {{"client", client}, {"request", request}, {"paths", n}, {"scene", h.scene.hex()}});
  StatusChanged();
  job->t0 = Clock::now();
  try {
    pool->Submit(
        entry->stored.scene, std::move(d.request), control,
        [this, job](size_t k, const CheckResult& r) {
          if (!job->stream) return;
          auto msg = std::make_shared<wire::ResultMessage>(job->client, job->request, id, false);
          msg->AddPath(job->index[k], r, job->object_names.get());
          msg->SetTotals(static_cast<uint32_t>(job->results.size()), r.stats);
          PostResult(job->partition, job->client, job->request, std::move(msg), false, {});
        },
        [this, job](std::vector<CheckResult> done) {
          try {
            for (size_t k = 0; k < done.size(); ++k) job->results[job->index[k]] = std::move(done[k]);
            // Every path is decided: the ledger may keep the answer for re-sends long after,
            // but not the scene (a dropped world's mapping goes with its last running check).
            job->entry.reset();
            FinishJob(job);
          } catch (const std::exception& e) {  // e.g. out of memory building the final
            admission.Release(job->client, job->load);
            job->load = {};
            const Key key{job->client, job->request};
            if (!ledger.Check(key, job->generation).current) return;  // superseded: the new run answers
            WriteFinalError(job->client, job->request, ErrorCode::kInternal,
                            std::string("cannot answer the request: ") + e.what(), 0,
                            static_cast<uint32_t>(job->results.size()), job->partition,
                            [this, key, gen = job->generation] { ledger.Settle(key, gen, nullptr); });
          }
        });
  } catch (const std::exception& e) {
    // Accepted but not queued (e.g. out of memory): still exactly one final message.
    admission.Release(client, load);
    ledger.Settle(key, begun.generation, nullptr);
    WriteFinalError(client, request, ErrorCode::kInternal, std::string("cannot queue the request: ") + e.what(), 0, n,
                    partition);
  }
}

// Runs on a worker (the job's last path). The final message goes to the result writer; the
// request stays in flight (a re-send is a duplicate) until the final is written.
std::unique_ptr<wire::ResultMessage> Server::Impl::FinalMessage(const Job& job) const {
  wire::FaultPoint("final_build");
  auto msg = std::make_unique<wire::ResultMessage>(job.client, job.request, id, true);
  CheckStats total;
  for (uint32_t i = 0; i < job.results.size(); ++i) {
    msg->AddPath(i, job.results[i], job.object_names.get());
    total += job.results[i].stats;
  }
  msg->SetTotals(static_cast<uint32_t>(job.results.size()), total);
  return msg;
}

void Server::Impl::FinishJob(const std::shared_ptr<Job>& job) {
  admission.Release(job->client, job->load);
  job->load = {};  // released once, whatever happens below
  const Key key{job->client, job->request};
  const auto now = ledger.Check(key, job->generation);
  if (!now.current) {  // re-sent after client loss: the new run answers
    log.Info("request_superseded", {{"client", job->client}, {"request", job->request}});
    return;
  }
  if (now.client_lost) {
    // Cancelled because the client looked gone: not an answer (its paths were not checked),
    // never remembered. Should the client be there after all (a pause, a partition), it
    // re-sends on this error and gets real verdicts.
    WriteFinalError(job->client, job->request, ErrorCode::kUnavailable,
                    "server " + id + " took this client for gone (its lease ran out) and dropped the request; re-send it",
                    0, static_cast<uint32_t>(job->results.size()), job->partition,
                    [this, key, gen = job->generation] { ledger.Settle(key, gen, nullptr); });
    return;
  }
  CheckStats total;
  size_t counts[4] = {0, 0, 0, 0};
  for (const CheckResult& r : job->results) {
    total += r.stats;
    ++counts[static_cast<int>(r.verdict)];
  }
  PostResult(job->partition, job->client, job->request, FinalMessage(*job), true, [this, key, job](bool) {
    ledger.Settle(key, job->generation, job);
    StatusChanged();  // answered: `adcc status` right after a batch shows it done
    return !ledger.HasInFlight(key.first);
  });
  ++requests_done;
  paths_done += job->results.size();
  log.Info("request_done", {{"client", job->client},
                            {"request", job->request},
                            {"paths", job->results.size()},
                            {"free", counts[0]},
                            {"colliding", counts[1]},
                            {"undecided", counts[2]},
                            {"invalid", counts[3]},
                            {"bv_tests", total.bv_tests},
                            {"cache_hits", total.cache_hits},
                            {"ms", std::chrono::duration<double, std::milli>(Clock::now() - job->t0).count()}});
}

void Server::Impl::CancelLostClient(const std::string& client) {
  const size_t n = ledger.CancelLostClient(client);
  if (n > 0) log.Info("client_requests_cancelled", {{"client", client}, {"requests", n}, {"reason", "client gone"}});
}

void Server::Impl::HandleCancel(const adcc_wire_Cancel& c, const dds_sample_info_t& info) {
  const std::string target = wire::FromBounded(c.server_id);
  if (!target.empty() && target != id) return;
  const std::string client = wire::FromBounded(c.client_id);
  if (!FromOwnPartition(r_cancel.get(), info, client)) return;
  if (ledger.Cancel({client, c.request_id}))
    log.Info("request_cancelled", {{"client", client}, {"request", c.request_id}});
}

}  // namespace adcc::server
