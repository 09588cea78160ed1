// adcc: the command-line front end of the core library.
//
//   adcc scene list                      builtin scenes
//   adcc scene info   --scene S          joints (configuration order), objects, pairs
//   adcc scene check  --scene S --config Q
//   adcc scene export --scene S --config Q -o scene.obj
//
// Every subcommand takes --json and then prints one JSON document (schemas: docs/cli.md).
// Errors go to stderr (or as {"error": ...} with --json) with a non-zero exit status.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <cstdio>
#include <iostream>
#include <string>

#include "adcc/checker/batch_checker.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/core/errors.h"
#include "adcc/core/format.h"
#include "adcc/core/logger.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"

namespace {

using nlohmann::json;

struct SceneArgs {
  std::string scene;
  std::string srdf;
  // The library knows no shared folder: the CLI's default is $ADCC_SHARED_MODELS, else the one
  // baked into this executable.
  std::string models_dir = adcc::ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
  bool json = false;
};

void AddSceneOptions(CLI::App* cmd, SceneArgs& a) {
  cmd->add_option("--scene", a.scene, "scene file (.yaml/.json), URDF file, compiled scene (.adccs), or builtin:NAME")
      ->required();
  cmd->add_option("--srdf", a.srdf, "SRDF with disabled collision pairs (for a bare URDF)");
  cmd->add_option("--models-dir", a.models_dir,
                  "shared robot models for builtin scenes (default: $ADCC_SHARED_MODELS, else the build's shared "
                  "folder; '' = procedural robots)")
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "print one JSON document");
}

// Loader warnings go to stderr; ROS_PACKAGE_PATH is searched after a URDF's own folders.
adcc::LoadOptions Options(const SceneArgs& a) {
  static const adcc::StderrLogger logger(adcc::LogLevel::kWarn);
  adcc::LoadOptions o;
  o.logger = &logger;
  o.models_dir = a.models_dir;
  o.fallback_package_paths = adcc::PackagePathsFromEnvironment();
  return o;
}

// A compiled scene file (*.adccs, from `adcc scene compile`) loads as it is; anything else is
// a scene description to compile.
adcc::CompiledScene Load(const SceneArgs& a) {
  if (a.scene.size() > 6 && a.scene.substr(a.scene.size() - 6) == ".adccs") return adcc::LoadCompiledScene(a.scene);
  return adcc::CompileScene(adcc::LoadSceneArgument(a.scene, a.srdf, Options(a)));
}

const char* KindName(int32_t kind) {
  switch (static_cast<adcc::flat::ObjectKind>(kind)) {
    case adcc::flat::ObjectKind::kRobotLink: return "robot_link";
    case adcc::flat::ObjectKind::kFixedObstacle: return "fixed_obstacle";
    case adcc::flat::ObjectKind::kMovingObstacle: return "moving_obstacle";
  }
  return "unknown";
}

int SceneCompile(const SceneArgs& a, const std::string& output) {
  const adcc::CompiledScene scene = Load(a);
  adcc::SaveCompiledScene(scene, output);
  if (a.json) {
    std::cout << json{{"output", output}, {"bytes", scene.bytes().size()}, {"checksum", scene.header().checksum}}.dump()
              << "\n";
  } else {
    std::printf("wrote %s (%zu bytes)\n", output.c_str(), scene.bytes().size());
  }
  return 0;
}

int SceneList(bool as_json) {
  json out = json::array();
  for (const auto& s : adcc::ListBuiltinScenes()) out.push_back({{"name", s.name}, {"description", s.description}});
  if (as_json) {
    std::cout << json{{"scenes", out}}.dump() << "\n";
  } else {
    for (const auto& s : out)
      std::printf("builtin:%-18s %s\n", s["name"].get<std::string>().c_str(), s["description"].get<std::string>().c_str());
  }
  return 0;
}

