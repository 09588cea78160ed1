// adcc scene list|info|check|compile|export and adcc distance.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "adcc/core/errors.h"
#include "adcc/core/format.h"
#include "adcc/core/logger.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "cli_common.h"

namespace adcc::cli {

void AddSceneOptions(CLI::App* cmd, SceneArgs& a) {
  cmd->add_option("--scene", a.scene, "scene file (.yaml/.json), URDF file, compiled scene (.adccs), or builtin:NAME")
      ->required();
  cmd->add_option("--srdf", a.srdf, "SRDF with disabled collision pairs (for a bare URDF)");
  a.models_dir = ModelsDirFromEnvironment(std::string(ADCC_SHARED_DIR) + "/models");
  cmd->add_option("--models-dir", a.models_dir,
                  "shared robot models for builtin scenes (default: $ADCC_SHARED_MODELS, else the build's shared "
                  "folder; '' = procedural robots)")
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "print one JSON document");
}

LoadOptions Options(const SceneArgs& a) {
  static const StderrLogger logger(LogLevel::kWarn);
  LoadOptions o;
  o.logger = &logger;
  o.models_dir = a.models_dir;
  o.fallback_package_paths = PackagePathsFromEnvironment();
  return o;
}

CompiledScene Load(const SceneArgs& a) {
  if (a.scene.size() > 6 && a.scene.substr(a.scene.size() - 6) == ".adccs") return LoadCompiledScene(a.scene);
  return CompileScene(LoadSceneArgument(a.scene, a.srdf, Options(a)));
}

