// The compile sandbox (compile_sandbox.h): the frames, the daemon's side that runs a worker,
// and the worker's main.
#include "compile_sandbox.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <optional>
#include <span>
#include <stdexcept>
#include <thread>

#include "adcc/core/errors.h"
#include "adcc/scene/scene_compiler.h"

extern char** environ;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ADCC_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define ADCC_SANITIZED 1
#endif
#endif

namespace adcc::server {

namespace {

using Status = CompileOutcome::Status;
using Clock = std::chrono::steady_clock;

constexpr char kFrameMagic[8] = {'A', 'D', 'C', 'C', 'C', 'W', '1', '\0'};

// --- reading and writing length-prefixed fields ------------------------------------------

void PutU64(std::string& out, uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void PutString(std::string& out, std::string_view s) {
  PutU64(out, s.size());
  out.append(s);
}

/// Reads fields back from bytes, throwing on anything short.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : rest_(bytes) {}
  uint64_t U64() {
    uint64_t v = 0;
    std::memcpy(&v, Take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string_view String() { return Take(U64()); }
  std::string_view Take(uint64_t n) {
    if (n > rest_.size()) throw std::runtime_error("truncated (" + std::to_string(n) + " bytes wanted, " +
                                                   std::to_string(rest_.size()) + " left)");
    const std::string_view s = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return s;
  }
  bool empty() const { return rest_.empty(); }

 private:
  std::string_view rest_;
};

/// The loader's warnings, kept for the daemon's log (a worker has no log of its own).
class CollectingLogger final : public Logger {
 public:
  explicit CollectingLogger(std::vector<std::pair<LogLevel, std::string>>* out) : out_(out) {}
  void Log(LogLevel level, std::string_view message) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    out_->emplace_back(level, std::string(message));
  }

 private:
  std::vector<std::pair<LogLevel, std::string>>* out_;
  mutable std::mutex mutex_;
};

bool WriteAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}
bool WriteU64(int fd, uint64_t v) { return WriteAll(fd, &v, sizeof v); }
bool WriteString(int fd, std::string_view s) { return WriteU64(fd, s.size()) && WriteAll(fd, s.data(), s.size()); }

std::string SignalName(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(sig);
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

/// Waits for `pid` until `deadline`, then kills it and waits for good. Returns the status.
int Reap(pid_t pid, Clock::time_point deadline, bool* killed) {
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return 0;
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  *killed = true;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

/// SIGPIPE is blocked on this thread while it writes to a worker (a worker that died early
/// must give EPIPE, not end the daemon); a pending one is consumed before unblocking.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlocked() {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

 private:
  sigset_t pipe_, old_;
};

void CloseFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

const char* CompileStatusName(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalid: return "invalid";
    case Status::kFailed: return "failed";
    case Status::kOutOfMemory: return "out_of_memory";
    case Status::kTimedOut: return "timed_out";
    case Status::kCrashed: return "crashed";
    case Status::kStopped: return "stopped";
    case Status::kTooLarge: return "too_large";
  }
  return "unknown";
}

std::string EncodeBundle(const SceneBundle& b) {
  std::string out;
  for (const std::string* s : {&b.entry, &b.srdf, &b.source, &b.models_dir}) PutString(out, *s);
  for (const auto* list : {&b.package_paths, &b.fallback_package_paths}) {
    PutU64(out, list->size());
    for (const auto& p : *list) PutString(out, p);
  }
  PutU64(out, b.files.size());
  for (const auto& f : b.files) {
    PutString(out, f.path);
    PutString(out, f.bytes);
  }
  return out;
}

SceneBundle DecodeBundle(std::string_view bytes) {
  try {
    Reader r(bytes);
    SceneBundle b;
    for (std::string* s : {&b.entry, &b.srdf, &b.source, &b.models_dir}) *s = r.String();
    // Counts are checked against the bytes left (each item takes at least 8) before reserving.
    auto count = [&r, &bytes] {
      const uint64_t n = r.U64();
      if (n > bytes.size() / 8) throw std::runtime_error("a count of " + std::to_string(n) + " items");
      return n;
    };
    for (auto* list : {&b.package_paths, &b.fallback_package_paths})
      for (uint64_t i = 0, n = count(); i < n; ++i) list->emplace_back(r.String());
    for (uint64_t i = 0, n = count(); i < n; ++i) {
      BundleFile f;
      f.path = r.String();
      f.bytes = r.String();
      b.files.push_back(std::move(f));
    }
    if (!r.empty()) throw std::runtime_error("bytes after the last file");
    return b;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("an encoded scene bundle: ") + e.what());
  }
}

CompileOutcome CompileHere(const SceneBundle& bundle) {
  CompileOutcome out;
  try {
    CollectingLogger logger(&out.log);
    LoadOptions o;
    o.logger = &logger;
    out.scene = CompileScene(LoadSceneBundle(bundle, o));
    out.status = Status::kOk;
  } catch (const std::bad_alloc&) {
    out.status = Status::kOutOfMemory;
    out.message = "out of memory";  // short enough to need no allocation
  } catch (const InputError& e) {
    out.status = Status::kInvalid;
    out.message = e.what();
  } catch (const std::exception& e) {
    out.status = Status::kFailed;
    out.message = e.what();
  }
  return out;
}

// Frame: magic, status, log lines (level, text), message, scene blob (empty unless kOk).
bool WriteOutcome(int fd, const CompileOutcome& o) {
  if (!WriteAll(fd, kFrameMagic, sizeof kFrameMagic) || !WriteU64(fd, static_cast<uint64_t>(o.status)) ||
      !WriteU64(fd, o.log.size()))
    return false;
  for (const auto& [level, text] : o.log)
    if (!WriteU64(fd, static_cast<uint64_t>(level)) || !WriteString(fd, text)) return false;
  const std::span<const std::byte> blob = o.scene.valid() ? o.scene.bytes() : std::span<const std::byte>{};
  return WriteString(fd, o.message) &&
         WriteString(fd, std::string_view(reinterpret_cast<const char*>(blob.data()), blob.size()));
}

CompileOutcome DecodeOutcome(std::string_view frame) {
  CompileOutcome out;
  try {
    Reader r(frame);
    if (r.Take(sizeof kFrameMagic) != std::string_view(kFrameMagic, sizeof kFrameMagic))
      throw std::runtime_error("no frame magic");
    const uint64_t status = r.U64();
    if (status > static_cast<uint64_t>(Status::kTooLarge))
      throw std::runtime_error("status " + std::to_string(status));
    for (uint64_t i = 0, n = r.U64(); i < n; ++i) {
      const uint64_t level = r.U64();
      if (level > static_cast<uint64_t>(LogLevel::kError)) throw std::runtime_error("log level " + std::to_string(level));
      out.log.emplace_back(static_cast<LogLevel>(level), std::string(r.String()));
    }
    out.message = r.String();
    const std::string_view blob = r.String();
    if (!r.empty()) throw std::runtime_error("bytes after the scene");
    out.status = static_cast<Status>(status);
    if (out.status == Status::kOk)
      out.scene = CompiledScene::FromBytes({reinterpret_cast<const std::byte*>(blob.data()), blob.size()});
    else if (!blob.empty())
      throw std::runtime_error("a scene with status " + std::string(CompileStatusName(out.status)));
  } catch (const std::exception& e) {
    out = {};
    out.status = Status::kFailed;
    out.message = std::string("the compile worker's answer is malformed: ") + e.what();
  }
  return out;
}

CompileOutcome CompileInWorker(const std::string& worker, const std::string& encoded_bundle,
                               const CompileLimits& limits, const std::function<bool()>& stop) {
  CompileOutcome out;
  auto fail = [&out](Status s, std::string message) {
    const int pid = out.worker_pid;
    out = {};
    out.status = s;
    out.message = std::move(message);
    out.worker_pid = pid;
    return out;
  };
  int to_worker[2] = {-1, -1}, from_worker[2] = {-1, -1};
  if (pipe2(to_worker, O_CLOEXEC) != 0) return fail(Status::kFailed, std::string("pipe: ") + std::strerror(errno));
  if (pipe2(from_worker, O_CLOEXEC) != 0) {
    CloseFd(to_worker[0]);
    CloseFd(to_worker[1]);
    return fail(Status::kFailed, std::string("pipe: ") + std::strerror(errno));
  }

  // The worker gets the two pipes as stdin and stdout, the daemon's stderr, nothing else (not
  // the DDS sockets), default signal dispositions and an empty mask (adccd blocks SIGTERM).
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, to_worker[0], 0);
  posix_spawn_file_actions_adddup2(&fa, from_worker[1], 1);
  posix_spawn_file_actions_addclosefrom_np(&fa, 3);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGPIPE, SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const std::string seconds = Seconds(limits.seconds);
  std::vector<std::string> args = {worker,         "--seconds", seconds, "--memory-bytes",
                                   std::to_string(limits.memory_bytes), "--parent", std::to_string(getpid())};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, worker.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  CloseFd(to_worker[0]);
  CloseFd(from_worker[1]);
  if (rc != 0) {
    CloseFd(to_worker[1]);
    CloseFd(from_worker[0]);
    return fail(Status::kFailed, "cannot start the compile worker " + worker + ": " + std::strerror(rc));
  }
  out.worker_pid = pid;

