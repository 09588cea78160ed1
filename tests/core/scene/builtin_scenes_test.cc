// Builtin scenes (METHOD.md section 6): well-formed, the paper's triangle counts and DOF, the
// Fig. 14 grazing geometry, and a mix of free and colliding random configurations (checked
// with FCL directly, independent of adcc's own checkers).
#include "adcc/scene/builtin_scenes.h"

#include <fcl/fcl.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "adcc/base/errors.h"
#include "adcc/scene/scene_compiler.h"
#include "test_util.h"

namespace adcc {
namespace {

// Sets an environment variable for one scope, restoring the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_.c_str(), old_.c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

bool IsProcedural(const RobotDescription& r) { return r.source.rfind("builtin:", 0) == 0; }

size_t RobotTriangles(const SceneDescription& s, bool* all_procedural) {
  size_t n = 0;
  *all_procedural = true;
  for (const RobotInstance& inst : s.robots) {
    *all_procedural = *all_procedural && IsProcedural(inst.robot);
    for (const LinkDescription& l : inst.robot.links) n += l.collision.num_triangles();
  }
  return n;
}

size_t ObstacleTriangles(const SceneDescription& s) {
  size_t n = 0;
  for (const ObstacleDescription& o : s.obstacles) n += o.mesh.num_triangles();
  return n;
}

int Dof(const SceneDescription& s) {
  int n = 0;
  for (const RobotInstance& inst : s.robots)
    for (const JointDescription& j : inst.robot.joints)
      if (j.type != JointType::kFixed && !j.mimic) ++n;
  return n;
}

// A tiny FK of the test's own: X_WL of every link, joints in file (parents-first) order,
// child = parent * X_PJ * motion(q) as in URDF. Mimic joints follow their leader.
std::map<std::string, Pose> LinkPoses(const RobotInstance& inst, const double* q) {
  const RobotDescription& r = inst.robot;
  std::map<std::string, Pose> X_WL{{r.root_link, inst.X_WB}};
  std::map<std::string, double> value;
  for (const JointDescription& j : r.joints) {
    double v = 0.0;
    if (j.type != JointType::kFixed) v = j.mimic ? 0.0 : *q++;
    value[j.name] = v;
  }
  for (const JointDescription& j : r.joints) {
    double v = value[j.name];
    if (j.mimic) v = j.mimic->multiplier * value.at(j.mimic->joint) + j.mimic->offset;
    Pose X_JC = Pose::Identity();
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous)
      X_JC.linear() = Eigen::AngleAxisd(v, j.axis.normalized()).toRotationMatrix();
    if (j.type == JointType::kPrismatic) X_JC.translation() = v * j.axis;
    X_WL[j.child_link] = X_WL.at(j.parent_link) * j.X_PJ * X_JC;
  }
  return X_WL;
}

const LinkDescription& Link(const RobotDescription& r, const std::string& name) {
  for (const LinkDescription& l : r.links)
    if (l.name == name) return l;
  ADD_FAILURE() << "no link " << name;
  return r.links.front();
}

double MinZ(const TriangleMesh& m, const Pose& X) {
  double z = INFINITY;
  for (const Vec3& p : m.vertices) z = std::min(z, (X * p).z());
  return z;
}

const ObstacleDescription& Obstacle(const SceneDescription& s, const std::string& name) {
  for (const ObstacleDescription& o : s.obstacles)
    if (o.name == name) return o;
  ADD_FAILURE() << "no obstacle " << name;
  return s.obstacles.front();
}

// The paper's counts (Fig. 1, 11, 12, 14): robot triangles (all robots, checked when they are
// procedural), obstacle triangles, active DOF. 0 = no paper figure.
struct Target {
  const char* name;
  size_t robot_triangles;
  size_t obstacle_triangles;
  int dof;
};
const Target kTargets[] = {
    {"demo", 0, 0, 6},
    {"fig1a", 2 * 320, 3 * 6000, 40},
    {"fig11a", 2991, 432, 6},
    {"fig11b", 2502, 432, 6},
    {"fig11c", 320, 384, 20},
    {"fig11c_9", 9 * 320, 384, 180},
    {"fig12a", 2502, 34171, 6},
    {"fig12b", 5450, 74681, 6},
    {"fig12c", 6 * 3594, 19668, 36},
    {"fig12d", 6 * 2502, 4016, 36},
    {"fig14_floor", 2502, 8000, 6},
    {"fig14_box", 2502, 6 * 8000, 6},
    {"fig14_narrow_box", 2502, 6 * 8000, 6},
};

const Target* FindTarget(const std::string& name) {
  for (const Target& t : kTargets)
    if (name == t.name) return &t;
  return nullptr;
}

void ExpectNear25(size_t got, size_t want, const std::string& what) {
  if (want == 0) return;
  EXPECT_GE(static_cast<double>(got), 0.75 * want) << what << ": " << got << " vs " << want;
  EXPECT_LE(static_cast<double>(got), 1.25 * want) << what << ": " << got << " vs " << want;
}

void ExpectMeshValid(const TriangleMesh& m, const std::string& what) {
  EXPECT_FALSE(m.empty()) << what;
  for (const Vec3& p : m.vertices) ASSERT_TRUE(p.allFinite()) << what;
  for (const auto& t : m.triangles)
    for (uint32_t i : t) ASSERT_LT(i, m.vertices.size()) << what;
}

void ExpectWellFormed(const SceneDescription& s) {
  std::set<std::string> robot_names, obstacle_names;
  for (const RobotInstance& inst : s.robots) {
    const RobotDescription& r = inst.robot;
    EXPECT_TRUE(robot_names.insert(r.name).second) << "duplicate robot " << r.name;
    EXPECT_TRUE(inst.X_WB.matrix().allFinite());
    std::set<std::string> links, joints;
    size_t with_geometry = 0;
    for (const LinkDescription& l : r.links) {
      EXPECT_TRUE(links.insert(l.name).second) << r.name << ": duplicate link " << l.name;
      // URDF models may have frame-only links (tool0); procedural links all have geometry.
      if (IsProcedural(r) || !l.collision.empty())
        ExpectMeshValid(l.collision, r.name + "/" + l.name);
      with_geometry += !l.collision.empty();
    }
    EXPECT_GT(with_geometry, 0u) << r.name;
    EXPECT_TRUE(links.count(r.root_link)) << r.name;
    for (const JointDescription& j : r.joints) {
      EXPECT_TRUE(joints.insert(j.name).second) << r.name << ": duplicate joint " << j.name;
      EXPECT_TRUE(links.count(j.parent_link)) << j.name;
      EXPECT_TRUE(links.count(j.child_link)) << j.name;
      EXPECT_TRUE(j.X_PJ.matrix().allFinite()) << j.name;
      if (j.type != JointType::kFixed) {
        EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.name;
        EXPECT_LT(j.lower, j.upper) << j.name;
      }
    }
  }
  for (const ObstacleDescription& o : s.obstacles) {
    EXPECT_TRUE(obstacle_names.insert(o.name).second) << "duplicate obstacle " << o.name;
    ExpectMeshValid(o.mesh, o.name);
    EXPECT_TRUE(o.X_WO.matrix().allFinite());
  }
}

TEST(BuiltinScenes, EveryListedSceneIsWellFormedWithThePapersCounts) {
  const auto list = ListBuiltinScenes();
  ASSERT_EQ(list.size(), std::size(kTargets));
  std::set<std::string> names;
  for (const BuiltinSceneInfo& info : list) {
    SCOPED_TRACE(info.name);
    EXPECT_TRUE(names.insert(info.name).second);
    EXPECT_FALSE(info.description.empty());
    // (How long generation takes is a benchmark's business, not a test's.)
    const SceneDescription s = MakeBuiltinScene(info.name, test::SharedModelsOptions());
    EXPECT_EQ(s.name, info.name);
    EXPECT_EQ(s.source, "builtin:" + info.name);
    EXPECT_GT(s.reference_length, 0.0);
    ExpectWellFormed(s);
    const Target* target = FindTarget(info.name);
    ASSERT_NE(target, nullptr);
    bool procedural = false;
    const size_t robot_tris = RobotTriangles(s, &procedural);
    if (procedural) ExpectNear25(robot_tris, target->robot_triangles, "robot triangles");
    ExpectNear25(ObstacleTriangles(s), target->obstacle_triangles, "obstacle triangles");
    EXPECT_EQ(Dof(s), target->dof);
    std::printf("  %-17s robots %6zu%s  obstacles %6zu  dof %3d  L_ref %.3f\n",
                info.name.c_str(), robot_tris, procedural ? "" : " (URDF)", ObstacleTriangles(s),
                Dof(s), s.reference_length);
  }
  EXPECT_LT(ObstacleTriangles(MakeBuiltinScene("demo")) + 0, 5000u);
}

TEST(BuiltinScenes, TableIIReferenceLengths) {
  EXPECT_EQ(MakeBuiltinScene("fig1a").reference_length, 0.5);
  EXPECT_EQ(MakeBuiltinScene("fig11c").reference_length, 0.5);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig12a").reference_length, 1.16);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig12d").reference_length, 1.32);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig11a").reference_length, 1.77);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig12c").reference_length, 1.59);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig11b").reference_length, 1.65);
  EXPECT_DOUBLE_EQ(MakeBuiltinScene("fig12b").reference_length, 0.64);
}

