// World updates (SceneUpload with robot_scene_id, adcc::Client::UploadWorld): a robot uploaded
// once and put into world after world by the daemon, with the verdicts of the same world
// compiled in process; a segment certified free and then reached by a moved obstacle is found
// colliding through the same daemon and cache; malformed worlds are refused naming the field;
// a client sending world after world leaves the daemon holding a bounded number of them.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include <fstream>
#include <unordered_set>

#include "adcc/geometry/shapes.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/server/scene_store.h"
#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

const std::string kUrdf = test::DataPath("urdf/arm3r.urdf");
const std::string kSrdf = test::DataPath("urdf/arm3r.srdf");

ObstacleDescription Box(const std::string& name, const Vec3& size, const Vec3& at, double yaw = 0) {
  Pose X = Pose::Identity();
  X.translation() = at;
  X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return {.name = name, .mesh = MakeBox(size), .X_WO = X};
}

/// Pillars around the planar arm, one of them turned (a pose with a rotation travels exactly):
/// a box of triangles, an exact cylinder and an exact box turned within its obstacle frame
/// (primitives travel as shapes, WorldObstacle::shapes).
WorldDescription Pillars(double shift = 0) {
  WorldDescription w;
  w.name = "pillars";
  ObstacleDescription b{.name = "pillar_b", .X_WO = Pose(Eigen::Translation3d(-1.0, 1.1 + shift, 0))};
  b.shapes = {PrimitiveShape::Cylinder(0.1, 1.0)};
  ObstacleDescription c{.name = "pillar_c", .X_WO = Pose(Eigen::Translation3d(0.3, -1.4, 0))};
  c.shapes = {PrimitiveShape::Box(Vec3(0.3, 0.2, 1), Pose(Eigen::AngleAxisd(-0.7, Vec3::UnitZ())))};
  w.obstacles = {Box("pillar_a", {0.2, 0.2, 1}, {1.2 + shift, 0.9, 0}, 0.4), b, c};
  return w;
}

std::shared_ptr<const CompiledScene> LocalRobot() {
  return std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(kUrdf, kSrdf)));
}

size_t SegmentsOf(const test::Daemon& d) { return server::SceneStore::ListSegments(d.prefix()).size(); }

/// The daemon's mappings of its segments (a dropped world still mapped is one too many).
size_t MappingsOf(const test::Daemon& d) {
  std::ifstream maps("/proc/" + std::to_string(d.pid()) + "/maps");
  size_t n = 0;
  for (std::string line; std::getline(maps, line);) n += line.find("/dev/shm/" + d.prefix()) != std::string::npos;
  return n;
}

TEST_F(ServiceTest, AWorldPutIntoAnUploadedRobotGivesTheVerdictsOfTheSameWorldCompiledHere) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  const RemoteScene robot = client.UploadScene(kUrdf, {.srdf = kSrdf});
  const auto local_robot = LocalRobot();
  ASSERT_EQ(robot.id, local_robot->id());

  const WorldDescription world = Pillars();
  const RemoteScene remote = client.UploadWorld(robot.id, world);
  const auto local = std::make_shared<const CompiledScene>(CompileWorld(*local_robot, world));
  EXPECT_EQ(remote.id, local->id()) << "the daemon made exactly the blob CompileWorld makes here";
  EXPECT_EQ(remote.name, "pillars");
  ASSERT_EQ(remote.object_names.size(), local->objects().size());
  EXPECT_TRUE(daemon->WaitForLog("world_compiled", 2s));

  CheckOptions o;
  o.use_cache = false;
  const auto segments = Segments(local, 24, 31);
  const CheckRequest request = SegmentRequest(segments, o, local->id());
  const auto r = client.Check(request);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  CheckerPool pool({.threads = 1});
  const auto expected = pool.Check(local, request);
  ExpectSameResults(r.paths, expected);
  size_t colliding = 0;
  for (const auto& p : expected) colliding += p.verdict == Verdict::kColliding;
  EXPECT_GT(colliding, 0u) << "the pillars are in reach: some segments must hit them";
  EXPECT_LT(colliding, segments.size());

  // The same world again is the same scene, compiled once.
  EXPECT_EQ(client.UploadWorld(robot.id, world).id, remote.id);
  EXPECT_TRUE(daemon->WaitForLog("world_known", 2s));
}

