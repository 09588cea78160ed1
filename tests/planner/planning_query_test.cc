// Query files (docs/query-format.md): malformed files name the file, the query and the field;
// every shipped file under examples/queries/ loads, validates against its scene, has free start
// and goal configurations, and a straight start -> goal segment that is not certified free
// (each query needs a planner).
#include "adcc/planner/planning_query.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/base/errors.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "test_util.h"

namespace adcc {
namespace {

namespace fs = std::filesystem;

// A query file written to a fresh temporary folder for one test.
class QueryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("adcc_query_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& text, const std::string& name = "q.yaml") {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // LoadQueryFile(text) throws InputError naming the file and containing every part.
  void ExpectError(const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = Write(text);
    std::vector<std::string> all = parts;
    all.push_back(path);
    test::ExpectThrowWith<InputError>([&] { LoadQueryFile(path); }, all);
  }
  fs::path dir_;
};

const char* kGood = R"(
scene: builtin:demo
queries:
  - name: reach
    description: from home to a raised pose
    start: [0, 0, 0, 0, 0, 0]
    goal: [0.5, 0.2, -0.1, 0, 0.3, 0]
  - name: walk
    start: [0, 0.1, 0, 0, 0, 0]
)";

TEST_F(QueryFileTest, ReadsScenesQueriesAndOptionalGoals) {
  const QueryFile f = LoadQueryFile(Write(kGood));
  EXPECT_EQ(f.scene, "builtin:demo");
  ASSERT_EQ(f.queries.size(), 2u);
  EXPECT_EQ(f.queries[0].name, "reach");
  EXPECT_EQ(f.queries[0].description, "from home to a raised pose");
  ASSERT_EQ(f.queries[0].start.size(), 6);
  ASSERT_TRUE(f.queries[0].goal.has_value());
  EXPECT_DOUBLE_EQ((*f.queries[0].goal)[4], 0.3);
  EXPECT_EQ(f.queries[1].name, "walk");
  EXPECT_TRUE(f.queries[1].description.empty());
  EXPECT_FALSE(f.queries[1].goal.has_value());
  EXPECT_DOUBLE_EQ(f.queries[1].start[1], 0.1);
}

TEST_F(QueryFileTest, RelativeSceneFilesAreNextToTheQueryFile) {
  const QueryFile f = LoadQueryFile(Write("scene: cells/cell.yaml\nqueries: [{name: a, start: [0]}]\n"));
  EXPECT_EQ(f.scene, (dir_ / "cells/cell.yaml").lexically_normal().string());
}

TEST_F(QueryFileTest, MalformedFilesNameTheFileTheQueryAndTheField) {
  test::ExpectThrowWith<InputError>([&] { LoadQueryFile((dir_ / "missing.yaml").string()); },
                                    {"missing.yaml", "cannot open"});
  ExpectError("scene: [unclosed\n", {"YAML syntax error at line"});
  ExpectError("- 1\n- 2\n", {"expected a map"});
  ExpectError("queries: [{name: a, start: [0]}]\n", {"scene", "missing required key 'scene'"});
  ExpectError("scene: builtin:demo\n", {"queries", "missing required key 'queries'"});
  ExpectError("scene: builtin:demo\nqueries: []\n", {"queries", "a non-empty list"});
  ExpectError("scene: builtin:demo\nsecne: x\nqueries: [{name: a, start: [0]}]\n", {"secne", "unknown key"});
  ExpectError("scene: builtin:demo\nqueries: [1]\n", {"queries[0]", "expected a map, got '1'"});
  ExpectError("scene: [a]\nqueries: [{name: a, start: [0]}]\n", {"scene", "a non-empty string"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0]}\n  - {start: [0]}\n",
              {"queries[1].name", "missing required key 'name'"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0]}\n  - {name: a, start: [0]}\n",
              {"queries[1].name", "duplicate query name 'a'", "line 4"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, strat: [0]}\n", {"queries[0] ('a').strat", "unknown key"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a}\n", {"queries[0] ('a').start", "missing required key"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: []}\n",
              {"queries[0] ('a').start", "a non-empty list of joint values"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: 0.5}\n",
              {"queries[0] ('a').start", "got '0.5'"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0, x, 0]}\n",
              {"queries[0] ('a').start[1]", "a finite number", "got 'x'"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0, .nan]}\n",
              {"queries[0] ('a').start[1]", "a finite number"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0, 0], goal: [0, [1]]}\n",
              {"queries[0] ('a').goal[1]", "a finite number"});
  ExpectError("scene: builtin:demo\nqueries:\n  - {name: a, start: [0, 0], goal: [0, 0, 0]}\n",
              {"queries[0] ('a').goal", "has 3 values but start has 2"});
  ExpectError("scene: builtin:demo\nqueries:\n  - name: a\n    start: [0]\n    description: [1]\n",
              {"queries[0] ('a').description", "a non-empty string", "line 5"});
}

