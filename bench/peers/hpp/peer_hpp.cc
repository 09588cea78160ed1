// hpp-core peer benchmark (issue 9): hpp-core 9's continuous path validation (Dichotomy and
// Progressive, tolerance 0) on the exported benchmark cells (bench/cells/README.md), against adcc's
// `adcc check` on the same segments in the same run. See bench/peers/hpp/README.md.
//
//   peer_hpp --cells DIR --adcc build/cli/adcc [--only a,b] [--samples 2000] [--out bench/results/peer_hpp]
//
// Each cell DIR/<cell>/ holds scene.yaml (robots: urdf, srdf, name, base; obstacles: mesh or box,
// pose), pairs.csv (the candidate object pairs adcc compiles; hpp is given the same ones) and
// segments.csv (q_a then q_b per row, columns named a:<dof>/b:<dof>).
//
// Ground truth per segment: colliding when hpp's static CollisionValidation (Coal, same pairs)
// finds a collision at one of --samples evenly spaced configurations, or at the witness
// configuration a checker reported. A checker that says free on such a segment missed it.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <coal/BVH/BVH_model.h>
#include <coal/mesh_loader/loader.h>
#include <coal/shape/geometric_shapes.h>
#include <hpp/core/collision-validation.hh>
#include <hpp/core/continuous-validation/dichotomy.hh>
#include <hpp/core/continuous-validation/progressive.hh>
#include <hpp/core/path-validation-report.hh>
#include <hpp/core/problem-solver.hh>
#include <hpp/core/problem.hh>
#include <hpp/core/steering-method.hh>
#include <hpp/pinocchio/collision-object.hh>
#include <hpp/pinocchio/device.hh>
#include <hpp/pinocchio/joint.hh>
#include <hpp/pinocchio/urdf/util.hh>
#include <pinocchio/algorithm/geometry.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/multibody/geometry.hpp>
#include <pinocchio/multibody/model.hpp>

namespace fs = std::filesystem;
namespace hp = hpp::pinocchio;
namespace hc = hpp::core;
using Clock = std::chrono::steady_clock;

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

std::string ReadText(const fs::path& p) {
  std::ifstream f(p);
  if (!f) Fail(p.string(), "cannot read");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// hpp-pinocchio hands URDF mesh URIs to Pinocchio, which does not resolve paths relative to the
// URDF's folder (the shared models use them): make every plain relative filename absolute.
std::string AbsoluteMeshPaths(const std::string& urdf, const fs::path& dir) {
  std::string out;
  size_t pos = 0;
  const std::string key = "filename=\"";
  for (size_t at; (at = urdf.find(key, pos)) != std::string::npos;) {
    const size_t start = at + key.size(), end = urdf.find('"', start);
    if (end == std::string::npos) Fail("URDF", "unterminated filename attribute");
    std::string file = urdf.substr(start, end - start);
    if (file.rfind("file://", 0) == 0) file = file.substr(7);
    if (!file.empty() && file[0] != '/' && file.find("://") == std::string::npos) file = (dir / file).lexically_normal();
    out += urdf.substr(pos, start - pos) + file;
    pos = end;
  }
  return out + urdf.substr(pos);
}

Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& field) {
  if (!n) return Eigen::Vector3d::Zero();
  if (!n.IsSequence() || n.size() != 3) Fail(field, "expected a list of 3 numbers");
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
}

hp::Transform3s Pose(const YAML::Node& n, const std::string& field) {
  hp::Transform3s X = hp::Transform3s::Identity();
  if (!n) return X;
  const Eigen::Vector3d t = Vec3(n["xyz"], field + ".xyz"), rpy = Vec3(n["rpy"], field + ".rpy");
  // URDF convention R = Rz(yaw) Ry(pitch) Rx(roll), as adcc's scene files.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  X.rotation(R);
  X.translation(t);
  return X;
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
  std::ifstream f(p);
  if (!f) Fail(p.string(), "cannot read");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(c);
    rows.push_back(row);
  }
  return rows;
}

double Number(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) Fail(where, "not a number: '" + s + "'");
  return v;
}

struct AdccResult {
  std::string verdict;
  double time_ms = 0;
  std::vector<double> witness;  // adcc dof order
};