int SceneInfo(const SceneArgs& a) {
  const adcc::CompiledScene scene = Load(a);
  json joints = json::array();
  for (const auto& d : scene.dofs()) {
    json j = {{"name", scene.str(d.name)},
              {"type", adcc::JointTypeName(static_cast<adcc::JointType>(d.joint_type))},
              {"lower", d.lower},
              {"upper", d.upper}};
    if (d.continuous) j["continuous"] = true;
    joints.push_back(j);
  }
  json objects = json::array();
  uint64_t triangles = 0;
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const auto& o = scene.objects()[i];
    triangles += o.triangle_count;
    objects.push_back({{"name", scene.object_name(i)},
                       {"triangles", o.triangle_count},
                       {"bvh_nodes", o.rss_count},
                       {"obb_nodes", o.obb_count},
                       {"kind", KindName(o.kind)},
                       {"moving", o.motion_count > 0}});
  }
  const auto& pc = scene.pair_counts();
  json pairs = {{"all", pc.all},       {"candidates", pc.candidates}, {"rigid", pc.rigid},
                {"adjacent", pc.adjacent}, {"disabled", pc.disabled},  {"culled", pc.culled},
                {"before_culling", pc.candidates + pc.culled}};
  if (a.json) {
    std::cout << json{{"name", scene.name()},     {"source", scene.source()}, {"dof", scene.dof()},
                      {"joints", joints},         {"objects", objects},       {"pairs", pairs},
                      {"triangles", triangles},   {"blob_bytes", scene.bytes().size()},
                      {"reference_length", scene.reference_length()}}
                     .dump()
              << "\n";
    return 0;
  }
  std::printf("scene %s (%s)\n", std::string(scene.name()).c_str(), std::string(scene.source()).c_str());
  std::printf("  %zu DOF, %zu objects, %llu triangles, compiled blob %zu bytes\n", scene.dof(),
              scene.objects().size(), static_cast<unsigned long long>(triangles), scene.bytes().size());
  std::printf("\nconfiguration order:\n");
  for (size_t i = 0; i < joints.size(); ++i)
    std::printf("  %3zu  %-32s %-10s [%9.4f, %9.4f]%s\n", i, joints[i]["name"].get<std::string>().c_str(),
                joints[i]["type"].get<std::string>().c_str(), joints[i]["lower"].get<double>(),
                joints[i]["upper"].get<double>(), joints[i].contains("continuous") ? "  (any value)" : "");
  std::printf("\nobjects:\n  %-36s %10s %10s %s\n", "name", "triangles", "rss nodes", "kind");
  for (const auto& o : objects)
    std::printf("  %-36s %10llu %10llu %s\n", o["name"].get<std::string>().c_str(),
                static_cast<unsigned long long>(o["triangles"].get<uint64_t>()),
                static_cast<unsigned long long>(o["bvh_nodes"].get<uint64_t>()), o["kind"].get<std::string>().c_str());
  std::printf("\npairs: %llu in all; %llu rigid, %llu adjacent, %llu disabled; %llu before culling, %llu culled, "
              "%llu candidates\n",
              static_cast<unsigned long long>(pc.all), static_cast<unsigned long long>(pc.rigid),
              static_cast<unsigned long long>(pc.adjacent), static_cast<unsigned long long>(pc.disabled),
              static_cast<unsigned long long>(pc.candidates + pc.culled), static_cast<unsigned long long>(pc.culled),
              static_cast<unsigned long long>(pc.candidates));
  return 0;
}

int SceneCheck(const SceneArgs& a, const std::string& config) {
  const adcc::CompiledScene scene = Load(a);
  const adcc::Config q = scene.ParseConfig(config, "--config");
  const auto r = adcc::StaticCheck(scene, q, true);
  if (a.json) {
    json pairs = json::array();
    for (const auto& [i, j] : r.pairs) pairs.push_back({scene.object_name(i), scene.object_name(j)});
    std::cout << json{{"collides", r.collides},
                      {"pairs", pairs},
                      {"stats", {{"bv_tests", r.counters.bv_tests}, {"tri_tests", r.counters.tri_tests}}}}
                     .dump()
              << "\n";
  } else {
    std::printf("%s\n", r.collides ? "collides" : "free");
    for (const auto& [i, j] : r.pairs)
      std::printf("  %s  <->  %s\n", std::string(scene.object_name(i)).c_str(), std::string(scene.object_name(j)).c_str());
  }
  return 0;
}

