#include "adcc/scene/scene_file.h"

#include <gtest/gtest.h>

#include <cmath>

#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

using test::DataPath;
using test::ExpectThrowWith;

const ObstacleDescription& Obstacle(const SceneDescription& s, const std::string& name) {
  for (const ObstacleDescription& o : s.obstacles)
    if (o.name == name) return o;
  ADD_FAILURE() << "no obstacle " << name;
  static const ObstacleDescription kNone;
  return kNone;
}

TEST(SceneFile, TwoArmsYaml) {
  const std::string path = DataPath("scenes/two_arms.yaml");
  testing::internal::CaptureStderr();  // arm3r.srdf names one unknown link on purpose
  const SceneDescription s = LoadSceneFile(path);
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(s.name, "two_arm_cell");
  EXPECT_EQ(s.source, path);
  EXPECT_DOUBLE_EQ(s.reference_length, 2.5);
  EXPECT_FALSE(s.exclude_adjacent);

  ASSERT_EQ(s.robots.size(), 4u);
  EXPECT_EQ(s.robots[0].robot.name, "left");
  EXPECT_EQ(s.robots[1].robot.name, "right");
  EXPECT_EQ(s.robots[2].robot.name, "slider");
  EXPECT_EQ(s.robots[3].robot.name, "pkg_body");
  EXPECT_FALSE(s.robots[0].moving_obstacle);
  EXPECT_FALSE(s.robots[1].moving_obstacle);
  EXPECT_TRUE(s.robots[2].moving_obstacle);
  EXPECT_TRUE(s.robots[3].moving_obstacle);
  EXPECT_EQ(s.robots[0].robot.joints.size(), 4u);
  EXPECT_EQ(s.robots[0].robot.disabled_pairs.size(), 2u);  // from the SRDF
  EXPECT_TRUE(s.robots[1].robot.disabled_pairs.empty());
  EXPECT_TRUE(s.robots[0].X_WB.isApprox(PoseFromXyzRpy(Vec3(-1, 0, 0.5), Vec3::Zero())));
  EXPECT_TRUE(s.robots[1].X_WB.isApprox(PoseFromXyzRpy(Vec3(1, 0, 0.5), Vec3(0, 0, M_PI))));
  EXPECT_TRUE(s.robots[3].X_WB.isApprox(Pose::Identity()));
  EXPECT_EQ(s.robots[3].robot.links[0].collision.num_triangles(), 12u);  // via package_paths

  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].name, "table");
  // Primitives stay exact solids (LoadOptions::exact_primitives).
  const ObstacleDescription& table = Obstacle(s, "table");
  ASSERT_EQ(table.shapes.size(), 1u);
  EXPECT_TRUE(table.mesh.empty());
  EXPECT_EQ(table.shapes[0].kind, ShapeKind::kBox);
  EXPECT_TRUE(table.X_WO.translation().isApprox(Vec3(0, 0, 0.4)));
  EXPECT_TRUE(table.shapes[0].box_size.isApprox(Vec3(1.0, 0.6, 0.05)));
  ASSERT_EQ(Obstacle(s, "post").shapes.size(), 1u);
  EXPECT_EQ(Obstacle(s, "post").shapes[0].kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(Obstacle(s, "post").shapes[0].radius, 0.05);
  EXPECT_DOUBLE_EQ(Obstacle(s, "post").shapes[0].length, 1.2);
  ASSERT_EQ(Obstacle(s, "ball").shapes.size(), 1u);
  EXPECT_EQ(Obstacle(s, "ball").shapes[0].kind, ShapeKind::kSphere);
  EXPECT_TRUE(Obstacle(s, "ball").X_WO.isApprox(Pose::Identity()));
  const ObstacleDescription& crate = Obstacle(s, "crate");
  EXPECT_EQ(crate.mesh.num_triangles(), 12u);
  EXPECT_TRUE(crate.mesh.Bounds().second.isApprox(Vec3(0.25, 0.25, 0.5)));  // scale applied
  EXPECT_TRUE(crate.X_WO.isApprox(PoseFromXyzRpy(Vec3(0, -0.5, 0.25), Vec3(0, 0, M_PI / 4))));

  ASSERT_EQ(s.disabled_pairs.size(), 2u);
  EXPECT_EQ(s.disabled_pairs[0], std::make_pair(std::string("left/link_1"), std::string("table")));
}

// LoadOptions::exact_primitives = false: every primitive tessellated, circumscribed (as before).
TEST(SceneFile, PrimitivesTessellatedWhenAskedTo) {
  LoadOptions o;
  o.exact_primitives = false;
  const SceneDescription s = LoadSceneFile(DataPath("scenes/two_arms.yaml"), o);
  const ObstacleDescription& table = Obstacle(s, "table");
  EXPECT_TRUE(table.shapes.empty());
  EXPECT_EQ(table.mesh.num_triangles(), 12u);
  EXPECT_TRUE(table.mesh.Bounds().second.isApprox(Vec3(0.5, 0.3, 0.025)));
  EXPECT_EQ(Obstacle(s, "post").mesh.num_triangles(), MakeCylinder(0.05, 1.2).num_triangles());
  EXPECT_EQ(Obstacle(s, "ball").mesh.num_triangles(), MakeSphere(0.1).num_triangles());
}

TEST(SceneFile, CapsuleObstacle) {
  const SceneDescription s = LoadSceneFile(DataPath("scenes/capsule.yaml"));
  ASSERT_EQ(s.obstacles.size(), 1u);
  ASSERT_EQ(s.obstacles[0].shapes.size(), 1u);
  EXPECT_EQ(s.obstacles[0].shapes[0].kind, ShapeKind::kCapsule);
  EXPECT_DOUBLE_EQ(s.obstacles[0].shapes[0].radius, 0.05);
  EXPECT_DOUBLE_EQ(s.obstacles[0].shapes[0].length, 0.4);
  const CompiledScene c = CompileScene(s);
  EXPECT_EQ(c.objects()[c.find_object("rail")].shape_count, 1u);
}