TEST_F(ServiceTest, ASegmentCertifiedFreeIsFoundCollidingOnceAWorldUpdateMovesAnObstacleIntoIt) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2"});
  Client client(daemon->client_options());
  const RemoteScene robot = client.UploadScene(kUrdf, {.srdf = kSrdf});
  const auto local_robot = LocalRobot();
  WorldDescription world = Pillars();
  const RemoteScene before = client.UploadWorld(robot.id, world);
  const auto local_before = std::make_shared<const CompiledScene>(CompileWorld(*local_robot, world));
  SegmentSamplerOptions so;
  so.seed = 8;
  so.kind = SegmentKind::kFree;
  const auto segments = SampleSegments(DynamicChecker(local_before), 1, so);
  ASSERT_EQ(segments.size(), 1u);
  CheckOptions o;
  o.use_cache = true;
  const auto first = client.Check(SegmentRequest(segments, o, before.id));
  ASSERT_EQ(first.error, ErrorCode::kOk) << first.message;
  ASSERT_EQ(first.paths[0].verdict, Verdict::kFree);
  const auto again = client.Check(SegmentRequest(segments, o, before.id));
  ASSERT_EQ(again.paths[0].verdict, Verdict::kFree);
  EXPECT_GT(again.stats.cache_hits, 0u) << "the second answer comes from the cache";

  // A small solid sphere (an exact shape) where a link vertex passes halfway along the segment.
  const auto& [q0, q1] = segments[0];
  const auto vertex = test::MovingLinkVertexAt(*local_before, 0.5 * (q0 + q1));
  ASSERT_TRUE(vertex.has_value());
  world.obstacles.push_back(
      {.name = "intruder", .X_WO = Pose(Eigen::Translation3d(*vertex)), .shapes = {PrimitiveShape::Sphere(0.025)}});
  const RemoteScene after = client.UploadWorld(robot.id, world);
  EXPECT_NE(after.id, before.id);
  const auto moved = client.Check(SegmentRequest(segments, o, after.id));
  ASSERT_EQ(moved.error, ErrorCode::kOk) << moved.message;
  EXPECT_EQ(moved.paths[0].verdict, Verdict::kColliding);
  ASSERT_TRUE(moved.paths[0].witness.has_value());
  const auto& names = after.object_names;
  EXPECT_TRUE(names[moved.paths[0].witness->a] == "intruder" || names[moved.paths[0].witness->b] == "intruder");
  // The old world is still held and still free.
  EXPECT_EQ(client.Check(SegmentRequest(segments, o, before.id)).paths[0].verdict, Verdict::kFree);
}

/// The error of a world update that must fail, with its message.
std::pair<ErrorCode, std::string> Refusal(Client& client, const SceneId& robot, const WorldDescription& world) {
  try {
    client.UploadWorld(robot, world);
  } catch (const ClientError& e) {
    return {e.code(), e.what()};
  }
  ADD_FAILURE() << "the world update was accepted";
  return {ErrorCode::kOk, ""};
}

