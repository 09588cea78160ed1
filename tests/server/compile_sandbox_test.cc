// The compile sandbox (server/compile_sandbox/include/adcc/server/compile_sandbox.h): an upload compiles in a worker process,
// and whatever the worker does (abort, hang, run out of memory, exit without an answer, answer
// garbage) becomes a status, never a crash or a hang of the caller. The daemon's side of it is
// in service_test.cc (ServiceTest.ACompileWorkerThatCrashesOrHangsLeavesTheDaemonServing).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "adcc/scene/scene_bundle.h"
#include "adcc/server/compile_sandbox.h"
#include "test_util.h"

extern char** environ;

namespace adcc::server {
namespace {

using Status = CompileOutcome::Status;

/// Sets ADCC_TEST_COMPILE_WORKER for the workers this test starts (they inherit the
/// environment), and clears it at the end.
class WorkerMode {
 public:
  explicit WorkerMode(const char* mode) { setenv("ADCC_TEST_COMPILE_WORKER", mode, 1); }
  ~WorkerMode() { unsetenv("ADCC_TEST_COMPILE_WORKER"); }
};

SceneBundle SmallScene() { return BundleScene(test::DataPath("scenes/two_arms.yaml")); }

SceneBundle GarbageMesh() {
  SceneBundle b;
  b.entry = "cell/scene.yaml";
  b.files = {{"cell/scene.yaml", "obstacles:\n  - name: rock\n    mesh: {file: rock.stl}\n"},
             {"cell/rock.stl", std::string(300, '\x7f')}};
  return b;
}

CompileOutcome InWorker(const SceneBundle& b, CompileLimits limits = {}, std::function<bool()> stop = {}) {
  return CompileInWorker(ADCC_COMPILE_WORKER_PATH, EncodeBundle(b), limits, stop);
}

/// A stand-in worker: a shell script with `body`, removed at the end.
class ScriptWorker {
 public:
  ScriptWorker(const std::string& name, const std::string& body) : path_(testing::TempDir() + name) {
    std::ofstream(path_) << "#!/bin/sh\n" << body << "\n";
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all);
  }
  ~ScriptWorker() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// True when no process `pid` is left (killed and reaped, not a zombie).
bool Gone(int pid) { return pid > 0 && kill(pid, 0) != 0 && errno == ESRCH; }

/// The frame WriteOutcome writes for `o`, captured through a pipe.
std::string FrameOf(const CompileOutcome& o) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  std::string frame;
  std::thread reader([&] {
    char buf[4096];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) frame.append(buf, static_cast<size_t>(n));
  });
  const bool written = WriteOutcome(fds[1], o);
  close(fds[1]);
  reader.join();
  close(fds[0]);
  return written ? frame : std::string();
}

TEST(CompileSandbox, BundlesRoundTripThroughTheirEncodingAndEveryTruncationIsRefused) {
  SceneBundle b = SmallScene();
  b.srdf = "x.srdf";
  b.source = "src";
  b.models_dir = "models";
  b.package_paths = {"a", "b/c"};
  b.fallback_package_paths = {"d"};
  ASSERT_GE(b.files.size(), 2u);
  const std::string bytes = EncodeBundle(b);
  const SceneBundle back = DecodeBundle(bytes);
  EXPECT_EQ(back.entry, b.entry);
  EXPECT_EQ(back.srdf, b.srdf);
  EXPECT_EQ(back.source, b.source);
  EXPECT_EQ(back.models_dir, b.models_dir);
  EXPECT_EQ(back.package_paths, b.package_paths);
  EXPECT_EQ(back.fallback_package_paths, b.fallback_package_paths);
  ASSERT_EQ(back.files.size(), b.files.size());
  for (size_t i = 0; i < b.files.size(); ++i) {
    EXPECT_EQ(back.files[i].path, b.files[i].path);
    EXPECT_EQ(back.files[i].bytes, b.files[i].bytes);
  }
  EXPECT_EQ(EncodeBundle(back), bytes);
  // Every cut, and a byte too many, is refused rather than read past.
  for (size_t n = 0; n < bytes.size(); n += 1 + n / 64)
    EXPECT_THROW(DecodeBundle(std::string_view(bytes).substr(0, n)), std::runtime_error) << n;
  EXPECT_THROW(DecodeBundle(bytes + "x"), std::runtime_error);
  // A count far past the bytes is refused before anything is reserved.
  std::string huge(8 * 4, '\0');
  const uint64_t n = uint64_t{1} << 60;
  huge.append(reinterpret_cast<const char*>(&n), sizeof n);
  EXPECT_THROW(DecodeBundle(huge), std::runtime_error);
}

