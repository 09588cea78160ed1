// Benchmark cells (bench/cells/README.md says how they are generated and written).
#include "cells.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/urdf_loader.h"
#include "support/mbm_set.h"

namespace adcc::bench::cells {
namespace {

namespace fs = std::filesystem;

// Portable uniform doubles (std::uniform_real_distribution differs between standard libraries).
struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double U() { return static_cast<double>(g() >> 11) * 0x1p-53; }
  double U(double a, double b) { return a + (b - a) * U(); }
  size_t Index(size_t n) { return static_cast<size_t>(g() % n); }
};

uint64_t Mix(uint64_t seed, const std::string& name) {
  uint64_t h = 1469598103934665603ull ^ seed;  // FNV-1a over the name, keyed by the seed
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct SharedModel {
  const char* folder;
  bool srdf;
  bool nosrdf_variant;
};
// Every shared model with an SRDF uses it; the two with one also get a variant without it.
const SharedModel kShared[] = {{"fetch", true, true},
                               {"abb_irb2400", true, true},
                               {"ur10", false, false},
                               {"franka_fer", false, false},
                               {"kuka_iiwa14", false, false}};
const char* kBuiltins[] = {"fig1a", "fig11a", "fig11c", "fig12a", "fig12c", "fig12d"};

// Rounds through a call the optimiser cannot fold: GCC 12 at -O3 vectorised the plain loop and
// left the last two vertices of 26 unrounded (the cylinders' cap centres).
[[gnu::noinline]] double ToFloat(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

void RoundToFloat(TriangleMesh& m) {
  for (size_t i = 0; i < m.vertices.size(); ++i)
    m.vertices[i] = Vec3(ToFloat(m.vertices[i].x()), ToFloat(m.vertices[i].y()), ToFloat(m.vertices[i].z()));
  for (const Vec3& v : m.vertices)
    if (v != Vec3(ToFloat(v.x()), ToFloat(v.y()), ToFloat(v.z()))) {
      std::fprintf(stderr, "%a %a %a\n", v.x(), v.y(), v.z());
      throw std::logic_error("cells: vertex not rounded to float");
    }
}

Config RandomConfig(const CompiledScene& s, Rng& rng) {
  Config q(s.dof());
  for (size_t i = 0; i < s.dof(); ++i) q[i] = rng.U(s.dofs()[i].lower, s.dofs()[i].upper);
  return q;
}

// Objects whose frame no joint moves (the robot's base and what is bolted to it).
std::vector<bool> StaticObjects(const CompiledScene& s) {
  std::vector<bool> moving_frame(s.frames().size(), false);
  for (size_t f = 0; f < s.frames().size(); ++f) {
    const auto& r = s.frames()[f];
    moving_frame[f] = r.dof >= 0 || (r.parent >= 0 && moving_frame[r.parent]);
  }
  std::vector<bool> out;
  for (const auto& o : s.objects()) out.push_back(!moving_frame[o.frame]);
  return out;
}

double FreeShare(const CompiledScene& s, uint64_t seed, int samples) {
  Rng rng(seed);
  int free = 0;
  for (int i = 0; i < samples; ++i) free += !StaticCheck(s, RandomConfig(s, rng), false).collides;
  return double(free) / samples;
}

// A random rotation (uniform quaternion).
Mat3 RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.U(-1, 1), rng.U(-1, 1), rng.U(-1, 1), rng.U(-1, 1));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

TriangleMesh MakeGrille(double side, int bars, double radius) {
  TriangleMesh g;
  const TriangleMesh bar = MakeCylinder(radius, side, 16);
  for (int i = 0; i < bars; ++i) {
    const double c = -side / 2 + side * (i + 0.5) / bars;
    Pose X = Pose::Identity();  // along x, in the plane z = 0
    X.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
    X.translation() = Vec3(0, c, 0);
    g.Append(bar, X);
    X.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // along y, one layer up
    X.translation() = Vec3(c, 0, 2 * radius);
    g.Append(bar, X);
  }
  return g;
}

// Thin obstacles around a robot: each is centred on a point of a moving link at a random
// configuration (so it lies in reach), randomly oriented, and kept only when it stays clear of
// the static links and leaves at least half of the random configurations free that were free
// before it.
void AddThinObstacles(SceneDescription& scene, uint64_t seed, bool ring) {
  Rng rng(seed);
  const CompiledScene robot_only = CompileScene(scene);
  const std::vector<bool> is_static = StaticObjects(robot_only);
  std::vector<uint32_t> moving;
  for (uint32_t i = 0; i < robot_only.objects().size(); ++i)
    if (!is_static[i]) moving.push_back(i);
  if (moving.empty()) throw InputError(scene.name, "", "robot has no moving link with geometry");
  // Distal half of the moving links: the obstacles end up where the arm sweeps most.
  moving.erase(moving.begin(), moving.begin() + static_cast<long>(moving.size() / 3));
  // Reach: the largest distance of a moving link's sphere from the base over random configs.
  std::vector<Pose> X_WF;
  double reach = 0;
  for (int i = 0; i < 64; ++i) {
    const Config q = RandomConfig(robot_only, rng);
    ForwardKinematics(robot_only, q.data(), X_WF);
    for (uint32_t o : moving) {
      const auto& rec = robot_only.objects()[o];
      reach = std::max(reach, (ObjectPose(robot_only, X_WF, o) * AsVec3(rec.sphere_center)).norm() + rec.sphere_radius);
    }
  }
  // World AABBs of the static links, inflated by 5 cm.
  std::vector<std::pair<Vec3, Vec3>> static_boxes;
  ForwardKinematics(robot_only, RandomConfig(robot_only, rng).data(), X_WF);
  for (uint32_t o = 0; o < robot_only.objects().size(); ++o) {
    if (!is_static[o]) continue;
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto& v : robot_only.vertices(robot_only.objects()[o])) {
      const Vec3 p = ObjectPose(robot_only, X_WF, o) * AsVec3(v.p);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    static_boxes.push_back({lo - Vec3::Constant(0.05), hi + Vec3::Constant(0.05)});
  }
  double free_before = FreeShare(robot_only, seed ^ 7, 100);
  const double free_robot = free_before;
  struct Kind {
    std::string name;
    int count;
  };
  const std::vector<Kind> kinds = {{"plate", 3}, {"rod", 3}, {ring ? "ring" : "grille", 1}};
  for (const Kind& k : kinds) {
    for (int n = 0; n < k.count; ++n) {
      bool placed = false;
      for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
        TriangleMesh m;
        if (k.name == "plate") {
          m = MakeBox(Vec3(rng.U(0.15, 0.35) * reach, rng.U(0.15, 0.35) * reach, rng.U(0.003, 0.005)));
        } else if (k.name == "rod") {
          m = MakeCylinder(rng.U(0.003, 0.005) / 2, rng.U(0.3, 0.6) * reach, 12);
        } else if (k.name == "ring") {
          m = MakeTorus(0.12 * reach, rng.U(0.003, 0.005) / 2, 96, 24);  // 4,608 triangles
        } else {
          m = MakeGrille(0.35 * reach, 20, rng.U(0.003, 0.005) / 2);  // 40 bars, ~2,500 triangles
        }
        const Config q = RandomConfig(robot_only, rng);
        ForwardKinematics(robot_only, q.data(), X_WF);
        const uint32_t o = moving[rng.Index(moving.size())];
        const auto verts = robot_only.vertices(robot_only.objects()[o]);
        Pose X = Pose::Identity();
        X.linear() = RandomRotation(rng);
        X.translation() = ObjectPose(robot_only, X_WF, o) * AsVec3(verts[rng.Index(verts.size())].p);
        m.Transform(X);
        RoundToFloat(m);
        const auto [lo, hi] = m.Bounds();
        bool clear = true;
        for (const auto& [blo, bhi] : static_boxes)
          clear = clear && !((lo.array() <= bhi.array()).all() && (hi.array() >= blo.array()).all());
        if (!clear) continue;
        SceneDescription trial = scene;
        trial.obstacles.push_back({k.name + "_" + std::to_string(n), m, Pose::Identity()});
        const double free_after = FreeShare(CompileScene(trial), seed ^ 7, 100);
        if (free_after < 0.5 * free_before || free_after < 0.1) continue;
        scene = std::move(trial);
        free_before = free_after;
        placed = true;
      }
      if (!placed) std::fprintf(stderr, "cells: %s: could not place %s_%d\n", scene.name.c_str(), k.name.c_str(), n);
    }
  }
  std::fprintf(stderr, "cells: %s: reach %.2f, free configurations %.0f%% of the robot alone's %.0f%%\n",
               scene.name.c_str(), reach, 100 * free_before, 100 * free_robot);
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

Vec3 Rpy(const Mat3& R) {  // URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)
  // atan2 for the pitch, not asin: accurate near +-pi/2 (asin(1 - d) loses half the digits).
  const double c = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), c);
  if (c < 1e-9) return Vec3(0, pitch, std::atan2(-R(0, 1), R(1, 1)));  // gimbal lock: roll folded into yaw
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

std::string XyzRpy(const Pose& X) {
  const Vec3 t = X.translation(), r = Rpy(X.linear());
  return "xyz=\"" + Num(t.x()) + " " + Num(t.y()) + " " + Num(t.z()) + "\" rpy=\"" + Num(r.x()) + " " + Num(r.y()) +
         " " + Num(r.z()) + "\"";
}

// Binary STL stores float32: a mesh of floats (RoundToFloat) reads back bit for bit.
void WriteStl(const TriangleMesh& m, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot write");
  char header[80] = "adcc bench cell";
  f.write(header, 80);
  const uint32_t n = static_cast<uint32_t>(m.triangles.size());
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : m.triangles) {
    float rec[12] = {0, 0, 0};
    const Vec3 nrm = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
    for (int k = 0; k < 3; ++k) rec[k] = std::isfinite(nrm[k]) ? static_cast<float>(nrm[k]) : 0.f;
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) rec[3 + 3 * v + k] = static_cast<float>(m.vertices[t[v]][k]);
    f.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const uint16_t attr = 0;
    f.write(reinterpret_cast<const char*>(&attr), 2);
  }
  if (!f) throw InputError(path, "", "write failed");
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw InputError(path, "", "cannot write");
}

