// adccd: the adcc batch checking daemon. See `adccd --help` and docs/service.md.
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "adcc/server/server.h"
#include "adcc/server/compile_sandbox.h"  // kMaxCompileSeconds

namespace {

// Signals are waited for on a thread of their own (sigwait), so that Stop() runs in normal
// context rather than inside an async-signal handler.
void BlockStopSignals(sigset_t& set) {
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

// A size option given in MiB (fractions allowed) and stored in bytes. Anything but a finite
// number >= 0 is refused by CLI11 with the option's name, never thrown past main.
void AddMebibytes(CLI::App& app, const std::string& name, size_t& bytes, const std::string& description) {
  app.add_option(
      name,
      [&bytes](const std::vector<std::string>& v) {
        char* end = nullptr;
        const double mib = std::strtod(v.at(0).c_str(), &end);
        if (end == v.at(0).c_str() || *end != '\0' || !(mib >= 0) || !std::isfinite(mib) || mib > 1e9) return false;
        bytes = static_cast<size_t>(mib * (1 << 20));
        return true;
      },
      description);
}

// adcc-compile-worker beside this executable (as the build and the install put it), or "".
std::string WorkerBesideUs() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const auto worker = self.parent_path() / "adcc-compile-worker";
  return std::filesystem::exists(worker, ec) ? worker.string() : "";
}

}  // namespace

int main(int argc, char** argv) {
  adcc::server::ServerConfig cfg;
  CLI::App app{"adccd: the adcc batch checking daemon (certified dynamic collision checking over DDS)"};
  app.set_config("--config", "", "read options from a TOML/INI file (keys are the long option names)");
  app.add_option("--domain", cfg.dds.domain, "DDS domain id")->capture_default_str();
  app.add_option("--interface", cfg.dds.interface, "network interface (name or address) DDS uses")
      ->capture_default_str();
  app.add_option("--peer", cfg.dds.peers, "unicast discovery peer address (repeatable; default: the interface)");
  app.add_flag("--multicast", cfg.dds.multicast, "allow multicast discovery (LAN)");
  app.add_option("--lease", cfg.dds.lease_s, "DDS lease duration in seconds (how soon a dead peer is noticed)")
      ->capture_default_str();
  app.add_option("--server-id", cfg.server_id, "server id on the wire (default <host>-<pid>)");
  app.add_option("--threads", cfg.threads, "worker threads (0 = one per core)")->capture_default_str();
  app.add_option("--split-after-us", cfg.split_after_us,
                 "a one-segment path running this long shares its queue with an idle worker (negative: never)")
      ->capture_default_str();
  AddMebibytes(app, "--cache-mb", cfg.cache_bytes, "partial-queue cache budget in MiB (default 512)");
  app.add_option("--shm-prefix", cfg.store.prefix, "scene segments are /dev/shm/<prefix>.<scene id>")
      ->capture_default_str();
  AddMebibytes(app, "--max-scene-mb", cfg.store.max_scene_bytes, "largest compiled scene in MiB (default 1024)");
  AddMebibytes(app, "--max-scenes-mb", cfg.store.max_total_bytes, "all scenes held, in MiB (default 8192)");
  AddMebibytes(app, "--max-upload-mb", cfg.max_upload_bytes, "largest scene upload in MiB (default 256)");
  AddMebibytes(app, "--max-sample-mb", cfg.dds.max_sample_bytes,
               "largest DDS sample accepted, in MiB (default: the largest upload or request + 16)");
  app.add_option("--max-paths", cfg.max_paths_per_request, "paths per request")->capture_default_str();
  app.add_option("--max-waypoints", cfg.max_waypoints_per_path, "waypoints per path")->capture_default_str();
  app.add_option("--max-queued-paths", cfg.max_queued_paths,
                 "admission limit (each client may hold a share of it); past it requests get 'busy'")
      ->capture_default_str();
  app.add_option("--max-queued-values", cfg.max_queued_values,
                 "admission limit on the configuration values (doubles) of queued requests")
      ->capture_default_str();
  app.add_option("--max-worlds", cfg.max_world_scenes,
                 "scenes from world updates held at once; the least recently used goes first")
      ->capture_default_str();
  app.add_option("--max-deadline", cfg.max_deadline_s, "cap on (and default of) a request's deadline, seconds")
      ->capture_default_str();
  app.add_option("--preload", cfg.preload, "compile this scene at start (builtin:NAME or a file; repeatable)");
  app.add_option("--models-dir", cfg.models_dir, "shared robot models for --preload builtin scenes ('' = procedural)");
  std::string security_dir, identity = "server";
  app.add_option("--security-dir", security_dir,
                 "DDS Security on, with the files scripts/make-test-pki.sh writes in this directory (docs/service.md)");
  app.add_option("--identity", identity, "with --security-dir: this daemon's identity in it")->capture_default_str();
  app.add_option("--max-client-partitions", cfg.max_client_partitions,
                 "answer partitions with writers at once (one per client; with --security-dir one per identity)")
      ->capture_default_str();
  app.add_option("--max-in-flight-per-client", cfg.max_in_flight_per_client,
                 "requests one client may have in flight; past it 'busy'")
      ->capture_default_str();
  cfg.compile_worker = WorkerBesideUs();
  CLI::Option* worker_option = app.add_option("--compile-worker", cfg.compile_worker,
                 "the adcc-compile-worker executable each upload compiles in ('' = inside the daemon, no limits; "
                 "default: beside adccd)")
      ->capture_default_str();
  app.add_option("--compile-seconds", cfg.compile_seconds, "time limit of one upload's compile, seconds")
      ->check(CLI::Range(0.01, adcc::server::kMaxCompileSeconds))
      ->capture_default_str();
  AddMebibytes(app, "--compile-memory-mb", cfg.compile_memory_bytes,
               "memory (address space) limit of one upload's compile, in MiB (default 4096)");
  std::string level = "info";
  app.add_option("--log-level", level, "debug, info, warn or error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    cfg.log_level = adcc::server::ParseLogLevel(level);
    if (cfg.compile_memory_bytes < (size_t{64} << 20))
      throw std::runtime_error("--compile-memory-mb: at least 64 (a worker has more than a few MiB mapped before it "
                               "reads its upload)");
    if (!cfg.compile_worker.empty() && access(cfg.compile_worker.c_str(), X_OK) != 0)
      throw std::runtime_error("--compile-worker " + cfg.compile_worker + ": not an executable file");
    if (worker_option->count() == 0 && cfg.compile_worker.empty())
      std::fprintf(stderr,
                   "{\"level\":\"warn\",\"event\":\"compile_worker_missing\",\"message\":\"no "
                   "adcc-compile-worker beside adccd: uploads compile inside the daemon, with no limits\"}\n");
    if (!security_dir.empty()) cfg.dds.security = adcc::wire::SecurityFromDir(security_dir, identity);
    sigset_t stop_signals;
    BlockStopSignals(stop_signals);  // before any thread starts, so all inherit the mask
    adcc::server::Server server(cfg);
    std::thread waiter([&] {
      int sig = 0;
      sigwait(&stop_signals, &sig);
      server.Stop();
    });
    server.Run();
    // Run() also returns on a waitset failure: wake the signal thread so it can be joined.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "{\"level\":\"error\",\"event\":\"startup_failed\",\"error\":\"%s\"}\n", e.what());
    return 1;
  }
}