TEST(CompileSandbox, TheWorkerCompilesTheSameSceneAsTheDaemonWould) {
  const SceneBundle b = SmallScene();
  const CompileOutcome here = CompileHere(b);
  ASSERT_EQ(here.status, Status::kOk) << here.message;
  const CompileOutcome there = InWorker(b);
  ASSERT_EQ(there.status, Status::kOk) << there.message;
  EXPECT_GT(there.worker_pid, 0);
  EXPECT_EQ(there.scene.id(), here.scene.id()) << "the same blob, byte for byte";
  EXPECT_EQ(there.scene.name(), here.scene.name());
}

TEST(CompileSandbox, AnInvalidBundleGetsTheLoadersMessageNamingTheFile) {
  const CompileOutcome here = CompileHere(GarbageMesh());
  const CompileOutcome there = InWorker(GarbageMesh());
  EXPECT_EQ(here.status, Status::kInvalid);
  EXPECT_EQ(there.status, Status::kInvalid);
  EXPECT_NE(there.message.find("rock.stl"), std::string::npos) << there.message;
  EXPECT_EQ(there.message, here.message);
  EXPECT_FALSE(there.scene.valid());
}

TEST(CompileSandbox, AnAbortInTheWorkerIsAStatus) {
  WorkerMode abort_mode("abort");
  const CompileOutcome o = InWorker(SmallScene());
  EXPECT_EQ(o.status, Status::kCrashed) << o.message;
  EXPECT_NE(o.message.find("SIGABRT"), std::string::npos) << o.message;
}

TEST(CompileSandbox, WhatALibraryPrintsToStdoutDoesNotCorruptTheAnswer) {
  WorkerMode noisy("noisy");
  const CompileOutcome o = InWorker(SmallScene());
  EXPECT_EQ(o.status, Status::kOk) << o.message;
}

TEST(CompileSandbox, AHangingWorkerIsKilledAtTheTimeLimit) {
  WorkerMode hang("hang");
  CompileLimits limits;
  limits.seconds = 0.3;
  const CompileOutcome o = InWorker(SmallScene(), limits);
  EXPECT_EQ(o.status, Status::kTimedOut) << o.message;
  EXPECT_NE(o.message.find("0.3 s"), std::string::npos) << o.message;
  // Killed and reaped: no such process is left.
  ASSERT_GT(o.worker_pid, 0);
  EXPECT_NE(kill(o.worker_pid, 0), 0);
}

TEST(CompileSandbox, AStopKillsTheWorker) {
  WorkerMode hang("hang");
  int polls = 0;
  const CompileOutcome o = InWorker(SmallScene(), {}, [&polls] { return ++polls >= 3; });
  EXPECT_EQ(o.status, Status::kStopped) << o.message;
  EXPECT_GE(polls, 3);
  EXPECT_TRUE(Gone(o.worker_pid)) << o.worker_pid;
}

TEST(CompileSandbox, AWorkerThatStopsReadingIsKilledAtTheTimeLimit) {
  // A bundle far larger than a pipe holds, to a worker that never reads it: the writes must
  // not block the daemon's thread past the deadline.
  SceneBundle big = SmallScene();
  big.files.push_back({"padding.bin", std::string(size_t{8} << 20, 'x')});
  const ScriptWorker deaf("adcc-deaf-worker.sh", "exec sleep 60");
  CompileLimits limits;
  limits.seconds = 0.5;
  const CompileOutcome o = CompileInWorker(deaf.path(), EncodeBundle(big), limits, {});
  EXPECT_EQ(o.status, Status::kTimedOut) << o.message;
  EXPECT_TRUE(Gone(o.worker_pid)) << o.worker_pid;
}

