// The adcc command line: JSON schemas that scripts rely on, exit codes, and bad input that
// is reported per line without stopping the batch.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/urdf_loader.h"
#include "fcl_reference.h"
#include "random_configs.h"
#include "test_util.h"

namespace adcc {
namespace {

using nlohmann::json;

std::vector<json> JsonLines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

std::string TempFile(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("adcc_cli_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << content;
  return path.string();
}

TEST(Cli, SceneInfoJsonSchema) {
  std::string out;
  ASSERT_EQ(test::RunCli("scene info --scene builtin:demo --json", &out), 0);
  const json j = json::parse(out);
  EXPECT_EQ(j["dof"], 6);
  ASSERT_EQ(j["joints"].size(), 6u);
  for (const auto& jt : j["joints"]) {
    EXPECT_TRUE(jt.contains("name") && jt.contains("type") && jt.contains("lower") && jt.contains("upper"));
  }
  ASSERT_FALSE(j["objects"].empty());
  for (const auto& o : j["objects"]) {
    EXPECT_TRUE(o.contains("name") && o.contains("triangles") && o.contains("bvh_nodes") && o.contains("moving"));
  }
  EXPECT_GT(j["pairs"]["all"].get<int>(), j["pairs"]["candidates"].get<int>());
}

TEST(Cli, ContinuousJointsReportTheirSamplingRange) {
  std::string out;
  ASSERT_EQ(test::RunCli("scene info --scene " + test::DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf") + " --json", &out), 0) << out;
  bool found = false;
  const json info = json::parse(out);  // a named value: the loop must not iterate a temporary's member
  for (const auto& jt : info["joints"])
    if (jt.value("continuous", false)) {
      found = true;
      EXPECT_NEAR(jt["lower"].get<double>(), -M_PI, 1e-12);
      EXPECT_NEAR(jt["upper"].get<double>(), M_PI, 1e-12);
    }
  EXPECT_TRUE(found);
}

TEST(Cli, SceneCheckAndDistanceJson) {
  std::string out;
  ASSERT_EQ(test::RunCli("scene check --scene builtin:demo --config 0,0,0,0,0,0 --json", &out), 0);
  json j = json::parse(out);
  EXPECT_FALSE(j["collides"].get<bool>());
  EXPECT_TRUE(j["pairs"].empty());
  ASSERT_EQ(test::RunCli("distance --scene builtin:demo --config 0,0,0,0,0,0 --method greedy --json", &out), 0);
  j = json::parse(out);
  ASSERT_FALSE(j["pairs"].empty());
  for (const auto& p : j["pairs"]) {
    EXPECT_GT(p["distance"].get<double>(), 0.0);
    EXPECT_GT(p["bv_tests"].get<int>(), 0);
  }
}

// A Latin-1 URDF (names and error messages quoting invalid UTF-8) still gives parseable JSON.
TEST(Cli, Latin1UrdfGivesValidJson) {
  std::string out, err;
  ASSERT_EQ(test::RunCli("scene info --scene " + test::DataPath("urdf/latin1_names.urdf") + " --json", &out, &err), 0)
      << err;
  const json info = json::parse(out);
  EXPECT_EQ(info["dof"], 1);
  EXPECT_EQ(info["joints"][0]["name"], "\xEF\xBF\xBDpaule");
  ASSERT_EQ(test::RunCli("scene check --scene " + test::DataPath("urdf/latin1_names.urdf") + " --config 0 --json", &out,
                         &err),
            0)
      << err;
  EXPECT_NO_THROW(json::parse(out));
  EXPECT_EQ(test::RunCli("scene info --scene " + test::DataPath("urdf/bad_latin1_mesh.urdf") + " --json", &out, &err),
            2);
  const json e = json::parse(out);
  EXPECT_NE(e["error"].get<std::string>().find("not found"), std::string::npos);
}

TEST(Cli, OutOfLimitsValuesPrintShort) {
  std::string out, err;
  EXPECT_EQ(test::RunCli("scene check --scene builtin:demo --config 1e308,0,0,0,0,0 --json", &out, &err), 2);
  const std::string msg = json::parse(out)["error"].get<std::string>();
  EXPECT_NE(msg.find("1e+308 is outside the joint limits"), std::string::npos) << msg;
  EXPECT_LT(msg.size(), 200u) << msg;
}

TEST(Cli, ModelsDirOption) {
  std::string out;
  ASSERT_EQ(test::RunCli("scene info --scene builtin:fig11a --models-dir /nonexistent --json", &out), 0);
  const json procedural = json::parse(out);
  EXPECT_GT(procedural["triangles"].get<int>(), 3000);  // the procedural arm, ~3k triangles + cage
  const std::string irb = test::SharedModel("abb_irb2400");
  if (irb.empty()) GTEST_SKIP() << "shared models absent";
  ASSERT_EQ(test::RunCli("scene info --scene builtin:fig11a --models-dir " +
                             std::filesystem::path(irb).parent_path().string() + " --json",
                         &out),
            0);
  EXPECT_NE(json::parse(out)["triangles"], procedural["triangles"]);
}

TEST(Cli, BadInputExitsTwoNamingTheProblem) {
  std::string out, err;
  EXPECT_EQ(test::RunCli("scene info --scene /nonexistent/scene.yaml", &out, &err), 2);
  EXPECT_NE(err.find("/nonexistent/scene.yaml"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("scene check --scene builtin:demo --config 0,0,nan,0,0,0", &out, &err), 2);
  EXPECT_NE(err.find("entry 2"), std::string::npos) << err;
  EXPECT_EQ(test::RunCli("scene check --scene builtin:demo --config 0,0,0 --json", &out, &err), 2);
  EXPECT_TRUE(json::parse(out).contains("error"));
  EXPECT_EQ(test::RunCli("scene info --scene builtin:nope", &out, &err), 2);
  EXPECT_NE(err.find("known:"), std::string::npos) << err;
}

TEST(Cli, CheckSegmentsFileReportsBadLinesAsInvalid) {
  const std::string file = TempFile("segs.txt",
                                    "# q_a then q_b\n"
                                    "0 0 0 0 0 0   0.1 0 0 0 0 0\n"
                                    "0 0 0 0 0 0   0.1 0 0 0 0\n"       // 11 numbers
                                    "0 0 0 0 0 0   nan 0 0 0 0 0\n"     // NaN
                                    "0 0 0 0 0 0   9 0 0 0 0 0\n"       // outside the limits
                                    "0 0 0 0 0 x   0 0 0 0 0 0\n"       // not a number
                                    "0 0 0 0 0 0   0 1.5 0 0 0 0   # a comment\n");
  std::string out;
  ASSERT_EQ(test::RunCli("check --scene builtin:demo --segments " + file + " --json", &out), 0);
  const auto rows = JsonLines(out);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0]["verdict"], "free");
  for (int i : {1, 2, 3, 4}) {
    EXPECT_EQ(rows[i]["verdict"], "invalid") << rows[i];
    EXPECT_FALSE(rows[i]["message"].get<std::string>().empty());
  }
  EXPECT_NE(rows[1]["message"].get<std::string>().find("line 3"), std::string::npos) << rows[1];
  for (const auto& r : rows) {
    EXPECT_TRUE(r.contains("index") && r.contains("stats"));
    EXPECT_TRUE(r["stats"].contains("bv_tests") && r["stats"].contains("fk_configs") && r["stats"].contains("time_ns"));
  }
  std::filesystem::remove(file);
}

TEST(Cli, CheckPathsAndRandomColliding) {
  const std::string file = TempFile("paths.txt",
                                    "0 0 0 0 0 0\n0.2 0 0 0 0 0\n0.4 0.1 0 0 0 0\n"
                                    "\n"
                                    "0 0 0 0 0 0\n0 0.3 0 0 0 0\n");
  std::string out;
  ASSERT_EQ(test::RunCli("check --scene builtin:demo --paths " + file + " --json", &out), 0);
  const auto rows = JsonLines(out);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_TRUE(r["verdict"] == "free" || r["verdict"] == "colliding") << r;
  ASSERT_EQ(test::RunCli("check --scene builtin:fig11a --random 5 --seed 2 --colliding --free-prefix --json --threads 2", &out), 0);
  const auto colliding = JsonLines(out);
  ASSERT_EQ(colliding.size(), 5u);
  for (const auto& r : colliding) {
    ASSERT_EQ(r["verdict"], "colliding");
    const auto& w = r["witness"];
    EXPECT_TRUE(w.contains("t") && w.contains("q") && w.contains("a") && w.contains("b"));
    EXPECT_LE(r["free_prefix"].get<double>(), w["t"].get<double>());
  }
  std::filesystem::remove(file);
}

TEST(Cli, SceneExportWritesAMesh) {
  const auto path = std::filesystem::temp_directory_path() / ("adcc_export_" + std::to_string(::getpid()) + ".obj");
  std::string out;
  ASSERT_EQ(test::RunCli("scene export --scene builtin:demo -o " + path.string() + " --json", &out), 0) << out;
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace adcc

namespace adcc {
namespace {

// `scene srdf` writes MoveIt-style <disable_collisions> that the SRDF loader reads back: every
// listed pair is disabled, and compiling with it leaves exactly the other candidates.
TEST(Cli, SceneSrdfParsesWithTheSrdfLoader) {
  ADCC_REQUIRE_SHARED_MODEL(dir, "kuka_iiwa14");
  const std::string urdf = dir + "/robot.urdf";
  const std::string out_path = TempFile("iiwa.srdf", "");
  std::string out;
  ASSERT_EQ(test::RunCli("scene srdf --scene " + urdf + " --epsilon 0.01 --sampled 200 --json -o " + out_path, &out),
            0)
      << out;
  const json j = JsonLines(out).back();
  const size_t listed = j["adjacent"].get<size_t>() + j["never"].get<size_t>() + j["never_sampled"].get<size_t>();
  EXPECT_GT(j["never"].get<size_t>(), 0u);
  std::ifstream in(out_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("reason=\"Adjacent\""), std::string::npos);
  if (j["never_sampled"].get<size_t>() > 0) {
    EXPECT_NE(text.find("Never (sampled): NOT certified"), std::string::npos);
  }

  RobotDescription robot = LoadUrdfFile(urdf, test::SharedModelsOptions());
  ApplySrdfFile(out_path, robot, test::SharedModelsOptions());
  EXPECT_EQ(robot.disabled_pairs.size(), listed);
  SceneDescription bare, with_srdf;
  bare.robots.push_back({LoadUrdfFile(urdf, test::SharedModelsOptions()), Pose::Identity(), false});
  with_srdf.robots.push_back({robot, Pose::Identity(), false});
  CompileOptions no_prune;
  no_prune.prune_pairs = false;
  const CompiledScene a = CompileScene(bare, no_prune), b = CompileScene(with_srdf, no_prune);
  EXPECT_EQ(b.pairs().size() + j["never"].get<size_t>() + j["never_sampled"].get<size_t>(), a.pairs().size());
  std::filesystem::remove(out_path);
}

// With whole-box proofs given one sub-box (--max-boxes 1), the Never pairs come from cell
// trees certified everywhere; each of them stays farther than epsilon at random configurations
// (FCL on the compiled triangles), and the default budget lists at least as many.
TEST(Cli, SceneSrdfNeverFromCellTreesStaysFar) {
  ADCC_REQUIRE_SHARED_MODEL(dir, "kuka_iiwa14");
  const std::string urdf = dir + "/robot.urdf";
  const std::string out_path = TempFile("iiwa_cells.srdf", "");
  std::string out;
  ASSERT_EQ(test::RunCli("scene srdf --scene " + urdf + " --epsilon 0.01 --max-boxes 1 --json -o " + out_path, &out), 0)
      << out;
  const json j = JsonLines(out).back();
  EXPECT_GT(j["never_cells"].get<size_t>(), 0u);
  std::ifstream in(out_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::set<std::pair<std::string, std::string>> never;
  const std::regex entry("link1=\"([^\"]+)\" link2=\"([^\"]+)\" reason=\"Never\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    never.insert({(*it)[1].str(), (*it)[2].str()});
  EXPECT_EQ(never.size(), j["never"].get<size_t>());

  SceneDescription bare;
  bare.robots.push_back({LoadUrdfFile(urdf, test::SharedModelsOptions()), Pose::Identity(), false});
  CompileOptions plain;
  plain.prune_pairs = false;
  plain.cell_certificates = false;
  const CompiledScene s = CompileScene(bare, plain);
  auto link = [&](uint32_t o) { return std::string(s.str(s.frames()[s.objects()[o].frame].link_name)); };
  test::FclReference fcl(s);
  std::mt19937 rng(11);
  std::vector<Config> qs;
  for (int k = 0; k < 400; ++k) qs.push_back(test::RandomConfig(s, rng));
  size_t checked = 0;
  for (const auto& pr : s.pairs()) {
    if (!never.count({link(pr.a), link(pr.b)}) && !never.count({link(pr.b), link(pr.a)})) continue;
    ++checked;
    for (const Config& q : qs) {
      fcl.SetConfig(q);
      ASSERT_GT(fcl.Distance(pr.a, pr.b), 0.01) << link(pr.a) << " - " << link(pr.b);
    }
  }
  EXPECT_GE(checked, j["never_cells"].get<size_t>());
  std::filesystem::remove(out_path);
}

}  // namespace
}  // namespace adcc