// A procedural robot as URDF: one STL per link with geometry (link frame), joints with origin,
// axis, limits and mimic; its disabled pairs as an SRDF beside it (returned, "" when none).
std::pair<std::string, std::string> WriteRobot(const RobotDescription& r, const fs::path& dir) {
  fs::create_directories(dir / "robots" / r.name);
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<!-- written by adcc_bench_cells -->\n<robot name=\"" << r.name << "\">\n";
  for (const LinkDescription& l : r.links) {
    u << "  <link name=\"" << l.name << "\">";
    if (!l.collision.empty()) {
      const std::string rel = "robots/" + r.name + "/" + l.name + ".stl";
      WriteStl(l.collision, (dir / rel).string());
      u << "<collision><geometry><mesh filename=\"" << r.name << "/" << l.name << ".stl\"/></geometry></collision>";
    }
    u << "</link>\n";
  }
  for (const JointDescription& j : r.joints) {
    u << "  <joint name=\"" << j.name << "\" type=\"" << JointTypeName(j.type) << "\"><parent link=\"" << j.parent_link
      << "\"/><child link=\"" << j.child_link << "\"/><origin " << XyzRpy(j.X_PJ) << "/>";
    if (j.type != JointType::kFixed)
      u << "<axis xyz=\"" << Num(j.axis.x()) << " " << Num(j.axis.y()) << " " << Num(j.axis.z()) << "\"/>";
    if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic)
      u << "<limit lower=\"" << Num(j.lower) << "\" upper=\"" << Num(j.upper) << "\" effort=\"1\" velocity=\"1\"/>";
    if (j.mimic)
      u << "<mimic joint=\"" << j.mimic->joint << "\" multiplier=\"" << Num(j.mimic->multiplier) << "\" offset=\""
        << Num(j.mimic->offset) << "\"/>";
    u << "</joint>\n";
  }
  u << "</robot>\n";
  const std::string urdf = "robots/" + r.name + ".urdf";
  WriteText((dir / urdf).string(), u.str());
  std::string srdf;
  if (!r.disabled_pairs.empty()) {
    std::ostringstream s;
    s << "<?xml version=\"1.0\"?>\n<robot name=\"" << r.name << "\">\n";
    for (const auto& [a, b] : r.disabled_pairs)
      s << "  <disable_collisions link1=\"" << a << "\" link2=\"" << b << "\" reason=\"builtin\"/>\n";
    s << "</robot>\n";
    srdf = "robots/" + r.name + ".srdf";
    WriteText((dir / srdf).string(), s.str());
  }
  return {urdf, srdf};
}

