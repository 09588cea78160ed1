// MoveIt's planning scenes and requests (moveit_planning_scene.h, moveit_request.h): read as
// written, groups from the SRDF, joints outside the group fixed, attached objects on their link,
// the allowed collision matrix, and an error naming the file and field for everything adcc
// cannot honour. The MotionBenchMaker set (../shared/datasets/mbm) loads whole when present.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_digest.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/scene/scene_file.h"
#include "adcc/scene/urdf_loader.h"
#include "test_util.h"

namespace adcc {
namespace {

namespace fs = std::filesystem;

MoveItRobot Arm() { return LoadMoveItRobot(test::DataPath("urdf/arm3r.urdf"), test::DataPath("moveit/arm3r.srdf")); }

// A file in a fresh folder of its own; the folder goes with the test binary's temp files.
std::string WriteFile(const std::string& name, const std::string& text) {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("adcc_moveit_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The error a planning scene text gives: what() must name `field` and say `says`.
void ExpectSceneError(const std::string& text, const std::string& field, const std::string& says) {
  const std::string path = WriteFile("bad_scene.yaml", text);
  try {
    const MoveItPlanningScene s = LoadMoveItPlanningScene(path);
    MakeMoveItScene(Arm(), "upper", s);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << "field " << field << " in: " << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << "'" << says << "' in: " << e.what();
  }
}

void ExpectRequestError(const std::string& text, const std::string& field, const std::string& says) {
  const std::string path = WriteFile("bad_request.yaml", text);
  try {
    LoadMoveItRequest(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << "field " << field << " in: " << e.what();
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << "'" << says << "' in: " << e.what();
  }
}

TEST(SrdfGroups, ChainsJointsLinksAndSubgroupsInUrdfOrder) {
  const MoveItRobot r = Arm();
  ASSERT_EQ(r.groups.size(), 3u);
  EXPECT_EQ(FindPlanningGroup(r.groups, "arm", "t").joints, (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  EXPECT_EQ(FindPlanningGroup(r.groups, "upper", "t").joints, (std::vector<std::string>{"shoulder", "elbow"}));
  EXPECT_EQ(FindPlanningGroup(r.groups, "upper_and_wrist", "t").joints,
            (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  try {
    FindPlanningGroup(r.groups, "legs", "req.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arm, upper, upper_and_wrist"), std::string::npos) << e.what();
  }
}

TEST(SrdfGroups, UnknownNamesAndCyclesAreErrorsNamingTheGroup) {
  const RobotDescription robot = LoadUrdfFile(test::DataPath("urdf/arm3r.urdf"));
  auto error = [&](const std::string& body) {
    const std::string p = WriteFile("g.srdf", "<robot name='arm3r'>" + body + "</robot>");
    try {
      LoadSrdfGroups(p, robot);
    } catch (const RobotModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("<group name='a'><joint name='knee'/></group>").find("no joint 'knee'"), std::string::npos);
  EXPECT_NE(error("<group name='a'><chain base_link='link_3' tip_link='link_1'/></group>").find("not an ancestor"),
            std::string::npos);
  EXPECT_NE(error("<group name='a'><group name='b'/></group><group name='b'><group name='a'/></group>").find("cycle"),
            std::string::npos);
  EXPECT_NE(error("<group name='a'><joint name='shoulder'/></group><group name='a'/>").find("defined twice"),
            std::string::npos);
}

TEST(MoveItScene, TheGroupIsTheConfigurationAndTheOtherJointsStayWhereTheStateHasThem) {
  const MoveItRobot robot = Arm();
  const MoveItPlanningScene ps = LoadMoveItPlanningScene(test::DataPath("moveit/scene.yaml"));
  const MoveItRequest req = LoadMoveItRequest(test::DataPath("moveit/request.yaml"));
  EXPECT_EQ(req.group_name, "upper");
  EXPECT_EQ(req.planner_id, "RRTConnect");
  EXPECT_DOUBLE_EQ(req.allowed_planning_time, 5.0);
  ASSERT_EQ(ps.world.size(), 4u);
  const auto scene = std::make_shared<const CompiledScene>(
      CompileScene(MakeMoveItScene(robot, req.group_name, ps, &req.start_state, req.source)));
  ASSERT_EQ(scene->dof(), 2u);
  EXPECT_EQ(scene->dof_name(0), "shoulder");
  EXPECT_EQ(scene->dof_name(1), "elbow");
  const Config start = MoveItStart(*scene, robot, ps, req);
  EXPECT_DOUBLE_EQ(start[0], -1.2);
  EXPECT_DOUBLE_EQ(start[1], 0.3);
  const Config goal = MoveItConfig(*scene, req.goal, req.source, "goal_constraints[0].joint_constraints");
  EXPECT_DOUBLE_EQ(goal[0], 1.2);
  EXPECT_DOUBLE_EQ(goal[1], -0.3);

  // The wrist is fixed at the request's start_state value (0.25), not the scene's (0.5): link_3
  // sits where the full arm puts it with the wrist there.
  SceneDescription full;
  RobotInstance inst;
  inst.robot = robot.robot;
  full.robots.push_back(inst);
  const CompiledScene arm = CompileScene(full);
  Config q3(3);
  q3 << 0.4, -0.7, 0.25;
  Config q2(2);
  q2 << 0.4, -0.7;
  std::vector<Pose> poses3, poses2;
  ForwardKinematics(arm, q3.data(), poses3);
  ForwardKinematics(*scene, q2.data(), poses2);
  const int f3 = arm.objects()[arm.find_object("link_3")].frame;
  const int f2 = scene->objects()[scene->find_object("link_3")].frame;
  EXPECT_TRUE(poses3[f3].isApprox(poses2[f2], 1e-12));
}

TEST(MoveItScene, AnAttachedObjectMovesWithItsLinkAndMayTouchItsTouchLinks) {
  const MoveItRobot robot = Arm();
  const MoveItPlanningScene ps = LoadMoveItPlanningScene(test::DataPath("moveit/scene.yaml"));
  const CompiledScene scene = CompileScene(MakeMoveItScene(robot, "arm", ps));
  const int box = scene.find_object("tool_box");
  ASSERT_GE(box, 0);
  // tool_box is a link of its own on link_3's frame chain: its pose follows the wrist.
  Config a(3), b(3);
  a << 0, 0, 0;
  b << 0, 0, 1;
  std::vector<Pose> pa, pb;
  ForwardKinematics(scene, a.data(), pa);
  ForwardKinematics(scene, b.data(), pb);
  const int frame = scene.objects()[box].frame;
  EXPECT_FALSE(pa[frame].isApprox(pb[frame], 1e-6));
  // No candidate pair of tool_box with its touch link (link_2) or its own link (adjacent).
  for (const auto& p : scene.pairs()) {
    const std::string x(scene.object_name(p.a)), y(scene.object_name(p.b));
    const bool with_box = x == "tool_box" || y == "tool_box";
    EXPECT_FALSE(with_box && (x == "link_2" || y == "link_2")) << x << " - " << y;
    EXPECT_FALSE(with_box && (x == "link_3" || y == "link_3")) << x << " - " << y;
  }
}

TEST(MoveItScene, TheAllowedCollisionMatrixRemovesPairsAndCanCheckAnSrdfPair) {
  const MoveItRobot robot = Arm();
  MoveItPlanningScene ps = LoadMoveItPlanningScene(test::DataPath("moveit/scene.yaml"));
  const CompiledScene scene = CompileScene(MakeMoveItScene(robot, "arm", ps));
  auto has_pair = [](const CompiledScene& s, const std::string& a, const std::string& b) {
    for (const auto& p : s.pairs()) {
      const std::string x(s.object_name(p.a)), y(s.object_name(p.b));
      if ((x == a && y == b) || (x == b && y == a)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has_pair(scene, "link_1", "pillar"));  // allowed in the matrix
  EXPECT_TRUE(has_pair(scene, "link_2", "pillar"));
  // base_link - link_2 is disabled by the SRDF; the matrix saying "false" checks it again.
  CompileOptions no_pruning;
  no_pruning.prune_pairs = false;
  no_pruning.cull_by_swept_spheres = false;
  EXPECT_FALSE(has_pair(CompileScene(MakeMoveItScene(robot, "arm", ps), no_pruning), "base_link", "link_2"));
  ps.allowed_pairs.emplace_back("base_link", "link_2", false);
  const CompiledScene checked = CompileScene(MakeMoveItScene(robot, "arm", ps), no_pruning);
  EXPECT_TRUE(has_pair(checked, "base_link", "link_2"));
}

// MoveIt's matrices name every link, those without collision geometry too (arm3r's "tool"), and
// the planning frame: such entries can change nothing and are skipped, not an error.
TEST(MoveItScene, MatrixEntriesForLinksWithoutGeometryAreSkipped) {
  const MoveItRobot robot = Arm();
  MoveItPlanningScene ps = LoadMoveItPlanningScene(test::DataPath("moveit/scene.yaml"));
  ps.allowed_pairs.emplace_back("tool", "pillar", true);
  ps.allowed_pairs.emplace_back("tool", "link_1", false);
  ps.allowed_default.emplace_back("tool", true);
  test::RecordingLogger log;
  LoadOptions o;
  o.logger = &log;
  EXPECT_NO_THROW(CompileScene(MakeMoveItScene(robot, "arm", ps, nullptr, "", o)));
  EXPECT_TRUE(log.lines().empty()) << log.lines().front();
  ps.allowed_pairs.emplace_back("no_such_thing", "pillar", true);
  EXPECT_NO_THROW(CompileScene(MakeMoveItScene(robot, "arm", ps, nullptr, "", o)));
  ASSERT_EQ(log.lines().size(), 1u);
  EXPECT_NE(log.lines()[0].find("1 allowed_collision_matrix entries"), std::string::npos) << log.lines()[0];
}

TEST(MoveItScene, PrimitivesAreExactAndPosedAsWritten) {
  const MoveItPlanningScene ps = LoadMoveItPlanningScene(test::DataPath("moveit/scene.yaml"));
  const auto obstacles = MoveItWorldObstacles(ps, Arm().robot);
  ASSERT_EQ(obstacles.size(), 4u);
  // The cylinder and the sphere as exact solids (shape_msgs: cylinder [height, radius]).
  EXPECT_EQ(obstacles[0].name, "pillar");
  ASSERT_EQ(obstacles[0].shapes.size(), 1u);
  EXPECT_TRUE(obstacles[0].mesh.empty());
  EXPECT_EQ(obstacles[0].shapes[0].kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(obstacles[0].shapes[0].radius, 0.05);
  EXPECT_DOUBLE_EQ(obstacles[0].shapes[0].length, 1.0);
  EXPECT_TRUE(obstacles[0].shapes[0].X_OS.translation().isApprox(Vec3(0.5, 0.5, 0)));
  ASSERT_EQ(obstacles[1].shapes.size(), 1u);
  EXPECT_EQ(obstacles[1].shapes[0].kind, ShapeKind::kSphere);
  // A cone and a box in one object, rotated 90 degrees about z: the cone tessellated, the box
  // exact, whose centre lands at (0, -1.5 + 0.3, 0) in the world. Compiled, the object is
  // triangles (its box tessellated with the cone: one object holds one kind).
  const ObstacleDescription& cb = obstacles[2];
  ASSERT_EQ(cb.shapes.size(), 1u);
  EXPECT_FALSE(cb.mesh.empty());
  EXPECT_TRUE((cb.X_WO * cb.shapes[0].X_OS).translation().isApprox(Vec3(0, -1.2, 0), 1e-6));
  TriangleMesh world = cb.mesh;
  world.Append(TessellateShape(cb.shapes[0]));
  world.Transform(cb.X_WO);
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& v : world.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_NEAR(hi.y(), -1.5 + 0.35, 1e-6);
  EXPECT_EQ(obstacles[3].mesh.num_triangles(), 4u);  // the mesh, as written
  EXPECT_TRUE(obstacles[3].shapes.empty());

  // Compiled: pillar and ball are objects of shapes, cone_and_box and wedge of triangles.
  const CompiledScene s = CompileScene(MakeMoveItScene(Arm(), "arm", ps, nullptr, ""));
  auto object = [&](const char* name) { return s.objects()[s.find_object(name)]; };
  EXPECT_EQ(object("pillar").shape_count, 1u);
  EXPECT_EQ(object("ball").shape_count, 1u);
  EXPECT_EQ(object("cone_and_box").shape_count, 0u);
  EXPECT_GT(object("cone_and_box").triangle_count, 12u);

  // Asked to, the loader tessellates every primitive (circumscribed), as adcc did before.
  const auto tessellated = MoveItWorldObstacles(ps, Arm().robot, /*exact_primitives=*/false);
  for (const ObstacleDescription& o : tessellated) {
    EXPECT_TRUE(o.shapes.empty()) << o.name;
    EXPECT_FALSE(o.mesh.empty()) << o.name;
  }
  EXPECT_EQ(tessellated[0].mesh.num_triangles(), MakeCylinder(0.05, 1.0).num_triangles());
}

TEST(Shapes, TheConeContainsEveryPointOfTheTrueCone) {
  const double r = 0.3, h = 0.8;
  const TriangleMesh m = MakeCone(r, h, 8);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 2000; ++i) {
    // A point of the true cone (its boundary included): height z, radius <= r (1/2 - z/h).
    const double z = -0.5 * h + h * u(rng);
    const double edge = r * (0.5 - z / h);  // every tenth point on the cone's surface
    const double rr = i % 10 == 0 ? edge : edge * std::sqrt(u(rng)), a = 2 * M_PI * u(rng);
    const Vec3 p(rr * std::cos(a), rr * std::sin(a), z);
    for (const auto& t : m.triangles) {  // outward faces: the point is behind every one
      const Vec3 &A = m.vertices[t[0]], &B = m.vertices[t[1]], &C = m.vertices[t[2]];
      const Vec3 n = (B - A).cross(C - A);
      EXPECT_LE(n.dot(p - A), 1e-12) << "point " << p.transpose() << " outside a face";
    }
  }
}

TEST(MoveItFiles, EveryUnsupportedFieldIsAnErrorNamingIt) {
  const std::string head = "robot_state:\n  joint_state: {name: [shoulder], position: [0]}\n";
  ExpectSceneError(head + "world:\n  octomap:\n    octomap: {binary: true, id: OcTree, resolution: 0.1, data: [1, 2]}\n",
                   "world.octomap", "octomaps are not supported");
  ExpectSceneError(head + "world:\n  collision_objects:\n    - id: floor\n      planes: [{coef: [0, 0, 1, 0]}]\n"
                          "      plane_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n",
                   "world.collision_objects[0].planes", "planes are not supported");
  ExpectSceneError(head + "link_padding: [{link_name: link_1, padding: 0.02}]\n", "link_padding[0]",
                   "padding is not supported");
  ExpectSceneError(head + "is_diff: true\n", "is_diff", "diff scene");
  ExpectSceneError(head + "world:\n  collision_objects:\n    - id: cup\n      header: {frame_id: link_2}\n"
                          "      primitives: [{type: box, dimensions: [1, 1, 1]}]\n"
                          "      primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n",
                   "world.collision_objects[0].header.frame_id", "relative to robot link 'link_2'");
  ExpectSceneError(head + "octomap_of_mine: 1\n", "octomap_of_mine", "unknown key");
  ExpectRequestError("group_name: upper\ngoal_constraints:\n  - position_constraints: [{link_name: tool}]\n",
                     "goal_constraints[0].position_constraints", "not supported");
  ExpectRequestError("group_name: upper\ngoal_constraints:\n  - orientation_constraints: [{link_name: tool}]\n",
                     "goal_constraints[0].orientation_constraints", "not supported");
  ExpectRequestError("group_name: upper\npath_constraints:\n  joint_constraints: [{joint_name: elbow, position: 0}]\n"
                     "goal_constraints:\n  - joint_constraints: [{joint_name: elbow, position: 0}]\n",
                     "path_constraints.joint_constraints", "path constraints are not supported");
  ExpectRequestError("group_name: upper\ngoal_constraints:\n  - joint_constraints: [{joint_name: elbow, position: 0}]\n"
                     "  - joint_constraints: [{joint_name: elbow, position: 1}]\n",
                     "goal_constraints", "expected one goal");
}

TEST(MoveItFiles, MalformedInputIsAnErrorNamingTheField) {
  const std::string head = "robot_state:\n  joint_state: {name: [shoulder], position: [0]}\n";
  auto object = [&](const std::string& prim, const std::string& orientation) {
    return head + "world:\n  collision_objects:\n    - id: thing\n      primitives: [" + prim +
           "]\n      primitive_poses: [{position: [0, 0, 0], orientation: " + orientation + "}]\n";
  };
  ExpectSceneError(object("{type: box, dimensions: [1, 1, 1]}", "[0, 0, 0, 0]"),
                   "world.collision_objects[0].primitive_poses[0].orientation", "quaternion of length 0");
  ExpectSceneError(object("{type: box, dimensions: [1, 1, 1]}", "[0, 0, 0, 3]"),
                   "world.collision_objects[0].primitive_poses[0].orientation", "not a rotation");
  ExpectSceneError(object("{type: torus, dimensions: [1, 1]}", "[0, 0, 0, 1]"),
                   "world.collision_objects[0].primitives[0].type", "unknown primitive type 'torus'");
  ExpectSceneError(object("{type: cylinder, dimensions: [1]}", "[0, 0, 0, 1]"),
                   "world.collision_objects[0].primitives[0].dimensions", "[height, radius]");
  ExpectSceneError(object("{type: sphere, dimensions: [-1]}", "[0, 0, 0, 1]"),
                   "world.collision_objects[0].primitives[0].dimensions[0]", "positive");
  ExpectSceneError("robot_state:\n  joint_state: {name: [shoulder, knee], position: [0, 1]}\n",
                   "robot_state.joint_state.name[1]", "the URDF has no joint 'knee'");
  ExpectSceneError("robot_state:\n  joint_state: {name: [shoulder, elbow], position: [0]}\n",
                   "robot_state.joint_state.position", "1 positions for 2 joint names");
  ExpectSceneError("robot_state:\n  joint_state: {name: [wrist], position: [2.5]}\n", "joint 'wrist'",
                   "outside its limits");
  ExpectSceneError(head + "world:\n  collision_objects:\n    - id: m\n      meshes: [{vertices: [[0,0,0],[1,0,0],[0,1,0]], "
                          "triangles: [[0, 1, 3]]}]\n      mesh_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n",
                   "world.collision_objects[0].meshes[0].triangles[0][2]", "not one of the 3 vertices");
  ExpectSceneError(head + "world:\n  collision_objects:\n    - id: a\n      primitives: [{type: box, dimensions: [1, 1, 1]}]\n"
                          "      primitive_poses: []\n",
                   "world.collision_objects[0].primitive_poses", "0 poses for 1 primitives");
  ExpectSceneError("world: [1, 2\n", "", "YAML syntax error");
}

TEST(MoveItFiles, AdccSceneFilesNameAMoveItProblemAndTakeQuaternions) {
  const std::string data = test::DataPath("");
  const std::string path = WriteFile(
      "cell.yaml", "name: cell\nmoveit:\n  urdf: " + data + "urdf/arm3r.urdf\n  srdf: " + data +
                       "moveit/arm3r.srdf\n  planning_scene: " + data + "moveit/scene.yaml\n  request: " + data +
                       "moveit/request.yaml\nobstacles:\n  - name: extra\n    box: [0.1, 0.1, 0.1]\n"
                       "    pose: {xyz: [3, 3, 0], quaternion: [0, 0, 0.3826834, 0.9238795]}\n");
  const SceneDescription d = LoadSceneFile(path);
  ASSERT_EQ(d.robots.size(), 1u);
  EXPECT_EQ(d.obstacles.size(), 5u);
  EXPECT_EQ(d.name, "cell");
  EXPECT_TRUE(d.obstacles.back().X_WO.linear().isApprox(
      Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix(), 1e-6));
  const CompiledScene s = CompileScene(d);
  EXPECT_EQ(s.dof(), 2u);  // the request's group, upper
  const std::string both = WriteFile("both.yaml", "obstacles:\n  - name: x\n    box: [1, 1, 1]\n"
                                                  "    pose: {rpy: [0, 0, 1], quaternion: [0, 0, 0, 1]}\n");
  EXPECT_THROW(LoadSceneFile(both), SceneFileError);
}

// `world: false`: the robot part of the same problem (its state, its attached box, the robot's
// own matrix entries) without the world, which DescriptionDigest recognises as the robot part
// that SplitWorld takes from the whole problem, whatever the files' names.
TEST(MoveItFiles, WorldFalseKeepsTheRobotPartOnly) {
  const std::string data = test::DataPath("");
  const std::string files = "moveit:\n  urdf: " + data + "urdf/arm3r.urdf\n  srdf: " + data +
                            "moveit/arm3r.srdf\n  planning_scene: " + data + "moveit/scene.yaml\n  request: " + data +
                            "moveit/request.yaml\n";
  const SceneDescription whole = LoadSceneFile(WriteFile("whole.yaml", "name: whole\n" + files));
  const SceneDescription robot = LoadSceneFile(WriteFile("robot.yaml", "name: robot\n" + files + "  world: false\n"));
  ASSERT_FALSE(whole.obstacles.empty());
  EXPECT_TRUE(robot.obstacles.empty());
  ASSERT_EQ(robot.robots.size(), whole.robots.size());
  EXPECT_EQ(DescriptionDigest(robot), DescriptionDigest(SplitWorld(whole).first));
  EXPECT_NE(DescriptionDigest(robot), DescriptionDigest(whole));
  // The digest sees what checks see: one fixed joint moved, or one obstacle, is another scene.
  SceneDescription moved = whole;
  moved.obstacles[0].X_WO.translation().x() += 1e-9;
  EXPECT_NE(DescriptionDigest(moved), DescriptionDigest(whole));
  SceneDescription renamed = whole;
  renamed.name = "another name";
  renamed.source = "another file";
  EXPECT_EQ(DescriptionDigest(renamed), DescriptionDigest(whole));
  EXPECT_THROW(LoadSceneFile(WriteFile("bad.yaml", files + "  world: maybe\n")), SceneFileError);
}

// ../shared/datasets/mbm: every one of the 700 MotionBenchMaker Panda problems loads from its
// MoveIt files; one per scenario compiles, with a valid start and goal.
TEST(MotionBenchMaker, All700ProblemsLoadFromTheirMoveItFiles) {
  const fs::path mbm = fs::path(ADCC_SHARED_DIR) / "datasets" / "mbm" / "panda";
  if (!fs::exists(mbm / "problems.tar.bz2")) GTEST_SKIP() << "no MotionBenchMaker set at " << mbm;
  const fs::path dir = fs::temp_directory_path() / ("adcc_mbm_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_EQ(std::system(("tar xjf " + (mbm / "problems.tar.bz2").string() + " -C " + dir.string()).c_str()), 0);
  const MoveItRobot robot = LoadMoveItRobot((mbm / "panda.urdf").string(), (mbm / "panda.srdf").string());
  size_t loaded = 0;
  for (const auto& scenario : fs::directory_iterator(dir / "problems")) {
    bool compiled = false;
    for (int i = 1; i <= 100; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%04d.yaml", i);
      const std::string scene_file = (scenario.path() / ("scene" + std::string(name))).string();
      const std::string request_file = (scenario.path() / ("request" + std::string(name))).string();
      const MoveItPlanningScene ps = LoadMoveItPlanningScene(scene_file);
      const MoveItRequest req = LoadMoveItRequest(request_file);
      const SceneDescription d = MakeMoveItScene(robot, req.group_name, ps, &req.start_state, req.source);
      EXPECT_FALSE(d.obstacles.empty()) << scene_file;
      ++loaded;
      if (!compiled) {
        const CompiledScene s = CompileScene(d);
        EXPECT_EQ(s.dof(), 7u);
        const Config start = MoveItStart(s, robot, ps, req);
        const Config goal = MoveItConfig(s, req.goal, req.source, "goal_constraints[0].joint_constraints");
        EXPECT_EQ(start.size(), 7);
        EXPECT_EQ(goal.size(), 7);
        compiled = true;
      }
    }
  }
  EXPECT_EQ(loaded, 700u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace adcc