// Runs `adcc check --json` on the segments (adcc dof order) and parses its JSON lines.
std::vector<AdccResult> RunAdcc(const std::string& adcc, const fs::path& scene, const std::string& method,
                                const std::vector<std::vector<double>>& segs, const fs::path& tmp) {
  {
    std::ofstream f(tmp);
    f.precision(17);
    for (const auto& s : segs) {
      for (size_t i = 0; i < s.size(); ++i) f << (i ? " " : "") << s[i];
      f << "\n";
    }
  }
  std::string cmd = "'" + adcc + "' check --scene '" + scene.string() + "' --segments '" + tmp.string() + "' --json";
  if (!method.empty()) cmd += " " + method;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) Fail(cmd, "cannot start");
  std::vector<AdccResult> out;
  char buf[1 << 16];
  std::string line;
  while (std::fgets(buf, sizeof buf, p)) {
    line += buf;
    if (line.empty() || line.back() != '\n') continue;
    AdccResult r;
    auto field = [&](const std::string& key) -> size_t {
      const size_t at = line.find("\"" + key + "\":");
      return at == std::string::npos ? at : at + key.size() + 3;
    };
    size_t at = field("verdict");
    if (at != std::string::npos) {
      while (line[at] == ' ' || line[at] == '"') ++at;
      r.verdict = line.substr(at, line.find('"', at) - at);
      if ((at = field("time_ns")) != std::string::npos) r.time_ms = std::strtod(line.c_str() + at, nullptr) * 1e-6;
      if ((at = line.find("\"witness\"")) != std::string::npos && (at = line.find("\"q\":", at)) != std::string::npos) {
        at = line.find('[', at) + 1;
        const size_t end = line.find(']', at);
        std::stringstream ss(line.substr(at, end - at));
        for (std::string c; std::getline(ss, c, ',');) r.witness.push_back(std::strtod(c.c_str(), nullptr));
      }
      out.push_back(r);
    }
    line.clear();
  }
  const int rc = pclose(p);
  if (out.size() != segs.size())
    Fail(cmd, "returned " + std::to_string(out.size()) + " results for " + std::to_string(segs.size()) +
                  " segments (exit status " + std::to_string(rc) + ")");
  return out;
}

struct Cell {
  std::string name;
  fs::path dir;
  hp::DevicePtr_t robot;
  hc::ProblemSolverPtr_t ps;  // holds the obstacles and the straight steering method
  std::vector<hp::CollisionObjectPtr_t> obstacles;
  // (joint, obstacle) pairs hpp would test but pairs.csv has for no link of that joint.
  std::vector<std::pair<hp::JointPtr_t, hp::CollisionObjectPtr_t>> removed;
  std::vector<std::string> dof_names;
  std::vector<std::pair<hp::size_type, int>> dof_rank;  // rank in hpp config, config size (1 or 2)
  struct Mimic {
    hp::size_type rank;
    size_t leader;  // index in dof_names
    double multiplier, offset;
  };
  std::vector<Mimic> mimics;  // URDF mimic joints, independent in Pinocchio's model: set from the leader
  hc::Configuration_t neutral;
  size_t robot_pairs = 0, obstacle_pairs = 0, extra_pairs = 0, triangles = 0;
  std::vector<std::vector<double>> segs;  // adcc order: q_a then q_b
};

hc::Configuration_t ToHpp(const Cell& c, const double* q) {
  hc::Configuration_t out = c.neutral;
  for (size_t i = 0; i < c.dof_rank.size(); ++i) {
    const auto [rank, size] = c.dof_rank[i];
    if (size == 1) {
      out[rank] = q[i];
    } else {  // continuous joint: (cos, sin)
      out[rank] = std::cos(q[i]);
      out[rank + 1] = std::sin(q[i]);
    }
  }
  for (const auto& m : c.mimics) out[m.rank] = m.multiplier * q[m.leader] + m.offset;
  return out;
}

