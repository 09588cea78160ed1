// The compile sandbox: an upload is untrusted input to assimp and urdfdom, whose bugs (Debian
// 12's assimp aborts on its internal asserts and leaks on some OBJ files, urdfdom leaks on
// malformed URDFs; bench/results/fuzz.md) would otherwise be the daemon's. So each upload
// compiles in a short-lived worker process, adcc-compile-worker, under a CPU-time and a memory
// limit and a wall-clock deadline. A crash, a hang, a leak or a runaway allocation ends the
// worker; the daemon answers the upload with an error and keeps serving.
//
//   daemon (compile thread)                     adcc-compile-worker
//     EncodeBundle -> stdin  ───────────────▶  DecodeBundle, CompileHere (load + compile)
//     DecodeOutcome <- stdout ◀───────────────  WriteOutcome (status, log lines, scene blob)
//     CompiledScene::FromBytes (validated, as a shared-memory segment is)
//
// Both ends run on one host from one build, so the frames use the host's byte order.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adcc/base/logger.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_bundle.h"

namespace adcc::server {

/// The longest time limit a compile can have (NaN, 0 or less read as this too).
constexpr double kMaxCompileSeconds = 1e6;
/// What one compile's answer may carry of the loader's messages: lines past the limit are
/// counted in one last line, longer lines cut (at a UTF-8 boundary).
constexpr size_t kMaxLogLines = 1000;
constexpr size_t kMaxLogLineBytes = 4096;

struct CompileLimits {
  double seconds = 300;                   ///< wall clock (and CPU time) for one upload
  size_t memory_bytes = size_t{4} << 30;  ///< the worker's address space (RLIMIT_AS; 0: none)
  size_t max_output_bytes = size_t{1} << 30;  ///< what the daemon reads back (a scene + log)
};

struct CompileOutcome {
  enum class Status : uint32_t {
    kOk = 0,
    kInvalid = 1,      ///< the bundle does not load (InputError: the message names the file)
    kFailed = 2,       ///< any other exception, or a worker that broke its protocol
    kOutOfMemory = 3,  ///< past the memory limit (std::bad_alloc)
    kTimedOut = 4,     ///< past the time limit: the worker was killed
    kCrashed = 5,      ///< the worker died on a signal (an abort in a library)
    kStopped = 6,      ///< the daemon shut down meanwhile: the worker was killed
    kTooLarge = 7,     ///< the worker wrote more than max_output_bytes
  };
  Status status = Status::kFailed;
  std::string message;
  CompiledScene scene;  ///< with kOk
  std::vector<std::pair<LogLevel, std::string>> log;  ///< the loader's warnings, in order
  int worker_pid = 0;  ///< 0 when compiled in this process
};
const char* CompileStatusName(CompileOutcome::Status s);

/// A bundle as bytes: every field length-prefixed, in a fixed order. The same bundle always
/// gives the same bytes (the daemon hashes them to compile a bundle once).
std::string EncodeBundle(const SceneBundle& bundle);
/// The inverse; throws std::runtime_error on bytes EncodeBundle did not write.
SceneBundle DecodeBundle(std::string_view bytes);

/// LoadSceneBundle + CompileScene in this process, every exception turned into a status.
CompileOutcome CompileHere(const SceneBundle& bundle);

/// Writes `outcome` to `fd` as one frame, allocating nothing (a worker out of memory still
/// reports it). Returns false when the write fails.
bool WriteOutcome(int fd, const CompileOutcome& outcome);
/// Reads a frame WriteOutcome wrote; the scene is validated (CompiledScene::FromBytes). A
/// frame that is short, malformed or carries an invalid scene gives kFailed.
CompileOutcome DecodeOutcome(std::string_view frame);

/// Runs `worker` (the adcc-compile-worker executable) on `encoded_bundle` with `limits`;
/// `stop` is polled about every 100 ms and kills the worker when it returns true. Nothing the
/// worker does makes it throw, and whichever way it returns, the worker has been reaped and
/// its pipes closed. A frame cannot claim kTimedOut, kCrashed, kStopped or kTooLarge: those
/// are this side's findings.
CompileOutcome CompileInWorker(const std::string& worker, const std::string& encoded_bundle,
                               const CompileLimits& limits, const std::function<bool()>& stop);

/// The worker executable's main: `adcc-compile-worker --seconds S --memory-bytes N --parent PID`,
/// an encoded bundle on stdin, one outcome frame on stdout (what the libraries print to stdout
/// goes to stderr). Exit status 0 with a frame written; 2 wrong arguments, 3 the parent gone, 4 the
/// frame not written, 5 stdout not set up, 6 a limit not set. The environment variable
/// ADCC_TEST_COMPILE_WORKER=abort|hang|spin|noisy makes it abort, sleep, burn CPU, or print to
/// stdout after reading its input, for the tests of the sandbox
/// (tests/service/compile_sandbox_test.cc).
int CompileWorkerMain(int argc, char** argv);

}  // namespace adcc::server