  // Feed the bundle and read the answer in one poll loop (the worker reads all its input
  // before it writes, but a worker that stops reading must not block this thread).
  SigpipeBlocked no_sigpipe;
  fcntl(to_worker[1], F_SETFL, O_NONBLOCK);
  fcntl(from_worker[0], F_SETFL, O_NONBLOCK);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(limits.seconds));
  std::string frame;
  size_t sent = 0;
  std::optional<Status> ended;  // why the loop stopped early
  char buf[1 << 16];
  if (encoded_bundle.empty()) CloseFd(to_worker[1]);
  while (from_worker[0] >= 0) {
    if (stop && stop()) {
      ended = Status::kStopped;
      break;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      ended = Status::kTimedOut;
      break;
    }
    pollfd fds[2] = {{from_worker[0], POLLIN, 0}, {to_worker[1], POLLOUT, 0}};
    const int n = poll(fds, to_worker[1] >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left, 100)));
    if (n < 0 && errno != EINTR) return fail(Status::kFailed, std::string("poll: ") + std::strerror(errno));
    if (to_worker[1] >= 0 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = ::write(to_worker[1], encoded_bundle.data() + sent,
                                std::min<size_t>(encoded_bundle.size() - sent, size_t{1} << 20));
      if (w > 0) sent += static_cast<size_t>(w);
      if ((w < 0 && errno != EAGAIN && errno != EINTR) || sent == encoded_bundle.size()) CloseFd(to_worker[1]);
    }
    if (fds[0].revents & (POLLIN | POLLERR | POLLHUP)) {
      const ssize_t r = ::read(from_worker[0], buf, sizeof buf);
      if (r == 0) CloseFd(from_worker[0]);
      if (r > 0) frame.append(buf, static_cast<size_t>(r));
      if (r < 0 && errno != EAGAIN && errno != EINTR) CloseFd(from_worker[0]);
      if (frame.size() > limits.max_output_bytes) {
        ended = Status::kTooLarge;
        break;
      }
    }
  }
  CloseFd(to_worker[1]);
  CloseFd(from_worker[0]);
  bool killed = false;
  if (ended) kill(pid, SIGKILL);
  // After its last byte a worker only exits: a second or so is plenty before it is killed.
  const int status = Reap(pid, ended ? Clock::now() : std::min(deadline, Clock::now() + std::chrono::seconds(5)), &killed);
  if (ended == Status::kStopped) return fail(Status::kStopped, "the daemon shut down during the compile");
  if (ended == Status::kTimedOut || (WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU))
    return fail(Status::kTimedOut, "the compile took longer than its limit of " + seconds + " s");
  if (ended == Status::kTooLarge)
    return fail(Status::kTooLarge, "the compile worker's answer exceeds " + std::to_string(limits.max_output_bytes) +
                                       " bytes (the limit per scene)");
  if (WIFSIGNALED(status))
    return fail(Status::kCrashed, "the compile worker died on " + SignalName(WTERMSIG(status)) +
                                      (killed ? " (it did not exit after its answer)" : "") + "; its limits: " +
                                      seconds + " s, " + std::to_string(limits.memory_bytes >> 20) + " MiB");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return fail(Status::kFailed, "the compile worker exited with status " + std::to_string(WEXITSTATUS(status)));
  CompileOutcome decoded = DecodeOutcome(frame);
  decoded.worker_pid = pid;
  return decoded;
}

