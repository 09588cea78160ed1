// The status thread: the durable ServerStatus once a second and within 20 ms of a request
// being admitted or answered (adcc status, the clients' placement and liveness: a status
// asked for right after a batch shows it done), and, without security, the closing of answer
// partitions whose client has gone. On a thread of its own, so that neither blocks the intake.
#include <unistd.h>

#include "detail/server_impl.h"

namespace adcc::server {

void Server::Impl::StatusLoop() {
  constexpr auto kStatusPeriod = std::chrono::seconds(1);
  constexpr auto kStatusGap = std::chrono::milliseconds(20);  // at most one change-driven sample per gap
  auto last_sweep = Clock::now() - kStatusPeriod;
  for (;;) {
    try {
      PublishServerStatus();
      if (!secure && Clock::now() - last_sweep >= kStatusPeriod) {
        last_sweep = Clock::now();
        partitions->Sweep([this](const std::string& p) { return results->Pending(p); }, std::chrono::seconds(10));
      }
    } catch (const std::exception& e) {
      log.Error("status_error", {{"error", e.what()}});
    }
    const auto published = Clock::now();
    std::unique_lock<std::mutex> lock(status_mutex);
    status_cv.wait_for(lock, kStatusPeriod, [&] { return stop.load() || status_changed; });
    if (stop.load()) return;
    if (status_changed) {  // a change: publish, but not more often than every kStatusGap
      status_cv.wait_until(lock, published + kStatusGap, [&] { return stop.load(); });
      if (stop.load()) return;
    }
    status_changed = false;  // before publishing: a change while publishing is published next
  }
}

// Without this a clean exit looked like a crash to the clients until the lease ran out: they
// kept the server listed as live, and a request placed on it (a restarted daemon's first,
// typically) waited for the lease, then went to the new daemon (bench/results/faults.md,
// "restart": +1.8 s with a 2 s lease). A kill -9 still takes the lease.
void Server::Impl::RetireServerStatus() {
  try {
    adcc_wire_ServerStatus key{};
    wire::CopyBounded(key.server_id, id);
    if (dds_dispose(w_server_status.get(), &key) == DDS_RETCODE_OK)
      dds_wait_for_acks(w_server_status.get(), DDS_MSECS(500));
  } catch (const std::exception& e) {
    log.Error("status_error", {{"error", e.what()}});
  }
}

void Server::Impl::StatusChanged() {
  {
    std::lock_guard<std::mutex> lock(status_mutex);
    status_changed = true;
  }
  status_cv.notify_all();
}

void Server::Impl::PublishServerStatus() {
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
  st.requests_in_flight = static_cast<uint32_t>(ledger.in_flight());
  std::vector<std::array<char, 65>> ids;
  {
    std::lock_guard<std::mutex> lock(scenes_mutex);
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

}  // namespace adcc::server