std::string Quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o + "\"";
}

// The variant without SRDF: drops every SRDF exclusion except those whose links overlap at
// (nearly) every configuration (fetch's torso parts; without them no configuration is free),
// found at 200 random configurations with the obstacles removed.
void KeepStructuralPairs(SceneDescription& scene) {
  SceneDescription bare = scene;
  bare.obstacles.clear();
  auto& pairs = bare.robots[0].robot.disabled_pairs;
  const auto srdf = pairs;
  pairs.clear();
  const CompiledScene s = CompileScene(bare);
  Rng rng(12345);
  std::map<std::pair<std::string, std::string>, int> hits;
  const int samples = 200;
  for (int i = 0; i < samples; ++i)
    for (const auto& [a, b] : StaticCheck(s, RandomConfig(s, rng), true).pairs) {
      std::string na(s.object_name(a)), nb(s.object_name(b));
      ++hits[{na, nb}];
      ++hits[{nb, na}];
    }
  std::vector<std::pair<std::string, std::string>> kept;
  for (const auto& p : srdf)
    if (hits[p] >= 0.9 * samples) kept.push_back(p);
  std::fprintf(stderr, "cells: %s: without SRDF: kept %zu of %zu exclusions (links overlapping at >= 90%% of configurations)\n",
               scene.name.c_str(), kept.size(), srdf.size());
  scene.robots[0].robot.disabled_pairs = kept;
}

}  // namespace

