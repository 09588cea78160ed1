#include "adcc/scene/urdf_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/geometry/shapes.h"
#include "test_util.h"

namespace adcc {
namespace {

using test::DataPath;
using test::ExpectThrowWith;

const LinkDescription& Link(const RobotDescription& r, const std::string& name) {
  for (const LinkDescription& l : r.links)
    if (l.name == name) return l;
  ADD_FAILURE() << "no link " << name;
  static const LinkDescription kNone;
  return kNone;
}

const JointDescription& Joint(const RobotDescription& r, const std::string& name) {
  for (const JointDescription& j : r.joints)
    if (j.name == name) return j;
  ADD_FAILURE() << "no joint " << name;
  static const JointDescription kNone;
  return kNone;
}

TEST(UrdfLoader, PlanarArmValues) {
  const std::string path = DataPath("urdf/arm3r.urdf");
  const RobotDescription r = LoadUrdfFile(path);
  EXPECT_EQ(r.name, "arm3r");
  EXPECT_EQ(r.source, path);
  EXPECT_EQ(r.root_link, "base_link");
  ASSERT_EQ(r.links.size(), 5u);
  EXPECT_EQ(r.links[0].name, "base_link");
  EXPECT_EQ(r.links[4].name, "tool");
  EXPECT_TRUE(r.links[4].collision.empty());  // a link without collision is still listed
  // File order, not urdfdom's alphabetical map order.
  ASSERT_EQ(r.joints.size(), 4u);
  EXPECT_EQ(r.joints[0].name, "shoulder");
  EXPECT_EQ(r.joints[1].name, "elbow");
  EXPECT_EQ(r.joints[2].name, "wrist");
  EXPECT_EQ(r.joints[3].name, "tool_joint");

  const JointDescription& elbow = r.joints[1];
  EXPECT_EQ(elbow.type, JointType::kRevolute);
  EXPECT_EQ(elbow.parent_link, "link_1");
  EXPECT_EQ(elbow.child_link, "link_2");
  EXPECT_TRUE(elbow.X_PJ.isApprox(PoseFromXyzRpy(Vec3(1, 0, 0), Vec3(0, 0, 0.5)), 1e-12));
  EXPECT_TRUE(elbow.axis.isApprox(Vec3::UnitZ()));
  EXPECT_DOUBLE_EQ(elbow.lower, -2.5);
  EXPECT_DOUBLE_EQ(elbow.upper, 2.5);
  EXPECT_FALSE(elbow.mimic.has_value());
  EXPECT_TRUE(r.joints[2].axis.isApprox(-Vec3::UnitZ()));
  EXPECT_EQ(r.joints[3].type, JointType::kFixed);
  EXPECT_TRUE(r.joints[3].X_PJ.translation().isApprox(Vec3(0.5, 0, 0)));

  // Box collision with its origin applied: link_1's box spans x in [0, 1].
  const TriangleMesh& c1 = Link(r, "link_1").collision;
  EXPECT_EQ(c1.num_triangles(), 12u);
  auto [lo, hi] = c1.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(0, -0.05, -0.05)));
  EXPECT_TRUE(hi.isApprox(Vec3(1, 0.05, 0.05)));
  // link_3's box (0.1 x 0.5 x 0.1) is turned 90 degrees about z: it spans x in [0, 0.5].
  std::tie(lo, hi) = Link(r, "link_3").collision.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(0, -0.05, -0.05), 1e-9)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Vec3(0.5, 0.05, 0.05), 1e-9)) << hi.transpose();
}

TEST(UrdfLoader, PrismaticAndMimic) {
  const RobotDescription r = LoadUrdfFile(DataPath("urdf/prismatic_mimic.urdf"));
  EXPECT_EQ(r.name, "gripper_slider");
  EXPECT_EQ(r.root_link, "rail");
  const JointDescription& slide = Joint(r, "slide");
  EXPECT_EQ(slide.type, JointType::kPrismatic);
  EXPECT_TRUE(slide.axis.isApprox(Vec3::UnitX()));  // "2 0 0" normalized
  EXPECT_DOUBLE_EQ(slide.lower, -0.9);
  EXPECT_DOUBLE_EQ(slide.upper, 0.9);
  EXPECT_FALSE(Joint(r, "finger_left_joint").mimic.has_value());
  const JointDescription& right = Joint(r, "finger_right_joint");
  ASSERT_TRUE(right.mimic.has_value());
  EXPECT_EQ(right.mimic->joint, "finger_left_joint");
  EXPECT_DOUBLE_EQ(right.mimic->multiplier, -1.5);
  EXPECT_DOUBLE_EQ(right.mimic->offset, 0.01);
}