int CompileWorkerMain(int argc, char** argv) {
  double seconds = 0;
  uint64_t memory = 0;
  long parent = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string_view k = argv[i];
    if (k == "--seconds") seconds = std::strtod(argv[i + 1], nullptr);
    else if (k == "--memory-bytes") memory = std::strtoull(argv[i + 1], nullptr, 10);
    else if (k == "--parent") parent = std::strtol(argv[i + 1], nullptr, 10);
  }
  if (argc < 2 || (argc - 1) % 2 != 0) {
    std::fprintf(stderr,
                 "adcc-compile-worker: run by adccd for each scene upload (docs/service.md), with an encoded "
                 "bundle on stdin.\nusage: adcc-compile-worker --seconds S --memory-bytes N [--parent PID]\n");
    return 2;
  }
  // Dies with the daemon's compile thread; a daemon gone before this line is noticed here.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (parent > 0 && getppid() != parent) return 3;
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // an abort in a library leaves no core file per upload
  if (seconds > 0) {
    const rlim_t cpu = static_cast<rlim_t>(std::ceil(seconds)) + 1;
    const rlimit r{cpu, cpu + 1};  // SIGXCPU at the soft limit (the daemon's deadline comes first)
    setrlimit(RLIMIT_CPU, &r);
  }
#ifndef ADCC_SANITIZED  // a sanitizer's shadow memory is terabytes of address space
  if (memory > 0) {
    const rlimit r{memory, memory};
    setrlimit(RLIMIT_AS, &r);
  }