int SceneExport(const SceneArgs& a, const std::string& config, const std::string& output) {
  const adcc::CompiledScene scene = Load(a);
  const adcc::Config q = config.empty() ? adcc::Config::Zero(scene.dof()) : scene.ParseConfig(config, "--config");
  if (config.empty()) scene.ValidateConfig(q, "default configuration (all zeros; pass --config)");
  std::vector<adcc::Pose> X_WF;
  adcc::ForwardKinematics(scene, q.data(), X_WF);
  std::vector<adcc::TriangleMesh> meshes(scene.objects().size());
  std::vector<adcc::ExportPart> parts;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const auto& o = scene.objects()[i];
    for (const auto& v : scene.vertices(o)) meshes[i].vertices.push_back(X_WF[o.frame] * adcc::Vec3(v.p[0], v.p[1], v.p[2]));
    for (const auto& t : scene.triangles(o)) meshes[i].triangles.push_back({t.v[0], t.v[1], t.v[2]});
    parts.push_back({std::string(scene.object_name(i)), &meshes[i]});
  }
  adcc::ExportMeshes(parts, output);
  if (a.json) {
    std::cout << json{{"output", output}, {"objects", parts.size()}}.dump() << "\n";
  } else {
    std::printf("wrote %zu objects to %s\n", parts.size(), output.c_str());
  }
  return 0;
}

int Distance(const SceneArgs& a, const std::string& config, const std::string& method, double epsilon) {
  const adcc::CompiledScene scene = Load(a);
  const adcc::Config q = scene.ParseConfig(config, "--config");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
    throw adcc::InputError("--epsilon", "", "must be a finite number >= 0, got " + adcc::FormatNumber(epsilon));
  std::vector<adcc::Pose> X_WF;
  adcc::ForwardKinematics(scene, q.data(), X_WF);
  adcc::DistanceWorkspace ws;
  std::vector<std::pair<int32_t, int32_t>> stack;
  json pairs = json::array();
  if (!a.json) std::printf("%-30s %-30s %14s %9s %9s\n", "a", "b", method == "collide" ? "collides" : "distance", "bv_tests", "tri_tests");
  for (const auto& p : scene.pairs()) {
    const adcc::Pose X_AB = adcc::ObjectPose(scene, X_WF, p.a).inverse() * adcc::ObjectPose(scene, X_WF, p.b);
    adcc::QueryCounters c;
    json row = {{"a", scene.object_name(p.a)}, {"b", scene.object_name(p.b)}};
    double value;
    if (method == "collide") {
      value = adcc::ObbCollide(scene, p.a, p.b, X_AB, c, stack) ? 1.0 : 0.0;
      row["collides"] = value > 0;
    } else {
      value = method == "greedy"  ? adcc::GreedyDistance(scene, p.a, p.b, X_AB, epsilon, c, ws)
              : method == "exact" ? adcc::ExactDistance(scene, p.a, p.b, X_AB, c, ws)
                                  : adcc::ApproxDistance(scene, p.a, p.b, X_AB, 0.2, c, ws);
      row["distance"] = value;
    }
    row["bv_tests"] = c.bv_tests;
    row["tri_tests"] = c.tri_tests;
    if (a.json) {
      pairs.push_back(row);
    } else {
      std::printf("%-30s %-30s %14.6g %9llu %9llu\n", std::string(scene.object_name(p.a)).c_str(),
                  std::string(scene.object_name(p.b)).c_str(), value, static_cast<unsigned long long>(c.bv_tests),
                  static_cast<unsigned long long>(c.tri_tests));
    }
  }
  if (a.json) std::cout << json{{"method", method}, {"epsilon", epsilon}, {"pairs", pairs}}.dump() << "\n";
  return 0;
}

struct CheckArgs {
  SceneArgs scene;
  std::string segments_file, paths_file, method = "adaptive";
  size_t random = 0;
  uint64_t seed = 1;
  bool colliding = false, free = false;
  double epsilon = 1e-3, delta = 0.01, clearance = 0.0, max_seconds = 30.0;
  uint64_t max_bv_tests = 200'000'000;
  int threads = 1;
};

// One item of a batch: a parsed path (2+ waypoints), or the reason its line is invalid.
struct Item {
  std::vector<adcc::Config> waypoints;
  std::string error;
};