TEST(UrdfLoader, ContinuousJointAndMergedCollisions) {
  // The URDF sits in pkgs/adcc_test_pkg/urdf/: its package:// mesh resolves by walking up.
  const RobotDescription r = LoadUrdfFile(DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf"));
  const JointDescription& spin = Joint(r, "spin");
  EXPECT_EQ(spin.type, JointType::kContinuous);
  EXPECT_DOUBLE_EQ(spin.lower, -M_PI);
  EXPECT_DOUBLE_EQ(spin.upper, M_PI);
  EXPECT_TRUE(spin.axis.isApprox(Vec3(0, 0.6, 0.8)));
  EXPECT_TRUE(Link(r, "no_geometry").collision.empty());
  EXPECT_TRUE(Link(r, "base").collision.empty());

  const TriangleMesh& wheel = Link(r, "wheel").collision;
  const size_t expected = MakeCylinder(0.3, 0.1).num_triangles() + MakeSphere(0.1).num_triangles() +
                          12 + 12 /* cube.obj */ + 2 /* square.stl */;
  EXPECT_EQ(wheel.num_triangles(), expected);
  // Each element kept its origin: the scaled cube spans y in [4, 6], the square sits at
  // z = -3, the box at x in [1.95, 2.05], the hub (turned about x) spans y in [-0.05, 0.05].
  const auto [lo, hi] = wheel.Bounds();
  EXPECT_NEAR(hi.y(), 6.0, 1e-9);
  EXPECT_NEAR(lo.z(), -3.0, 1e-9);
  EXPECT_NEAR(hi.x(), 2.05, 1e-9);
  size_t in_hub = 0;
  for (const Vec3& p : wheel.vertices)
    if (std::abs(p.y()) <= 0.05 + 1e-12 && std::abs(p.z()) < 0.4 && std::abs(p.x()) < 0.4) ++in_hub;
  EXPECT_GE(in_hub, 2u * kCircleSegments);
}

TEST(UrdfLoader, PackageUriNeedsSearchPathOutsideThePackage) {
  const std::string path = DataPath("urdf/package_ref.urdf");
  ExpectThrowWith<MeshError>([&] { LoadUrdfFile(path); },
                             {path, "link 'body' collision 0",
                              "package://adcc_test_pkg/meshes/cube.obj", "not found", "searched"});
  const RobotDescription r = LoadUrdfFile(path, MeshSearchPath{{DataPath("pkgs")}});
  EXPECT_EQ(Link(r, "body").collision.num_triangles(), 12u);
  // A search path that is the package folder itself works too (P/rest).
  const RobotDescription r2 = LoadUrdfFile(path, MeshSearchPath{{DataPath("pkgs/adcc_test_pkg")}});
  EXPECT_EQ(Link(r2, "body").collision.num_triangles(), 12u);
}

TEST(UrdfLoader, StringWithFileUriAndBaseDir) {
  const std::string cube = std::filesystem::absolute(DataPath("meshes/cube.obj")).string();
  const std::string xml = R"(<robot name="s"><link name="l">
      <collision><geometry><mesh filename="file://)" +
                          cube + R"("/></geometry></collision>
      <collision><geometry><mesh filename="square.stl"/></geometry></collision>
    </link></robot>)";
  const RobotDescription r = LoadUrdfString(xml, "<string>", DataPath("meshes"));
  EXPECT_EQ(r.source, "<string>");
  EXPECT_EQ(r.root_link, "l");
  EXPECT_EQ(Link(r, "l").collision.num_triangles(), 14u);
}

struct BadUrdf {
  std::string file;
  bool mesh_error;  // MeshError rather than RobotModelError
  std::vector<std::string> parts;
};