#endif
  // The frame goes out on a copy of stdout, and stdout itself becomes stderr: a library that
  // prints (console_bridge sends info lines to stdout) lands in the daemon's log, not the frame.
  const int frame_fd = fcntl(1, F_DUPFD_CLOEXEC, 3);
  if (frame_fd < 0 || dup2(2, 1) < 0) return 5;
  try {
    std::string input;
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(0, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      input.append(buf, static_cast<size_t>(n));
    }
    if (const char* test = std::getenv("ADCC_TEST_COMPILE_WORKER")) {
      if (std::string_view(test) == "abort") std::abort();
      if (std::string_view(test) == "hang")
        for (;;) pause();
      if (std::string_view(test) == "noisy") {
        std::fputs("adcc-compile-worker: noise on stdout, as a library might print\n", stdout);
        std::fflush(stdout);
      }
    }
    return WriteOutcome(frame_fd, CompileHere(DecodeBundle(input))) ? 0 : 4;
  } catch (const std::bad_alloc&) {
    CompileOutcome o;
    o.status = Status::kOutOfMemory;
    o.message = "out of memory";
    return WriteOutcome(frame_fd, o) ? 0 : 4;
  } catch (const std::exception& e) {
    CompileOutcome o;
    o.status = Status::kFailed;
    o.message = e.what();
    return WriteOutcome(frame_fd, o) ? 0 : 4;
  }
}

}  // namespace adcc::server
