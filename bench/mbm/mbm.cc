// MotionBenchMaker (Chamzas et al., RA-L 2022): the 7 Panda scenarios, 100 problems each, every
// problem its own MoveIt PlanningScene and MotionPlanRequest, read as written (docs/moveit.md).
// Per problem, with the same sampler seeds for every method (SeededSampler):
//   A-SBL          adcc's SBL with certified edges (the refined checker), in process;
//   certified      adcc::ompl::CertifiedPlanner around OMPL's RRTConnect;
//   OMPL f=0.005   OMPL's RRTConnect, FCL state checks on the exact primitives, DiscreteMotionValidator
//                  at MoveIt's default longest valid segment fraction;
//   OMPL f=0.01    the same at OMPL's default.
// World load: adcc compiles the Panda once and puts each world into it (CompileWorld); the OMPL
// side builds FCL objects of the world's primitives. Both parse the same YAML files, counted in
// both. Every returned path is simplified the same way (OMPL's shortcutPath with each method's
// own motion validator: certified for adcc, sampled for OMPL), then checked by an independent
// dense check: FCL's exact boxes and cylinders against the robot's meshes, every
// `--dense` radians of the largest joint step, self pairs included.
//
//   build/bench/adcc_bench_mbm [--problems 100] [--scenarios a,b] [--time 10] [--seed 1]
//                              [--dense 0.0005] [--out mbm]
// writes bench/results/<out>.{md,csv} and <out>.png (plot_mbm.py).
#include <fcl/narrowphase/collision.h>
#include <yaml-cpp/yaml.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adcc/client/remote_path_checker.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/cell_certificate.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/ompl/certified_planner.h"
#include "adcc/ompl/motion_validator.h"
#include "adcc/ompl/state_validity_checker.h"
#include "adcc/planner/local_path_checker.h"
#include "adcc/planner/sbl_planner.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_digest.h"
#include "adcc/scene/scene_file.h"
#include "adcc/scene/world_compiler.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"
#include "support/fcl_checker.h"
#include "support/bench_daemon.h"
#include "support/mbm_set.h"

namespace {

using namespace adcc;
namespace fs = std::filesystem;
namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;
using json = nlohmann::json;

// ---- the independent side: FCL on the exact primitives --------------------------------------

// The primitives of a planning scene's objects, as FCL shapes in the world frame. The scene
// file is read here a second time with yaml-cpp's own reading of the fields (independent of
// adcc's reader and of its shapes).
struct FclWorld {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<std::string> names;  // the collision object's id, per FCL object
};

Pose PoseOfYaml(const YAML::Node& p) {
  Pose X = Pose::Identity();
  if (p["position"]) X.translation() = Vec3(p["position"][0].as<double>(), p["position"][1].as<double>(), p["position"][2].as<double>());
  if (p["orientation"]) {
    const auto& o = p["orientation"];
    X.linear() = Eigen::Quaterniond(o[3].as<double>(), o[0].as<double>(), o[1].as<double>(), o[2].as<double>())
                     .normalized()
                     .toRotationMatrix();
  }
  return X;
}

FclWorld LoadFclWorld(const std::string& scene_file) {
  FclWorld w;
  const YAML::Node root = YAML::LoadFile(scene_file);
  for (const auto& o : root["world"]["collision_objects"]) {
    const std::string id = o["id"].as<std::string>();
    const Pose X_WO = o["pose"] ? PoseOfYaml(o["pose"]) : Pose::Identity();
    for (size_t i = 0; i < o["primitives"].size(); ++i) {
      const auto& prim = o["primitives"][i];
      const std::string type = prim["type"].as<std::string>();
      const auto& d = prim["dimensions"];
      std::shared_ptr<fcl::CollisionGeometryd> g;
      if (type == "box") g = std::make_shared<fcl::Boxd>(d[0].as<double>(), d[1].as<double>(), d[2].as<double>());
      else if (type == "cylinder") g = std::make_shared<fcl::Cylinderd>(d[1].as<double>(), d[0].as<double>());
      else if (type == "sphere") g = std::make_shared<fcl::Sphered>(d[0].as<double>());
      else if (type == "cone") g = std::make_shared<fcl::Coned>(d[1].as<double>(), d[0].as<double>());
      else throw std::runtime_error(scene_file + ": primitive " + type + " has no FCL shape here");
      const Pose X = X_WO * PoseOfYaml(o["primitive_poses"][i]);
      auto obj = std::make_unique<fcl::CollisionObjectd>(g, X.linear(), X.translation());
      obj->computeAABB();
      w.objects.push_back(std::move(obj));
      w.names.push_back(id);
    }
  }
  return w;
}

// The robot's link meshes (the URDF's, as adcc loaded them: meshes are not tessellated) as FCL
// BVHs, its self pairs (the candidate robot-robot pairs), and the links allowed to touch an
// object (none in MotionBenchMaker). Built once; the world changes per problem.
class FclRobot {
 public:
  explicit FclRobot(const CompiledScene& robot) : robot_(robot) {
    for (size_t o = 0; o < robot.objects().size(); ++o)
      links_.push_back(std::make_unique<fcl::CollisionObjectd>(bench::FclMeshOf(robot, o)));
    for (const auto& p : robot.pairs()) self_.emplace_back(p.a, p.b);  // every candidate, pruned ones too
  }
  // The first colliding pair at q ("link - object"), or "".
  std::string Collision(const double* q, const FclWorld& world) {
    ForwardKinematics(robot_, q, X_);
    for (size_t o = 0; o < links_.size(); ++o) {
      const Pose& X = X_[robot_.objects()[o].frame];
      links_[o]->setTransform(X.linear(), X.translation());
      links_[o]->computeAABB();
    }
    const fcl::CollisionRequestd req;
    for (size_t o = 0; o < links_.size(); ++o)
      for (size_t k = 0; k < world.objects.size(); ++k) {
        if (!links_[o]->getAABB().overlap(world.objects[k]->getAABB())) continue;
        fcl::CollisionResultd res;
        if (fcl::collide(links_[o].get(), world.objects[k].get(), req, res) > 0)
          return std::string(robot_.object_name(o)) + " - " + world.names[k];
      }
    for (const auto& [a, b] : self_) {
      fcl::CollisionResultd res;
      if (fcl::collide(links_[a].get(), links_[b].get(), req, res) > 0)
        return std::string(robot_.object_name(a)) + " - " + std::string(robot_.object_name(b));
    }
    return "";
  }

