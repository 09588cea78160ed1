// The checker against an independent oracle (issue 19; oracle_scene.h says what is independent).
//
// Every scene gets thin obstacles placed where its arm reaches: a 2 mm wire, a 3 mm plate, a
// 2 cm rod and a second wire (sizes relative to the robot's reach), each through one of the
// deepest links at a random configuration. Three kinds of segments, all with oracle-free
// endpoints:
// - crossing: centred on a configuration the oracle finds in contact with an obstacle, the
//   endpoints pushed apart until free, so the contact is strictly inside;
// - grazing: from a crossing segment, the first contact located by bisection between free
//   samples (to 2^-50 of the segment) and the segment cut to end just past the contact (or to
//   start just before it): the endpoints are free but within a hair of the obstacle, so the
//   endpoint check cannot decide and the motion bounds must;
// - random: short random motions, swept by the oracle at kSweepSamples samples each.
// A segment the oracle knows to collide (a verified colliding configuration strictly inside)
// must never be called free; a segment the checker calls free is swept by the oracle at the
// test's own density (kSweepSamples), and the certified free prefix of a colliding one too.
// Each scene reports its counts and must have at least kMinInside segments colliding strictly
// inside. ADCC_LONG_SAMPLES=N multiplies the segments (21 per scene; N = 25: about 10^4 in all).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <random>
#include <map>
#include <set>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/scene/scene_file.h"
#include "oracle/oracle_scene.h"
#include "test_util.h"