TEST(SceneFile, JsonWithTabsAndDefaults) {
  const std::string path = DataPath("scenes/one_arm.json");
  const SceneDescription s = LoadSceneFile(path);
  EXPECT_EQ(s.name, "one_arm");  // file stem
  EXPECT_DOUBLE_EQ(s.reference_length, 0.0);
  EXPECT_TRUE(s.exclude_adjacent);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_EQ(s.robots[0].robot.name, "arm3r");  // a single robot keeps its URDF name
  EXPECT_TRUE(s.robots[0].X_WB.translation().isApprox(Vec3(0, 0, 1)));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "floor");
}

struct BadScene {
  std::string file;
  std::vector<std::string> parts;
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.file; }

class SceneFileBad : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneFileBad, ThrowsSceneFileErrorNamingFileAndField) {
  const std::string path = DataPath("scenes/" + GetParam().file);
  std::vector<std::string> parts = GetParam().parts;
  parts.push_back(path);
  ExpectThrowWith<SceneFileError>([&] { LoadSceneFile(path); }, parts);
}

INSTANTIATE_TEST_SUITE_P(
    SceneFixtures, SceneFileBad,
    ::testing::Values(
        BadScene{"bad_unknown_key.yaml",
                 {"robots[0].bse", "unknown key 'bse'", "expected one of", "line 3"}},
        BadScene{"bad_unknown_top_key.yaml", {"robot: unknown key 'robot'", "moving_obstacles"}},
        BadScene{"bad_wrong_type.yaml",
                 {"robots[1].base.xyz", "expected a list of 3 numbers, got a map"}},
        BadScene{"bad_number.yaml",
                 {"obstacles[0].box[1]", "expected a positive number, got 'wide'"}},
        BadScene{"bad_missing_urdf_file.yaml",
                 {"robots[0].urdf", "URDF file '../urdf/no_such_robot.urdf' not found"}},
        BadScene{"bad_missing_urdf_key.yaml", {"robots[0].urdf", "missing required key 'urdf'"}},
        BadScene{"bad_syntax.yaml", {"YAML syntax error at line 5"}},
        BadScene{"bad_duplicate.yaml",
                 {"obstacles[1].name", "duplicate name 'arm'", "robots[0].name"}},
        BadScene{"bad_two_shapes.yaml",
                 {"obstacles[0]",
                  "expected exactly one of box, cylinder, capsule, sphere, mesh, got box, sphere"}},
        BadScene{"bad_capsule.yaml", {"obstacles[0].capsule.length", "expected a positive number"}},
        BadScene{"bad_unnamed_robots.yaml", {"robots[0].name", "missing required key 'name'"}},
        BadScene{"bad_missing_mesh.yaml",
                 {"obstacles[0].mesh.file", "mesh file '../meshes/rock.stl' not found"}},
        BadScene{"no_such_scene.yaml", {"scene file not found"}}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

TEST(SceneArgument, BareUrdf) {
  const std::string path = DataPath("urdf/arm3r.urdf");
  const SceneDescription s = LoadSceneArgument(path);
  EXPECT_EQ(s.name, "arm3r");
  EXPECT_EQ(s.source, path);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_EQ(s.robots[0].robot.links.size(), 5u);
  EXPECT_TRUE(s.robots[0].X_WB.isApprox(Pose::Identity()));
  EXPECT_FALSE(s.robots[0].moving_obstacle);
  EXPECT_TRUE(s.robots[0].robot.disabled_pairs.empty());
  EXPECT_TRUE(s.obstacles.empty());
}

TEST(SceneArgument, BareUrdfWithSrdfAndUppercaseExtension) {
  testing::internal::CaptureStderr();
  const SceneDescription s =
      LoadSceneArgument(DataPath("urdf/arm3r.urdf"), DataPath("urdf/arm3r.srdf"));
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(s.robots.at(0).robot.disabled_pairs.size(), 2u);
  // Case-insensitive extension: a missing .URDF is reported as a missing file, not a bad form.
  ExpectThrowWith<InputError>([] { LoadSceneArgument(DataPath("urdf/NOPE.URDF")); },
                              {"NOPE.URDF", "scene file not found"});
}

TEST(SceneArgument, SceneFileAndErrors) {
  EXPECT_EQ(LoadSceneArgument(DataPath("scenes/one_arm.json")).name, "one_arm");
  ExpectThrowWith<InputError>([] { LoadSceneArgument(DataPath("scenes/missing.yml")); },
                              {"missing.yml", "scene file not found"});
  ExpectThrowWith<InputError>([] { LoadSceneArgument(DataPath("meshes/cube.obj")); },
                              {"cube.obj", "builtin:NAME", ".yaml", ".urdf"});
  ExpectThrowWith<InputError>(
      [] { LoadSceneArgument(DataPath("scenes/one_arm.json"), DataPath("urdf/arm3r.srdf")); },
      {"one_arm.json", "SRDF", ".urdf"});
  ExpectThrowWith<InputError>([] { LoadSceneArgument("builtin:x", DataPath("urdf/arm3r.srdf")); },
                              {"builtin:x"});
}

TEST(SceneArgument, BuiltinUnknownNameThrows) {
  // MakeBuiltinScene lists the known names; any InputError naming the scene will do here.
  ExpectThrowWith<InputError>([] { LoadSceneArgument("builtin:no_such_builtin_scene"); },
                              {"no_such_builtin_scene"});
}

}  // namespace
}  // namespace adcc