Cell LoadCell(const fs::path& dir) {
  Cell c;
  c.dir = dir;
  c.name = dir.filename().string();
  const fs::path scene_path = dir / "scene.yaml";
  const YAML::Node scene = YAML::LoadFile(scene_path.string());
  c.robot = hp::Device::create(c.name);
  const YAML::Node robots = scene["robots"];
  if (!robots || robots.size() == 0) Fail(scene_path.string(), "robots: none");
  if (scene["moving_obstacles"] && scene["moving_obstacles"].size() > 0)
    Fail(scene_path.string(), "moving_obstacles are not supported by this benchmark");
  const bool named = robots.size() > 1;
  for (size_t i = 0; i < robots.size(); ++i) {
    const std::string field = "robots[" + std::to_string(i) + "]";
    const YAML::Node r = robots[i];
    const fs::path urdf = fs::absolute(dir / r["urdf"].as<std::string>());
    const std::string prefix = named ? r["name"].as<std::string>() + "/" : "";
    const std::string srdf = r["srdf"] ? ReadText(dir / r["srdf"].as<std::string>()) : "";
    hp::urdf::loadModelFromString(c.robot, 0, prefix, "anchor", AbsoluteMeshPaths(ReadText(urdf), urdf.parent_path()),
                                  srdf, Pose(r["base"], scene_path.string() + ": " + field + ".base"));
  }

  // Object names as adcc writes them: the link (body frame) a geometry belongs to.
  const auto& model = c.robot->model();
  hp::GeomModel& gm = c.robot->geomModel();
  std::map<std::string, std::vector<size_t>> geoms_of;  // link -> geometry indices
  std::map<std::string, hp::JointIndex> joint_of;
  for (size_t g = 0; g < gm.geometryObjects.size(); ++g) {
    const auto& go = gm.geometryObjects[g];
    const std::string link = model.frames[go.parentFrame].name;
    geoms_of[link].push_back(g);
    joint_of[link] = go.parentJoint;
    if (auto bvh = std::dynamic_pointer_cast<coal::BVHModelBase>(go.geometry)) c.triangles += bvh->num_tris;
  }

  // Obstacles, in the world frame.
  c.ps = hc::ProblemSolver::create();
  c.ps->robot(c.robot);
  coal::MeshLoader loader;
  std::map<std::string, size_t> obstacle_index;
  if (const YAML::Node obs = scene["obstacles"]) {
    for (size_t i = 0; i < obs.size(); ++i) {
      const std::string field = scene_path.string() + ": obstacles[" + std::to_string(i) + "]";
      const YAML::Node o = obs[i];
      const std::string name = o["name"].as<std::string>();
      hp::CollisionGeometryPtr_t geom;
      if (o["mesh"]) {
        const fs::path file = dir / o["mesh"]["file"].as<std::string>();
        const Eigen::Vector3d s = o["mesh"]["scale"] ? Vec3(o["mesh"]["scale"], field + ".mesh.scale") : Eigen::Vector3d::Ones();
        if (!fs::exists(file)) Fail(field + ".mesh.file", "'" + file.string() + "' not found");
        auto bvh = loader.load(file.string(), s);
        c.triangles += bvh->num_tris;
        geom = bvh;
      } else if (o["box"]) {
        const Eigen::Vector3d b = Vec3(o["box"], field + ".box");
        geom = std::make_shared<coal::Box>(b.x(), b.y(), b.z());
        c.triangles += 12;
      } else {
        Fail(field, "only mesh and box obstacles are supported by this benchmark");
      }
      c.ps->addObstacle(name, geom, Pose(o["pose"], field + ".pose"), true, true);
      obstacle_index[name] = c.obstacles.size();
      c.obstacles.push_back(c.ps->obstacle(name));
    }
  }

  // Pairs: exactly pairs.csv for robot-robot pairs; for robot-obstacle pairs hpp works per joint
  // (every body of a joint against an obstacle), so a joint is dropped for an obstacle only when
  // none of its links pairs with it, and the links it then tests in excess are counted.
  const auto rows = ReadCsv(dir / "pairs.csv");
  gm.removeAllCollisionPairs();  // not collisionPairs.clear(): it keeps the pair mapping, and adds then no-op
  std::set<std::pair<hp::JointIndex, size_t>> joint_obstacle;
  std::set<std::pair<std::string, size_t>> link_obstacle;
  for (size_t k = 1; k < rows.size(); ++k) {
    const std::string where = (dir / "pairs.csv").string() + ": line " + std::to_string(k + 1);
    if (rows[k].size() != 2) Fail(where, "expected 2 columns");
    std::string a = rows[k][0], b = rows[k][1];
    if (obstacle_index.count(a)) std::swap(a, b);
    if (!geoms_of.count(a)) Fail(where, "no robot link '" + a + "' with collision geometry in hpp's model");
    if (obstacle_index.count(b)) {
      joint_obstacle.insert({joint_of[a], obstacle_index[b]});
      link_obstacle.insert({a, obstacle_index[b]});
      ++c.obstacle_pairs;
      continue;
    }
    if (!geoms_of.count(b)) Fail(where, "no object '" + b + "'");
    for (size_t ga : geoms_of[a])
      for (size_t gb : geoms_of[b]) gm.addCollisionPair(::pinocchio::CollisionPair(ga, gb));
    ++c.robot_pairs;
  }
  c.robot->createGeomData();
  for (size_t j = 1; j < model.njoints; ++j)
    for (size_t o = 0; o < c.obstacles.size(); ++o) {
      std::vector<std::string> links;
      for (const auto& [link, jo] : joint_of)
        if (jo == j) links.push_back(link);
      if (links.empty()) continue;
      if (!joint_obstacle.count({j, o})) {
        c.removed.push_back({hp::Joint::create(c.robot, static_cast<hp::JointIndex>(j)), c.obstacles[o]});
      } else {
        for (const auto& l : links) c.extra_pairs += !link_obstacle.count({l, o});
      }
    }

  // Segments, and the map from adcc's dof order to hpp's configuration.
  const auto seg_rows = ReadCsv(dir / "segments.csv");
  if (seg_rows.empty()) Fail((dir / "segments.csv").string(), "empty");
  const auto& header = seg_rows[0];
  const size_t dof = (header.size() - 1) / 2;
  if (header.size() != 2 * dof + 1 || dof == 0) Fail((dir / "segments.csv").string(), "header: expected segment,a:...,b:...");
  c.neutral = ::pinocchio::neutral(model);
  for (size_t i = 0; i < dof; ++i) {
    const std::string name = header[1 + i].substr(2);
    c.dof_names.push_back(name);
    if (!model.existJointName(name)) Fail((dir / "segments.csv").string(), "dof '" + name + "' is no joint of hpp's model");
    const auto id = model.getJointId(name);
    c.dof_rank.push_back({model.idx_qs[id], model.nqs[id]});
  }
  // URDF mimic joints (adcc excludes them from the dof list).
  for (size_t i = 0; i < robots.size(); ++i) {
    const fs::path urdf = fs::absolute(dir / robots[i]["urdf"].as<std::string>());
    const std::string prefix = named ? robots[i]["name"].as<std::string>() + "/" : "";
    const std::string text = ReadText(urdf);
    for (size_t at = 0; (at = text.find("<joint", at)) != std::string::npos; ++at) {
      const size_t end = text.find("</joint>", at), m = text.find("<mimic", at);
      if (m == std::string::npos || m > end) continue;
      auto attr = [&](size_t from, const std::string& key) -> std::string {
        const size_t k = text.find(key + "=\"", from), close = text.find('>', from);
        if (k == std::string::npos || k > close) return "";
        const size_t v = k + key.size() + 2;
        return text.substr(v, text.find('"', v) - v);
      };
      const std::string name = prefix + attr(at, "name"), leader = prefix + attr(m, "joint");
      const auto it = std::find(c.dof_names.begin(), c.dof_names.end(), leader);
      if (!model.existJointName(name) || it == c.dof_names.end()) Fail(urdf.string(), "mimic joint '" + name + "': leader '" + leader + "' is no dof");
      const std::string mul = attr(m, "multiplier"), off = attr(m, "offset");
      const auto id = model.getJointId(name);
      c.mimics.push_back({model.idx_qs[id], static_cast<size_t>(it - c.dof_names.begin()),
                          mul.empty() ? 1.0 : Number(mul, urdf.string()), off.empty() ? 0.0 : Number(off, urdf.string())});
    }
  }
  if (static_cast<size_t>(model.nv) != dof + c.mimics.size())
    Fail(c.name, "hpp's model has " + std::to_string(model.nv) + " dof, segments.csv " + std::to_string(dof) + " + " +
                     std::to_string(c.mimics.size()) + " mimic");
  for (size_t k = 1; k < seg_rows.size(); ++k) {
    const std::string where = (dir / "segments.csv").string() + ": line " + std::to_string(k + 1);
    if (seg_rows[k].size() != 2 * dof + 1) Fail(where, "expected " + std::to_string(2 * dof + 1) + " columns");
    std::vector<double> s;
    for (size_t i = 1; i < seg_rows[k].size(); ++i) s.push_back(Number(seg_rows[k][i], where));
    c.segs.push_back(s);
  }
  return c;
}