namespace adcc {
namespace {

constexpr int kSweepSamples = 2000;  // samples per swept segment: fixed here, not by the checker
constexpr int kMinInside = 8;        // segments colliding strictly inside, per scene (CI size)

struct Scenario {
  SceneDescription description;  // what the library compiles
  oracle::OracleScene oracle;    // what the oracle checks
};

// Shared models whose links touch at every configuration and that have no SRDF: the test's
// own disabled list, given to both sides as an SRDF would be.
std::vector<std::pair<std::string, std::string>> ModelDisabledPairs(const std::string& model) {
  if (model == "abb_irb2400_12_155")
    return {{"link_1", "link_lever_a"}, {"link_1", "link_lever_b"}, {"link_lever_a", "link_lever_b"},
            {"link_lever_a", "link_3"}, {"link_lever_b", "link_2"}, {"link_4", "link_6"}};
  return {};
}

void SharedModelScenario(Scenario& s, const std::string& dir, const std::string& model) {
  const std::string urdf = dir + "/robot.urdf";
  const std::string srdf = std::filesystem::exists(dir + "/robot.srdf") ? dir + "/robot.srdf" : "";
  s.description = LoadSceneArgument(urdf, srdf);
  s.oracle.AddUrdfRobot(urdf, srdf, "");  // urdfdom's tree, the original STLs, its own SRDF read
  for (const auto& [a, b] : ModelDisabledPairs(model)) {
    s.description.robots[0].robot.disabled_pairs.emplace_back(a, b);
    s.oracle.DisablePair(a, b);
  }
}

// Builtin scenes have no URDF: the oracle reads the description the generator produces (the
// compiler's input), with its own FK over the description's joints, FCL over the
// description's meshes and its own pair list. Independent of the compiler, FK, bounds and
// checkers; not of the generator (a wrong generator makes another scene, not a missed collision).
void BuiltinScenario(Scenario& s, const std::string& name) {
  s.description = MakeBuiltinScene(name, test::SharedModelsOptions());
  const SceneDescription& d = s.description;
  for (size_t r = 0; r < d.robots.size(); ++r) {
    const std::string n = d.robots[r].robot.name.empty() ? "robot" + std::to_string(r) : d.robots[r].robot.name;
    s.oracle.AddDescriptionRobot(d.robots[r], d.robots.size() > 1 ? n + "/" : "");
  }
  for (const auto& o : d.obstacles) s.oracle.AddDescriptionObstacle(o);
  for (const auto& [a, b] : d.disabled_pairs) s.oracle.DisablePair(a, b);
  s.oracle.set_exclude_adjacent(d.exclude_adjacent);
}

Eigen::VectorXd RandomConfig(const oracle::OracleScene& o, std::mt19937& rng) {
  Eigen::VectorXd q(o.dof());
  for (size_t i = 0; i < o.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(o.config_joint(i).lower, o.config_joint(i).upper)(rng);
  return q;
}

bool WithinLimits(const oracle::OracleScene& o, const Eigen::VectorXd& q) {
  for (size_t i = 0; i < o.dof(); ++i)
    if (!(q[i] >= o.config_joint(i).lower && q[i] <= o.config_joint(i).upper)) return false;
  return true;
}

Eigen::Isometry3d RandomPoseAt(const Eigen::Vector3d& p, std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

using NamedConfig = std::vector<std::pair<std::string, double>>;  // survives re-binding the order

NamedConfig Named(const oracle::OracleScene& o, const Eigen::VectorXd& q) {
  NamedConfig n;
  for (size_t i = 0; i < o.dof(); ++i) n.emplace_back(o.config_joint(i).name, q[i]);
  return n;
}

Eigen::VectorXd Unnamed(const oracle::OracleScene& o, const NamedConfig& n) {
  Eigen::VectorXd q(o.dof());
  for (size_t i = 0; i < o.dof(); ++i)
    for (const auto& [name, v] : n)
      if (name == o.config_joint(i).name) q[i] = v;
  return q;
}

// Thin obstacles where the arm reaches, added to both sides: each through the centre of one of
// the deepest links at a random configuration, at which the oracle confirms the contact.
// Returns those configurations. Three are exact primitives in the compiled scene (issue 32: a
// cylinder wire, a turned box plate, a rod of two capsules; FCL's own solids in the oracle), the
// last a box of triangles (a mesh obstacle; FCL's solid box in the oracle, as before).
std::vector<NamedConfig> PlaceObstacles(Scenario& s, std::mt19937& rng) {
  oracle::OracleScene& o = s.oracle;
  o.Finish(o.ActiveJointNames());
  std::vector<std::pair<int, int>> by_depth;  // (-moving depth, link)
  for (size_t l = 0; l < o.links().size(); ++l)
    if (o.links()[l].sphere_radius >= 0 && o.links()[l].body >= 0 && o.MovingDepth(static_cast<int>(l)) > 0)
      by_depth.emplace_back(-o.MovingDepth(static_cast<int>(l)), static_cast<int>(l));
  std::sort(by_depth.begin(), by_depth.end());
  std::vector<Eigen::Isometry3d> X;
  std::map<int, int> root_of_body;
  for (size_t l = 0; l < o.links().size(); ++l)
    if (o.links()[l].body >= 0 && o.links()[l].parent_joint < 0) root_of_body[o.links()[l].body] = static_cast<int>(l);
  double reach = 0.05;  // the robots' size: the farthest link centre from its robot's root
  for (int k = 0; k < 8; ++k) {
    o.LinkPoses(RandomConfig(o, rng), X);
    for (const auto& [d, l] : by_depth)
      reach = std::max(reach, (X[l] * o.links()[l].sphere_center - X[root_of_body[o.links()[l].body]].translation()).norm());
  }
  // The zero configuration (the linkage scenes' free home) stays free if it was.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(o.dof());
  const bool zero_free = WithinLimits(o, zero) && !o.Collision(zero);
  // Sizes relative to the reach R (a 1 m arm: a 2 mm wire, a 3 mm plate, a 2 cm rod), long
  // or wide enough to cross the surface of the link they go through (bounding radius r).
  enum Shape { kWire, kPlate, kRod, kMeshWire };
  const std::pair<const char*, Shape> kinds[] = {
      {"oracle_wire_a", kWire}, {"oracle_plate", kPlate}, {"oracle_rod", kRod}, {"oracle_wire_b", kMeshWire}};
  std::vector<NamedConfig> placed;
  const size_t deep = std::min<size_t>(3, by_depth.size());
  for (size_t k = 0; k < std::size(kinds) && deep > 0; ++k) {
    const int link = by_depth[k % deep].second;
    const double r = o.links()[link].sphere_radius;
    const auto& [kind_name, shape] = kinds[k];
    const double len = std::max(4 * r, 0.3 * reach), wide = std::max(3 * r, 0.4 * reach);
    const Eigen::Vector3d size = shape == kWire || shape == kMeshWire ? Eigen::Vector3d(0.002 * reach, 0.002 * reach, len)
                                 : shape == kRod                      ? Eigen::Vector3d(0.02 * reach, 0.02 * reach, len)
                                                                      : Eigen::Vector3d(wide, wide, 0.003 * reach);
    ObstacleDescription ob{.name = kind_name};
    if (shape == kMeshWire)
      ob.mesh = MakeBox(size);
    else if (shape == kWire)
      ob.shapes = {PrimitiveShape::Cylinder(0.5 * size.x(), size.z())};
    else if (shape == kRod) {
      // Two capsules end to end (their union is one capsule), each turned about its own axis: a
      // hierarchy with an internal node, and poses composed with X_OS != identity.
      const double r = 0.5 * size.x(), segment = size.z() - size.x();
      for (double side : {-1.0, 1.0})
        ob.shapes.push_back(PrimitiveShape::Capsule(
            r, 0.5 * segment,
            Pose(Eigen::Translation3d(0, 0, 0.25 * side * segment) * Eigen::AngleAxisd(1.0 + side, Vec3::UnitZ()))));
    } else {
      ob.shapes = {PrimitiveShape::Box(size, Pose(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized())))};
    }
    for (int attempt = 0; attempt < 30; ++attempt) {
      const Eigen::VectorXd q = RandomConfig(o, rng);
      o.LinkPoses(q, X);
      const Eigen::Vector3d p = X[link] * o.links()[link].sphere_center;
      const Eigen::Isometry3d X_WO = RandomPoseAt(p, rng);
      oracle::OracleScene trial = o;
      ob.X_WO = X_WO;
      if (shape == kMeshWire)
        trial.AddBoxObstacle(kind_name, size, X_WO);
      else
        trial.AddShapeObstacle(kind_name, ob.shapes, X_WO);
      trial.Finish(o.ActiveJointNames());
      if (!trial.LinkCollides(q, trial.find_link(kind_name))) continue;
      if (zero_free && trial.Collision(zero)) continue;
      o = std::move(trial);
      s.description.obstacles.push_back(ob);
      placed.push_back(Named(o, q));
      break;
    }
  }
  return placed;
}

enum class Kind { kCrossing, kGrazing, kRandom };

struct Segment {
  Eigen::VectorXd q_a, q_b;
  Kind kind;
  double witness_t = -1;  // an oracle-verified colliding configuration strictly inside, or -1
};

Eigen::VectorXd At(const Segment& s, double t) { return s.q_a + t * (s.q_b - s.q_a); }

// The oracle's sweep: samples k/n, k = 1..n-1 (the endpoints are known free); first hit or -1.
int Sweep(const oracle::OracleScene& o, const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b, int n, int from = 1) {
  for (int k = from; k < n; ++k)
    if (o.Collision(q_a + (double(k) / n) * (q_b - q_a))) return k;
  return -1;
}

// Bisection between t_free and t_hit (oracle-free and -colliding); returns the free end, 2^-50 away.
double Bisect(const oracle::OracleScene& o, const Segment& s, double t_free, double t_hit) {
  for (int i = 0; i < 50; ++i) {
    const double m = 0.5 * (t_free + t_hit);
    (o.Collision(At(s, m)) ? t_hit : t_free) = m;
  }
  return t_free;
}

// Free configurations to start from: the zero configuration (the linkage scenes' home) and
// random ones, grown by short random steps from free ones where random configurations
// mostly collide (fig11c_9, fig12d).
std::vector<Eigen::VectorXd> FreePool(const oracle::OracleScene& o, std::mt19937& rng, size_t want) {
  std::vector<Eigen::VectorXd> pool;
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(o.dof());
  for (size_t i = 0; i < o.dof(); ++i) zero[i] = std::clamp(0.0, o.config_joint(i).lower, o.config_joint(i).upper);
  if (!o.Collision(zero)) pool.push_back(zero);
  for (int i = 0; i < 100 && pool.size() < want; ++i) {
    const Eigen::VectorXd q = RandomConfig(o, rng);
    if (!o.Collision(q)) pool.push_back(q);
  }
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (int i = 0; i < 400 && !pool.empty() && pool.size() < want; ++i) {
    Eigen::VectorXd q = pool[rng() % pool.size()];
    for (int m = 0; m < 6; ++m) {  // a few joints at a time: many-joint scenes are cluttered
      const size_t k = rng() % q.size();
      q[k] = std::clamp(q[k] + u(rng), o.config_joint(k).lower, o.config_joint(k).upper);
    }
    if (!o.Collision(q)) pool.push_back(q);
  }
  return pool;
}

// A crossing segment found by walking: from a free configuration of the pool along a random
// direction in up to six joints, in steps of 0.02, to the first colliding step and on to the
// next free one. For scenes whose obstacles leave little room round the placed ones.
std::optional<Segment> Walk(const oracle::OracleScene& o, const std::vector<Eigen::VectorXd>& pool, std::mt19937& rng) {
  if (pool.empty()) return std::nullopt;
  const Eigen::VectorXd a = pool[rng() % pool.size()];
  Eigen::VectorXd d = Eigen::VectorXd::Zero(a.size());
  std::uniform_real_distribution<double> u(-1, 1);
  for (int m = 0; m < 6; ++m) d[rng() % d.size()] = u(rng);
  if (d.norm() == 0) return std::nullopt;
  d /= d.lpNorm<Eigen::Infinity>();
  double s_hit = -1;
  for (int k = 1; k <= 300; ++k) {
    const double s = 0.02 * k;
    const Eigen::VectorXd q = a + s * d;
    if (!WithinLimits(o, q)) return std::nullopt;
    const bool hit = o.Collision(q).has_value();
    if (hit && s_hit < 0) s_hit = s;
    if (!hit && s_hit > 0) return Segment{a, q, Kind::kCrossing, s_hit / s};
  }
  return std::nullopt;
}

// A segment through a configuration the oracle finds colliding near `center`, with free
// endpoints: either pushed apart symmetrically along a random direction until both are free,
// or from a free configuration of the pool through the colliding one and on until free.
std::optional<Segment> Crossing(const oracle::OracleScene& o, const Eigen::VectorXd& center,
                                const std::vector<Eigen::VectorXd>& pool, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int attempt = 0; attempt < 20; ++attempt) {
    Eigen::VectorXd c = center;
    const double noise[] = {0.0, 0.002, 0.01, 0.02};  // small: a wire through a 2 cm finger
    for (Eigen::Index i = 0; i < c.size(); ++i) c[i] += noise[attempt % 4] * u(rng);
    if (!WithinLimits(o, c) || !o.Collision(c)) continue;
    const bool from_pool = !pool.empty() && (attempt % 2 == 1);
    Eigen::VectorXd d(c.size());
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = u(rng);
    const Eigen::VectorXd a0 = from_pool ? pool[rng() % pool.size()] : c;
    if (from_pool) d = (c - a0).normalized();
    if (!d.allFinite() || d.norm() == 0) continue;
    for (double s = std::uniform_real_distribution<double>(0.03, 0.15)(rng); s < 1.6; s *= 1.6) {
      const Eigen::VectorXd a = from_pool ? a0 : Eigen::VectorXd(c - s * d), b = c + s * d;
      if (!WithinLimits(o, a) || !WithinLimits(o, b)) break;
      if (!o.Collision(a) && !o.Collision(b)) {
        // c's parameter on [a, b]
        const double t = from_pool ? (c - a).norm() / (b - a).norm() : 0.5;
        return Segment{a, b, Kind::kCrossing, t};
      }
    }
  }
  return std::nullopt;
}

// Cuts a crossing segment at its first contact: the contact interval [t_in, t_out] is found by
// sweeping and bisection between free and colliding samples; the result ends just past it
// (or starts just before it) at a free configuration.
std::optional<Segment> Grazing(const oracle::OracleScene& o, const Segment& c, bool end_past, int n) {
  const int k1 = Sweep(o, c.q_a, c.q_b, n);
  if (k1 < 0) return std::nullopt;  // only the centre collides and the sweep stepped over it
  int k3 = k1 + 1;
  while (k3 < n && o.Collision(At(c, double(k3) / n))) ++k3;
  const double t_hit = double(k1) / n;
  Segment g = c;
  g.kind = Kind::kGrazing;
  if (end_past) {
    if (k3 >= n) return std::nullopt;
    const double t_out = Bisect(o, c, double(k3) / n, double(k3 - 1) / n);
    g.q_b = At(c, t_out);
    g.witness_t = t_hit / t_out;
  } else {
    const double t_in = Bisect(o, c, double(k1 - 1) / n, t_hit);
    g.q_a = At(c, t_in);
    g.witness_t = (t_hit - t_in) / (1 - t_in);
  }
  if (o.Collision(g.q_a) || o.Collision(g.q_b)) return std::nullopt;
  return g;
}

// A short random motion from a free configuration of the pool, or from a random one.
std::optional<Segment> RandomSegment(const oracle::OracleScene& o, const std::vector<Eigen::VectorXd>& pool,
                                     std::mt19937& rng) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::uniform_real_distribution<double> u(attempt < 100 ? -0.4 : -0.1, attempt < 100 ? 0.4 : 0.1);
    const Eigen::VectorXd a = attempt % 2 == 0 && !pool.empty() ? pool[rng() % pool.size()] : RandomConfig(o, rng);
    if (o.Collision(a)) continue;
    Eigen::VectorXd b = a;
    for (Eigen::Index i = 0; i < b.size(); ++i) {
      const size_t k = b.size() <= 7 ? i : rng() % b.size();  // many-joint scenes: seven at a time
      if (b.size() > 7 && i >= 7) break;
      b[k] = std::clamp(a[k] + u(rng), o.config_joint(k).lower, o.config_joint(k).upper);
    }
    if (o.Collision(b)) continue;
    return Segment{a, b, Kind::kRandom, -1};
  }
  return std::nullopt;
}

