// The compile sandbox (compile_sandbox.h): the frames, the daemon's side that runs a worker,
// and the worker's main.
#include "adcc/server/compile_sandbox.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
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

constexpr char kFrameMagic[8] = {'A', 'D', 'C', 'C', 'C', 'W', '2', '\0'};
/// A frame begins with its magic and the size of the rest, so the daemon refuses an oversized
/// answer before reading it and reads a good one into one buffer of the right size.
constexpr size_t kFrameHeaderBytes = sizeof kFrameMagic + sizeof(uint64_t);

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

/// The loader's warnings, kept for the daemon's log (a worker has no log of its own), at most
/// kMaxLogLines of at most kMaxLogLineBytes each: a mesh that warns once per face must not
/// make the answer, or the daemon's log, as large as the mesh.
class CollectingLogger final : public Logger {
 public:
  explicit CollectingLogger(std::vector<std::pair<LogLevel, std::string>>* out) : out_(out) {}
  void Log(LogLevel level, std::string_view message) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (out_->size() + 1 >= kMaxLogLines) {
      ++dropped_;
      return;
    }
    out_->emplace_back(level, std::string(Utf8Prefix(message, kMaxLogLineBytes)));
  }
  /// Adds the line that says how many were dropped, if any were.
  void Finish() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (dropped_ > 0)
      out_->emplace_back(LogLevel::kWarn, std::to_string(dropped_) + " more loader messages not kept (at most " +
                                              std::to_string(kMaxLogLines) + " per upload)");
  }

 private:
  std::vector<std::pair<LogLevel, std::string>>* out_;
  mutable std::mutex mutex_;
  mutable size_t dropped_ = 0;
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

