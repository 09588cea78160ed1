// A bounded smoke of the load generator (bench/service/load/): a daemon on loopback with a private
// domain and a small admission limit, the generator at a rate past it for a few seconds, and
// every request answered exactly once with the reference verdicts; and the verdict check
// catching deliberately wrong references.
#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "service/daemon_fixture.h"

namespace adcc {
namespace {

#ifdef ADCC_LOAD_GENERATOR_PATH
/// Runs the generator and returns its last stdout line parsed, or null when it failed.
nlohmann::json RunGenerator(const std::vector<std::string>& args, int* status) {
  const std::string out =
      (std::filesystem::temp_directory_path() / ("adcc-load-" + std::to_string(getpid()) + ".json")).string();
  std::vector<std::string> all = {ADCC_LOAD_GENERATOR_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ADCC_LOAD_GENERATOR_PATH, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return nullptr;
  waitpid(pid, status, 0);
  std::ifstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::filesystem::remove(out);
  return last.empty() ? nlohmann::json() : nlohmann::json::parse(last, nullptr, false);
}
#endif

#ifdef ADCC_LOAD_GENERATOR_PATH
/// A daemon with 1,500 queued paths at most, and the generator against it for 3 s: a
/// 1,000-segment batch behind another is answered busy (the offered 8 batches/s exceed what two
/// workers check), so a run covers accepted, rejected and streamed answers.
nlohmann::json RunAgainstDaemon(const std::vector<std::string>& extra) {
  test::Daemon daemon(
      {"--threads", "2", "--preload", "builtin:demo", "--max-queued-paths", "1500", "--log-level", "warn"});
  int status = -1;
  // clang-format off
  std::vector<std::string> args = {"--domain", std::to_string(daemon.domain()), "--scene", "builtin:demo",
                                   "--rate", "40", "--threads", "2", "--duration", "3",
                                   "--mix", "0.5,0.3,0.2", "--batch", "1000",
                                   "--pool-segments", "3000", "--pool-paths", "200",
                                   "--stream", "1", "--drain", "10", "--connect-timeout", "15"};
  // clang-format on
  args.insert(args.end(), extra.begin(), extra.end());
  const nlohmann::json r = RunGenerator(args, &status);
  daemon.Stop();
  daemon.RemoveSegments();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "generator status " << status << "\n" << daemon.log();
  return r;
}
#endif

TEST(LoadGenerator, SmokeNothingLostDuplicatedOrWrong) {
#ifndef ADCC_LOAD_GENERATOR_PATH
  GTEST_SKIP() << "benchmarks not built (ADCC_BUILD_BENCH=OFF)";
#else
  const nlohmann::json r = RunAgainstDaemon({});
  ASSERT_TRUE(r.is_object()) << "no JSON line from the generator";
  SCOPED_TRACE(r.dump());
  EXPECT_EQ(r["lost"], 0);
  EXPECT_EQ(r["duplicated"], 0);
  EXPECT_EQ(r["wrong"], 0);
  EXPECT_EQ(r["detail"]["wire_missing"], 0);
  EXPECT_EQ(r["detail"]["stream_missing"], 0);
  EXPECT_GE(r["sent"].get<int>(), 100);
  EXPECT_EQ(r["answered"], r["sent"]) << "every request gets one final answer";
  EXPECT_EQ(r["detail"]["wire_finals"], r["sent"]) << "exactly one final message per request on the wire";
  EXPECT_GT(r["ok"].get<int>(), 0);
  EXPECT_GT(r["decided_paths"].get<int>(), 0);
#endif
}

// The verdict check is live: with a tenth of the reference flipped, wrong answers are counted.
TEST(LoadGenerator, FlippedReferenceVerdictsAreCountedWrong) {
#ifndef ADCC_LOAD_GENERATOR_PATH
  GTEST_SKIP() << "benchmarks not built (ADCC_BUILD_BENCH=OFF)";
#else
  const nlohmann::json r = RunAgainstDaemon({"--flip-reference", "300"});
  ASSERT_TRUE(r.is_object()) << "no JSON line from the generator";
  SCOPED_TRACE(r.dump());
  EXPECT_GT(r["wrong"].get<int>(), 0);
  EXPECT_EQ(r["lost"], 0);
  EXPECT_EQ(r["duplicated"], 0);
#endif
}

}  // namespace
}  // namespace adcc