 private:
  const CompiledScene& robot_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> links_;
  std::vector<std::pair<uint32_t, uint32_t>> self_;
  std::vector<Pose> X_;
};

// Dense check of a path: every `step` radians of the largest joint change; the first hit.
std::string DenseCollision(FclRobot& robot, const FclWorld& world, const std::vector<Config>& path, double step) {
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Config d = path[i + 1] - path[i];
    const int n = std::max(1, int(std::ceil(d.cwiseAbs().maxCoeff() / step)));
    for (int j = 0; j <= n; ++j) {
      const Config q = path[i] + (double(j) / n) * d;
      std::string hit = robot.Collision(q.data(), world);
      if (!hit.empty()) return hit + " at segment " + std::to_string(i) + ", t = " + std::to_string(double(j) / n);
    }
  }
  return "";
}

// ---- one problem, four methods ----------------------------------------------------------------

struct Result {
  std::string scenario;
  int problem = 0;
  std::string method;
  bool valid = true;
  std::string invalid_reason;
  bool solved = false;
  double plan_ms = 0, load_ms = 0, simplify_ms = 0, length = 0;
  double world_ms = 0;       // adcc: CompileWorld alone (the robot compiled once), within load_ms
  double whole_hash_ms = 0;  // adcc: a SHA-256 of the whole world blob (the id before chunk reuse), not in load_ms
  bool certified = false;    // adcc's refined checker, epsilon 0, calls the simplified path free
  std::string not_certified;  // when not: the verdict, its witness or the work it did
  std::string dense_hit;     // the independent check's first collision, or ""
  // certified RRTConnect: where its time went (CertifiedPlanner::Statistics)
  double certify_ms = 0;
  uint64_t candidates = 0, repairs = 0, restarts = 0;
  uint64_t state_checks = 0;  // isValid calls (OMPL's state validity checker), RRTConnect methods
};

// OMPL seeds its generators once per process (RNG::setSeed refuses once one exists), so per
// problem and method the bench seeds the state samplers itself: the n-th sampler a method's
// planning allocates gets the same seed in every method, and RRTConnect's trees grow from the
// same samples until the methods' checks disagree (a paired comparison).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// Counts the isValid calls of the checker it wraps.
class CountingValidityChecker final : public ob::StateValidityChecker {
 public:
  CountingValidityChecker(const ob::SpaceInformationPtr& si, std::function<bool(const ob::State*)> inner)
      : ob::StateValidityChecker(si), inner_(std::move(inner)) {}
  CountingValidityChecker(const ob::SpaceInformationPtr& si, const ob::StateValidityCheckerPtr& inner)
      : CountingValidityChecker(si, [inner](const ob::State* st) { return inner->isValid(st); }) {}
  bool isValid(const ob::State* state) const override {
    ++calls;
    return inner_(state);
  }
  mutable std::atomic<uint64_t> calls{0};