std::vector<double> ParseNumbers(const std::string& line, std::string& error) {
  std::vector<double> v;
  std::istringstream in(line);
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size()) {
      error = "'" + tok + "' is not a number";
      return {};
    }
    v.push_back(x);
  }
  return v;
}

std::string StripComment(std::string line) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.resize(hash);
  return line;
}

std::vector<Item> ReadSegments(const std::string& file, size_t dof) {
  std::ifstream in(file);
  if (!in) throw adcc::InputError(file, "", "cannot open the segment file");
  std::vector<Item> items;
  std::string line;
  for (size_t lineno = 1; std::getline(in, line); ++lineno) {
    line = StripComment(line);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Item it;
    const auto v = ParseNumbers(line, it.error);
    if (it.error.empty() && v.size() != 2 * dof)
      it.error = "expected " + std::to_string(2 * dof) + " numbers (q_a then q_b), got " + std::to_string(v.size());
    if (it.error.empty()) {
      it.waypoints.push_back(Eigen::Map<const adcc::VecX>(v.data(), dof));
      it.waypoints.push_back(Eigen::Map<const adcc::VecX>(v.data() + dof, dof));
    } else {
      it.error = file + ": line " + std::to_string(lineno) + ": " + it.error;
    }
    items.push_back(std::move(it));
  }
  return items;
}