namespace {

const char* KindName(int32_t kind) {
  switch (static_cast<flat::ObjectKind>(kind)) {
    case flat::ObjectKind::kRobotLink:
      return "robot_link";
    case flat::ObjectKind::kFixedObstacle:
      return "fixed_obstacle";
    case flat::ObjectKind::kMovingObstacle:
      return "moving_obstacle";
  }
  return "unknown";
}

int SceneCompile(const SceneArgs& a, const std::string& output) {
  const CompiledScene scene = Load(a);
  SaveCompiledScene(scene, output);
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
  for (const auto& s : ListBuiltinScenes()) out.push_back({{"name", s.name}, {"description", s.description}});
  if (as_json) {
    std::cout << json{{"scenes", out}}.dump() << "\n";
  } else {
    for (const auto& s : out)
      std::printf("builtin:%-18s %s\n", s["name"].get<std::string>().c_str(),
                  s["description"].get<std::string>().c_str());
  }
  return 0;
}

int SceneInfo(const SceneArgs& a) {
  const CompiledScene scene = Load(a);
  json joints = json::array();
  for (const auto& d : scene.dofs()) {
    json j = {{"name", scene.str(d.name)},
              {"type", JointTypeName(static_cast<JointType>(d.joint_type))},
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
  json pairs = {{"all", pc.all},
                {"candidates", pc.candidates},
                {"rigid", pc.rigid},
                {"adjacent", pc.adjacent},
                {"disabled", pc.disabled},
                {"culled", pc.culled},
                {"before_culling", pc.candidates + pc.culled}};
  if (a.json) {
    std::cout << json{{"name", scene.name()},
                      {"source", scene.source()},
                      {"dof", scene.dof()},
                      {"joints", joints},
                      {"objects", objects},
                      {"pairs", pairs},
                      {"triangles", triangles},
                      {"blob_bytes", scene.bytes().size()},
                      {"reference_length", scene.reference_length()}}
                     .dump()
              << "\n";
    return 0;
  }
  std::printf("scene %s (%s)\n", std::string(scene.name()).c_str(), std::string(scene.source()).c_str());
  std::printf("  %zu DOF, %zu objects, %llu triangles, compiled blob %zu bytes\n", scene.dof(), scene.objects().size(),
              static_cast<unsigned long long>(triangles), scene.bytes().size());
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
  std::printf(
      "\npairs: %llu in all; %llu rigid, %llu adjacent, %llu disabled; %llu before culling, %llu culled, "
      "%llu candidates\n",
      static_cast<unsigned long long>(pc.all), static_cast<unsigned long long>(pc.rigid),
      static_cast<unsigned long long>(pc.adjacent), static_cast<unsigned long long>(pc.disabled),
      static_cast<unsigned long long>(pc.candidates + pc.culled), static_cast<unsigned long long>(pc.culled),
      static_cast<unsigned long long>(pc.candidates));
  return 0;
}

int SceneCheck(const SceneArgs& a, const std::string& config) {
  const CompiledScene scene = Load(a);
  const Config q = scene.ParseConfig(config, "--config");
  const auto r = StaticCheck(scene, q, true);
  if (a.json) {
    json pairs = json::array();
    for (const auto& [i, j] : r.pairs) pairs.push_back({scene.object_name(i), scene.object_name(j)});
    std::cout << json{{"collides", r.collides},
                      {"pairs", pairs},
                      {"stats", {{"bv_tests", r.stats.bv_tests}, {"tri_tests", r.stats.tri_tests}}}}
                     .dump()
              << "\n";
  } else {
    std::printf("%s\n", r.collides ? "collides" : "free");
    for (const auto& [i, j] : r.pairs)
      std::printf("  %s  <->  %s\n", std::string(scene.object_name(i)).c_str(),
                  std::string(scene.object_name(j)).c_str());
  }
  return 0;
}

int SceneExport(const SceneArgs& a, const std::string& config, const std::string& output) {
  const CompiledScene scene = Load(a);
  const Config q = config.empty() ? Config::Zero(scene.dof()) : scene.ParseConfig(config, "--config");
  if (config.empty()) scene.ValidateConfig(q, "default configuration (all zeros; pass --config)");
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  std::vector<TriangleMesh> meshes(scene.objects().size());
  std::vector<ExportPart> parts;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const auto& o = scene.objects()[i];
    for (const auto& v : scene.vertices(o)) meshes[i].vertices.push_back(X_WF[o.frame] * Vec3(v.p[0], v.p[1], v.p[2]));
    for (const auto& t : scene.triangles(o)) meshes[i].triangles.push_back({t.v[0], t.v[1], t.v[2]});
    parts.push_back({std::string(scene.object_name(i)), &meshes[i]});
  }
  ExportMeshes(parts, output);
  if (a.json) {
    std::cout << json{{"output", output}, {"objects", parts.size()}}.dump() << "\n";
  } else {
    std::printf("wrote %zu objects to %s\n", parts.size(), output.c_str());
  }
  return 0;
}

int Distance(const SceneArgs& a, const std::string& config, const std::string& method, double epsilon) {
  const CompiledScene scene = Load(a);
  const Config q = scene.ParseConfig(config, "--config");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
    throw InputError("--epsilon", "", "must be a finite number >= 0, got " + FormatNumber(epsilon));
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  DistanceWorkspace ws;
  std::vector<std::pair<int32_t, int32_t>> stack;
  json pairs = json::array();
  if (!a.json)
    std::printf("%-30s %-30s %14s %9s %9s\n", "a", "b", method == "collide" ? "collides" : "distance", "bv_tests",
                "tri_tests");
  for (const auto& p : scene.pairs()) {
    const Pose X_AB = ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b);
    CheckStats c;
    json row = {{"a", scene.object_name(p.a)}, {"b", scene.object_name(p.b)}};
    double value;
    if (method == "collide") {
      value = ObbCollide(scene, p.a, p.b, X_AB, c, stack) ? 1.0 : 0.0;
      row["collides"] = value > 0;
    } else {
      value = method == "greedy"  ? GreedyDistance(scene, p.a, p.b, X_AB, epsilon, c, ws)
              : method == "exact" ? ExactDistance(scene, p.a, p.b, X_AB, c, ws)
                                  : ApproxDistance(scene, p.a, p.b, X_AB, 0.2, c, ws);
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

}  // namespace

void RegisterSceneCommands(CLI::App& app, Command& selected) {
  // Arguments live as long as the program: the parse fills them, the command reads them.
  struct Args {
    bool list_json = false;
    SceneArgs info, check, compile, exp, dist;
    std::string check_config, export_config, export_output, compile_output, dist_config, dist_method = "greedy";
    double dist_epsilon = 0.0;
  };
  static Args a;
  CLI::App* scene_cmd = app.add_subcommand("scene", "inspect, check and export scenes");
  scene_cmd->require_subcommand(1);
  CLI::App* list = scene_cmd->add_subcommand("list", "list the builtin scenes");
  list->add_flag("--json", a.list_json, "print one JSON document");
  CLI::App* info = scene_cmd->add_subcommand("info", "joints, objects, BVH sizes, candidate pairs");
  AddSceneOptions(info, a.info);
  CLI::App* check = scene_cmd->add_subcommand("check", "static collision check at one configuration");
  AddSceneOptions(check, a.check);
  check->add_option("--config", a.check_config, "comma-separated joint values, in `scene info` order")->required();
  CLI::App* comp = scene_cmd->add_subcommand("compile", "compile a scene to a file that loads without recompiling");
  AddSceneOptions(comp, a.compile);
  comp->add_option("-o,--output", a.compile_output, "output file (*.adccs)")->required();
  CLI::App* exp = scene_cmd->add_subcommand("export", "write the scene at a configuration as one mesh file");
  AddSceneOptions(exp, a.exp);
  exp->add_option("--config", a.export_config, "comma-separated joint values (default: all zeros)");
  exp->add_option("-o,--output", a.export_output, "output file (.obj, .stl, .ply, .gltf, .glb)")->required();

  CLI::App* dist = app.add_subcommand("distance", "distance bounds of every candidate pair at one configuration");
  AddSceneOptions(dist, a.dist);
  dist->add_option("--config", a.dist_config, "comma-separated joint values, in `scene info` order")->required();
  dist->add_option("--method", a.dist_method, "greedy (GREEDY-DIST), exact, approx (rel. error 0.2), collide (OBB)")
      ->check(CLI::IsMember({"greedy", "exact", "approx", "collide"}));
  dist->add_option("--epsilon", a.dist_epsilon, "clearance threshold for greedy (workspace units)");

  list->callback([&selected] { selected = [] { return SceneList(a.list_json); }; });
  info->callback([&selected] { selected = [] { return SceneInfo(a.info); }; });
  check->callback([&selected] { selected = [] { return SceneCheck(a.check, a.check_config); }; });
  comp->callback([&selected] { selected = [] { return SceneCompile(a.compile, a.compile_output); }; });
  exp->callback([&selected] { selected = [] { return SceneExport(a.exp, a.export_config, a.export_output); }; });
  dist->callback(
      [&selected] { selected = [] { return Distance(a.dist, a.dist_config, a.dist_method, a.dist_epsilon); }; });
}

}  // namespace adcc::cli