 private:
  std::function<bool(const ob::State*)> inner_;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

std::string Fmt(double v, int digits = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// What one state check costs each side (OMPL's isValid): adcc's certified state check (the
// path checker's IsFree, what adcc's StateValidityChecker asks) against FCL on the exact
// primitives, on random states of a scenario's first problem.
struct StateCost {
  size_t states = 0, adcc_free = 0, fcl_free = 0, adcc_free_fcl_colliding = 0;
  double adcc_us = 0, fcl_us = 0;
  double value_us = 0;       // the same verdicts from GREEDY-DIST's value per pair (StateByValues)
  size_t value_free = 0;
};
std::map<std::string, StateCost> g_state_costs;

// A state check from GREEDY-DIST's value per pair, as CheckState decided before it asked for the
// verdict alone: each candidate pair's cell certificate where it holds q, else GreedyDistance with
// threshold epsilon + mu, free when every pair's bound is above 0 (PairEta > 0). Built from the
// public queries, for the before/after of the state-check table.
bool StateByValues(const CompiledScene& scene, const Config& q, const CheckOptions& o) {
  static thread_local std::vector<Pose> X;
  static thread_local DistanceWorkspace ws;
  ForwardKinematics(scene, q.data(), X);
  const double threshold = o.epsilon + o.clearance;
  const bool cells = o.use_cells && threshold <= scene.cell_threshold();
  const auto pairs = scene.pairs_for(threshold);
  for (uint32_t p = 0; p < pairs.size(); ++p) {
    if (cells) {
      const double level = CellLevelAt(scene, p, q.data());
      if (level >= threshold && level > o.clearance) continue;
    }
    const Pose X_AB = ObjectPose(scene, X, pairs[p].a).inverse() * ObjectPose(scene, X, pairs[p].b);
    CheckStats c;
    if (GreedyDistance(scene, pairs[p].a, pairs[p].b, X_AB, threshold, c, ws) > o.clearance) continue;
    return false;
  }
  return true;
}

const std::vector<std::string> kMethods = {"A-SBL", "certified RRTConnect", "OMPL f=0.005", "OMPL f=0.01"};
// --methods only: certified RRTConnect's first candidate alone (RRTConnect, adcc's state checks,
// DiscreteMotionValidator at its fraction 0.01, nothing certified), to split its cost.
const std::string kSampledAdcc = "sampled f=0.01 adcc states";
const std::string kBaseline = "OMPL f=0.005";
// --daemon-scenario: the adcc methods again, every check answered by adccd (RemotePathChecker;
// milestones too), each world sent as a world update to the robot uploaded once.
const std::string kViaDaemon = " via adccd";
const std::vector<std::string> kDaemonMethods = {"A-SBL via adccd", "certified RRTConnect via adccd"};
std::vector<std::string> AllMethods() {
  std::vector<std::string> all = kMethods;
  all.push_back(kSampledAdcc);
  all.insert(all.end(), kDaemonMethods.begin(), kDaemonMethods.end());
  return all;
}

void Report(const std::vector<Result>& rows, const std::string& command, double limit, double dense,
            const std::string& out, double robot_compile_ms, const std::map<std::string, double>& full_compile_ms) {
  std::ostringstream md, csv;
  csv << "scenario,problem,method,valid,solved,plan_ms,load_ms,world_ms,simplify_ms,length,certified,dense_colliding,"
         "dense_hit,invalid_reason,certify_ms,candidates,repairs,restarts,state_checks,whole_hash_ms\n";
  for (const Result& r : rows)
    csv << r.scenario << "," << r.problem << "," << r.method << "," << r.valid << "," << r.solved << ","
        << Fmt(r.plan_ms, 3) << "," << Fmt(r.load_ms, 3) << "," << Fmt(r.world_ms, 3) << "," << Fmt(r.simplify_ms, 3) << "," << Fmt(r.length, 4)
        << "," << r.certified << "," << !r.dense_hit.empty() << ",\"" << r.dense_hit << "\",\"" << r.invalid_reason
        << "\"," << Fmt(r.certify_ms, 3) << "," << r.candidates << "," << r.repairs << "," << r.restarts << "," << r.state_checks << "," << Fmt(r.whole_hash_ms, 3) << "\n";
  md << "# MotionBenchMaker Panda problems: certified planning against sampled checking\n\n"
     << "Machine: " << bench::CpuName() << " (2 cores, shared with other jobs; one thread). Command: `" << command
     << "`.\n\n"
     << "Each problem is its own MoveIt `PlanningScene` and `MotionPlanRequest` YAML, read as written "
        "(docs/moveit.md). Methods, the same seeds per problem (OMPL's state samplers seeded per problem and method, so RRTConnect grows from the same samples in every method until their checks disagree; A-SBL its own seed): **A-SBL** (adcc, certified edges); **certified "
        "RRTConnect** (`adcc::ompl::CertifiedPlanner` around OMPL's RRTConnect); **OMPL f=0.005 / 0.01** "
        "(RRTConnect, FCL state checks on the exact primitives, `DiscreteMotionValidator` at that longest valid "
        "segment fraction; MoveIt's default is 0.005). Time limit "
     << Fmt(limit, 0)
     << " s. **World load**: parsing the two YAML files (once each) plus, for adcc, `CompileWorld` into the Panda "
        "compiled once ("
     << Fmt(robot_compile_ms, 0) << " ms, not counted per problem) and, for OMPL, FCL objects of the primitives. "
     << "**Length**: joint-space length after the same simplification (OMPL's `shortcutPath`, each method's own "
        "motion validator). **Colliding**: returned paths an independent dense check hits (FCL's exact boxes and "
        "cylinders against the robot meshes and self pairs, every "
     << dense
     << " rad of the largest joint step). **Not cert.**: simplified paths adcc's refined checker (epsilon 0) does "
        "not certify. Ratios are medians over the scenario against " << kBaseline << " in the same run. **via adccd** "
        "(one scenario, `--daemon-scenario`): the adcc methods with every check answered by a local adccd (one "
        "worker) through `RemotePathChecker` (with `--daemon-local-states 1` states and milestones are checked on a "
        "local copy of the daemon's blob, motions by the daemon); the Panda's robot part uploaded once, each "
        "problem's world sent as a world update (`Client::UploadWorld`, its round trip is the world load).\n\n";
  if (!full_compile_ms.empty()) {
    md << "Full compile of robot + world per problem, the way before one-robot-many-worlds (median of the first "
          "problems measured): ";
    bool first = true;
    for (const auto& [s, ms] : full_compile_ms) md << (first ? "" : ", ") << s << " " << Fmt(ms, 0) << " ms", first = false;
    md << ".\n\n";
  }
  std::vector<std::string> scenarios;
  for (const Result& r : rows)
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end()) scenarios.push_back(r.scenario);
  md << "| scenario | method | valid | solved | median ms | p95 ms | world load ms (median) | median ms + load | "
        "ratio | ratio with load | length (median) | colliding | not cert. |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& s : scenarios) {
    std::map<std::string, double> med, med_load;
    for (const std::string& m : AllMethods()) {
      std::vector<double> t, tl;
      for (const Result& r : rows)
        if (r.scenario == s && r.method == m && r.valid) t.push_back(r.plan_ms), tl.push_back(r.plan_ms + r.load_ms);
      med[m] = Quantile(t, 0.5), med_load[m] = Quantile(tl, 0.5);
    }
    for (const std::string& m : AllMethods()) {
      int valid = 0, solved = 0, colliding = 0, uncert = 0;
      std::vector<double> t, load, len;
      for (const Result& r : rows) {
        if (r.scenario != s || r.method != m) continue;
        load.push_back(r.load_ms);
        if (!r.valid) continue;
        ++valid;
        t.push_back(r.plan_ms);
        if (!r.solved) continue;
        ++solved;
        len.push_back(r.length);
        colliding += !r.dense_hit.empty();
        uncert += !r.certified;
      }
      if (t.empty()) continue;
      const double base = med[kBaseline], base_l = med_load[kBaseline];
      md << "| " << s << " | " << m << " | " << valid << " | " << solved << " | " << Fmt(Quantile(t, 0.5)) << " | "
         << Fmt(Quantile(t, 0.95)) << " | " << Fmt(Quantile(load, 0.5), 2) << " | " << Fmt(med_load[m]) << " | "
         << (base > 0 ? Fmt(med[m] / base, 2) + "x" : "-") << " | "
         << (base_l > 0 ? Fmt(med_load[m] / base_l, 2) + "x" : "-") << " | " << Fmt(Quantile(len, 0.5), 2) << " | "
         << colliding << " | " << uncert << " |\n";
    }
  }
  md << "| all | VAMP (reference: published, AMD Ryzen 9 7950X, SIMD sphere models, fixed-resolution checks, not "
        "certified) | 699 | 699 | 0.035 | - | - | - | - | - | - | - | - |\n";
  {
    // Where certified RRTConnect's time goes: the wrapped planner's sampled candidates and
    // repairs against adcc's certifications, and how often a candidate is rejected.
    md << "\n**Where certified RRTConnect's time goes** (medians over the solved problems; *sampled* is planning "
          "time outside the certifications: the sampled first candidate and any repairs, a certified repair's edge checks included; *certify* is the checks of whole candidate paths):\n\n"
          "| scenario | median ms | sampled ms | certify ms | problems repaired | median ms, not repaired | "
          "median ms, repaired | OMPL f=0.01 median ms |\n|---|---|---|---|---|---|---|---|\n";
    for (const std::string& s : scenarios) {
      std::vector<double> t, sampled, cert, t_clean, t_rep, f01;
      for (const Result& r : rows) {
        if (r.scenario != s || !r.valid) continue;
        if (r.method == "OMPL f=0.01") f01.push_back(r.plan_ms);
        if (r.method != "certified RRTConnect" || !r.solved) continue;
        t.push_back(r.plan_ms);
        sampled.push_back(r.plan_ms - r.certify_ms);
        cert.push_back(r.certify_ms);
        (r.repairs == 0 ? t_clean : t_rep).push_back(r.plan_ms);
      }
      if (t.empty()) continue;
      md << "| " << s << " | " << Fmt(Quantile(t, 0.5)) << " | " << Fmt(Quantile(sampled, 0.5)) << " | "
         << Fmt(Quantile(cert, 0.5), 2) << " | " << t_rep.size() << " of " << t.size() << " | "
         << Fmt(Quantile(t_clean, 0.5)) << " | " << (t_rep.empty() ? "-" : Fmt(Quantile(t_rep, 0.5))) << " | "
         << Fmt(Quantile(f01, 0.5)) << " |\n";
    }
  }
  md << "\n**Replacing the world** of the compiled Panda (`CompileWorld` alone, parse excluded), median / p95 "
        "per scenario, and in brackets the median of a SHA-256 of the same whole blob, timed right after (what "
        "the id cost before it reused the robot's chunk digests, scene/detail/blob_id.h): ";
  {
    std::string adcc_method;  // one in-process adcc method: each problem's world compiled once
    for (const Result& r : rows)
      if (adcc_method.empty() && r.method.rfind("OMPL", 0) != 0 && r.method.find(kViaDaemon) == std::string::npos)
        adcc_method = r.method;
    bool first = true;
    for (const std::string& s : scenarios) {
      std::vector<double> w, h;
      for (const Result& r : rows)
        if (r.scenario == s && r.method == adcc_method) w.push_back(r.world_ms), h.push_back(r.whole_hash_ms);
      md << (first ? "" : ", ") << s << " " << Fmt(Quantile(w, 0.5), 2) << " / " << Fmt(Quantile(w, 0.95), 2)
         << " ms (" << Fmt(Quantile(h, 0.5), 2) << ")";
      first = false;
    }
    md << ".\n\n";
  }
  if (!g_state_costs.empty()) {
    md << "**State checks** (OMPL's isValid; the first problem of each scenario, random states in the joint limits): "
          "adcc's certified check (every candidate pair farther apart than epsilon = 1 mm; the obstacles exact shapes, "
          "or circumscribed triangles with --tessellate 1) "
          "against FCL's boolean check on the exact primitives, per state (the fastest of 5 rounds, run in turn). *by values*: the same verdicts from "
          "GREEDY-DIST's value per pair (each pair's cell certificate, else `GreedyDistance` > 0), as state checks "
          "were decided before they asked for the verdict alone (`SeparatedBeyond`, root spheres first: "
          "docs/checker.md), timed in the same run.\n\n"
          "| scenario | states | adcc us | by values us | adcc / by values | FCL us | adcc / FCL | free by adcc | free by "
          "values | free by FCL | adcc free, FCL colliding |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [sc, c] : g_state_costs)
      md << "| " << sc << " | " << c.states << " | " << Fmt(c.adcc_us) << " | " << Fmt(c.value_us) << " | "
         << Fmt(c.adcc_us / c.value_us, 2) << "x | " << Fmt(c.fcl_us) << " | " << Fmt(c.adcc_us / c.fcl_us, 2) << "x | "
         << c.adcc_free << " | " << c.value_free << " | " << c.fcl_free << " | " << c.adcc_free_fcl_colliding << " |\n";
    md << "\n";
  }
  // Invalid problems and colliding paths, named.
  md << "Invalid problems (start or goal in collision by FCL's exact check, which pair):\n\n";
  bool any = false;
  for (const Result& r : rows)
    if (!r.valid && r.method == kMethods[0]) md << "- " << r.scenario << " " << r.problem << ": " << r.invalid_reason << "\n", any = true;
  if (!any) md << "- none\n";
  md << "\nReturned paths that collide (independent dense check):\n\n";
  any = false;
  for (const Result& r : rows)
    if (!r.dense_hit.empty()) md << "- " << r.scenario << " " << r.problem << ", " << r.method << ": " << r.dense_hit << "\n", any = true;
  if (!any) md << "- none\n";
  // An adcc path the epsilon-0 check does not certify is not a miss by itself (the planner
  // certified it at its own epsilon; the check has a 10 s budget), but it says which.
  md << "\nReturned adcc paths that the epsilon-0 check does not certify:\n\n";
  any = false;
  for (const Result& r : rows)
    if (r.solved && !r.certified && r.method.rfind("OMPL", 0) != 0)
      md << "- " << r.scenario << " " << r.problem << ", " << r.method << ": " << r.not_certified << "\n", any = true;
  if (!any) md << "- none\n";
  bench::Write(out + ".md", md.str());
  bench::Write(out + ".csv", csv.str());
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"problems", "100"}, {"scenarios", ""}, {"time", "10"}, {"seed", "1"}, {"dense", "0.0005"},
                           {"out", "mbm"}, {"full-compiles", "2"}, {"daemon-scenario", ""}, {"from", "1"}, {"ompl-log", "none"}, {"daemon-local-states", "0"}, {"tessellate", "0"}, {"methods", ""}, {"certified", ""}},
                          "[--problems N (per scenario)] [--scenarios a,b] [--time S] [--seed S] [--dense RAD] "
                          "[--out NAME] [--full-compiles N (per scenario, the old way, for the record)] "
                          "[--daemon-scenario NAME (its problems also planned through adccd)] [--from K (first problem)] [--ompl-log none|debug] [--daemon-local-states 1 (via adccd: states and "
                          "milestones checked on a local copy of the daemon's blob)] [--tessellate 1 (adcc's obstacles as circumscribed triangles, "
                          "not exact primitives: the A/B of issue 32 item 2)] [--methods a,b (of the four, or 'sampled f=0.01 adcc states': certified RRTConnect's first candidate alone)] [--certified key=value,... (CertifiedPlannerOptions: simplify, fraction, repair_factor, certified_repair_depth, min_repair_seconds)]");
  std::signal(SIGINT, bench::OnStopSignal);
  std::signal(SIGTERM, bench::OnStopSignal);
  ::ompl::msg::setLogLevel(args["ompl-log"] == "debug" ? ::ompl::msg::LOG_DEBUG : ::ompl::msg::LOG_NONE);
  const auto mbm = bench::MbmSet::Unpack();
  if (!mbm) return 0;
  const int problems = std::stoi(args["problems"]), full_compiles = std::stoi(args["full-compiles"]);
  const double limit = std::stod(args["time"]), dense = std::stod(args["dense"]);
  const uint64_t seed = std::stoull(args["seed"]);
  ::ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));  // the other generators (simplifiers), once
  std::string command = "build/bench/adcc_bench_mbm";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

  std::vector<std::string> scenarios = bench::MbmSet::Scenarios();
  if (!args["scenarios"].empty()) scenarios = bench::Split(args["scenarios"]);
  adcc::ompl::CertifiedPlannerOptions certified_options;
  for (const std::string& kv : bench::Split(args["certified"])) {
    // --certified key=value,...: CertifiedPlannerOptions for the A/B runs of bench/results/mbm_tuning.md
    if (kv.empty()) continue;
    const size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const double v = eq == std::string::npos ? 0 : std::stod(kv.substr(eq + 1));
    if (key == "simplify") certified_options.simplify = v != 0;
    else if (key == "fraction") certified_options.fraction = v;
    else if (key == "repair_factor") certified_options.repair_factor = v;
    else if (key == "certified_repair_depth") certified_options.certified_repair_depth = int(v);
    else if (key == "min_repair_seconds") certified_options.min_repair_seconds = v;
    else {
      std::fprintf(stderr, "--certified: unknown option '%s' (simplify, fraction, repair_factor, certified_repair_depth, min_repair_seconds)\n", key.c_str());
      return 2;
    }
  }
  std::vector<std::string> methods = kMethods;
  if (!args["methods"].empty()) {
    methods = bench::Split(args["methods"]);
    for (const std::string& m : methods)
      if (std::find(kMethods.begin(), kMethods.end(), m) == kMethods.end() && m != kSampledAdcc) {
        std::fprintf(stderr, "--methods: unknown method '%s' (known: %s, %s, %s, %s, %s)\n", m.c_str(), kMethods[0].c_str(),
                     kMethods[1].c_str(), kMethods[2].c_str(), kMethods[3].c_str(), kSampledAdcc.c_str());
        return 2;
      }
  }

  const MoveItRobot robot = LoadMoveItRobot(mbm->urdf(), mbm->srdf());
  std::shared_ptr<const CompiledScene> compiled_robot;
  SceneId robot_digest;  // DescriptionDigest of the robot part compiled_robot was compiled from
  // --daemon-scenario: a daemon, a client, and the robot part it holds (by digest).
  std::unique_ptr<bench::Daemon> daemon;
  std::unique_ptr<Client> client;
  std::optional<RemoteScene> remote_robot;
  SceneId remote_digest;
  const bool local_states = args["daemon-local-states"] == "1";
  std::shared_ptr<const CompiledScene> local_remote_robot, local_remote_world;  // with local_states
  const fs::path robot_file = fs::temp_directory_path() / ("adcc_mbm_robot." + std::to_string(getpid()) + ".json");
  double robot_compile_ms = 0;
  std::unique_ptr<FclRobot> fcl_robot;
  std::map<std::string, double> full_compile_ms;
  std::vector<Result> rows;
  const double t_start = bench::Seconds();

  for (const std::string& scenario : scenarios) {
    std::vector<double> full;
    const int from = std::stoi(args["from"]);
    for (int k = from; k < from + problems; ++k) {
      const std::string scene_file = mbm->scene(scenario, k), request_file = mbm->request(scenario, k);

      // adcc's world load: parse, then the world into the robot compiled once (recompiled only
      // when the robot part of the description changes: another group, other fixed joints).
      const double t0 = bench::Seconds();
      const MoveItPlanningScene ps = LoadMoveItPlanningScene(scene_file);
      const MoveItRequest req = LoadMoveItRequest(request_file);
      LoadOptions load;
      load.exact_primitives = args["tessellate"] != "1";
      SceneDescription d = MakeMoveItScene(robot, req.group_name, ps, &req.start_state, req.source, load);
      auto [robot_part, world] = SplitWorld(d);
      const double t_parse = bench::Seconds() - t0;
      const SceneId digest = DescriptionDigest(robot_part);
      if (!compiled_robot || !(digest == robot_digest)) {
        const double tc = bench::Seconds();
        compiled_robot = std::make_shared<const CompiledScene>(CompileScene(robot_part));
        robot_compile_ms = 1e3 * (bench::Seconds() - tc);
        robot_digest = digest;
        fcl_robot = std::make_unique<FclRobot>(*compiled_robot);
      }
      const double t1 = bench::Seconds();
      auto scene = std::make_shared<const CompiledScene>(CompileWorld(*compiled_robot, world));
      const double world_ms = 1e3 * (bench::Seconds() - t1);
      const double th = bench::Seconds();
      const SceneId whole_blob_hash = SceneId::Of(scene->bytes());
      const double whole_hash_ms = 1e3 * (bench::Seconds() - th);
      if (whole_blob_hash.empty()) std::fprintf(stderr, "SHA-256 of the world blob is all zero\n");  // keeps the hash
      const double adcc_load_ms = 1e3 * t_parse + world_ms;
      if (k < from + full_compiles) {
        const double tf = bench::Seconds();
        CompileScene(d);
        full.push_back(1e3 * (bench::Seconds() - tf));
      }
      // The OMPL side's world load: each file parsed once, as a MoveIt user's loader parses them
      // (the request as above; the scene's YAML in LoadFclWorld, which reads its primitives), then
      // FCL objects of the exact primitives. (Until 2026-12-25 the scene was parsed twice here,
      // once as above and once in LoadFclWorld, which overstated OMPL's load by a parse.)
      const double t2 = bench::Seconds();
      LoadMoveItRequest(request_file);
      const FclWorld fcl_world = LoadFclWorld(scene_file);
      const double ompl_load_ms = 1e3 * (bench::Seconds() - t2);

      const Config start = MoveItStart(*scene, robot, ps, req);
      const Config goal = MoveItConfig(*scene, req.goal, req.source, "goal_constraints[0].joint_constraints");
      // Validity by the independent check: which end collides, and which pair.
      std::string invalid;
      if (const std::string h = fcl_robot->Collision(start.data(), fcl_world); !h.empty()) invalid = "start collides: " + h;
      else if (const std::string g = fcl_robot->Collision(goal.data(), fcl_world); !g.empty()) invalid = "goal collides: " + g;

      // Through adccd: the robot part uploaded when it changes (a scene file naming this problem's
      // files with world: false), the world as a world update.
      const bool via_daemon = scenario == args["daemon-scenario"];
      std::optional<RemoteScene> remote;
      double remote_world_ms = 0;
      if (via_daemon) {
        if (!daemon) {
          const uint32_t domain = 140 + uint32_t(getpid() % 40);
          daemon = std::make_unique<bench::Daemon>(
              std::vector<std::string>{"--domain", std::to_string(domain), "--threads", "1", "--shm-prefix",
                                       "adccbenchmbm" + std::to_string(getpid()), "--lease", "2"},
              (fs::temp_directory_path() / ("adcc_mbm_daemon." + std::to_string(getpid()) + ".log")).string());
          ClientOptions co;
          co.dds.domain = domain;
          co.dds.lease_s = 2;
          co.connect_timeout = std::chrono::seconds(20);
          client = std::make_unique<Client>(co);
        }
        if (!remote_robot || !(digest == remote_digest)) {
          std::ofstream(robot_file) << json{{"name", "panda"},
                                            {"moveit",
                                             {{"urdf", mbm->urdf()},
                                              {"srdf", mbm->srdf()},
                                              {"planning_scene", scene_file},
                                              {"request", request_file},
                                              {"world", false}}}}
                                           .dump()
                                    << "\n";
          remote_robot = client->UploadScene(robot_file.string());
          remote_digest = digest;
          // --daemon-local-states: the same robot blob here (the same file compiles to the same
          // bytes), so that each world compiled here is the daemon's blob too.
          if (local_states) {
            local_remote_robot = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(robot_file.string())));
            if (!(local_remote_robot->id() == remote_robot->id)) {
              std::fprintf(stderr, "the robot compiled here is not the daemon's blob\n");
              return 1;
            }
          }
        }
        const double tw = bench::Seconds();
        remote = client->UploadWorld(remote_robot->id, world);
        if (local_states) local_remote_world = std::make_shared<const CompiledScene>(CompileWorld(*local_remote_robot, world));
        remote_world_ms = 1e3 * (bench::Seconds() - tw);
      }

      const PlanningSpace space = PlanningSpace::FromScene(*scene);
      const adcc::ompl::PathCheckerFactory local_checkers = adcc::ompl::LocalCheckers(scene);
      if (k == from) {
        // The cost of one state check each side, on the same random states.
        StateCost& c = g_state_costs[scenario];
        std::mt19937 rng(seed);
        std::vector<Config> states;
        for (int i = 0; i < 1000; ++i) {
          Config q(scene->dof());
          for (size_t j = 0; j < scene->dof(); ++j)
            q[j] = std::uniform_real_distribution<double>(scene->dofs()[j].lower, scene->dofs()[j].upper)(rng);
          states.push_back(q);
        }
        LocalPathChecker pc(scene);
        std::vector<char> adcc_free(states.size()), fcl_free(states.size());
        // The three in turn, kStateRounds times, the fastest round of each: a round is 10-50 ms,
        // short enough for another job on this shared machine to slow one of them alone.
        constexpr int kStateRounds = 5;
        const double n = double(states.size());
        c.adcc_us = c.value_us = c.fcl_us = std::numeric_limits<double>::infinity();
        for (int round = 0; round < kStateRounds; ++round) {
          double t = bench::Seconds();
          for (size_t i = 0; i < states.size(); ++i) adcc_free[i] = pc.IsFree(states[i], CheckOptions{});
          c.adcc_us = std::min(c.adcc_us, 1e6 * (bench::Seconds() - t) / n);
          t = bench::Seconds();
          size_t value_free = 0;
          for (const Config& q : states) value_free += StateByValues(*scene, q, CheckOptions{});
          c.value_us = std::min(c.value_us, 1e6 * (bench::Seconds() - t) / n);
          c.value_free = value_free;
          t = bench::Seconds();
          for (size_t i = 0; i < states.size(); ++i) fcl_free[i] = fcl_robot->Collision(states[i].data(), fcl_world).empty();
          c.fcl_us = std::min(c.fcl_us, 1e6 * (bench::Seconds() - t) / n);
        }
        c.states = states.size();
        for (size_t i = 0; i < states.size(); ++i) {
          c.adcc_free += adcc_free[i];
          c.fcl_free += fcl_free[i];
          c.adcc_free_fcl_colliding += adcc_free[i] && !fcl_free[i];
        }
      }
      Client* const remote_client = client.get();
      const adcc::ompl::PathCheckerFactory remote_checkers = [remote_client, &remote,
                                                               &local_remote_world]() -> std::unique_ptr<PathChecker> {
        // With a local copy of the blob, states and milestones are checked here (the same answers:
        // RemotePathChecker checks the ids match); motions still go to the daemon.
        return std::make_unique<RemotePathChecker>(*remote_client, *remote,
                                                   RemotePathCheckerOptions{.local_scene = local_remote_world});
      };
      DynamicChecker verifier(scene);
      CheckerWorkspace vws;
      CheckOptions verify;
      verify.epsilon = 0;
      verify.use_cache = false;
      verify.max_seconds = 10;

      for (const std::string& method : via_daemon ? AllMethods() : methods) {
        Result r{scenario, k, method};
        const bool remote_method = method.size() > kViaDaemon.size() &&
                                   method.compare(method.size() - kViaDaemon.size(), kViaDaemon.size(), kViaDaemon) == 0;
        const std::string base = remote_method ? method.substr(0, method.size() - kViaDaemon.size()) : method;
        const adcc::ompl::PathCheckerFactory& checkers = remote_method ? remote_checkers : local_checkers;
        r.load_ms = method.rfind("OMPL", 0) == 0 ? ompl_load_ms
                    : remote_method             ? 1e3 * t_parse + remote_world_ms
                                                : adcc_load_ms;
        r.world_ms = method.rfind("OMPL", 0) == 0 ? 0 : remote_method ? remote_world_ms : world_ms;
        r.whole_hash_ms = method.rfind("OMPL", 0) == 0 ? 0 : whole_hash_ms;
        r.valid = invalid.empty();
        r.invalid_reason = invalid;
        if (!r.valid) {
          rows.push_back(r);
          continue;
        }
        og::SimpleSetup ss(adcc::ompl::MakeStateSpace(space));
        ss.getStateSpace()->setStateSamplerAllocator(
            [next = std::make_shared<std::uint_fast32_t>(static_cast<std::uint_fast32_t>(seed * 1000003u + uint64_t(k) * 7919u))](
                const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, (*next)++); });
        auto si = ss.getSpaceInformation();
        FclWorld const* fw = &fcl_world;
        FclRobot* fr = fcl_robot.get();
        std::shared_ptr<CountingValidityChecker> counted;
        if (method.rfind("OMPL", 0) == 0) {
          counted = std::make_shared<CountingValidityChecker>(
              si, [fr, fw](const ob::State* st) {
                return fr->Collision(st->as<ob::RealVectorStateSpace::StateType>()->values, *fw).empty();
              });
          ss.setStateValidityChecker(counted);
          si->setStateValidityCheckingResolution(method == "OMPL f=0.005" ? 0.005 : 0.01);
          ss.setPlanner(std::make_shared<og::RRTConnect>(si));
        } else if (method == kSampledAdcc) {
          counted = std::make_shared<CountingValidityChecker>(
              si, std::make_shared<adcc::ompl::StateValidityChecker>(si, checkers));
          ss.setStateValidityChecker(counted);
          si->setStateValidityCheckingResolution(adcc::ompl::CertifiedPlannerOptions{}.fraction);
          ss.setPlanner(std::make_shared<og::RRTConnect>(si));
        } else {
          counted = std::make_shared<CountingValidityChecker>(
              si, std::make_shared<adcc::ompl::StateValidityChecker>(si, checkers));
          ss.setStateValidityChecker(counted);
          si->setMotionValidator(std::make_shared<adcc::ompl::MotionValidator>(si, checkers));
          if (base == "certified RRTConnect")
            ss.setPlanner(std::make_shared<adcc::ompl::CertifiedPlanner>(
                si, [](const ob::SpaceInformationPtr& s) { return std::make_shared<og::RRTConnect>(s); }, checkers,
                certified_options));
          else  // A-SBL plans by itself; OMPL's setup still wants a planner (it picks one from a goal otherwise)
            ss.setPlanner(std::make_shared<og::RRTConnect>(si));
        }
        ss.setup();
        std::vector<Config> path;
        const double tp = bench::Seconds();
        if (base == "A-SBL") {
          const std::unique_ptr<PathChecker> checker = checkers();
          PathChecker& pc = *checker;
          SblOptions so;
          so.seed = seed + uint64_t(k);
          PlanControl control;
          control.max_seconds = limit;
          const PlanResult pr = SblPlanner(pc, so).Solve(start, goal, control);
          r.plan_ms = 1e3 * (bench::Seconds() - tp);
          r.solved = pr.status == PlanStatus::kSolved;
          path = pr.path;
        } else {
          ob::ScopedState<> s0(ss.getStateSpace()), s1(ss.getStateSpace());
          adcc::ompl::CopyToState(start, s0.get());
          adcc::ompl::CopyToState(goal, s1.get());
          ss.setStartAndGoalStates(s0, s1);
          const ob::PlannerStatus status = ss.solve(limit);
          r.plan_ms = 1e3 * (bench::Seconds() - tp);
          r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
          if (auto* cp = dynamic_cast<adcc::ompl::CertifiedPlanner*>(ss.getPlanner().get())) {
            const auto& st = cp->statistics();
            r.certify_ms = 1e-6 * double(st.certify_ns.load());
            r.candidates = st.candidates, r.repairs = st.repairs, r.restarts = st.restarts;
          }
          if (counted) r.state_checks = counted->calls;
          if (r.solved)
            for (const ob::State* s : ss.getSolutionPath().getStates()) path.push_back(adcc::ompl::ToConfig(s, scene->dof()));
        }
        if (r.solved) {
          // The same simplification for every method, with the method's own motion validator.
          og::PathGeometric pg(si);
          for (const Config& q : path) {
            ob::ScopedState<> st(ss.getStateSpace());
            adcc::ompl::CopyToState(q, st.get());
            pg.append(st.get());
          }
          const double ts = bench::Seconds();
          og::PathSimplifier(si).shortcutPath(pg, 100);
          r.simplify_ms = 1e3 * (bench::Seconds() - ts);
          path.clear();
          for (const ob::State* s : pg.getStates()) path.push_back(adcc::ompl::ToConfig(s, scene->dof()));
          r.length = adcc::PathLength(path);
          const CheckResult vr = verifier.CheckPath(path, verify, vws);
          r.certified = vr.verdict == Verdict::kFree;
          if (!r.certified) {
            char why[200];
            if (vr.verdict == Verdict::kColliding && vr.witness)
              std::snprintf(why, sizeof why, "colliding at segment %d, t = %.9f", int(vr.witness->segment), vr.witness->t);
            else
              std::snprintf(why, sizeof why, "%s after %llu queue pops", vr.verdict == Verdict::kUndecided ? "undecided" : "not free",
                            static_cast<unsigned long long>(vr.stats.queue_pops));
            r.not_certified = why;
          }
          r.dense_hit = DenseCollision(*fcl_robot, fcl_world, path, dense);
        }
        rows.push_back(r);
      }
      bench::Progress(scenario, size_t(k - from + 1), size_t(problems));
    }
    if (!full.empty()) full_compile_ms[scenario] = Quantile(full, 0.5);
    Report(rows, command, limit, dense, args["out"], robot_compile_ms, full_compile_ms);
    std::fprintf(stderr, "  %s done, %.0f s so far\n", scenario.c_str(), bench::Seconds() - t_start);
  }
  client.reset();
  if (daemon) {
    daemon->Stop();
    bench::RemoveSegments("adccbenchmbm" + std::to_string(getpid()));
    fs::remove(robot_file);
  }
  Report(rows, command, limit, dense, args["out"], robot_compile_ms, full_compile_ms);
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3 " : "python3 ";
  const std::string plot = py + ADCC_BENCH_SOURCE_DIR + "/plot_mbm.py " + bench::ResultsDir() + "/" + args["out"] + ".csv";
  if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "plot failed: %s\n", plot.c_str());
  return 0;
}
