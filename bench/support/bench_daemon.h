// adccd as a child process of a benchmark driver, with the clean-up a benchmark needs: a
// restart gap longer than a DDS lease, SIGTERM then SIGKILL, PR_SET_PDEATHSIG, and a signal
// handler (OnStopSignal) that takes the daemons along when the driver is interrupted.
// ADCC_BENCH_ADCCD is the adccd built beside the driver (adcc_bench_service in CMakeLists.txt).
#pragma once

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace adcc::bench {

using Clock = std::chrono::steady_clock;

// The daemons' pids for the signal handler: a Ctrl-C of this driver takes the daemons along
// (the scale-out phase runs two at once).
constexpr int kMaxDaemons = 4;
inline std::atomic<pid_t> g_daemon_pids[kMaxDaemons];

inline void OnStopSignal(int sig) {
  for (auto& slot : g_daemon_pids)
    if (const pid_t pid = slot.load(); pid > 0) kill(pid, SIGTERM);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

inline void RegisterDaemon(pid_t pid) {
  for (auto& slot : g_daemon_pids) {
    pid_t none = 0;
    if (slot.compare_exchange_strong(none, pid)) return;
  }
}
inline void UnregisterDaemon(pid_t pid) {
  for (auto& slot : g_daemon_pids) {
    pid_t expected = pid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

inline constexpr std::chrono::milliseconds kRestartGap{3000};
inline Clock::time_point g_last_stop;  // when the last daemon exited

/// adccd as a child process: started by the constructor, SIGTERM (then SIGKILL after 10 s) by
/// Stop() or the destructor, so that it dies also when a phase throws. PR_SET_PDEATHSIG
/// covers this driver being killed outright.
class Daemon {
 public:
  Daemon(const std::vector<std::string>& args, std::string log_path) : log_(std::move(log_path)) {
    // Keep restarts apart by more than the 2 s lease: a client lists a daemon killed outright as
    // live until its lease ends and routes requests to it (a clean exit disposes its status at
    // once; before it did, the first request after a restart waited ~1.8 s).
    const auto since = Clock::now() - g_last_stop;
    if (since < kRestartGap) std::this_thread::sleep_for(kRestartGap - since);
    std::vector<std::string> all = {ADCC_BENCH_ADCCD};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    // Only async-signal-safe calls between fork and exec (this process has threads).
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
      execv(argv[0], argv.data());
      _exit(127);
    }
    RegisterDaemon(pid_);
  }
  ~Daemon() { Stop(); }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// True while the child runs; records its exit status otherwise.
  bool alive() {
    if (pid_ <= 0) return false;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      UnregisterDaemon(pid_);
      pid_ = 0;
    }
    return pid_ > 0;
  }

  void Stop() {
    if (pid_ <= 0) return;
    if (!alive()) {  // exited by itself, or Kill()ed: reaped just now
      g_last_stop = Clock::now();
      return;
    }
    kill(pid_, SIGTERM);
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (alive() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (alive()) {
      std::fprintf(stderr, "adccd (pid %d) ignored SIGTERM for 10 s: SIGKILL\n", pid_);
      kill(pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
      UnregisterDaemon(pid_);
      pid_ = 0;
    }
    g_last_stop = Clock::now();
  }

  /// A crash: SIGKILL, nothing cleaned up. The child stays a zombie (its CPU time still
  /// readable in /proc) until Stop() or the destructor reaps it.
  void Kill() {
    if (pid_ > 0) kill(pid_, SIGKILL);
  }

  /// The last lines the daemon wrote, for error messages.
  std::string LogTail() const {
    std::ifstream f(log_);
    std::vector<std::string> lines;
    for (std::string l; std::getline(f, l);) lines.push_back(l);
    std::string out;
    for (size_t i = lines.size() > 10 ? lines.size() - 10 : 0; i < lines.size(); ++i) out += "    " + lines[i] + "\n";
    return out;
  }
  const std::string& log_path() const { return log_; }
  pid_t pid() const { return pid_; }

 private:
  std::string log_;
  pid_t pid_ = 0;
  int status_ = 0;
};

/// Unlinks every /dev/shm segment of `prefix` (the daemons' compiled scenes).
inline size_t RemoveSegments(const std::string& prefix) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix + ".", 0) == 0 && shm_unlink(("/" + name).c_str()) == 0) ++n;
  }
  return n;
}

}  // namespace adcc::bench