TEST_F(ServiceTest, MalformedWorldsAreRefusedNamingTheFieldAndTheDaemonServesOn) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  const RemoteScene robot = client.UploadScene(kUrdf, {.srdf = kSrdf});
  auto expect = [&](const WorldDescription& w, ErrorCode code, const std::string& text) {
    const auto [got, message] = Refusal(client, robot.id, w);
    EXPECT_EQ(got, code) << message;
    EXPECT_NE(message.find(text), std::string::npos) << "'" << message << "' should name '" << text << "'";
  };
  {
    SceneId unknown;
    unknown.bytes.fill(7);
    const auto [got, message] = Refusal(client, unknown, Pillars());
    EXPECT_EQ(got, ErrorCode::kUnknownScene) << message;
    EXPECT_NE(message.find("upload the robot"), std::string::npos) << message;
  }
  WorldDescription w = Pillars();
  w.obstacles[0].mesh.triangles[3][1] = 99;
  expect(w, ErrorCode::kSceneInvalid, "world[0].triangles[10]");
  w = Pillars();
  w.obstacles[0].mesh.vertices[4].y() = std::numeric_limits<double>::quiet_NaN();
  expect(w, ErrorCode::kSceneInvalid, "world[0].vertices[4]");
  w = Pillars();
  w.obstacles[0].X_WO.linear() *= 2.0;  // not a rotation
  expect(w, ErrorCode::kSceneInvalid, "world[0].rotation");
  w = Pillars();
  w.obstacles[2].name = "pillar_a";
  expect(w, ErrorCode::kSceneInvalid, "world[2].name");
  w = Pillars();
  w.obstacles[0].name = "link_2";  // a robot link's name
  expect(w, ErrorCode::kSceneInvalid, "link_2");
  w = Pillars();
  w.obstacles[0].mesh.triangles.clear();
  expect(w, ErrorCode::kSceneInvalid, "world[0].triangles");
  w = Pillars();
  w.obstacles[1].shapes[0].radius = -0.1;
  expect(w, ErrorCode::kSceneInvalid, "world[1].shapes[0]");
  w = Pillars();
  w.obstacles[2].shapes[0].kind = static_cast<ShapeKind>(9);
  expect(w, ErrorCode::kSceneInvalid, "world[2].shapes[0].kind");
  // A world into a scene that has a world already: the robot must come without one.
  const RemoteScene pillars = client.UploadWorld(robot.id, Pillars());
  const auto [got, message] = Refusal(client, pillars.id, Pillars(0.1));
  EXPECT_EQ(got, ErrorCode::kSceneInvalid) << message;

  // And it serves on.
  const auto local = std::make_shared<const CompiledScene>(CompileWorld(*LocalRobot(), Pillars()));
  const auto r = client.Check(SegmentRequest(Segments(local, 4, 3), {}, pillars.id));
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
}

// A client that sends world after world (a planner whose world changes between requests) must
// not fill the host: past --max-worlds the least recently used world is dropped, its segment
// unlinked. A dropped world is answered unknown_scene, and sending it again makes it again.
TEST_F(ServiceTest, WorldAfterWorldLeavesTheDaemonHoldingABoundedNumberOfThem) {
  constexpr size_t kKeep = 4;
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--max-worlds", std::to_string(kKeep)});
  Client client(daemon->client_options());
  const RemoteScene robot = client.UploadScene(kUrdf, {.srdf = kSrdf});
  const size_t updates = std::max<size_t>(40, size_t(400 * test::SampleScale()));
  std::vector<SceneId> ids;
  size_t most_segments = 0, most_mappings = 0;
  const auto local = std::make_shared<const CompiledScene>(CompileWorld(*LocalRobot(), Pillars()));
  const auto segments = Segments(local, 2, 5);
  for (size_t k = 0; k < updates; ++k) {
    ids.push_back(client.UploadWorld(robot.id, Pillars(0.001 * double(k))).id);
    if (k % 10 == 0) {
      // A checked world is remembered by the answered request (for re-sends), which must not keep
      // its mapping once the world is dropped.
      ASSERT_EQ(client.Check(SegmentRequest(segments, {}, ids.back())).error, ErrorCode::kOk);
      most_segments = std::max(most_segments, SegmentsOf(*daemon));
      most_mappings = std::max(most_mappings, MappingsOf(*daemon));
    }
  }
  most_segments = std::max(most_segments, SegmentsOf(*daemon));
  // The robot, kKeep worlds, and the newest one between its reply and the drop that follows it.
  EXPECT_LE(most_segments, 2 + kKeep) << "the robot and at most " << kKeep << " worlds";
  EXPECT_LE(most_mappings, 2 + kKeep) << "dropped worlds are unmapped";
  EXPECT_EQ((std::unordered_set<SceneId, SceneIdHash>(ids.begin(), ids.end()).size()), updates) << "every world is a scene of its own";

  const auto dropped = client.Check(SegmentRequest(segments, {}, ids.front()));
  EXPECT_EQ(dropped.error, ErrorCode::kUnknownScene) << dropped.message;
  EXPECT_EQ(client.Check(SegmentRequest(segments, {}, ids.back())).error, ErrorCode::kOk);
  EXPECT_EQ(client.UploadWorld(robot.id, Pillars()).id, ids.front()) << "made again, the same scene";
  EXPECT_EQ(client.Check(SegmentRequest(segments, {}, ids.front())).error, ErrorCode::kOk);
  EXPECT_TRUE(daemon->WaitForLog("world_dropped", 2s));

  // A clean stop takes the worlds' segments along; the uploaded robot stays for the next start.
  daemon->Stop();
  EXPECT_EQ(SegmentsOf(*daemon), 1u);
}

}  // namespace
}  // namespace adcc
