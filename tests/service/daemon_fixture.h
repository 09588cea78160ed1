// Starts adccd for a test, on loopback with a private DDS domain id and a private
// shared-memory prefix, and stops it (SIGTERM, then SIGKILL) at the end.
#pragma once

#include <algorithm>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "adcc/client/client.h"
#include "adcc/server/scene_store.h"

extern char** environ;

namespace adcc::test {

/// A DDS domain id no other test process uses, and a new one for each call within a process
/// (a daemon killed by one test must not linger, for its lease, in the next test's domain).
/// Ids 100..219, each held by an exclusive lock on /tmp/adcc-test-domain-<id>.lock for the rest
/// of the process (the kernel drops it at exit), so tests run in parallel (ctest -j) never
/// share one; the search starts at a pid-dependent id so that consecutive processes move on.
inline uint32_t PrivateDomain() {
  static uint32_t calls = 0;
  const uint32_t start = static_cast<uint32_t>(getpid() * 13 + calls++);
  for (uint32_t k = 0; k < 120; ++k) {
    const uint32_t id = 100 + (start + k) % 120;
    const std::string path = "/tmp/adcc-test-domain-" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the lock lives with us
    close(fd);
  }
  throw std::runtime_error("PrivateDomain: all 120 test domain ids are in use");
}
inline std::string PrivatePrefix() { return "adcctest" + std::to_string(getpid()); }

class Daemon {
 public:
  /// `launcher`: a command that runs the daemon and becomes it (exec), e.g. `ip netns exec NS`
  /// for a daemon on another "host" (netns_lab.h); the pid stays the daemon's.
  explicit Daemon(std::vector<std::string> args, uint32_t domain = PrivateDomain(),
                  std::string prefix = PrivatePrefix(), std::vector<std::string> launcher = {})
      : domain_(domain), prefix_(std::move(prefix)), launcher_(std::move(launcher)) {
    log_path_ = (std::filesystem::temp_directory_path() /
                 ("adccd-" + std::to_string(getpid()) + "-" + std::to_string(counter()++) + ".log"))
                    .string();
    // A fresh log: a file left by an earlier test process with the same pid (pids get reused)
    // would otherwise satisfy WaitForLog("server_started") before this daemon wrote a line.
    std::error_code ec;
    std::filesystem::remove(log_path_, ec);
    // A short lease keeps the failover tests quick (production default: 5 s).
    args.insert(args.begin(),
                {ADCCD_PATH, "--domain", std::to_string(domain_), "--shm-prefix", prefix_, "--lease", "2"});
    // The service tests compare remote answers with in-process ones bit for bit, work counts
    // and witnesses included: no shared segments unless a test asks for them.
    if (std::find(args.begin(), args.end(), "--split-after-us") == args.end())
      args.insert(args.end(), {"--split-after-us", "-1"});
    Start(args);
  }
  ~Daemon() {
    Stop();
    std::error_code ec;
    std::filesystem::remove(log_path_, ec);  // failed assertions have printed it already
  }

  void Start(const std::vector<std::string>& args) {
    args_ = args;
    std::vector<char*> argv;
    for (const auto& a : launcher_) argv.push_back(const_cast<char*>(a.c_str()));
    for (const auto& a : args_) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
  }
  /// SIGTERM (clean shutdown) and wait; returns the exit status.
  int Stop(int sig = SIGTERM) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    int status = 0;
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  /// Restarts with the same arguments (after Stop or a kill).
  void Restart() {
    Stop();
    Start(args_);
  }
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  std::string log() const {
    std::ifstream in(log_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  /// Waits until the log contains `text`.
  bool WaitForLog(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (log().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  ClientOptions client_options() const {
    ClientOptions o;
    o.dds.domain = domain_;
    o.dds.lease_s = 2;
    o.connect_timeout = std::chrono::milliseconds(15'000);
    return o;
  }
  uint32_t domain() const { return domain_; }
  const std::string& prefix() const { return prefix_; }
  /// Removes this daemon's shared-memory segments (tests leave none behind).
  void RemoveSegments() const {
    for (const auto& s : server::SceneStore::ListSegments(prefix_)) shm_unlink(("/" + s.name).c_str());
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  uint32_t domain_;
  std::string prefix_, log_path_;
  std::vector<std::string> args_, launcher_;
  pid_t pid_ = -1;
};

}  // namespace adcc::test