std::vector<std::string> CellNames(const std::string& models_dir) {
  std::vector<std::string> out;
  if (!models_dir.empty())
    for (const SharedModel& m : kShared) {
      if (!fs::exists(fs::path(models_dir) / m.folder / "robot.urdf")) continue;
      out.push_back(std::string(m.folder) + "_thin");
      if (m.nosrdf_variant) out.push_back(std::string(m.folder) + "_nosrdf_thin");
    }
  for (const char* b : kBuiltins) out.push_back(b);
  return out;
}

namespace {

// mbm_SCENARIO[_K]: problem K (default 1) of a MotionBenchMaker Panda scenario, read from its
// MoveIt files as `adcc plan` reads them (the group's joints; boxes and cylinders exact shapes).
Cell MbmCell(const std::string& name) {
  std::string scenario = name.substr(4);
  int k = 1;
  if (const size_t u = scenario.find_last_of('_'); u != std::string::npos &&
      scenario.find_first_not_of("0123456789", u + 1) == std::string::npos && u + 1 < scenario.size()) {
    k = std::stoi(scenario.substr(u + 1));
    scenario = scenario.substr(0, u);
  }
  const auto& all = MbmSet::Scenarios();
  if (std::find(all.begin(), all.end(), scenario) == all.end())
    throw InputError(name, "", "unknown MotionBenchMaker scenario '" + scenario + "'");
  const auto set = MbmSet::Unpack();
  if (!set) throw InputError(name, "", "the MotionBenchMaker set is absent");
  const MoveItRobot robot = LoadMoveItRobot(set->urdf(), set->srdf());
  const MoveItPlanningScene ps = LoadMoveItPlanningScene(set->scene(scenario, k));
  const MoveItRequest req = LoadMoveItRequest(set->request(scenario, k));
  Cell c;
  c.name = name;
  c.scene = MakeMoveItScene(robot, req.group_name, ps, &req.start_state, req.source);
  c.scene.name = name;
  c.urdf.push_back(set->urdf());
  c.srdf.push_back(set->srdf());
  c.description = "MotionBenchMaker " + scenario + " problem " + std::to_string(k) + " (Panda, group " +
                  req.group_name + "; its boxes and cylinders exact shapes)";
  return c;
}

}  // namespace