TEST_F(QueryFileTest, ValidationNamesTheQueryAndWhetherStartOrGoal) {
  const auto scene = CompileScene(MakeBuiltinScene("demo"));
  QueryFile f = LoadQueryFile(Write(kGood));
  EXPECT_NO_THROW(ValidateQueryFile(f, scene, "q.yaml"));
  f.queries[1].start = Config::Zero(5);
  test::ExpectThrowWith<ConfigurationError>([&] { ValidateQueryFile(f, scene, "q.yaml"); },
                                            {"q.yaml", "queries[1] ('walk').start", "expected 6 values, got 5"});
  f.queries[1].start = Config::Zero(6);
  (*f.queries[0].goal)[2] = 3.0;  // joint 3's limits are [-1.05, 1.13]
  try {
    ValidateQueryFile(f, scene, "q.yaml");
    ADD_FAILURE() << "no throw";
  } catch (const ConfigurationError& e) {
    EXPECT_EQ(e.source(), "q.yaml");
    EXPECT_EQ(e.element(), "queries[0] ('reach').goal entry 2 (joint 'joint_3')");
    EXPECT_NE(std::string(e.what()).find("outside the joint limits"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The shipped files.

std::vector<std::string> ShippedQueryFiles() {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(ADCC_QUERIES_DIR))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedQueries, EveryPlanningBenchmarkHasAFile) {
  std::set<std::string> scenes;
  for (const std::string& path : ShippedQueryFiles()) scenes.insert(LoadQueryFile(path).scene);
  for (const char* name : {"fig11a", "fig11b", "fig12a", "fig12b", "fig12c", "fig12d", "fig1a", "fig11c", "fig11c_9"})
    EXPECT_TRUE(scenes.count(std::string("builtin:") + name)) << name;
}

// Each start and goal is free (a zero-length segment certified at the default epsilon 1e-3)
// and the straight start -> goal segment is not certified free, for the procedural scene and,
// when ../shared/models is there, with the shared IRB 2400 (the IRB scenes use it then).
void CheckShipped(const LoadOptions& options, const std::string& label) {
  for (const std::string& path : ShippedQueryFiles()) {
    SCOPED_TRACE(path + " (" + label + ")");
    const QueryFile f = LoadQueryFile(path);
    EXPECT_FALSE(f.queries.empty());
    const auto scene = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(f.scene, "", options)));
    ASSERT_NO_THROW(ValidateQueryFile(f, *scene, path));
    const DynamicChecker checker(scene);
    CheckerWorkspace ws;
    const CheckOptions defaults;
    for (const PlanningQuery& q : f.queries) {
      SCOPED_TRACE(q.name);
      EXPECT_FALSE(q.description.empty());
      EXPECT_EQ(checker.CheckSegment(q.start, q.start, defaults, ws).verdict, Verdict::kFree) << "start";
      if (!q.goal) continue;
      EXPECT_EQ(checker.CheckSegment(*q.goal, *q.goal, defaults, ws).verdict, Verdict::kFree) << "goal";
      EXPECT_NE(checker.CheckSegment(q.start, *q.goal, defaults, ws).verdict, Verdict::kFree)
          << "the straight segment is free: no planner needed";
    }
  }
}

TEST(ShippedQueries, LoadAndHaveFreeEndsAndABlockedStraightLine) { CheckShipped(LoadOptions{}, "procedural"); }

TEST(ShippedQueries, HoldWithTheSharedIrb2400) {
  ADCC_REQUIRE_SHARED_MODEL(irb, "abb_irb2400");
  LoadOptions o;
  o.models_dir = fs::path(irb).parent_path().string();
  CheckShipped(o, "shared models");
}

}  // namespace
}  // namespace adcc