// Fig. 11b and 12b (the planning environments of Tables IV and V): they compile, with the
// paper's triangle counts within 5% (the +-25% band above is for every scene), and the welding
// gun of 11b is bent: its nozzle ends below the flange axis.
TEST(BuiltinScenes, Fig11bAnd12bCompileWithThePapersCounts) {
  for (const char* name : {"fig11b", "fig12b"}) {
    SCOPED_TRACE(name);
    const SceneDescription s = MakeBuiltinScene(name);
    bool procedural = false;
    const size_t robot_tris = RobotTriangles(s, &procedural);
    ASSERT_TRUE(procedural);
    const Target& t = *FindTarget(name);
    EXPECT_NEAR(static_cast<double>(robot_tris), t.robot_triangles, 0.05 * t.robot_triangles);
    EXPECT_NEAR(static_cast<double>(ObstacleTriangles(s)), t.obstacle_triangles, 0.05 * t.obstacle_triangles);
    const CompiledScene c = CompileScene(s);
    EXPECT_EQ(c.dof(), 6u);
    EXPECT_EQ(c.num_robots(), 1u);
    EXPECT_EQ(c.reference_length(), s.reference_length);
    EXPECT_GT(c.pairs().size(), s.obstacles.size());  // every obstacle meets some moving link
  }
  const SceneDescription s = MakeBuiltinScene("fig11b");
  const TriangleMesh& ee = Link(s.robots[0].robot, "link_6").collision;
  const auto [lo, hi] = ee.Bounds();
  const double k = 1.65 / 0.767;  // F 200 units per IRB metre (forearm 1.65)
  EXPECT_GT(hi.x(), 0.4 * k);    // body + neck + nozzle reach ~0.45 along the flange axis
  EXPECT_LT(lo.z(), -0.1 * k);   // the swan neck bends the nozzle off the axis
  EXPECT_LT(hi.z(), 0.05 * k);   // and only to one side (the flange is 0.04 in radius)
}

