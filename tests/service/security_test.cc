// The DDS Security profile (docs/service.md, "DDS Security"), end to end on loopback: a daemon
// with identity `server` of a test PKI made at test time by scripts/make-test-pki.sh, a
// secured client_a in this process, and raw participants (adcc_dds_probe) in processes of their
// own, plain or as client_b, because a process configures each DDS domain once.
// Skipped, with the reason, when openssl or Cyclone's security plugins are absent.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/wire/dds.h"
#include "service/daemon_fixture.h"
#include "test_util.h"

extern char** environ;

namespace adcc {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

/// Why the profile cannot run here, or "" when it can.
std::string MissingPrerequisite() {
  if (std::system("command -v openssl > /dev/null 2>&1") != 0) return "openssl is not installed";
  for (const char* p : {"auth", "ac", "crypto"}) {
    const std::string lib = wire::SecuritySettings{}.plugin_dir + "/libdds_security_" + p + ".so";
    if (!std::filesystem::exists(lib)) return lib + " is missing (Debian package libddsc0debian)";
  }
  return "";
}

/// The test PKI, made once per test process in a private temp folder.
const std::string& PkiDir() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / ("adcc-pki-" + std::to_string(getpid()))).string();
    const std::string cmd = std::string(ADCC_MAKE_TEST_PKI) + " " + d + " > /dev/null";
    if (std::system(cmd.c_str()) != 0) return std::string();
    static std::string made;  // constructed before the handler is registered: still alive when it runs
    made = d;
    std::atexit([] { std::filesystem::remove_all(made); });  // keys made for this run only
    return d;
  }();
  return dir;
}

/// adcc_dds_probe running in the background; Finish() waits and parses its JSON line.
class Probe {
 public:
  explicit Probe(std::vector<std::string> args) {
    out_ = (std::filesystem::temp_directory_path() /
            ("adcc-probe-" + std::to_string(getpid()) + "-" + std::to_string(counter_++) + ".json"))
               .string();
    args.insert(args.begin(), ADCC_DDS_PROBE_PATH);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, (out_ + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, ADCC_DDS_PROBE_PATH, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Probe() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    std::filesystem::remove(out_);
    std::filesystem::remove(out_ + ".err");
  }
  json Finish() {
    if (pid_ <= 0) return json{{"error", "adcc_dds_probe did not start"}};
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    std::ifstream in(out_);
    std::string line;
    std::getline(in, line);
    json j = json::parse(line, nullptr, false);
    // A probe that crashed, even after printing (at exit), fails the test: say why, with the
    // wait status and the probe's stderr.
    const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (j.is_discarded() || !clean) {
      std::ifstream err(out_ + ".err");
      std::stringstream ss;
      ss << err.rdbuf();
      j = json{{"error", std::string(j.is_discarded() ? "no JSON" : "JSON " + line) +
                             " from adcc_dds_probe, wait status " + std::to_string(status) + ": " + ss.str()}};
    }
    return j;
  }

 private:
  static inline int counter_ = 0;
  std::string out_;
  pid_t pid_ = -1;
};

struct ServiceSecurityTest : ::testing::Test {
  void SetUp() override {
    const std::string missing = MissingPrerequisite();
    if (!missing.empty()) GTEST_SKIP() << "DDS Security profile not testable here: " << missing;
    ASSERT_FALSE(PkiDir().empty()) << "scripts/make-test-pki.sh failed";
    daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--security-dir", PkiDir(), "--identity", "server",
                                                                     "--threads", "1", "--preload", "builtin:demo"});
    ASSERT_TRUE(daemon->WaitForLog("server_started", 10s)) << daemon->log();
    ASSERT_NE(daemon->log().find("\"security\":true"), std::string::npos) << daemon->log();
  }
  void TearDown() override {
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  ClientOptions Secured(const std::string& identity) const {
    ClientOptions o = daemon->client_options();
    o.dds.security = wire::SecurityFromDir(PkiDir(), identity);
    return o;
  }
  std::vector<std::string> ProbeArgs(double seconds) const {
    return {"--domain", std::to_string(daemon->domain()), "--seconds", std::to_string(seconds)};
  }
  /// A batch of client_a's, with the in-process answer.
  std::pair<CheckRequest, std::vector<CheckResult>> Batch(uint64_t seed) const {
    static const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo")));
    SegmentSamplerOptions so;
    so.seed = seed;
    CheckOptions o;
    o.use_cache = false;
    CheckRequest request = SegmentRequest(SampleSegments(DynamicChecker(scene), 20, so), o, scene->id());
    return {request, CheckerPool({.threads = 1}).Check(scene, request)};
  }
  /// Runs the probe with `args` while client_a (connected before the probe starts, so that its
  /// answers overlap the probe's run) checks batches; the probe's JSON, client_a's answered
  /// batches and its mismatched or failed answers.
  json ProbeWhileClientAIsServed(const std::vector<std::string>& args, int* answered, int* bad) const {
    Client client(Secured("client_a"));
    Probe probe(args);
    std::atomic<bool> stop{false};
    std::thread checker([&] { *bad = CheckUntil(client, stop, answered); });
    const json out = probe.Finish();
    stop = true;
    checker.join();
    return out;
  }
  /// client_a checking batches (at least one) until `stop`; the number of mismatched or failed
  /// answers.
  int CheckUntil(Client& client, const std::atomic<bool>& stop, int* answered) const {
    int bad = 0;
    for (uint64_t seed = 1; seed == 1 || !stop.load(); ++seed) {
      const auto [request, local] = Batch(seed);
      const BatchResult r = client.Check(request);
      bad += r.error != ErrorCode::kOk || r.paths.size() != local.size();
      for (size_t i = 0; i < std::min(r.paths.size(), local.size()); ++i)
        bad += r.paths[i].verdict != local[i].verdict || r.paths[i].free_prefix != local[i].free_prefix;
      ++*answered;
    }
    return bad;
  }
  std::unique_ptr<test::Daemon> daemon;
};