struct Tally {
  int segments = 0, inside = 0, crossing = 0, grazing = 0, random_colliding = 0, random_free = 0;
  int checker_free = 0, checker_colliding = 0, checker_undecided = 0, prefixes_swept = 0, misses = 0;
};

// The scene as the checker sees it: compiled whole, or (one robot, many worlds) the robot
// compiled alone and put into its world by CompileWorld (world_compiler.h).
CompiledScene Compile(const SceneDescription& description, bool via_world) {
  if (!via_world) return CompileScene(description);
  auto [robot, world] = SplitWorld(description);
  return CompileWorld(CompileScene(robot), world);
}

void RunScene(const std::string& label, Scenario& s, uint64_t seed, bool via_world = false) {
  std::mt19937 rng(seed);
  const std::vector<NamedConfig> placements = PlaceObstacles(s, rng);
  ASSERT_FALSE(placements.empty()) << "no obstacle could be placed where the arm reaches";
  const auto scene = std::make_shared<const CompiledScene>(Compile(s.description, via_world));
  std::vector<std::string> dof_names;
  for (size_t i = 0; i < scene->dof(); ++i) dof_names.emplace_back(scene->dof_name(i));
  oracle::OracleScene& o = s.oracle;
  o.Finish(dof_names);
  ASSERT_EQ(o.dof(), scene->dof());
  // The segments: crossing ones round the placements, grazing ones cut from them, random ones.
  const int scale = test::SampleScale();
  const int n_crossing = 10 * scale, n_grazing = 6 * scale, n_random = 5 * scale;
  std::vector<Segment> segs;
  std::vector<Segment> crossings;
  const std::vector<Eigen::VectorXd> pool = FreePool(o, rng, 24);
  for (int i = 0; i < 4 * n_crossing && static_cast<int>(crossings.size()) < n_crossing; ++i)
    if (auto c = Crossing(o, Unnamed(o, placements[i % placements.size()]), pool, rng)) crossings.push_back(*c);
  for (int i = 0; i < 10 * n_crossing && static_cast<int>(crossings.size()) < n_crossing; ++i)
    if (auto c = Walk(o, pool, rng)) crossings.push_back(*c);
  int grazings = 0;
  for (size_t i = 0; i < crossings.size() && grazings < n_grazing; ++i)
    if (auto g = Grazing(o, crossings[i], i % 2 == 0, kSweepSamples)) {
      segs.push_back(*g);
      ++grazings;
    }
  segs.insert(segs.end(), crossings.begin(), crossings.end());
  for (int i = 0; i < n_random; ++i)
    if (auto r = RandomSegment(o, pool, rng)) segs.push_back(*r);

  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  Tally t;
  for (size_t i = 0; i < segs.size(); ++i) {
    Segment& g = segs[i];
    if (g.kind == Kind::kRandom) {  // the oracle decides at its own density
      const int k = Sweep(o, g.q_a, g.q_b, kSweepSamples);
      if (k > 0) g.witness_t = double(k) / kSweepSamples;
      ++(k > 0 ? t.random_colliding : t.random_free);
    }
    ++t.segments;
    if (g.witness_t > 0) ++t.inside;
    if (g.kind == Kind::kCrossing) ++t.crossing;
    if (g.kind == Kind::kGrazing) ++t.grazing;
    CheckOptions opt;
    opt.method = i % 2 == 0 ? CheckMethod::kAdaptive : CheckMethod::kRefined;
    opt.epsilon = (i / 2) % 2 == 0 ? 0.0 : 1e-3;
    opt.max_seconds = 30;
    opt.free_prefix = true;
    const CheckResult r = checker.CheckSegment(g.q_a, g.q_b, opt, ws);
    ASSERT_NE(r.verdict, Verdict::kInvalid) << r.message;
    const char* what = g.kind == Kind::kCrossing ? "crossing" : g.kind == Kind::kGrazing ? "grazing" : "random";
    if (r.verdict == Verdict::kFree) {
      ++t.checker_free;
      const int k = g.witness_t > 0 ? -2 : Sweep(o, g.q_a, g.q_b, kSweepSamples);
      if (k != -1) {
        ++t.misses;
        const double at = k == -2 ? g.witness_t : double(k) / kSweepSamples;
        const auto pair = o.Collision(At(g, at));
        ADD_FAILURE() << label << ": MISSED COLLISION: " << what << " segment " << i << " ("
                      << (opt.method == CheckMethod::kAdaptive ? "adaptive" : "refined") << ", epsilon " << opt.epsilon
                      << ") called free, but the oracle finds " << (pair ? o.links()[pair->first].name : "?") << " / "
                      << (pair ? o.links()[pair->second].name : "?") << " in contact at t = " << at;
      }
    } else if (r.verdict == Verdict::kColliding) {
      ++t.checker_colliding;
      // The certified-free prefix is free by the oracle too (a quarter of the samples: it is short).
      if (r.free_prefix > 0) {
        ++t.prefixes_swept;
        const Eigen::VectorXd q_p = At(g, r.free_prefix);
        const int k = Sweep(o, g.q_a, q_p, kSweepSamples / 4);
        const bool end_hit = o.Collision(q_p).has_value();
        if (k > 0 || end_hit) {
          ++t.misses;
          ADD_FAILURE() << label << ": " << what << " segment " << i << ": certified-free prefix [0, " << r.free_prefix
                        << "] collides at prefix t = " << (end_hit ? 1.0 : double(k) / (kSweepSamples / 4));
        }
      }
    } else {
      ++t.checker_undecided;
    }
  }
  // After the segments (so that the dynamic findings come first): every pair of the oracle's
  // own list is among the compiled candidates (pruned and culled ones included:
  // CompiledScene::pairs() holds them all), matched by object name.
  std::set<std::pair<std::string, std::string>> compiled;
  for (const auto& p : scene->pairs()) {
    const std::string a(scene->object_name(p.a)), b(scene->object_name(p.b));
    compiled.insert({std::min(a, b), std::max(a, b)});
  }
  int lacking = 0;
  for (const auto& [a, b] : o.pairs()) {
    const std::string& na = o.links()[a].name;
    const std::string& nb = o.links()[b].name;
    if (!compiled.count({std::min(na, nb), std::max(na, nb)})) {
      ++lacking;
      ADD_FAILURE() << label << ": PAIR LACKING: the compiled scene never tests " << na << " / " << nb;
    }
  }

  std::cout << "[oracle] " << label << ": " << t.segments << " segments, " << t.inside
            << " colliding strictly inside (crossing " << t.crossing << ", grazing " << t.grazing << ", random "
            << t.random_colliding << "), " << t.random_free << " random swept free, checker free " << t.checker_free
            << ", colliding " << t.checker_colliding << ", undecided " << t.checker_undecided << ", prefixes swept "
            << t.prefixes_swept << ", oracle pairs " << o.pairs().size() << " (compiled candidates "
            << scene->pairs().size() << ", " << lacking << " of the oracle's lacking), misses " << t.misses << std::endl;
  ::testing::Test::RecordProperty("inside", t.inside);
  ::testing::Test::RecordProperty("misses", t.misses);
  EXPECT_EQ(t.misses, 0);
  EXPECT_GE(t.inside, kMinInside * scale) << label << ": too few segments collide strictly inside";
  EXPECT_GT(t.grazing, 0) << label << ": no grazing segment";
  EXPECT_EQ(lacking, 0);
}