TEST(BuiltinScenes, Deterministic) {
  for (const BuiltinSceneInfo& info : ListBuiltinScenes()) {
    const SceneDescription a = MakeBuiltinScene(info.name), b = MakeBuiltinScene(info.name);
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size()) << info.name;
    for (size_t i = 0; i < a.obstacles.size(); ++i) {
      ASSERT_EQ(a.obstacles[i].mesh.vertices, b.obstacles[i].mesh.vertices) << info.name;
      ASSERT_EQ(a.obstacles[i].mesh.triangles, b.obstacles[i].mesh.triangles) << info.name;
    }
    ASSERT_EQ(a.robots.size(), b.robots.size());
    for (size_t i = 0; i < a.robots.size(); ++i)
      EXPECT_TRUE(a.robots[i].X_WB.isApprox(b.robots[i].X_WB)) << info.name;
  }
}

TEST(BuiltinScenes, UnknownNameThrowsListingTheKnownOnes) {
  try {
    MakeBuiltinScene("fig99");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "builtin:fig99");
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown builtin scene"), std::string::npos) << what;
    EXPECT_NE(what.find("fig14_narrow_box"), std::string::npos) << what;
  }
  EXPECT_THROW(MakeFig14Scene("ceiling", 0.01), InputError);
  EXPECT_THROW(MakeFig14Scene("floor", 0.0), InputError);
  EXPECT_THROW(MakeFig14Scene("floor", NAN), InputError);
}

