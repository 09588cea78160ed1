// Daemons and clients that stop, die and come back: reattached scenes, clean shutdown, kill and
// restart without a lost verdict, a client restarted under its id.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

TEST_F(ServiceTest, RestartedDaemonReattachesScenesWithoutCompiling) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  {
    Client client(daemon->client_options());
    const auto r = client.Check(SegmentRequest(Segments(scene, 5, 6), {}, scene->id()));
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  }
  ASSERT_TRUE(daemon->WaitForLog("scene_preloaded", 5s));
  daemon->Stop(SIGKILL);  // a crash: nothing is cleaned up
  // Restart without --preload: the scene must come from shared memory.
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "1"});
  Client client(daemon->client_options());
  ASSERT_TRUE(daemon->WaitForLog("\"event\":\"scene_attached\"", 10s)) << daemon->log();
  const std::string log = daemon->log();
  EXPECT_NE(log.find(scene->id().hex()), std::string::npos);
  // Asked by id alone (no upload), the restarted daemon answers.
  const auto r = client.Check(SegmentRequest(Segments(scene, 5, 7), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_EQ(r.paths.size(), 5u);
  // An upload of the same scene is recognised, not recompiled.
  const RemoteScene again = client.UploadScene("builtin:demo");
  EXPECT_EQ(again.id, scene->id());
  EXPECT_EQ(again.state, 1) << "attached from shared memory";
}

// The server remembers answered (client id, request id) pairs past a client's life: a process
// restarted under the same client id must get answers to its own requests, not its predecessor's.
TEST_F(ServiceTest, AClientRestartedUnderItsIdGetsItsOwnAnswers) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  DynamicChecker local(scene);
  std::vector<CheckRequest> batches;
  std::vector<std::vector<Verdict>> expected;
  for (uint64_t seed : {21, 22}) {
    batches.push_back(SegmentRequest(Segments(scene, 24, seed), {}, scene->id()));
    expected.emplace_back();
    CheckerWorkspace ws;
    for (const auto& p : batches.back().paths) expected.back().push_back(local.CheckPath(p, {}, ws).verdict);
  }
  ASSERT_NE(expected[0], expected[1]) << "the two batches must tell their answers apart";
  ClientOptions o = daemon->client_options();
  o.client_id = "planner-with-a-fixed-id";
  for (size_t life = 0; life < 2; ++life) {
    Client client(o);
    const BatchResult got = client.Check(batches[life]);
    ASSERT_EQ(got.paths.size(), expected[life].size());
    for (size_t i = 0; i < got.paths.size(); ++i)
      EXPECT_EQ(got.paths[i].verdict, expected[life][i]) << "life " << life << ", path " << i;
  }
}

TEST_F(ServiceTest, CleanShutdownAnswersWhatIsInFlight) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  auto pending = client.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(300ms);
  const int status = daemon->Stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  ASSERT_EQ(pending.result.wait_for(5s), std::future_status::ready) << "the final message was sent before exit";
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  size_t cancelled = 0;
  for (const auto& x : r.paths) cancelled += x.error == ErrorCode::kCancelled ? 1 : 0;
  EXPECT_GT(cancelled, 0u);
}

TEST_F(ServiceTest, KilledAndRestartedDaemonLosesNoVerdict) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  Client client(daemon->client_options());
  const CheckRequest heavy = HeavyRequest(scene, 3000);
  auto pending = client.CheckAsync(heavy);
  std::this_thread::sleep_for(300ms);
  daemon->Stop(SIGKILL);  // mid-request: no final message was sent
  // The kill landed mid-request (else this test would pass without any failover): the killed
  // daemon never logged the request done.
  const std::string killed_log = daemon->log();
  ASSERT_EQ(killed_log.find("request_done"), std::string::npos) << "the request was done before the kill";
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "2"});
  // The client notices the lost server (its lease), re-sends the request with the same id to
  // the restarted one, which re-attached the scene from shared memory.
  ASSERT_EQ(pending.result.wait_for(60s), std::future_status::ready);
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), heavy.paths.size());
  CheckerPool pool({.threads = 2});
  ExpectSameResults(r.paths, pool.Check(scene, heavy));
  EXPECT_NE(daemon->log().find("scene_attached"), std::string::npos);
  EXPECT_NE(daemon->log().find("request_done", killed_log.size()), std::string::npos) << "the restarted daemon did it";
}

TEST_F(ServiceTest, SubmitRidesOverADaemonKilledAndRestarted) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  const std::string dir = std::filesystem::temp_directory_path() / ("submit-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  // Enough work that the kill 400 ms after the upload lands mid-run however fast the machine is
  // (1,200 segments were once all answered within those 400 ms).
  const auto segs = Segments(scene, 4000, 25);
  {
    std::ofstream f(dir + "/segments.txt");
    f.precision(17);
    for (const auto& [a, b] : segs) {
      for (int i = 0; i < a.size(); ++i) f << a[i] << ' ';
      for (int i = 0; i < b.size(); ++i) f << b[i] << ' ';
      f << '\n';
    }
  }
  const std::vector<std::string> args = {ADCC_CLI_PATH, "submit",
                                         "--scene",     "builtin:fig11c",
                                         "--epsilon",   "0",
                                         "--segments",  dir + "/segments.txt",
                                         "--domain",    std::to_string(daemon->domain()),
                                         "--lease",     "2",
                                         "--json"};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir + "/out.jsonl").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir + "/err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t submit = -1;
  ASSERT_EQ(posix_spawn(&submit, ADCC_CLI_PATH, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  ASSERT_TRUE(daemon->WaitForLog("upload_known", 15s)) << daemon->log();
  std::this_thread::sleep_for(400ms);
  daemon->Stop(SIGKILL);
  // The kill landed mid-run: the submit had not exited (it exits once every answer is in).
  ASSERT_EQ(waitpid(submit, nullptr, WNOHANG), 0) << "adcc submit was done before the kill: no failover tested";
  const size_t killed_log = daemon->log().size();
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "2"});
  int status = 0;
  for (int i = 0; i < 1200 && waitpid(submit, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(50ms);
  if (waitpid(submit, &status, WNOHANG) == 0) {
    kill(submit, SIGKILL);
    waitpid(submit, &status, 0);
    FAIL() << "adcc submit did not finish";
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << std::ifstream(dir + "/err.txt").rdbuf();
  std::ifstream out(dir + "/out.jsonl");
  std::string line;
  size_t lines = 0, decided = 0;
  while (std::getline(out, line)) {
    ++lines;
    decided += line.find("\"verdict\":\"free\"") != std::string::npos ||
                       line.find("\"verdict\":\"colliding\"") != std::string::npos
                   ? 1
                   : 0;
  }
  EXPECT_EQ(lines, segs.size()) << "every result printed";
  EXPECT_EQ(decided, segs.size()) << "and every one decided: no verdict lost to the crash";
  EXPECT_NE(daemon->log().find("request_done", killed_log), std::string::npos) << "the restarted daemon did work";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace adcc