// A fixed seed per scene (FNV-1a of its name): the same segments on every run and machine.
uint64_t Seed(const std::string& name) {
  uint64_t h = 1469598103934665603ull;
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

class BuiltinOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinOracle, NeverCallsACollidingMotionFree) {
  Scenario s;
  BuiltinScenario(s, GetParam());
  RunScene("builtin:" + GetParam(), s, Seed(GetParam()));
}

std::vector<std::string> BuiltinNames() {
  std::vector<std::string> names;
  for (const auto& info : ListBuiltinScenes()) names.push_back(info.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(IndependentOracle, BuiltinOracle, ::testing::ValuesIn(BuiltinNames()),
                         [](const auto& info) { return info.param; });

// The same, on scenes whose world CompileWorld added to a robot compiled alone.
class WorldOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(WorldOracle, NeverCallsACollidingMotionFree) {
  Scenario s;
  BuiltinScenario(s, GetParam());
  RunScene("builtin:" + GetParam() + " via CompileWorld", s, Seed(GetParam()) + 1, /*via_world=*/true);
}

INSTANTIATE_TEST_SUITE_P(IndependentOracle, WorldOracle, ::testing::ValuesIn(BuiltinNames()),
                         [](const auto& info) { return info.param; });

class SharedModelOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedModelOracle, NeverCallsACollidingMotionFree) {
  ADCC_REQUIRE_SHARED_MODEL(dir, GetParam());
  Scenario s;
  SharedModelScenario(s, dir, GetParam());
  RunScene(GetParam(), s, Seed(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(IndependentOracle, SharedModelOracle,
                         ::testing::Values("abb_irb2400", "abb_irb2400_12_155", "franka_fer_arm", "franka_fer", "ur5",
                                           "ur10", "kuka_iiwa14", "fetch"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace adcc