std::optional<Cell> MakeCellOrSkip(const std::string& name, const std::string& models_dir, uint64_t seed) {
  try {
    return MakeCell(name, models_dir, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skipping %s: %s\n", name.c_str(), e.what());
    return std::nullopt;
  }
}

Cell MakeCell(const std::string& name, const std::string& models_dir, uint64_t seed) {
  Cell c;
  c.name = name;
  for (size_t i = 0; i < std::size(kShared); ++i) {
    const SharedModel& m = kShared[i];
    const std::string base = m.folder;
    const bool plain = name == base + "_thin", nosrdf = m.nosrdf_variant && name == base + "_nosrdf_thin";
    if (!plain && !nosrdf) continue;
    const fs::path dir = fs::path(models_dir) / m.folder;
    if (models_dir.empty() || !fs::exists(dir / "robot.urdf"))
      throw InputError(name, "", "shared model " + dir.string() + " not found");
    RobotInstance inst;
    inst.robot = LoadUrdfFile((dir / "robot.urdf").string());
    c.urdf.push_back(fs::absolute(dir / "robot.urdf").string());
    c.srdf.push_back("");
    if (m.srdf) {
      ApplySrdfFile((dir / "robot.srdf").string(), inst.robot);
      if (plain) c.srdf.back() = fs::absolute(dir / "robot.srdf").string();
    }
    c.scene.name = name;
    c.scene.source = "adcc_bench_cells:" + name;
    c.scene.robots.push_back(std::move(inst));
    // The same obstacles with and without SRDF: placed with the SRDF's exclusions (without
    // them most random configurations of some robots collide with themselves), from a seed of
    // the model, not of the variant; the variant then drops the exclusions.
    AddThinObstacles(c.scene, Mix(seed, base), i % 2 == 0);
    if (nosrdf) KeepStructuralPairs(c.scene);
    c.thin = true;
    c.description = base + (plain && m.srdf ? " + SRDF" : nosrdf ? " without SRDF (adjacent pairs and links that always overlap)" : " (no SRDF)") +
                    ", 3 plates, 3 rods, a " + (i % 2 == 0 ? "ring" : "grille") + ", seed " + std::to_string(seed);
    return c;
  }
  if (name.rfind("mbm_", 0) == 0) return MbmCell(name);
  if (std::find(std::begin(kBuiltins), std::end(kBuiltins), name) == std::end(kBuiltins))
    throw InputError(name, "", "unknown cell");
  LoadOptions o;
  o.models_dir = models_dir;
  c.scene = MakeBuiltinScene(name, o);
  for (RobotInstance& r : c.scene.robots) {
    for (LinkDescription& l : r.robot.links) RoundToFloat(l.collision);
    c.urdf.push_back("");
    c.srdf.push_back("");
  }
  for (ObstacleDescription& ob : c.scene.obstacles) {  // world frame, floats
    ob.mesh.Transform(ob.X_WO);
    ob.X_WO = Pose::Identity();
    RoundToFloat(ob.mesh);
  }
  for (const BuiltinSceneInfo& b : ListBuiltinScenes())
    if (b.name == name) c.description = b.description;
  return c;
}

Segments MakeSegments(const CompiledScene& s, size_t n, const SegmentOptions& o) {
  Rng rng(o.seed);
  Segments out;
  const size_t attempts = o.max_attempts ? o.max_attempts : 2000 * std::max<size_t>(n, 1);
  for (size_t a = 0; a < attempts && out.size() < n; ++a) {
    const Config q_a = RandomConfig(s, rng), q_c = RandomConfig(s, rng);
    const double f = o.reach * (1.0 - rng.U());  // (0, reach]
    const Config q_b = q_a + f * (q_c - q_a);
    if (StaticCheck(s, q_a, false).collides || StaticCheck(s, q_b, false).collides) continue;
    out.push_back({q_a, q_b});
  }
  if (out.size() < n)
    throw InputError(std::string(s.name()), "", "found only " + std::to_string(out.size()) + " of " +
                                                    std::to_string(n) + " segments with free endpoints");
  return out;
}

std::string ExportCell(const Cell& cell, const CompiledScene& compiled, const Segments& segments,
                       const std::string& out_dir) {
  const fs::path dir = fs::absolute(fs::path(out_dir) / cell.name);
  fs::create_directories(dir / "obstacles");
  const SceneDescription& s = cell.scene;
  std::ostringstream y;
  y << "# " << cell.description << "\n# written by adcc_bench_cells (bench/cells/README.md)\n";
  y << "name: " << Quote(cell.name) << "\nreference_length: " << Num(s.reference_length)
    << "\nexclude_adjacent: " << (s.exclude_adjacent ? "true" : "false") << "\n";
  const bool named = s.robots.size() > 1;
  // Exclusions of a loaded URDF that no SRDF file carries (the variants without SRDF keep a
  // few) go to the scene file's disabled_pairs, by object name.
  std::vector<std::pair<std::string, std::string>> extra_pairs = s.disabled_pairs;
  for (size_t i = 0; i < s.robots.size(); ++i)
    if (!cell.urdf[i].empty() && cell.srdf[i].empty())
      for (const auto& [a, b] : s.robots[i].robot.disabled_pairs) {
        const std::string prefix = named ? s.robots[i].robot.name + "/" : "";
        extra_pairs.push_back({prefix + a, prefix + b});
      }
  for (const bool moving : {false, true}) {
    bool header = false;
    for (size_t i = 0; i < s.robots.size(); ++i) {
      const RobotInstance& r = s.robots[i];
      if (r.moving_obstacle != moving) continue;
      if (!header) y << (moving ? "moving_obstacles:\n" : "robots:\n");
      header = true;
      std::string urdf = cell.urdf[i], srdf = cell.srdf[i];
      if (urdf.empty()) {
        std::tie(urdf, srdf) = WriteRobot(r.robot, dir);
      } else {
        urdf = fs::relative(urdf, dir).string();
        if (!srdf.empty()) srdf = fs::relative(srdf, dir).string();
      }
      y << "  - urdf: " << Quote(urdf) << "\n";
      if (named) y << "    name: " << Quote(r.robot.name) << "\n";
      if (!srdf.empty()) y << "    srdf: " << Quote(srdf) << "\n";
      const Vec3 t = r.X_WB.translation(), rpy = Rpy(r.X_WB.linear());
      y << "    base: {xyz: [" << Num(t.x()) << ", " << Num(t.y()) << ", " << Num(t.z()) << "], rpy: [" << Num(rpy.x())
        << ", " << Num(rpy.y()) << ", " << Num(rpy.z()) << "]}\n";
    }
  }
  if (!s.obstacles.empty()) y << "obstacles:\n";
  for (const ObstacleDescription& ob : s.obstacles) {
    // Exact shapes (mbm_ cells) are exported tessellated, circumscribed: the peers read meshes.
    TriangleMesh m = ob.mesh;
    for (const PrimitiveShape& sh : ob.shapes) m.Append(TessellateShape(sh));
    m.Transform(ob.X_WO);  // identity for the shared-model and builtin cells (MakeCell); kept general
    WriteStl(m, (dir / "obstacles" / (ob.name + ".stl")).string());
    y << "  - name: " << Quote(ob.name) << "\n    mesh: {file: " << Quote("obstacles/" + ob.name + ".stl") << "}\n";
  }
  if (!extra_pairs.empty()) {
    y << "disabled_pairs:\n";
    for (const auto& [a, b] : extra_pairs) y << "  - [" << Quote(a) << ", " << Quote(b) << "]\n";
  }
  WriteText((dir / "scene.yaml").string(), y.str());

  std::ostringstream p;
  p << "a,b\n";
  for (const auto& pr : compiled.pairs_for(0.0)) p << compiled.object_name(pr.a) << "," << compiled.object_name(pr.b) << "\n";
  WriteText((dir / "pairs.csv").string(), p.str());

  std::ostringstream c;
  c << "segment";
  for (const char* end : {"a", "b"})
    for (size_t i = 0; i < compiled.dof(); ++i) c << "," << end << ":" << compiled.dof_name(i);
  c << "\n";
  for (size_t k = 0; k < segments.size(); ++k) {
    c << k;
    for (const Config* q : {&segments[k].first, &segments[k].second})
      for (Eigen::Index i = 0; i < q->size(); ++i) c << "," << Num((*q)[i]);
    c << "\n";
  }
  WriteText((dir / "segments.csv").string(), c.str());
  return (dir / "scene.yaml").string();
}

Segments ReadSegments(const std::string& path, size_t dof) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot read");
  std::string line;
  std::getline(f, line);  // header
  Segments out;
  for (size_t ln = 2; std::getline(f, line); ++ln) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      v.push_back(std::strtod(cell.c_str(), &end));
      if (end == cell.c_str() || *end != '\0')
        throw InputError(path, "line " + std::to_string(ln), "not a number: '" + cell + "'");
    }
    if (v.size() != 1 + 2 * dof)
      throw InputError(path, "line " + std::to_string(ln),
                       "expected " + std::to_string(1 + 2 * dof) + " fields, got " + std::to_string(v.size()));
    out.push_back({Eigen::Map<Config>(v.data() + 1, dof), Eigen::Map<Config>(v.data() + 1 + dof, dof)});
  }
  return out;
}