void PrintTo(const BadUrdf& b, std::ostream* os) { *os << b.file; }

class UrdfLoaderBad : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(UrdfLoaderBad, ThrowsNamingFileAndElement) {
  const BadUrdf& bad = GetParam();
  const std::string path = DataPath("urdf/" + bad.file);
  std::vector<std::string> parts = bad.parts;
  parts.push_back(path);
  if (bad.mesh_error)
    ExpectThrowWith<MeshError>([&] { LoadUrdfFile(path); }, parts);
  else
    ExpectThrowWith<RobotModelError>([&] { LoadUrdfFile(path); }, parts);
}

INSTANTIATE_TEST_SUITE_P(
    UrdfFixtures, UrdfLoaderBad,
    ::testing::Values(
        BadUrdf{"bad_syntax.urdf", false, {"XML syntax error at line 3", "mismatched element"}},
        BadUrdf{
            "bad_planar.urdf",
            false,
            {"joint 'slider_plane'",
             "joint type planar is not supported (only revolute, continuous, prismatic, fixed)"}},
        BadUrdf{"bad_floating.urdf",
                false,
                {"joint 'free_body'", "joint type floating is not supported"}},
        BadUrdf{"bad_zero_axis.urdf", false, {"joint 'twist'", "axis", "(0 0 0)"}},
        BadUrdf{
            "bad_limits.urdf", false, {"joint 'bent'", "lower <= upper", "lower=1", "upper=-1"}},
        BadUrdf{"bad_unknown_link.urdf", false, {"urdfdom rejected the robot", "nowhere"}},
        BadUrdf{"bad_mimic_unknown.urdf", false, {"joint 'copy'", "mimic", "'ghost'"}},
        BadUrdf{"bad_missing_mesh.urdf",
                true,
                {"link 'link_3' collision 1", "mesh 'package://x/y.stl' not found (searched: "}},
        BadUrdf{"bad_empty_mesh.urdf", true, {"link 'hollow' collision 0", "no_triangles.obj"}},
        BadUrdf{"bad_mesh_no_file_name.urdf", true, {"link 'body' collision 0", "cube.obj/"}}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

TEST(UrdfLoader, MissingFileThrows) {
  ExpectThrowWith<RobotModelError>([] { LoadUrdfFile(DataPath("urdf/nope.urdf")); },
                                   {"nope.urdf", "not found"});
}

// A chain of tens of thousands of links would overflow the stack of the loading thread (urdfdom
// frees its tree by recursion; in adccd that thread loads uploads): refused from the XML, first.
TEST(UrdfLoader, TreesPastTheLimitsAreRefusedBeforeUrdfdom) {
  auto chain = [](size_t joints, bool branch) {
    std::string xml = "<robot name='long'><link name='l0'/>";
    for (size_t i = 1; i <= joints; ++i) {
      const std::string parent = branch ? "l0" : "l" + std::to_string(i - 1);
      xml += "<link name='l" + std::to_string(i) + "'/><joint name='j" + std::to_string(i) +
             "' type='revolute'><parent link='" + parent + "'/><child link='l" + std::to_string(i) +
             "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
    }
    return xml + "</robot>";
  };
  EXPECT_EQ(LoadUrdfString(chain(1024, false), "<chain>", ".").links.size(), 1025u);
  ExpectThrowWith<RobotModelError>([&] { LoadUrdfString(chain(1025, false), "<chain>", "."); },
                                   {"<chain>", "link 'l1025'", "more than 1024 joints above it"});
  ExpectThrowWith<RobotModelError>([&] { LoadUrdfString(chain(4096, true), "<star>", "."); },
                                   {"<star>", "4097 links; at most 4096"});
  ExpectThrowWith<RobotModelError>([&] { LoadUrdfString(chain(30000, false), "<deep>", "."); }, {"<deep>"});
}

TEST(UrdfLoader, StringNotARobot) {
  ExpectThrowWith<RobotModelError>([] { LoadUrdfString("<model/>", "<string>", "."); },
                                   {"<string>", "expected root element <robot>, got <model>"});
}

TEST(UrdfSrdf, AddsPairsSkipsUnknownAndDuplicates) {
  RobotDescription r = LoadUrdfFile(DataPath("urdf/arm3r.urdf"));
  const std::string srdf = DataPath("urdf/arm3r.srdf");
  test::RecordingLogger logger;
  LoadOptions options;
  options.logger = &logger;
  testing::internal::CaptureStderr();
  ApplySrdfFile(srdf, r, options);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(r.disabled_pairs.size(), 2u);
  EXPECT_EQ(r.disabled_pairs[0], std::make_pair(std::string("base_link"), std::string("link_1")));
  EXPECT_EQ(r.disabled_pairs[1], std::make_pair(std::string("link_1"), std::string("link_3")));
  EXPECT_EQ(err, "");  // the library never prints: the warning goes to the caller's logger
  EXPECT_EQ(logger.lines(),
            std::vector<std::string>{"warn: " + srdf +
                                     ": skipped 1 disable_collisions naming unknown links 'gripper_finger'"});
  // Without a logger: silent.
  RobotDescription r2 = LoadUrdfFile(DataPath("urdf/arm3r.urdf"));
  testing::internal::CaptureStderr();
  ApplySrdfFile(srdf, r2);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(r2.disabled_pairs, r.disabled_pairs);
}

TEST(UrdfSrdf, MalformedAndMissingThrow) {
  RobotDescription r = LoadUrdfFile(DataPath("urdf/arm3r.urdf"));
  ExpectThrowWith<RobotModelError>([&] { ApplySrdfFile(DataPath("urdf/bad_syntax.srdf"), r); },
                                   {"bad_syntax.srdf", "XML syntax error at line"});
  ExpectThrowWith<RobotModelError>([&] { ApplySrdfFile(DataPath("urdf/nope.srdf"), r); },
                                   {"nope.srdf", "not found"});
}

// ---- text from files is valid UTF-8 ----

TEST(UrdfUtf8, Latin1NamesBecomeValidUtf8) {
  const std::string fffd = "\xEF\xBF\xBD";
  const RobotDescription r = LoadUrdfFile(DataPath("urdf/latin1_names.urdf"));
  EXPECT_EQ(r.name, "robot_" + fffd);
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_EQ(r.links[1].name, "bras_" + fffd);
  ASSERT_EQ(r.joints.size(), 1u);
  EXPECT_EQ(r.joints[0].name, fffd + "paule");
  EXPECT_EQ(r.joints[0].child_link, r.links[1].name);  // still matches its link
  for (const LinkDescription& l : r.links) EXPECT_TRUE(IsValidUtf8(l.name));
}

TEST(UrdfUtf8, ErrorsQuotingLatin1AreValidUtf8) {
  try {
    LoadUrdfFile(DataPath("urdf/bad_latin1_mesh.urdf"));
    FAIL() << "no throw";
  } catch (const MeshError& e) {
    EXPECT_TRUE(IsValidUtf8(e.what())) << e.what();
    EXPECT_TRUE(IsValidUtf8(e.element()));
    EXPECT_NE(std::string(e.what()).find("mod\xEF\xBF\xBDle.stl"), std::string::npos) << e.what();
  }
}

TEST(UrdfErrors, HugeLimitsPrintShort) {
  const std::string xml =
      "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='revolute'><parent link='a'/>"
      "<child link='b'/><axis xyz='0 0 1'/><limit lower='1e308' upper='-1e308' effort='1' "
      "velocity='1'/></joint></robot>";
  ExpectThrowWith<RobotModelError>([&] { LoadUrdfString(xml, "<string>", "."); }, {"lower=1e+308 upper=-1e+308"});
}

// ---- shared models (models/README.md) ----

struct SharedExpectation {
  int active_dof, mimic, links;
  size_t triangles;
};

const std::map<std::string, SharedExpectation>& SharedTable() {
  // README's counts are mesh triangles only; the primitives are added here at adcc's
  // tessellation: franka_fer's fingers are 8 boxes; fetch's "2 box primitives" (README,
  // SOURCE.txt) are in fact 2 <sphere>s in robot.urdf (torso_lift_link_collision_2, head_pan_link).
  static const size_t kSphere = MakeSphere(1.0).num_triangles();
  static const std::map<std::string, SharedExpectation> kTable = {
      {"abb_irb2400", {6, 0, 9, 1918}},
      {"abb_irb2400_12_155", {6, 2, 11, 1602}},
      {"franka_fer_arm", {7, 0, 10, 2100}},
      {"franka_fer", {8, 1, 14, 2300 + 8 * 12}},
      {"ur5", {6, 0, 11, 5328}},
      {"ur10", {6, 0, 11, 5862}},
      {"kuka_iiwa14", {7, 0, 10, 46070}},
      {"fetch", {8, 0, 17, 1802 + 2 * kSphere}},
  };
  return kTable;
}

class UrdfSharedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(UrdfSharedModel, MatchesReadme) {
  ADCC_REQUIRE_SHARED_MODEL(dir, GetParam());
  const RobotDescription r = LoadUrdfFile(dir + "/robot.urdf");
  const SharedExpectation& want = SharedTable().at(GetParam());
  int active = 0, mimic = 0;
  for (const JointDescription& j : r.joints) {
    if (j.type == JointType::kFixed) continue;
    (j.mimic ? mimic : active)++;
  }
  size_t triangles = 0;
  for (const LinkDescription& l : r.links) triangles += l.collision.num_triangles();
  EXPECT_EQ(active, want.active_dof);
  EXPECT_EQ(mimic, want.mimic);
  EXPECT_EQ(static_cast<int>(r.links.size()), want.links);
  EXPECT_EQ(triangles, want.triangles);
  EXPECT_FALSE(r.root_link.empty());
  for (const JointDescription& j : r.joints) {
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.name;
    EXPECT_LE(j.lower, j.upper) << j.name;
  }
}

INSTANTIATE_TEST_SUITE_P(UrdfModels, UrdfSharedModel,
                         ::testing::Values("abb_irb2400", "abb_irb2400_12_155", "franka_fer_arm",
                                           "franka_fer", "ur5", "ur10", "kuka_iiwa14", "fetch"),
                         [](const auto& info) { return info.param; });

TEST(UrdfSharedModels, EveryRobotUrdfLoadsAndIsInTheTable) {
  const std::string root = test::SharedModel("");
  if (root.empty()) GTEST_SKIP() << "../shared/models is absent";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root)) {
    const std::filesystem::path urdf = entry.path() / "robot.urdf";
    if (!std::filesystem::exists(urdf)) continue;
    EXPECT_NO_THROW(LoadUrdfFile(urdf.string())) << urdf;
    EXPECT_TRUE(SharedTable().count(entry.path().filename().string()))
        << "not in the table: " << urdf;
    ++loaded;
  }
  EXPECT_GE(loaded, 8);
}