TEST_F(ServiceSecurityTest, SecuredClientGetsCorrectResults) {
  Client client(Secured("client_a"));
  EXPECT_EQ(client.id().rfind("client_a/", 0), 0u) << "the id is bound to the identity: " << client.id();
  const RemoteScene remote = client.UploadScene("builtin:demo");
  for (uint64_t seed : {1, 2, 3}) {
    const auto [request, local] = Batch(seed);
    ASSERT_EQ(remote.id, request.scene);
    const BatchResult r = client.Check(request);
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
    ASSERT_EQ(r.paths.size(), local.size());
    for (size_t i = 0; i < local.size(); ++i) {
      EXPECT_EQ(r.paths[i].verdict, local[i].verdict) << "path " << i;
      EXPECT_EQ(r.paths[i].free_prefix, local[i].free_prefix) << "path " << i;
      EXPECT_EQ(r.paths[i].stats.bv_tests, local[i].stats.bv_tests) << "path " << i;
    }
  }
  EXPECT_TRUE(daemon->WaitForLog("partition_opened\",\"partition\":\"adcc.c.client_a\"", 1s)) << daemon->log();
}

// An unauthenticated participant (no security at all) is not let in: it discovers no server,
// its requests never reach the daemon, and its readers, in client_a's partition and in the
// default one, receive nothing while client_a is answered.
TEST_F(ServiceSecurityTest, UnauthenticatedParticipantCanNeitherSubmitNorRead) {
  // The plain client library (in a process of its own: this one's domain is secured) sees no server.
  std::string cli_out, cli_err;
  EXPECT_EQ(test::RunCli("status --domain " + std::to_string(daemon->domain()) + " --lease 2 --connect-timeout 2",
                         &cli_out, &cli_err),
            1);
  EXPECT_NE(cli_err.find("no adccd server answered"), std::string::npos) << cli_err;

  auto args = ProbeArgs(4);
  for (const char* a : {"--read-partition", "adcc.c.client_a", "--read-partition", "default", "--request-partition",
                        "adcc.c.client_a", "--client-id", "client_a/intruder"})
    args.push_back(a);
  int answered = 0, bad = 0;
  const json out = ProbeWhileClientAIsServed(args, &answered, &bad);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_GT(answered, 0);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(out["requests_written"].get<int>(), 0) << out.dump();  // it did try
  EXPECT_EQ(out["request_writer_matched"], 0) << out.dump();
  EXPECT_EQ(out["server_status_samples"], 0) << out.dump();
  EXPECT_EQ(out["results"]["adcc.c.client_a"], 0) << out.dump();
  EXPECT_EQ(out["results"]["default"], 0) << out.dump();
  EXPECT_EQ(out["replies"]["adcc.c.client_a"], 0) << out.dump();
  EXPECT_EQ(daemon->log().find("intruder"), std::string::npos) << "a plain request reached the daemon";
}

// Access control confines client_b to its own partition: a reader (or request writer) of its
// in client_a's partition is refused locally (its signed permissions do not grant it, and a
// patched library would still be refused by the daemon's remote check of those permissions);
// in its own partition it may read, and gets none of client_a's answers. A request of
// client_b's claiming one of client_a's client ids is dropped by the daemon.
TEST_F(ServiceSecurityTest, OtherIdentityCannotReadClientAResults) {
  auto args = ProbeArgs(4);
  for (const char* a : {"--security-dir", PkiDir().c_str(), "--identity", "client_b", "--read-partition",
                        "adcc.c.client_a", "--read-partition", "adcc.c.client_b", "--request-partition",
                        "adcc.c.client_b", "--client-id", "client_a/posing"})
    args.push_back(a);
  int answered = 0, bad = 0;
  const json out = ProbeWhileClientAIsServed(args, &answered, &bad);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_GT(answered, 0);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(out["server_status_samples"].get<int>(), 0) << "client_b is authenticated: " << out.dump();
  EXPECT_EQ(out["reader_errors"]["adcc.c.client_a"], "Not Allowed By Security") << out.dump();
  EXPECT_FALSE(out["reader_errors"].contains("adcc.c.client_b")) << out.dump();
  EXPECT_EQ(out["results"]["adcc.c.client_b"], 0) << out.dump();
  EXPECT_EQ(out["request_writer_matched"], 1) << out.dump();
  EXPECT_TRUE(daemon->WaitForLog("\"event\":\"command_dropped\",\"client\":\"client_a/posing\"", 1s)) << daemon->log();
  EXPECT_EQ(daemon->log().find("\"request_rejected\",\"client\":\"client_a/posing\""), std::string::npos);
}

// The control for the two tests above: the same probe, as client_a, reads client_a's results in
// its partition (so a count of 0 there means refused, not a probe that cannot read).
TEST_F(ServiceSecurityTest, ProbeWithClientAIdentityDoesReadItsResults) {
  auto args = ProbeArgs(4);
  for (const char* a :
       {"--security-dir", PkiDir().c_str(), "--identity", "client_a", "--read-partition", "adcc.c.client_a"})
    args.push_back(a);
  int answered = 0, bad = 0;
  const json out = ProbeWhileClientAIsServed(args, &answered, &bad);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_EQ(bad, 0);
  EXPECT_GT(out["results"]["adcc.c.client_a"].get<int>(), 0) << out.dump();
}

}  // namespace
}  // namespace adcc