std::vector<std::string> CompareCompiled(const CompiledScene& a, const CompiledScene& b) {
  std::vector<std::string> d;
  if (a.dof() != b.dof()) d.push_back("dof " + std::to_string(a.dof()) + " vs " + std::to_string(b.dof()));
  if (a.frames().size() != b.frames().size()) d.push_back("frame counts differ");
  for (size_t f = 0; d.empty() && f < a.frames().size(); ++f) {
    const Pose Xa = ToPose(a.frames()[f].X_PJ), Xb = ToPose(b.frames()[f].X_PJ);
    if ((Xa.matrix() - Xb.matrix()).cwiseAbs().maxCoeff() > 1e-12) d.push_back("frame " + std::to_string(f) + " origin");
  }
  for (size_t i = 0; d.empty() && i < a.dof(); ++i)
    if (a.dofs()[i].lower != b.dofs()[i].lower || a.dofs()[i].upper != b.dofs()[i].upper)
      d.push_back("limits of dof " + std::string(a.dof_name(i)));
  if (a.objects().size() != b.objects().size()) d.push_back("object counts differ");
  for (size_t o = 0; d.size() < 10 && o < std::min(a.objects().size(), b.objects().size()); ++o) {
    const auto &oa = a.objects()[o], &ob = b.objects()[o];
    const std::string on(a.object_name(o));
    if (on != b.object_name(o)) {
      d.push_back("object " + std::to_string(o) + " named " + on + " vs " + std::string(b.object_name(o)));
      continue;
    }
    if (oa.triangle_count != ob.triangle_count) {
      d.push_back(on + ": triangle counts differ");
      continue;
    }
    // As multisets of triangles: the BVH build may order them differently for another vertex
    // indexing (assimp joins identical vertices), which is the same geometry.
    auto soup = [](const CompiledScene& s, const flat::ObjectRecord& r) {
      std::vector<std::array<double, 9>> out;
      const auto v = s.vertices(r);
      for (const auto& t : s.triangles(r)) {
        std::array<double, 9> x;
        for (int k = 0; k < 3; ++k) std::memcpy(&x[3 * k], v[t.v[k]].p, sizeof(double[3]));
        out.push_back(x);
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    if (soup(a, oa) != soup(b, ob)) d.push_back(on + ": triangles differ");
  }
  std::set<std::pair<std::string, std::string>> pa, pb;
  for (const auto& p : a.pairs()) pa.insert({std::string(a.object_name(p.a)), std::string(a.object_name(p.b))});
  for (const auto& p : b.pairs()) pb.insert({std::string(b.object_name(p.a)), std::string(b.object_name(p.b))});
  if (pa != pb) d.push_back("candidate pairs differ (" + std::to_string(pa.size()) + " vs " + std::to_string(pb.size()) + ")");
  return d;
}

}  // namespace adcc::bench::cells