TEST(CompileSandbox, TheWorkerEnforcesItsOwnCpuLimit) {
  // The CPU limit is a backstop behind the daemon's deadline, so CompileInWorker never waits
  // long enough to see it: run the worker by hand, burning CPU, with a 1 s limit (SIGXCPU at
  // ceil(1) + 1 = 2 s of CPU).
  WorkerMode spin("spin");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::string worker = ADCC_COMPILE_WORKER_PATH;
  std::vector<std::string> args = {worker, "--seconds", "1", "--memory-bytes", "0"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, worker.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGXCPU);
  // And the daemon's side reads SIGXCPU as the time limit, not as a library fault.
  const ScriptWorker xcpu("adcc-xcpu-worker.sh", "kill -XCPU $$");
  const CompileOutcome o = CompileInWorker(xcpu.path(), EncodeBundle(SmallScene()), {}, {});
  EXPECT_EQ(o.status, Status::kTimedOut) << o.message;
}

TEST(CompileSandbox, AnyTimeLimitIsOneAClockCanHold) {
  // 1e12 s overflows steady_clock's nanoseconds: read as the longest limit, not as one past.
  for (double seconds : {1e12, HUGE_VAL, std::nan(""), -1.0}) {
    CompileLimits limits;
    limits.seconds = seconds;
    const CompileOutcome o = InWorker(SmallScene(), limits);
    EXPECT_EQ(o.status, Status::kOk) << seconds << ": " << o.message;
  }
}

TEST(CompileSandbox, AWorkersExitStatusIsExplained) {
  const ScriptWorker no_limits("adcc-exit6-worker.sh", "cat >/dev/null; exit 6");
  const CompileOutcome o = CompileInWorker(no_limits.path(), EncodeBundle(SmallScene()), {}, {});
  EXPECT_EQ(o.status, Status::kFailed);
  EXPECT_NE(o.message.find("status 6: it could not set its limits"), std::string::npos) << o.message;
}

TEST(CompileSandbox, TheLoadersMessagesAreBounded) {
  // An SRDF naming thousands of links the robot lacks: one warning, cut to the line limit.
  SceneBundle b = SmallScene();
  bool found = false;
  for (BundleFile& f : b.files) {
    if (!f.path.ends_with("arm3r.srdf")) continue;
    std::string pairs;
    for (int i = 0; i < 2000; ++i)
      pairs += "<disable_collisions link1=\"ghost_" + std::to_string(i) + "\" link2=\"link_1\" reason=\"Never\"/>";
    const size_t end = f.bytes.rfind("</robot>");
    ASSERT_NE(end, std::string::npos);
    f.bytes.insert(end, pairs);
    found = true;
  }
  ASSERT_TRUE(found);
  for (const CompileOutcome& o : {CompileHere(b), InWorker(b)}) {
    ASSERT_EQ(o.status, Status::kOk) << o.message;
    ASSERT_FALSE(o.log.empty());
    bool cut = false;  // the warning names all 2,000 (some 24 KB), so it was cut to the limit
    for (const auto& [level, text] : o.log) {
      EXPECT_LE(text.size(), kMaxLogLineBytes);
      cut = cut || (text.find("ghost_") != std::string::npos && text.size() + 8 > kMaxLogLineBytes);
    }
    EXPECT_TRUE(cut);
  }
}

TEST(CompileSandbox, TheMemoryLimitIsAnErrorAnswer) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a sanitized worker runs without its memory limit";
#endif
  CompileLimits limits;
  limits.memory_bytes = 1 << 20;  // far below what the process has mapped already
  const CompileOutcome o = InWorker(SmallScene(), limits);
  EXPECT_EQ(o.status, Status::kOutOfMemory) << CompileStatusName(o.status) << ": " << o.message;
}

