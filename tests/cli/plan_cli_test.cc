// adcc plan: solves a builtin problem in process and through adccd, writes a path file that
// adcc check --paths certifies, plots the clearance profile, and names bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "service/daemon_fixture.h"
#include "test_util.h"

namespace adcc {
namespace {

using nlohmann::json;

// A demo query whose straight segment collides (both ends free), as the planner tests use.
const char* kStart = "2.5,-0.5,0.3,1.2,0.8,-1.7";
const char* kGoal = "-2,1,1,0,0,0";

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("adcc_plan_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(PlanCli, SolvesWritesAPathThatChecksFreeAndPlots) {
  // The query really needs a planner.
  const std::string seg = Temp("seg.txt");
  {
    std::ofstream f(seg);
    std::string a = kStart, b = kGoal;
    for (auto* s : {&a, &b})
      for (char& c : *s) c = c == ',' ? ' ' : c;
    f << a << " " << b << "\n";
  }
  std::string out;
  ASSERT_EQ(test::RunCli("check --scene builtin:demo --segments " + seg + " --json", &out), 0);
  EXPECT_EQ(json::parse(out)["verdict"], "colliding");

  const std::string path = Temp("path.txt"), png = Temp("clearance.png");
  ASSERT_EQ(test::RunCli(std::string("plan --scene builtin:demo --start ") + kStart + " --goal=" + kGoal +
                             " --seed 3 --smooth 30 -o " + path + " --clearance-png " + png + " --json",
                         &out),
            0)
      << out;
  const json j = json::parse(out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_LE(j["length"].get<double>(), j["initial_length"].get<double>() * (1 + 1e-12));
  ASSERT_GE(j["path"].size(), 3u);
  EXPECT_GT(j["min_sampled_clearance"].get<double>(), 0.0);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  // The path file reads back as one path, certified free.
  ASSERT_EQ(test::RunCli("check --scene builtin:demo --paths " + path + " --json", &out), 0);
  EXPECT_EQ(json::parse(out)["verdict"], "free") << out;
  // Same seed, same path.
  std::string again;
  ASSERT_EQ(test::RunCli(std::string("plan --scene builtin:demo --start ") + kStart + " --goal=" + kGoal +
                             " --seed 3 --smooth 30 --json",
                         &again),
            0);
  EXPECT_EQ(json::parse(again)["path"], j["path"]);
  for (const auto& f : {seg, path, png}) std::filesystem::remove(f);
}

TEST(PlanCli, ThroughTheDaemonGivesTheSamePath) {
  test::Daemon daemon({"--threads", "1"});
  std::string local, remote, err;
  const std::string query = std::string("plan --scene builtin:demo --start ") + kStart + " --goal=" + kGoal + " --seed 5 --json";
  ASSERT_EQ(test::RunCli(query, &local), 0) << local;
  ASSERT_EQ(test::RunCli(query + " --domain " + std::to_string(daemon.domain()) + " --lease 2", &remote, &err), 0)
      << remote << err << daemon.log();
  const json l = json::parse(local), r = json::parse(remote);
  EXPECT_TRUE(r["remote"].get<bool>());
  EXPECT_EQ(r["status"], "solved");
  EXPECT_EQ(r["path"], l["path"]);
  daemon.Stop();
  daemon.RemoveSegments();
}

TEST(PlanCli, BadQueriesAreNamedWithExit2) {
  std::string out, err;
  EXPECT_EQ(test::RunCli("plan --scene builtin:demo --start 0,0,0 --goal=-2,1,1,0,0,0", &out, &err), 2);
  EXPECT_NE(err.find("--start"), std::string::npos) << err;
  EXPECT_NE(err.find("expected 6 values, got 3"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --scene builtin:demo --start 0,0,0,0,0,0 --goal=-2,1,nan,0,0,0", &out, &err), 2);
  EXPECT_NE(err.find("--goal"), std::string::npos) << err;
  EXPECT_NE(err.find("not finite"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --scene builtin:demo --start 0,0,0,0,0,0 --goal=0,0,x,0,0,0", &out, &err), 2);
  EXPECT_NE(err.find("'x' is not a number"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --scene builtin:demo --start 0,0,0,0,0,0", &out, &err), 2);
  EXPECT_NE(err.find("--goal"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --query /nonexistent/q.yaml", &out, &err), 2);
  EXPECT_NE(err.find("/nonexistent/q.yaml"), std::string::npos) << err;
}

}  // namespace
}  // namespace adcc