std::vector<Item> ReadPaths(const std::string& file, size_t dof) {
  std::ifstream in(file);
  if (!in) throw adcc::InputError(file, "", "cannot open the path file");
  std::vector<Item> items;
  Item cur;
  bool open = false;
  std::string line;
  auto close = [&] {
    if (open) items.push_back(std::move(cur));
    cur = Item{};
    open = false;
  };
  for (size_t lineno = 1; std::getline(in, line); ++lineno) {
    const bool blank = line.find_first_not_of(" \t\r") == std::string::npos;
    line = StripComment(line);
    if (blank) {
      close();
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // a comment line
    open = true;
    if (!cur.error.empty()) continue;
    const auto v = ParseNumbers(line, cur.error);
    if (cur.error.empty() && v.size() != dof)
      cur.error = "expected " + std::to_string(dof) + " numbers per waypoint, got " + std::to_string(v.size());
    if (cur.error.empty())
      cur.waypoints.push_back(Eigen::Map<const adcc::VecX>(v.data(), dof));
    else
      cur.error = file + ": line " + std::to_string(lineno) + ": " + cur.error;
  }
  close();
  return items;
}

json ConfigJson(const adcc::Config& q) { return std::vector<double>(q.data(), q.data() + q.size()); }

json ResultJson(const adcc::CompiledScene& scene, size_t index, const adcc::CheckResult& r, bool path) {
  json j = {{"index", index}, {"verdict", adcc::VerdictName(r.verdict)}};
  if (!r.message.empty()) j["message"] = r.message;
  if (r.verdict == adcc::Verdict::kColliding) {
    json w = {{"t", r.witness.t}, {"q", ConfigJson(r.witness.q)}, {"a", scene.object_name(r.witness.a)},
              {"b", scene.object_name(r.witness.b)}};
    if (path) w["segment"] = r.witness.segment;
    j["witness"] = w;
  }
  if (r.verdict == adcc::Verdict::kColliding || r.verdict == adcc::Verdict::kFree) j["free_prefix"] = r.free_prefix;
  j["stats"] = {{"bv_tests", r.stats.bv_tests},         {"tri_tests", r.stats.tri_tests},
                {"fk_configs", r.stats.fk_configs},     {"distance_queries", r.stats.distance_queries},
                {"queue_pops", r.stats.queue_pops},     {"cache_hits", r.stats.cache_hits},
                {"time_us", r.stats.time_us}};
  return j;
}

int Check(const CheckArgs& a) {
  auto scene = std::make_shared<const adcc::CompiledScene>(Load(a.scene));
  if ((a.segments_file.empty() ? 0 : 1) + (a.paths_file.empty() ? 0 : 1) + (a.random ? 1 : 0) != 1)
    throw adcc::InputError("adcc check", "", "give exactly one of --segments FILE, --paths FILE, --random N");
  adcc::CheckOptions o;
  o.method = a.method == "fixed" ? adcc::CheckMethod::kFixed
             : a.method == "refined" ? adcc::CheckMethod::kRefined
                                     : adcc::CheckMethod::kAdaptive;
  o.epsilon = a.epsilon;
  o.delta = a.delta;
  o.clearance = a.clearance;
  o.max_bv_tests = a.max_bv_tests;
  o.max_seconds = a.max_seconds;
  adcc::BatchChecker batch(scene, std::make_shared<adcc::QueueCache>(), a.threads);
  std::vector<Item> items;
  const bool paths = !a.paths_file.empty();
  if (!a.segments_file.empty()) items = ReadSegments(a.segments_file, scene->dof());
  if (paths) items = ReadPaths(a.paths_file, scene->dof());
  if (a.random) {
    adcc::SegmentSamplerOptions so;
    so.seed = a.seed;
    so.kind = a.colliding ? adcc::SegmentKind::kColliding : a.free ? adcc::SegmentKind::kFree : adcc::SegmentKind::kAny;
    for (auto& [qa, qb] : adcc::SampleSegments(batch.checker(), a.random, so)) items.push_back({{qa, qb}, ""});
  }
  std::vector<std::vector<adcc::Config>> work;
  std::vector<size_t> where;
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].error.empty()) {
      work.push_back(items[i].waypoints);
      where.push_back(i);
    }
  const auto results = batch.CheckPaths(work, o);
  std::vector<adcc::CheckResult> all(items.size());
  for (size_t i = 0; i < items.size(); ++i)
    if (!items[i].error.empty()) {
      all[i].verdict = adcc::Verdict::kInvalid;
      all[i].message = items[i].error;
    }
  for (size_t k = 0; k < results.size(); ++k) all[where[k]] = results[k];
  size_t counts[4] = {0, 0, 0, 0};
  adcc::CheckStats total;
  for (size_t i = 0; i < all.size(); ++i) {
    ++counts[static_cast<int>(all[i].verdict)];
    total += all[i].stats;
    if (a.scene.json) {
      std::cout << ResultJson(*scene, i, all[i], paths).dump() << "\n";
    } else {
      const auto& r = all[i];
      std::printf("%4zu  %-9s", i, adcc::VerdictName(r.verdict));
      if (r.verdict == adcc::Verdict::kColliding)
        std::printf("  %s <-> %s at %st=%.6f, free prefix %.4f", std::string(scene->object_name(r.witness.a)).c_str(),
                    std::string(scene->object_name(r.witness.b)).c_str(),
                    paths ? ("segment " + std::to_string(r.witness.segment) + " ").c_str() : "", r.witness.t,
                    r.free_prefix);
      if (!r.message.empty()) std::printf("  %s", r.message.c_str());
      std::printf("  [%llu BV, %llu tri, %llu FK, %.0f us]\n", static_cast<unsigned long long>(r.stats.bv_tests),
                  static_cast<unsigned long long>(r.stats.tri_tests), static_cast<unsigned long long>(r.stats.fk_configs),
                  r.stats.time_us);
    }
  }
  if (!a.scene.json)
    std::printf("%zu %s: %zu free, %zu colliding, %zu undecided, %zu invalid (%s, epsilon %g, %d thread%s)\n",
                all.size(), paths ? "paths" : "segments", counts[0], counts[1], counts[2], counts[3],
                a.method.c_str(), a.epsilon, batch.threads(), batch.threads() == 1 ? "" : "s");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcc: adaptive dynamic collision checking (Schwarzer, Saha, Latombe 2005)"};
  app.require_subcommand(1);
  bool any_json = false;
  for (int i = 1; i < argc; ++i) any_json |= std::string(argv[i]) == "--json";

  CLI::App* scene_cmd = app.add_subcommand("scene", "inspect, check and export scenes");
  scene_cmd->require_subcommand(1);
  bool list_json = false;
  CLI::App* list = scene_cmd->add_subcommand("list", "list the builtin scenes");
  list->add_flag("--json", list_json, "print one JSON document");
  SceneArgs info_args, check_args, export_args;
  std::string check_config, export_config, export_output;
  CLI::App* info = scene_cmd->add_subcommand("info", "joints, objects, BVH sizes, candidate pairs");
  AddSceneOptions(info, info_args);
  CLI::App* check = scene_cmd->add_subcommand("check", "static collision check at one configuration");
  AddSceneOptions(check, check_args);
  check->add_option("--config", check_config, "comma-separated joint values, in `scene info` order")->required();
  SceneArgs compile_args;
  std::string compile_output;
  CLI::App* comp = scene_cmd->add_subcommand("compile", "compile a scene to a file that loads without recompiling");
  AddSceneOptions(comp, compile_args);
  comp->add_option("-o,--output", compile_output, "output file (*.adccs)")->required();
  CLI::App* exp = scene_cmd->add_subcommand("export", "write the scene at a configuration as one mesh file");
  AddSceneOptions(exp, export_args);
  exp->add_option("--config", export_config, "comma-separated joint values (default: all zeros)");
  exp->add_option("-o,--output", export_output, "output file (.obj, .stl, .ply, .gltf, .glb)")->required();

  SceneArgs dist_args;
  std::string dist_config, dist_method = "greedy";
  double dist_epsilon = 0.0;
  CLI::App* dist = app.add_subcommand("distance", "distance bounds of every candidate pair at one configuration");
  AddSceneOptions(dist, dist_args);
  dist->add_option("--config", dist_config, "comma-separated joint values, in `scene info` order")->required();
  dist->add_option("--method", dist_method, "greedy (GREEDY-DIST), exact, approx (rel. error 0.2), collide (OBB)")
      ->check(CLI::IsMember({"greedy", "exact", "approx", "collide"}));
  dist->add_option("--epsilon", dist_epsilon, "clearance threshold for greedy (workspace units)");

  CheckArgs dyn_args;
  CLI::App* chk = app.add_subcommand("check", "dynamic check of segments or paths: free along their whole length?");
  AddSceneOptions(chk, dyn_args.scene);
  chk->add_option("--segments", dyn_args.segments_file, "file: one segment per line, q_a then q_b ('#' comments)");
  chk->add_option("--paths", dyn_args.paths_file, "file: one waypoint per line, paths separated by blank lines");
  chk->add_option("--random", dyn_args.random, "check N random segments");
  chk->add_option("--seed", dyn_args.seed, "seed for --random");
  chk->add_flag("--colliding", dyn_args.colliding, "with --random: only colliding segments");
  chk->add_flag("--free", dyn_args.free, "with --random: only collision-free segments");
  chk->add_option("--method", dyn_args.method, "adaptive (default), refined, fixed")
      ->check(CLI::IsMember({"adaptive", "refined", "fixed"}));
  chk->add_option("--epsilon", dyn_args.epsilon, "clearance threshold epsilon (workspace units, default 1e-3)");
  chk->add_option("--delta", dyn_args.delta, "fixed-resolution step in c-space (default 0.01)");
  chk->add_option("--clearance", dyn_args.clearance, "certify this minimum clearance mu (default 0)");
  chk->add_option("--threads", dyn_args.threads, "worker threads (default 1; 0 = all cores)");
  chk->add_option("--max-bv-tests", dyn_args.max_bv_tests, "work budget per segment/path (0 = none)");
  chk->add_option("--max-seconds", dyn_args.max_seconds, "time budget per segment/path (0 = none)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*list) return SceneList(list_json);
    if (*info) return SceneInfo(info_args);
    if (*comp) return SceneCompile(compile_args, compile_output);
    if (*check) return SceneCheck(check_args, check_config);
    if (*exp) return SceneExport(export_args, export_config, export_output);
    if (*dist) return Distance(dist_args, dist_config, dist_method, dist_epsilon);
    if (*chk) return Check(dyn_args);
  } catch (const adcc::InputError& e) {
    if (any_json) std::cout << json{{"error", e.what()}, {"source", e.source()}, {"element", e.element()}}.dump() << "\n";
    std::fprintf(stderr, "adcc: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    if (any_json) std::cout << json{{"error", e.what()}}.dump() << "\n";
    std::fprintf(stderr, "adcc: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
