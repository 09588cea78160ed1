// adcc plan / check on a MoveIt problem as written (docs/moveit.md): --robot URDF --srdf SRDF
// --planning-scene YAML --request YAML, in process and through adccd (whose upload carries every
// file, named by absolute paths), and the errors for options that do not go together.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "service/daemon_fixture.h"
#include "test_util.h"

namespace adcc {
namespace {

using nlohmann::json;

std::string Problem() {
  return " --robot " + test::DataPath("urdf/arm3r.urdf") + " --srdf " + test::DataPath("moveit/arm3r.srdf") +
         " --planning-scene " + test::DataPath("moveit/scene.yaml") + " --request " + test::DataPath("moveit/request.yaml");
}

TEST(MoveItCli, PlansTheRequestFromItsStartToItsGoalCertified) {
  std::string out, err;
  ASSERT_EQ(test::RunCli("plan" + Problem() + " --seed 3 --json", &out, &err), 0) << out << err;
  const json r = json::parse(out);
  EXPECT_EQ(r["status"], "solved");
  EXPECT_TRUE(r["certified"].get<bool>());
  const auto path = r["path"];
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), json::parse("[-1.2, 0.3]"));
  EXPECT_EQ(path.back(), json::parse("[1.2, -0.3]"));
  // The path reads back through `adcc check` on the same problem: certified free.
  const std::string file = testing::TempDir() + "/moveit_path.txt";
  {
    std::ofstream f(file);
    for (const auto& q : path) f << q[0].get<double>() << " " << q[1].get<double>() << "\n";
  }
  ASSERT_EQ(test::RunCli("check" + Problem() + " --paths " + file + " --json", &out, &err), 0) << out << err;
  EXPECT_EQ(json::parse(out)["verdict"], "free") << out;
}

TEST(MoveItCli, ThroughTheDaemonGivesTheSamePath) {
  test::Daemon daemon({"--threads", "1"});
  std::string local, remote, err;
  const std::string cmd = "plan" + Problem() + " --seed 3 --json";
  ASSERT_EQ(test::RunCli(cmd, &local), 0) << local;
  ASSERT_EQ(test::RunCli(cmd + " --domain " + std::to_string(daemon.domain()) + " --lease 2", &remote, &err), 0)
      << remote << err << daemon.log();
  const json l = json::parse(local), r = json::parse(remote);
  EXPECT_TRUE(r["remote"].get<bool>());
  EXPECT_EQ(r["path"], l["path"]);
  daemon.Stop();
  daemon.RemoveSegments();
}

TEST(MoveItCli, OptionsThatDoNotGoTogetherAreNamed) {
  std::string out, err;
  EXPECT_EQ(test::RunCli("plan --planning-scene " + test::DataPath("moveit/scene.yaml"), &out, &err), 2);
  EXPECT_NE(err.find("--planning-scene"), std::string::npos) << err;
  EXPECT_NE(err.find("needs --robot"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --robot " + test::DataPath("urdf/arm3r.urdf") + " --group arm", &out, &err), 2);
  EXPECT_NE(err.find("needs --srdf"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --scene builtin:demo" + Problem(), &out, &err), 2);
  EXPECT_NE(err.find("not both"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("plan --robot " + test::DataPath("urdf/arm3r.urdf") + " --srdf " +
                             test::DataPath("moveit/arm3r.srdf") + " --group legs",
                         &out, &err),
            2);
  EXPECT_NE(err.find("no planning group 'legs'"), std::string::npos) << err;
}

}  // namespace
}  // namespace adcc