TEST(UrdfSharedModels, AbbSrdfApplies) {
  ADCC_REQUIRE_SHARED_MODEL(dir, "abb_irb2400");
  RobotDescription r = LoadUrdfFile(dir + "/robot.urdf");
  testing::internal::CaptureStderr();
  ApplySrdfFile(dir + "/robot.srdf", r);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(r.disabled_pairs.empty());
  EXPECT_EQ(err, "");
}

TEST(UrdfSharedModels, FetchSrdfWarnsButApplies) {
  ADCC_REQUIRE_SHARED_MODEL(dir, "fetch");
  RobotDescription r = LoadUrdfFile(dir + "/robot.urdf");
  test::RecordingLogger logger;
  LoadOptions options;
  options.logger = &logger;
  testing::internal::CaptureStderr();
  EXPECT_NO_THROW(ApplySrdfFile(dir + "/robot.srdf", r, options));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(r.disabled_pairs.empty());
  const std::vector<std::string> lines = logger.lines();
  ASSERT_EQ(lines.size(), 1u);  // one message, however many pairs
  EXPECT_NE(lines[0].find("disable_collisions naming unknown links"), std::string::npos);
  for (const auto& [a, b] : r.disabled_pairs) {
    EXPECT_NO_FATAL_FAILURE(Link(r, a));
    EXPECT_NO_FATAL_FAILURE(Link(r, b));
  }
}

}  // namespace
}  // namespace adcc