/// A started worker and the daemon's ends of its pipes. However CompileInWorker leaves (an
/// early return, an exception such as bad_alloc while reading), the destructor closes the
/// pipes and kills and reaps the worker: no descriptor and no process outlives the call.
struct RunningWorker {
  pid_t pid = -1;
  int to = -1;    // its stdin
  int from = -1;  // its frame
  RunningWorker() = default;
  RunningWorker(const RunningWorker&) = delete;
  RunningWorker& operator=(const RunningWorker&) = delete;
  ~RunningWorker() {
    CloseFd(to);
    CloseFd(from);
    if (pid > 0) {
      kill(pid, SIGKILL);
      while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  }
  /// Waits for the worker until `deadline`, then kills it and waits for good. The exit status,
  /// or nullopt with `*error` set when it cannot be known (waitpid failed: ECHILD when the
  /// embedding program ignores SIGCHLD, so the kernel reaped the worker itself).
  std::optional<int> Wait(Clock::time_point deadline, bool* killed, int* error) {
    int status = 0;
    const pid_t p = std::exchange(pid, -1);
    for (;;) {
      const pid_t r = waitpid(p, &status, WNOHANG);
      if (r == p) return status;
      if (r < 0 && errno != EINTR) {
        *error = errno;
        return std::nullopt;
      }
      if (Clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(p, SIGKILL);
    *killed = true;
    for (;;) {
      if (waitpid(p, &status, 0) == p) return status;
      if (errno != EINTR) {
        *error = errno;
        return std::nullopt;
      }
    }
  }
};

/// The whole frame's size, from its first kFrameHeaderBytes; nullopt when they are not a frame's.
std::optional<uint64_t> FrameSize(std::string_view header) {
  if (header.substr(0, sizeof kFrameMagic) != std::string_view(kFrameMagic, sizeof kFrameMagic)) return std::nullopt;
  uint64_t rest = 0;
  std::memcpy(&rest, header.data() + sizeof kFrameMagic, sizeof rest);
  if (rest > UINT64_MAX - kFrameHeaderBytes) return UINT64_MAX;
  return kFrameHeaderBytes + rest;
}

/// What a worker's exit status other than 0 means (CompileWorkerMain's returns).
std::string WorkerExit(int code) {
  switch (code) {
    case 2: return "2: it was started with wrong arguments";
    case 3: return "3: the daemon that started it was gone";
    case 4: return "4: it could not write its answer";
    case 5: return "5: it could not set up its stdout";
    case 6: return "6: it could not set its limits (its message is in the daemon's stderr)";
    default: return std::to_string(code);
  }
}

/// A time limit a clock can hold: NaN, 0 or less and anything past kMaxCompileSeconds read
/// as kMaxCompileSeconds (a duration of 1e10 s overflows steady_clock's nanoseconds).
double ClampSeconds(double s) { return s > 0 && s < kMaxCompileSeconds ? s : kMaxCompileSeconds; }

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
  const CollectingLogger logger(&out.log);
  try {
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
  try {
    logger.Finish();
  } catch (const std::bad_alloc&) {  // the count of dropped lines is lost, nothing else
  }
  return out;
}

// Frame: magic, the size of the rest, status, log lines (level, text), message, scene blob
// (empty unless kOk).
bool WriteOutcome(int fd, const CompileOutcome& o) {
  const std::span<const std::byte> blob = o.scene.valid() ? o.scene.bytes() : std::span<const std::byte>{};
  uint64_t rest = 8 + 8 + 8 + o.message.size() + 8 + blob.size();
  for (const auto& line : o.log) rest += 8 + 8 + line.second.size();
  if (!WriteAll(fd, kFrameMagic, sizeof kFrameMagic) || !WriteU64(fd, rest) ||
      !WriteU64(fd, static_cast<uint64_t>(o.status)) || !WriteU64(fd, o.log.size()))
    return false;
  for (const auto& [level, text] : o.log)
    if (!WriteU64(fd, static_cast<uint64_t>(level)) || !WriteString(fd, text)) return false;
  return WriteString(fd, o.message) &&
         WriteString(fd, std::string_view(reinterpret_cast<const char*>(blob.data()), blob.size()));
}

CompileOutcome DecodeOutcome(std::string_view frame) {
  CompileOutcome out;
  try {
    if (frame.size() < kFrameHeaderBytes) throw std::runtime_error("truncated (" + std::to_string(frame.size()) + " bytes)");
    const std::optional<uint64_t> size = FrameSize(frame);
    if (!size) throw std::runtime_error("no frame magic");
    if (*size != frame.size())
      throw std::runtime_error("a frame announcing " + std::to_string(*size) + " bytes, with " +
                               std::to_string(frame.size()));
    Reader r(frame.substr(kFrameHeaderBytes));
    // A worker reports only what happened inside it; timeouts, crashes, stops and sizes are the
    // daemon's own findings, which a frame cannot claim.
    const uint64_t status = r.U64();
    if (status > static_cast<uint64_t>(Status::kOutOfMemory))
      throw std::runtime_error("status " + std::to_string(status));
    const uint64_t lines = r.U64();
    if (lines > kMaxLogLines) throw std::runtime_error(std::to_string(lines) + " log lines");
    for (uint64_t i = 0; i < lines; ++i) {
      const uint64_t level = r.U64();
      if (level > static_cast<uint64_t>(LogLevel::kError)) throw std::runtime_error("log level " + std::to_string(level));
      const std::string_view text = r.String();
      if (text.size() > kMaxLogLineBytes) throw std::runtime_error("a log line of " + std::to_string(text.size()) + " bytes");
      out.log.emplace_back(static_cast<LogLevel>(level), std::string(text));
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
  RunningWorker w;
  int to_worker[2] = {-1, -1}, from_worker[2] = {-1, -1};
  if (pipe2(to_worker, O_CLOEXEC) != 0) return fail(Status::kFailed, std::string("pipe: ") + std::strerror(errno));
  w.to = to_worker[1];
  if (pipe2(from_worker, O_CLOEXEC) != 0) {
    CloseFd(to_worker[0]);
    return fail(Status::kFailed, std::string("pipe: ") + std::strerror(errno));
  }
  w.from = from_worker[0];

  // The worker gets the two pipes as stdin and stdout, the daemon's stderr, nothing else (not
  // the DDS sockets), default signal dispositions, an empty mask (adccd blocks SIGTERM) and a
  // process group of its own (a Ctrl-C at the daemon's terminal is the daemon's to handle: it
  // stops, and the stop kills the worker).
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
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  const double limit_seconds = ClampSeconds(limits.seconds);
  const std::string seconds = Seconds(limit_seconds);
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
  if (rc != 0) return fail(Status::kFailed, "cannot start the compile worker " + worker + ": " + std::strerror(rc));
  w.pid = pid;
  out.worker_pid = pid;

  const std::string limits_text =
      "its limits: " + seconds + " s, " +
      (limits.memory_bytes > 0 ? std::to_string(limits.memory_bytes >> 20) + " MiB" : std::string("no memory limit"));
  try {
    // Feed the bundle and read the answer in one poll loop (the worker reads all its input
    // before it writes, but a worker that stops reading must not block this thread).
    SigpipeBlocked no_sigpipe;
    fcntl(w.to, F_SETFL, O_NONBLOCK);
    fcntl(w.from, F_SETFL, O_NONBLOCK);
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_seconds));
    std::string frame;
    std::optional<uint64_t> frame_size;  // once its header is in
    size_t sent = 0;
    std::optional<Status> ended;  // why the loop stopped early
    std::string malformed;        // with ended == kFailed
    char buf[1 << 16];
    if (encoded_bundle.empty()) CloseFd(w.to);
    while (w.from >= 0) {
      if (stop && stop()) {
        ended = Status::kStopped;
        break;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) {
        ended = Status::kTimedOut;
        break;
      }
      pollfd fds[2] = {{w.from, POLLIN, 0}, {w.to, POLLOUT, 0}};
      const int n = poll(fds, w.to >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left, 100)));
      if (n < 0 && errno != EINTR) return fail(Status::kFailed, std::string("poll: ") + std::strerror(errno));
      if (w.to >= 0 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
        const ssize_t wrote = ::write(w.to, encoded_bundle.data() + sent,
                                      std::min<size_t>(encoded_bundle.size() - sent, size_t{1} << 20));
        if (wrote > 0) sent += static_cast<size_t>(wrote);
        if ((wrote < 0 && errno != EAGAIN && errno != EINTR) || sent == encoded_bundle.size()) CloseFd(w.to);
      }
      if (fds[0].revents & (POLLIN | POLLERR | POLLHUP)) {
        const ssize_t r = ::read(w.from, buf, sizeof buf);
        if (r == 0) CloseFd(w.from);
        if (r > 0) frame.append(buf, static_cast<size_t>(r));
        if (r < 0 && errno != EAGAIN && errno != EINTR) CloseFd(w.from);
        if (!frame_size && frame.size() >= kFrameHeaderBytes) {
          frame_size = FrameSize(frame);
          if (!frame_size) {
            ended = Status::kFailed;
            malformed = "no frame magic";
            break;
          }
          if (*frame_size > limits.max_output_bytes) {
            ended = Status::kTooLarge;
            break;
          }
          frame.reserve(*frame_size);
        }
        if (frame_size && frame.size() > *frame_size) {
          ended = Status::kFailed;
          malformed = "more than the " + std::to_string(*frame_size) + " bytes its header announced";
          break;
        }
      }
    }
    CloseFd(w.to);
    CloseFd(w.from);
    bool killed = false;
    int wait_error = 0;
    if (ended) kill(pid, SIGKILL);
    // After its last byte a worker only exits: a few seconds are plenty before it is killed.
    const std::optional<int> status =
        w.Wait(ended ? Clock::now() : Clock::now() + std::chrono::seconds(5), &killed, &wait_error);
    const bool signalled = status && WIFSIGNALED(*status);
    if (ended == Status::kStopped || (signalled && stop && stop()))
      return fail(Status::kStopped, "the daemon shut down during the compile");
    if (ended == Status::kTimedOut || (signalled && WTERMSIG(*status) == SIGXCPU))
      return fail(Status::kTimedOut, "the compile took longer than its limit of " + seconds + " s");
    if (ended == Status::kTooLarge)
      return fail(Status::kTooLarge, "the compile worker's answer of " + std::to_string(*frame_size) +
                                         " bytes exceeds " + std::to_string(limits.max_output_bytes) +
                                         " (the limit per scene)");
    if (ended == Status::kFailed) return fail(Status::kFailed, "the compile worker's answer is malformed: " + malformed);
    if (signalled)
      return fail(Status::kCrashed, "the compile worker died on " + SignalName(WTERMSIG(*status)) +
                                        (killed ? " (it did not exit after its answer)" : "") + "; " + limits_text);
    if (status && WIFEXITED(*status) && WEXITSTATUS(*status) != 0)
      return fail(Status::kFailed, "the compile worker exited with status " + WorkerExit(WEXITSTATUS(*status)));
    // Exited 0, or an exit status that cannot be known: the frame, validated, decides.
    CompileOutcome decoded = DecodeOutcome(frame);
    if (!status && decoded.status == Status::kFailed)
      decoded.message += std::string(" (the worker's exit status is unknown: waitpid: ") + std::strerror(wait_error) + ")";
    decoded.worker_pid = pid;
    return decoded;
  } catch (const std::bad_alloc&) {
    return fail(Status::kFailed, "the daemon ran out of memory reading the compile worker's answer");
  } catch (const std::exception& e) {
    return fail(Status::kFailed, std::string("running the compile worker: ") + e.what());
  }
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
  // Limits only ever lower what the daemon was started with (raising a hard limit needs
  // privileges), so a daemon under a tighter ulimit still gets working workers.
  auto limit = [](int resource, const char* name, rlim_t value, rlim_t hard) {
    rlimit r{value, hard};
    rlimit now{};
    if (getrlimit(resource, &now) == 0 && now.rlim_max != RLIM_INFINITY) {
      r.rlim_max = std::min(r.rlim_max, now.rlim_max);
      r.rlim_cur = std::min(r.rlim_cur, r.rlim_max);
    }
    if (setrlimit(resource, &r) == 0) return true;
    std::fprintf(stderr, "adcc-compile-worker: setrlimit(%s, %llu): %s\n", name, static_cast<unsigned long long>(value),
                 std::strerror(errno));
    return false;
  };
  // An abort in a library leaves no core file per upload.
  if (!limit(RLIMIT_CORE, "RLIMIT_CORE", 0, 0)) return 6;
  // SIGXCPU at the soft limit, a backstop: the daemon's wall-clock deadline comes first.
  const rlim_t cpu = static_cast<rlim_t>(std::ceil(ClampSeconds(seconds))) + 1;
  if (!limit(RLIMIT_CPU, "RLIMIT_CPU", cpu, cpu + 1)) return 6;
#ifndef ADCC_SANITIZED  // a sanitizer's shadow memory is terabytes of address space
  if (memory > 0 && !limit(RLIMIT_AS, "RLIMIT_AS", memory, memory)) return 6;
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
      if (std::string_view(test) == "spin") {
        std::atomic<uint64_t> spins{0};  // an atomic: a loop with no side effect may be elided
        for (;;) spins.fetch_add(1, std::memory_order_relaxed);
      }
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