template <class PV>
void AddObstacles(const Cell& c, PV& pv) {
  for (const auto& o : c.obstacles) pv->addObstacle(o);
  for (const auto& [j, o] : c.removed) pv->removeObstacleFromJoint(j, o);
}

struct Row {
  std::string cell, checker;
  size_t segments = 0, colliding_truth = 0, said_colliding = 0, missed = 0, unconfirmed = 0;
  double ms_per_segment = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> args = {{"cells", ""}, {"adcc", ""}, {"only", ""},
                                             {"samples", "2000"}, {"progressive-tolerance", "1e-3"}, {"debug", "-1"}, {"out", "bench/results/peer_hpp"}};
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i];
    if (k.rfind("--", 0) != 0 || !args.count(k.substr(2))) {
      std::fprintf(stderr, "unknown option '%s'\n", argv[i]);
      return 2;
    }
    args[k.substr(2)] = argv[i + 1];
  }
  if (args["cells"].empty() || args["adcc"].empty()) {
    std::fprintf(stderr, "usage: %s --cells DIR --adcc PATH [--only a,b] [--samples N] [--out PREFIX]\n", argv[0]);
    return 2;
  }
  const size_t samples = std::stoul(args["samples"]);
  const double progressive_tolerance = std::stod(args["progressive-tolerance"]);
  std::set<std::string> only;
  {
    std::stringstream ss(args["only"]);
    for (std::string s; std::getline(ss, s, ',');) only.insert(s);
  }
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(args["cells"]))
    if (fs::exists(e.path() / "scene.yaml") && fs::exists(e.path() / "segments.csv") &&
        (only.empty() || only.count(e.path().filename().string())))
      dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) {
    std::fprintf(stderr, "%s: no cell folders (scene.yaml + segments.csv)\n", args["cells"].c_str());
    return 2;
  }

  std::vector<Row> rows;
  std::vector<std::string> notes, skipped;
  for (const fs::path& dir : dirs) {
    Cell c;
    try {
      c = LoadCell(dir);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skip %s: %s\n", dir.filename().c_str(), e.what());
      skipped.push_back(dir.filename().string() + ": " + e.what());
      continue;
    }
    const size_t n = c.segs.size(), dof = c.dof_names.size();
    std::fprintf(stderr, "%s: %zu dof, %zu triangles, pairs %zu robot + %zu obstacle (+%zu link-obstacle in excess), %zu segments\n",
                 c.name.c_str(), dof, c.triangles, c.robot_pairs, c.obstacle_pairs, c.extra_pairs, n);
    if (const long dbg = std::stol(args["debug"]); dbg >= 0) {
      // Distances hpp's model sees at q_a of segment dbg, per robot pair.
      auto& gm = c.robot->geomModel();
      auto& gd = c.robot->geomData();
      auto& data = c.robot->data();
      const hc::Configuration_t q = ToHpp(c, c.segs.at(dbg).data());
      ::pinocchio::updateGeometryPlacements(c.robot->model(), data, gm, gd, q);
      ::pinocchio::computeDistances(gm, gd);
      for (size_t i = 0; i < gm.collisionPairs.size(); ++i)
        std::fprintf(stderr, "  pair %s %s active %d distance %g\n",
                     gm.geometryObjects[gm.collisionPairs[i].first].name.c_str(),
                     gm.geometryObjects[gm.collisionPairs[i].second].name.c_str(), int(gd.activeCollisionPairs[i]),
                     gd.distanceResults[i].min_distance);
    }
    auto sm = c.ps->problem()->steeringMethod();
    std::vector<hc::PathPtr_t> paths;
    for (const auto& s : c.segs) paths.push_back((*sm)(ToHpp(c, s.data()), ToHpp(c, s.data() + dof)));

    // Ground truth: dense static checks.
    auto cv = hc::CollisionValidation::create(c.robot);
    AddObstacles(c, cv);
    auto collides = [&](const hc::Configuration_t& q) {
      hc::ValidationReportPtr_t report;
      return !cv->validate(q, report);
    };
    std::vector<char> truth(n, 0);
    const auto t_gt = Clock::now();
    for (size_t k = 0; k < n; ++k) {
      const auto& s = c.segs[k];
      for (size_t i = 0; i <= samples && !truth[k]; ++i) {
        const double t = static_cast<double>(i) / samples;
        std::vector<double> q(dof);
        for (size_t d = 0; d < dof; ++d) q[d] = s[d] + t * (s[dof + d] - s[d]);
        truth[k] = collides(ToHpp(c, q.data()));
      }
    }
    const double gt_s = std::chrono::duration<double>(Clock::now() - t_gt).count();

    // hpp's continuous validations.
    struct Verdicts {
      std::string name;
      std::vector<char> colliding;
      std::vector<hc::Configuration_t> witness;
      double ms = 0;
    };
    std::vector<Verdicts> results;
    for (const std::string type : {"Dichotomy", "Progressive"}) {
      hc::PathValidationPtr_t pv;
      if (type == "Dichotomy") {
        auto d = hc::continuousValidation::Dichotomy::create(c.robot, 0);
        AddObstacles(c, d);
        pv = d;
      } else {
        // Progressive refuses tolerance 0 (it steps by (distance + tolerance) / velocity bound).
        auto p = hc::continuousValidation::Progressive::create(c.robot, progressive_tolerance);
        AddObstacles(c, p);
        pv = p;
      }
      Verdicts v{"hpp " + type, std::vector<char>(n), std::vector<hc::Configuration_t>(n)};
      const auto t0 = Clock::now();
      for (size_t k = 0; k < n; ++k) {
        hc::PathPtr_t valid;
        hc::PathValidationReportPtr_t report;
        v.colliding[k] = !pv->validate(paths[k], false, valid, report);
        if (v.colliding[k] && report) {
          bool ok = false;
          v.witness[k] = paths[k]->eval(report->parameter, ok);
          if (!ok) v.witness[k].resize(0);
        }
      }
      v.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      results.push_back(std::move(v));
    }

    // adcc on the same segments, the default checker and refined.
    // default: what a user gets without --method (epsilon 1e-3); refined e=0: the same semantics as
    // hpp's tolerance 0 (plain overlap). A 1 s budget per segment, as the OMPL peer benchmark.
    for (const auto& [label, method] : std::vector<std::pair<std::string, std::string>>{
             {"adcc default", "--max-seconds 1"}, {"adcc refined e=0", "--method refined --epsilon 0 --max-seconds 1"}}) {
      Verdicts v{label, std::vector<char>(n), std::vector<hc::Configuration_t>(n)};
      const auto r = RunAdcc(args["adcc"], dir / "scene.yaml", method, c.segs, fs::temp_directory_path() / ("peer_hpp_" + c.name + ".txt"));
      for (size_t k = 0; k < n; ++k) {
        if (r[k].verdict != "free" && r[k].verdict != "colliding")
          notes.push_back(c.name + " segment " + std::to_string(k) + ": " + v.name + " " + r[k].verdict);
        v.colliding[k] = r[k].verdict != "free";
        v.ms += r[k].time_ms;
        if (r[k].witness.size() == dof) v.witness[k] = ToHpp(c, r[k].witness.data());
      }
      results.push_back(std::move(v));
    }

    // A witness that hpp's static check confirms makes the segment colliding too.
    for (const auto& v : results)
      for (size_t k = 0; k < n; ++k)
        if (v.colliding[k] && !truth[k] && v.witness[k].size() > 0 && collides(v.witness[k])) truth[k] = 1;
    const size_t n_colliding = std::count(truth.begin(), truth.end(), 1);
    std::fprintf(stderr, "  ground truth: %zu of %zu colliding (%zu samples per segment, %.1f s)\n", n_colliding, n,
                 samples, gt_s);
    for (const auto& v : results) {
      Row row{c.name, v.name, n, n_colliding};
      for (size_t k = 0; k < n; ++k) {
        row.said_colliding += v.colliding[k];
        row.missed += truth[k] && !v.colliding[k];
        row.unconfirmed += !truth[k] && v.colliding[k];
      }
      row.ms_per_segment = v.ms / n;
      std::string which;
      for (size_t k = 0; k < n; ++k)
        if (truth[k] != v.colliding[k]) which += " " + std::to_string(k) + (truth[k] ? "(missed)" : "");
      std::fprintf(stderr, "  %-14s %9.3f ms/segment  colliding %3zu  missed %zu  unconfirmed %zu%s%s\n", v.name.c_str(),
                   row.ms_per_segment, row.said_colliding, row.missed, row.unconfirmed, which.empty() ? "" : ":",
                   which.c_str());
      rows.push_back(row);
    }
  }

  // Tables: ratios against hpp's Dichotomy on the same cell, measured in this run.
  const std::string out = args["out"];
  fs::create_directories(fs::path(out).parent_path());
  std::ofstream csv(out + ".csv"), md(out + ".md");
  csv << "cell,checker,segments,colliding_truth,said_colliding,missed,unconfirmed,ms_per_segment,ratio_to_dichotomy\n";
  md << "# hpp-core peer benchmark\n\nhpp-core 9.0.2 (cmeel wheels, bench/peers/hpp/requirements.txt), continuous validation: Dichotomy at "
        "tolerance 0, Progressive at tolerance "
     << progressive_tolerance
     << " (it refuses 0; it then allows that penetration), against `adcc check` (default method, and `--method refined`) on the same segments, in one run. "
        "Ground truth: hpp's static collision validation at "
     << samples
     << "+1 evenly spaced configurations per segment, plus any checker's witness configuration it confirms. "
        "*missed*: said free, truly colliding. *unconfirmed*: said colliding where no sample or witness collides "
        "(adcc's default counts pairs closer than epsilon = 1e-3 as colliding; refined e=0 and Dichotomy test plain overlap). "
        "adcc times are the per-segment `time_ns` of `adcc check --json` (checking only; the scene is compiled once per run), "
        "hpp's the wall time of `PathValidation::validate` per segment; single thread.\n\n"
        "| cell | checker | segments | colliding | said colliding | missed | unconfirmed | ms / segment | x Dichotomy |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    double base = 0;
    for (const Row& b : rows)
      if (b.cell == r.cell && b.checker == "hpp Dichotomy") base = b.ms_per_segment;
    const double ratio = base > 0 ? r.ms_per_segment / base : 0;
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%zu,%zu,%zu,%zu,%zu,%.4f,%.4f\n", r.cell.c_str(), r.checker.c_str(), r.segments,
                  r.colliding_truth, r.said_colliding, r.missed, r.unconfirmed, r.ms_per_segment, ratio);
    csv << line;
    std::snprintf(line, sizeof line, "| %s | %s | %zu | %zu | %zu | %zu | %zu | %.3f | %.3f |\n", r.cell.c_str(),
                  r.checker.c_str(), r.segments, r.colliding_truth, r.said_colliding, r.missed, r.unconfirmed,
                  r.ms_per_segment, ratio);
    md << line;
  }
  if (!skipped.empty()) {
    md << "\nCells not run:\n\n";
    for (const auto& s : skipped) md << "- " << s << "\n";
  }
  if (!notes.empty()) {
    md << "\nNot decided (counted as colliding):\n\n";
    for (const auto& s : notes) md << "- " << s << "\n";
  }
  std::fprintf(stderr, "wrote %s.md and %s.csv\n", out.c_str(), out.c_str());
  return 0;
}