TEST(BuiltinScenes, ModelsDirFromEnvironmentPrefersTheEnvironment) {
  {
    ScopedEnv env("ADCC_SHARED_MODELS", "/nonexistent");
    EXPECT_EQ(ModelsDirFromEnvironment(test::DataPath("")), "");
  }
  {
    ScopedEnv env("ADCC_SHARED_MODELS", "");  // empty: the fallback
    EXPECT_EQ(ModelsDirFromEnvironment(test::DataPath("urdf")), test::DataPath("urdf"));
    EXPECT_EQ(ModelsDirFromEnvironment("/nonexistent"), "");
  }
  const std::string irb = test::SharedModel("abb_irb2400");
  if (!irb.empty()) {
    ScopedEnv env("ADCC_SHARED_MODELS", std::filesystem::path(irb).parent_path().c_str());
    EXPECT_EQ(ModelsDirFromEnvironment("/nonexistent"), std::filesystem::path(irb).parent_path().string());
  }
}

// The library reads no environment: without LoadOptions::models_dir the IRB scenes are procedural
// whatever ADCC_SHARED_MODELS says.
TEST(BuiltinScenes, WithoutSharedModelsTheIrbScenesUseTheProceduralArm) {
  const std::string irb = test::SharedModel("abb_irb2400");
  ScopedEnv env("ADCC_SHARED_MODELS", irb.empty() ? "/nonexistent" : std::filesystem::path(irb).parent_path().c_str());
  LoadOptions missing;
  missing.models_dir = "/nonexistent";
  for (const char* name : {"fig11a", "fig12b", "fig12c"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(IsProcedural(MakeBuiltinScene(name, missing).robots[0].robot));
    const SceneDescription s = MakeBuiltinScene(name);
    ExpectWellFormed(s);
    bool procedural = false;
    const size_t tris = RobotTriangles(s, &procedural);
    EXPECT_TRUE(procedural);
    ExpectNear25(tris, FindTarget(name)->robot_triangles, "robot triangles");
    std::printf("  %-17s procedural robots %6zu  L_ref %.3f\n", name, tris, s.reference_length);
    EXPECT_EQ(Dof(s), FindTarget(name)->dof);
  }
}

TEST(BuiltinScenes, WithTheSharedIrb2400TheIrbScenesLoadIt) {
  ADCC_REQUIRE_SHARED_MODEL(irb, "abb_irb2400");
  LoadOptions with_models;
  with_models.models_dir = std::filesystem::path(irb).parent_path().string();
  const SceneDescription s = MakeBuiltinScene("fig11a", with_models);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_FALSE(IsProcedural(s.robots[0].robot));
  EXPECT_EQ(s.robots[0].robot.name, "irb2400");
  EXPECT_FALSE(s.robots[0].robot.disabled_pairs.empty());  // from robot.srdf
  EXPECT_NEAR(s.reference_length, 0.767, 0.001);           // the URDF's forearm, metres
  const SceneDescription c = MakeBuiltinScene("fig12c", with_models);
  ASSERT_EQ(c.robots.size(), 6u);
  for (const RobotInstance& r : c.robots) EXPECT_FALSE(IsProcedural(r.robot));
  const SceneDescription b = MakeBuiltinScene("fig12b", with_models);
  ASSERT_EQ(b.robots.size(), 1u);
  EXPECT_FALSE(IsProcedural(b.robots[0].robot));
  EXPECT_NEAR(b.reference_length, 0.767, 0.001);
}

// Fig. 14: at q_a and through a full turn of joint 1, the end-effector's lowest vertex stays
// exactly `clearance` above the obstacle's top, and it is the robot's closest part by far.
TEST(BuiltinScenes, Fig14EndEffectorGrazesAtConstantClearance) {
  for (const char* variant : {"floor", "box", "narrow_box"}) {
    for (double clearance : {0.1, 0.01, 1e-3, 1e-4}) {
      SCOPED_TRACE(std::string(variant) + " clearance " + std::to_string(clearance));
      const SceneDescription s = MakeFig14Scene(variant, clearance);
      ASSERT_EQ(s.robots.size(), 1u);
      const RobotInstance& inst = s.robots[0];
      EXPECT_EQ(Link(inst.robot, "link_6").collision.num_triangles(), 1080u);
      const ObstacleDescription& obstacle = Obstacle(s, variant[0] == 'f' ? "floor" : "box");
      double top = -INFINITY;
      Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
      for (const Vec3& p : obstacle.mesh.vertices) {
        const Vec3 p_W = obstacle.X_WO * p;
        top = std::max(top, p_W.z());
        lo = lo.cwiseMin(p_W);
        hi = hi.cwiseMax(p_W);
      }
      Config q = Fig14StartConfiguration();
      ASSERT_EQ(q.size(), 6);
      int over = 0, beside = 0;
      const int steps = 72;
      for (int i = 0; i <= steps; ++i) {
        q[0] = 2.0 * M_PI * i / steps;
        const auto X_WL = LinkPoses(inst, q.data());
        const TriangleMesh& ee = Link(inst.robot, "link_6").collision;
        const double ee_z = MinZ(ee, X_WL.at("link_6"));
        ASSERT_NEAR(ee_z - top, clearance, 1e-9 + 1e-6 * clearance) << "angle " << q[0];
        for (const LinkDescription& l : inst.robot.links) {
          if (l.name == "link_6") continue;
          EXPECT_GT(MinZ(l.collision, X_WL.at(l.name)) - top, 0.005) << l.name;
        }
        // Is the end-effector tip (link 6's lowest point) over the obstacle's footprint?
        const Vec3 tip = X_WL.at("link_6").translation();
        const bool inside =
            tip.x() > lo.x() && tip.x() < hi.x() && tip.y() > lo.y() && tip.y() < hi.y();
        (inside ? over : beside)++;
      }
      EXPECT_GT(over, 0);
      if (std::string(variant) == "floor") {
        EXPECT_EQ(beside, 0);  // the floor is under the whole circle
      } else {
        EXPECT_GT(beside, over);  // the box is grazed for a fraction of the turn only
      }
    }
  }
  // The narrow box is grazed over a shorter arc than the box.
  const auto arc = [](const char* variant) {
    const SceneDescription s = MakeFig14Scene(variant, 0.01);
    const auto [lo, hi] = Obstacle(s, "box").mesh.Bounds();
    return hi.y() - lo.y();
  };
  EXPECT_LT(arc("narrow_box"), arc("box"));
}

// ---------------------------------------------------------------------------------------------
// Free / colliding mix, with FCL: every moving link against obstacles, other robots' links,
// and the non-adjacent links of its own robot (minus SRDF exclusions).

class FclScene {
 public:
  explicit FclScene(const SceneDescription& s) : s_(s) {
    for (const ObstacleDescription& o : s.obstacles)
      obstacles_.push_back(Object(Model(o.mesh), o.X_WO));
    for (const RobotInstance& inst : s.robots) {
      std::map<std::string, std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>> links;
      for (const LinkDescription& l : inst.robot.links)
        if (!l.collision.empty()) links[l.name] = Model(l.collision);
      links_.push_back(links);
    }
  }

  bool Collides(const Config& q) const {
    struct Placed {
      size_t robot;
      std::string link;
      std::unique_ptr<fcl::CollisionObjectd> obj;
      bool moving;
    };
    std::vector<Placed> placed;
    const double* qp = q.data();
    for (size_t r = 0; r < s_.robots.size(); ++r) {
      const RobotInstance& inst = s_.robots[r];
      const auto X_WL = LinkPoses(inst, qp);
      for (const JointDescription& j : inst.robot.joints)
        qp += j.type != JointType::kFixed && !j.mimic;
      for (const auto& [name, model] : links_[r])
        placed.push_back({r, name, Object(model, X_WL.at(name)), name != inst.robot.root_link});
    }
    fcl::CollisionRequestd req;
    for (size_t a = 0; a < placed.size(); ++a) {
      if (!placed[a].moving) continue;
      for (const auto& o : obstacles_)
        if (Hit(*placed[a].obj, *o, req)) return true;
      for (size_t b = 0; b < placed.size(); ++b) {
        if (b == a || (placed[b].moving && b < a)) continue;  // moving pairs once
        if (placed[a].robot == placed[b].robot &&
            Excluded(placed[a].robot, placed[a].link, placed[b].link))
          continue;
        if (Hit(*placed[a].obj, *placed[b].obj, req)) return true;
      }
    }
    return false;
  }

 private:
  static std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> Model(const TriangleMesh& m) {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> tris;
    for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
    model->beginModel();
    model->addSubModel(m.vertices, tris);
    model->endModel();
    return model;
  }
  static std::unique_ptr<fcl::CollisionObjectd> Object(
      const std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>& m, const Pose& X) {
    return std::make_unique<fcl::CollisionObjectd>(m, X);
  }
  static bool Hit(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b,
                  const fcl::CollisionRequestd& req) {
    fcl::CollisionResultd res;
    return fcl::collide(&a, &b, req, res) > 0;
  }
  bool Excluded(size_t robot, const std::string& a, const std::string& b) const {
    const RobotDescription& r = s_.robots[robot].robot;
    for (const JointDescription& j : r.joints)
      if ((j.parent_link == a && j.child_link == b) || (j.parent_link == b && j.child_link == a))
        return true;
    for (const auto& [x, y] : r.disabled_pairs)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  }

  const SceneDescription& s_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles_;
  std::vector<std::map<std::string, std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>>> links_;
};

Config RandomConfig(const SceneDescription& s, std::mt19937& rng) {
  std::vector<double> q;
  for (const RobotInstance& inst : s.robots)
    for (const JointDescription& j : inst.robot.joints)
      if (j.type != JointType::kFixed && !j.mimic)
        q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
  return Eigen::Map<Config>(q.data(), static_cast<Eigen::Index>(q.size()));
}

void ExpectHomeFreeAndAMix(const std::vector<std::string>& names, const LoadOptions& options) {
  std::mt19937 rng(20050601);
  const int samples = 100 * test::SampleScale();
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const SceneDescription s = MakeBuiltinScene(name, options);
    const FclScene fcl_scene(s);
    Config home = Config::Zero(Dof(s));
    if (name.rfind("fig14", 0) == 0) home = Fig14StartConfiguration();
    EXPECT_FALSE(fcl_scene.Collides(home)) << "home configuration collides";
    int colliding = 0;
    for (int i = 0; i < samples; ++i) colliding += fcl_scene.Collides(RandomConfig(s, rng));
    const double fraction = static_cast<double>(colliding) / samples;
    std::printf("  %-17s %3.0f%% of random configurations collide\n", name.c_str(), 100 * fraction);
    if (name.rfind("fig14", 0) == 0) continue;  // a fixed path, not a sampling scene
    EXPECT_GT(fraction, 0.05);
    // Nine linkages in one lattice: nearly every sample collides (Table VII walks from home).
    if (name != "fig11c_9") {
      EXPECT_LT(fraction, 0.95);
    }
  }
}

TEST(BuiltinScenes, HomeIsFreeAndRandomConfigurationsMix) {
  std::vector<std::string> names;
  for (const BuiltinSceneInfo& info : ListBuiltinScenes()) names.push_back(info.name);
  ExpectHomeFreeAndAMix(names, test::SharedModelsOptions());
}

TEST(BuiltinScenes, HomeIsFreeAndRandomConfigurationsMixWithTheProceduralIrb) {
  ExpectHomeFreeAndAMix({"fig11a", "fig12b", "fig12c"}, LoadOptions{});
}

}  // namespace
}  // namespace adcc
