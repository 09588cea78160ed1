// The compile sandbox (server/src/compile_sandbox.h): an upload compiles in a worker process,
// and whatever the worker does (abort, hang, run out of memory, exit without an answer, answer
// garbage) becomes a status, never a crash or a hang of the caller. The daemon's side of it is
// in service_test.cc (ServiceTest.ACompileWorkerThatCrashesOrHangsLeavesTheDaemonServing).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "adcc/scene/scene_bundle.h"
#include "compile_sandbox.h"
#include "test_util.h"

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
  // An answer too long for the limit: a worker that writes forever.
  const std::string endless = testing::TempDir() + "adcc-endless-worker.sh";
  {
    std::ofstream f(endless);
    f << "#!/bin/sh\nexec yes\n";
  }
  std::filesystem::permissions(endless, std::filesystem::perms::owner_all);
  CompileLimits small;
  small.max_output_bytes = 1 << 20;
  o = CompileInWorker(endless, input, small, {});
  EXPECT_EQ(o.status, Status::kTooLarge) << o.message;
  std::filesystem::remove(endless);
}

TEST(CompileSandbox, MalformedFramesAreFailuresNotScenes) {
  const CompileOutcome good = CompileHere(SmallScene());
  ASSERT_EQ(good.status, Status::kOk);
  // The frame the worker would write, captured through a pipe.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  std::string frame;
  std::thread reader([&] {
    char buf[4096];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) frame.append(buf, static_cast<size_t>(n));
  });
  ASSERT_TRUE(WriteOutcome(fds[1], good));
  close(fds[1]);
  reader.join();
  close(fds[0]);
  const CompileOutcome back = DecodeOutcome(frame);
  ASSERT_EQ(back.status, Status::kOk) << back.message;
  EXPECT_EQ(back.scene.id(), good.scene.id());
  for (size_t n : {size_t{0}, size_t{7}, size_t{20}, frame.size() / 2, frame.size() - 1})
    EXPECT_EQ(DecodeOutcome(std::string_view(frame).substr(0, n)).status, Status::kFailed) << n;
  std::string flipped = frame;
  flipped[flipped.size() - 100] ^= 0x5a;  // inside the scene blob: its validation refuses it
  EXPECT_EQ(DecodeOutcome(flipped).status, Status::kFailed);
  std::string bad_status = frame;
  bad_status[8] = 99;
  EXPECT_EQ(DecodeOutcome(bad_status).status, Status::kFailed);
}

}  // namespace
}  // namespace adcc::server