TEST(CompileSandbox, AWorkerThatBreaksTheProtocolIsAFailureNamingWhy) {
  const std::string input = EncodeBundle(SmallScene());
  CompileOutcome o = CompileInWorker("/bin/true", input, {}, {});
  EXPECT_EQ(o.status, Status::kFailed);
  EXPECT_NE(o.message.find("malformed"), std::string::npos) << o.message;
  o = CompileInWorker("/bin/false", input, {}, {});
  EXPECT_EQ(o.status, Status::kFailed);
  EXPECT_NE(o.message.find("exited with status 1"), std::string::npos) << o.message;
  o = CompileInWorker("/nonexistent/adcc-compile-worker", input, {}, {});
  EXPECT_EQ(o.status, Status::kFailed);
  EXPECT_NE(o.message.find("/nonexistent/adcc-compile-worker"), std::string::npos) << o.message;
  // A worker that writes garbage forever is stopped at its first bytes.
  {
    const ScriptWorker endless("adcc-endless-worker.sh", "exec yes");
    o = CompileInWorker(endless.path(), input, {}, {});
    EXPECT_EQ(o.status, Status::kFailed);
    EXPECT_NE(o.message.find("no frame magic"), std::string::npos) << o.message;
  }
  // A frame announcing more than the limit is refused before it is read (the worker then
  // sleeps: only the announcement can end the call before its 20 s).
  CompileLimits limits;
  limits.seconds = 20;
  {
    const ScriptWorker huge("adcc-huge-worker.sh",
                            "printf 'ADCCCW2\\000\\377\\377\\377\\377\\377\\377\\377\\177'; exec sleep 60");
    o = CompileInWorker(huge.path(), input, limits, {});
    EXPECT_EQ(o.status, Status::kTooLarge) << o.message;
    EXPECT_NE(o.message.find("exceeds"), std::string::npos) << o.message;
  }
  // A frame that goes on past its announced size.
  {
    const ScriptWorker longer("adcc-longer-worker.sh",
                              "printf 'ADCCCW2\\000\\030\\000\\000\\000\\000\\000\\000\\000'; exec yes");
    o = CompileInWorker(longer.path(), input, limits, {});
    EXPECT_EQ(o.status, Status::kFailed) << o.message;
    EXPECT_NE(o.message.find("more than the 40 bytes its header announced"), std::string::npos) << o.message;
  }
}

TEST(CompileSandbox, MalformedFramesAreFailuresNotScenes) {
  const CompileOutcome good = CompileHere(SmallScene());
  ASSERT_EQ(good.status, Status::kOk);
  const std::string frame = FrameOf(good);
  ASSERT_FALSE(frame.empty());
  const CompileOutcome back = DecodeOutcome(frame);
  ASSERT_EQ(back.status, Status::kOk) << back.message;
  EXPECT_EQ(back.scene.id(), good.scene.id());
  for (size_t n : {size_t{0}, size_t{7}, size_t{20}, frame.size() / 2, frame.size() - 1})
    EXPECT_EQ(DecodeOutcome(std::string_view(frame).substr(0, n)).status, Status::kFailed) << n;
  std::string flipped = frame;
  flipped[flipped.size() - 100] ^= 0x5a;  // inside the scene blob: its validation refuses it
  EXPECT_EQ(DecodeOutcome(flipped).status, Status::kFailed);
  // A status out of range, or one only the daemon's side can find (a frame claiming a timeout,
  // a crash, a stop or an oversized answer).
  for (int status : {99, 4, 5, 6, 7}) {
    std::string bad_status = frame;
    bad_status[16] = static_cast<char>(status);  // after the magic and the size
    EXPECT_EQ(DecodeOutcome(bad_status).status, Status::kFailed) << status;
  }
}

TEST(CompileSandbox, AFrameCarriesNoMoreLogThanAWorkerKeeps) {
  CompileOutcome o;
  o.status = Status::kInvalid;
  o.message = "m";
  o.log.assign(kMaxLogLines, {LogLevel::kWarn, std::string(kMaxLogLineBytes, 'w')});
  EXPECT_EQ(DecodeOutcome(FrameOf(o)).status, Status::kInvalid) << "the most a worker writes";
  o.log.emplace_back(LogLevel::kWarn, "one line too many");
  const CompileOutcome too_many = DecodeOutcome(FrameOf(o));
  EXPECT_EQ(too_many.status, Status::kFailed);
  EXPECT_NE(too_many.message.find("log lines"), std::string::npos) << too_many.message;
  o.log.assign(1, {LogLevel::kWarn, std::string(kMaxLogLineBytes + 1, 'w')});
  EXPECT_EQ(DecodeOutcome(FrameOf(o)).status, Status::kFailed);
}

}  // namespace
}  // namespace adcc::server
