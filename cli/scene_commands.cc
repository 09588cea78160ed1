// adcc scene list|info|check|compile|export and adcc distance.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "adcc/motion/cell_certificate.h"
#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/base/logger.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/geometry/primitive_shape.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "cli_common.h"

namespace adcc::cli {

namespace {

// The adcc scene file (JSON, which is YAML) that names the MoveIt problem of the options, in a
// folder of its own under the temp directory, named by what it says: the same options give the
// same file, so the same scene source and the same compiled blob (scene id) run after run.
// Options that do not go together exit 2 (bad input), as other input errors do.
[[noreturn]] void Refuse(const std::string& option, const std::string& why) {
  throw CLI::ParseError(option + ": " + why, kExitInputError);
}

void ResolveMoveIt(SceneArgs& a) {
  const bool moveit = !a.robot.empty();
  for (const auto& [value, name] : {std::pair{&a.planning_scene, "--planning-scene"}, std::pair{&a.request, "--request"},
                                    std::pair{&a.group, "--group"}})
    if (!moveit && !value->empty()) Refuse(name, "needs --robot (and --srdf): a MoveIt problem");
  if (!moveit) {
    if (a.scene.empty() && !a.scene_optional) throw CLI::RequiredError("--scene (or --robot with --srdf)");
    return;
  }
  if (!a.scene.empty()) Refuse("--scene", "give --scene or --robot, not both");
  if (a.srdf.empty()) Refuse("--robot", "needs --srdf: MoveIt's planning groups are in it");
  if (a.group.empty() && a.request.empty())
    Refuse("--robot", "needs --group or --request (which names the group)");
  namespace fs = std::filesystem;
  json moveit_doc = {{"urdf", fs::absolute(a.robot).lexically_normal().string()},
                     {"srdf", fs::absolute(a.srdf).lexically_normal().string()}};
  if (!a.group.empty()) moveit_doc["group"] = a.group;
  if (!a.planning_scene.empty()) moveit_doc["planning_scene"] = fs::absolute(a.planning_scene).lexically_normal().string();
  if (!a.request.empty()) moveit_doc["request"] = fs::absolute(a.request).lexically_normal().string();
  const std::string stem = fs::path(!a.planning_scene.empty() ? a.planning_scene : a.robot).stem().string();
  const std::string text = json{{"name", stem}, {"moveit", moveit_doc}}.dump(2) + "\n";
  uint64_t h = 1469598103934665603ull;  // FNV-1a: a file name, not a checksum
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  const fs::path dir = fs::temp_directory_path() / "adcc-moveit";
  fs::create_directories(dir);
  const fs::path file = dir / (stem + "-" + hex + ".json");
  // Written beside it and renamed into place: another adcc process with the same options may
  // be reading the file right now, and a rename is atomic where a rewrite in place is not.
  const fs::path part = dir / (stem + "-" + hex + ".json." + std::to_string(::getpid()));
  {
    std::ofstream out(part, std::ios::trunc);
    out << text;
    if (!out) throw InputError(part.string(), "", "cannot write the scene file for the MoveIt problem");
  }
  std::error_code ec;
  fs::rename(part, file, ec);
  if (ec) throw InputError(file.string(), "", "cannot write the scene file for the MoveIt problem: " + ec.message());
  a.scene = file.string();
  a.moveit_srdf = a.srdf;
  a.srdf.clear();
}

}  // namespace

void AddSceneOptions(CLI::App* cmd, SceneArgs& a) {
  cmd->add_option("--scene", a.scene, "scene file (.yaml/.json), URDF file, compiled scene (.adccs), or builtin:NAME");
  cmd->add_option("--srdf", a.srdf, "SRDF: disabled collision pairs of a bare URDF, or with --robot its planning groups");
  cmd->add_option("--robot", a.robot, "a MoveIt problem's URDF (with --srdf, --planning-scene, --request; docs/moveit.md)");
  cmd->add_option("--planning-scene", a.planning_scene, "with --robot: a MoveIt PlanningScene YAML (world, robot state)");
  cmd->add_option("--request", a.request, "with --robot: a MoveIt MotionPlanRequest YAML (group, start, joint goal)");
  cmd->add_option("--group", a.group, "with --robot: the SRDF planning group (default: the request's)");
  cmd->parse_complete_callback([&a] { ResolveMoveIt(a); });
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
                       {"shapes", o.shape_count},
                       {"bvh_nodes", o.rss_count},
                       {"obb_nodes", o.obb_count},
                       {"kind", flat::ObjectKindName(o.kind)},
                       {"moving", o.motion_count > 0}});
  }
  const auto& pc = scene.pair_counts();
  json pairs = {{"all", pc.all},
                {"candidates", pc.candidates},
                {"rigid", pc.rigid},
                {"adjacent", pc.adjacent},
                {"disabled", pc.disabled},
                {"culled", pc.culled},
                {"pruned", pc.pruned},
                {"prune_threshold", scene.prune_threshold()},
                {"before_culling", pc.candidates + pc.culled}};
  // Cell certificates (motion/cell_certificate.h): what each active pair's tree covers.
  const flat::Header& h = scene.header();
  json cell_pairs = json::array();
  for (const PairCellReport& r : ReportCells(scene)) {
    const auto& pr = scene.pairs()[r.pair];
    cell_pairs.push_back({{"a", scene.object_name(pr.a)},
                          {"b", scene.object_name(pr.b)},
                          {"joints", r.dims},
                          {"nodes", r.nodes},
                          {"boxes", r.boxes},
                          {"certified_fine", r.certified_volume[0]},
                          {"certified_coarse", r.certified_volume[1]}});
  }
  json cells = {{"fine_threshold", h.cell_thresholds[0]},
                {"coarse_threshold", h.cell_thresholds[1]},
                {"margin", h.cell_margin},
                {"max_boxes_per_pair", h.cell_max_boxes_per_pair},
                {"max_joints", h.cell_max_dims},
                {"max_boxes", h.cell_max_boxes},
                {"boxes", h.cell_boxes},
                {"pairs", cell_pairs}};
  if (a.json) {
    std::cout << json{{"name", scene.name()},
                      {"id", scene.id().hex()},
                      {"source", scene.source()},
                      {"dof", scene.dof()},
                      {"joints", joints},
                      {"objects", objects},
                      {"pairs", pairs},
                      {"cells", cells},
                      {"triangles", triangles},
                      {"blob_bytes", scene.bytes().size()},
                      {"reference_length", scene.reference_length()}}
                     .dump()
              << "\n";
    return 0;
  }
  std::printf("scene %s (%s)\n", std::string(scene.name()).c_str(), std::string(scene.source()).c_str());
  std::printf("  id %s\n", scene.id().hex().c_str());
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
      "%llu candidates (%llu certified never within %g: skipped when epsilon + clearance <= it)\n",
      static_cast<unsigned long long>(pc.all), static_cast<unsigned long long>(pc.rigid),
      static_cast<unsigned long long>(pc.adjacent), static_cast<unsigned long long>(pc.disabled),
      static_cast<unsigned long long>(pc.candidates + pc.culled), static_cast<unsigned long long>(pc.culled),
      static_cast<unsigned long long>(pc.candidates), static_cast<unsigned long long>(pc.pruned),
      scene.prune_threshold());
  if (cell_pairs.empty()) {
    std::printf("\ncell certificates: none\n");
    return 0;
  }
  std::printf(
      "\ncell certificates: %zu pairs, %llu sub-boxes evaluated (budget %llu, %u per pair, pairs with <= %u joints);\n"
      "  share of each pair's joint box certified separated by > %g (used when epsilon + clearance <= it) and > %g:\n",
      cell_pairs.size(), static_cast<unsigned long long>(h.cell_boxes),
      static_cast<unsigned long long>(h.cell_max_boxes), h.cell_max_boxes_per_pair, h.cell_max_dims,
      h.cell_thresholds[0], h.cell_thresholds[1]);
  std::printf("  %-24s %-24s %6s %7s %8s %8s\n", "object a", "object b", "joints", "boxes", "fine", "coarse");
  for (const auto& c : cell_pairs)
    std::printf("  %-24s %-24s %6u %7u %7.1f%% %7.1f%%\n", c["a"].get<std::string>().c_str(),
                c["b"].get<std::string>().c_str(), c["joints"].get<uint32_t>(), c["boxes"].get<uint32_t>(),
                100.0 * c["certified_fine"].get<double>(), 100.0 * c["certified_coarse"].get<double>());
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
    // Exact primitives have no triangles: exported as their (circumscribed) tessellation.
    for (const auto& sh : scene.shapes(o)) meshes[i].Append(TessellateShape(ShapeOfRecord(sh)), X_WF[o.frame]);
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

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// MoveIt setup-assistant style <disable_collisions> for the robot links of a one-robot scene:
// Adjacent (a joint chain with nothing moving between them, or parent and child), Never
// (certified: swept spheres farther apart than epsilon, pruned by a proof over the joint-limit
// box, pair_pruning.h, or a cell tree every leaf of which is certified at epsilon,
// cell_certificate.h: the same proof on finer boxes) and, only with --sampled, Never
// (sampled), flagged in a comment as not certified.
int SceneSrdf(const SceneArgs& a, double epsilon, int sampled, uint32_t max_boxes, const std::string& output) {
  if (!(std::isfinite(epsilon) && epsilon >= 0.0)) throw InputError("--epsilon", "", "expected a finite number >= 0");
  if (sampled < 0) throw InputError("--sampled", "", "expected a number of configurations >= 0");
  const SceneDescription description = LoadSceneArgument(a.scene, a.srdf, Options(a));
  if (description.robots.size() != 1)
    throw InputError(a.scene, "", "scene srdf needs a scene with exactly one robot, got " +
                                      std::to_string(description.robots.size()));
  CompileOptions co;
  co.prune_threshold = epsilon;
  co.prune_max_boxes = max_boxes;
  co.prune_max_dims = std::numeric_limits<uint32_t>::max();  // one robot: try every pair
  co.prune_max_total_boxes = std::numeric_limits<uint64_t>::max();
  // Cell trees at epsilon (both levels): a pair whose every leaf is certified is certified
  // over its whole joint box, a Never entry the whole-box proof missed for lack of sub-boxes.
  co.cell_fine_threshold = epsilon;
  co.cell_coarse_threshold = epsilon;
  const CompiledScene scene = CompileScene(description, co);
  auto cells_cover = [&](size_t p) {
    const flat::CellTreeRecord& t = scene.cell_tree(static_cast<uint32_t>(p));
    if (t.node_count == 0 || !(epsilon > 0.0)) return false;
    for (const flat::CellNode& n : scene.cell_nodes(t))
      if (n.dim < 0 && !(n.level >= epsilon)) return false;
    return true;
  };
  size_t never_cells = 0;
  const auto frames = scene.frames();
  const auto objects = scene.objects();
  std::map<std::pair<uint32_t, uint32_t>, size_t> candidate;
  for (size_t p = 0; p < scene.pairs().size(); ++p) candidate[{scene.pairs()[p].a, scene.pairs()[p].b}] = p;
  const size_t active = scene.pairs_for(epsilon).size();
  auto moves_below = [&](int32_t f, int32_t c) {
    for (; f != c; f = frames[f].parent)
      if (frames[f].dof >= 0) return true;
    return false;
  };
  auto ancestor = [&](int32_t x, int32_t y) {
    while (frames[x].depth > frames[y].depth) x = frames[x].parent;
    while (frames[y].depth > frames[x].depth) y = frames[y].parent;
    while (x != y) x = frames[x].parent, y = frames[y].parent;
    return x;
  };
  std::vector<int32_t> object_of_frame(frames.size(), -1);
  for (uint32_t i = 0; i < objects.size(); ++i) object_of_frame[objects[i].frame] = static_cast<int32_t>(i);
  auto geometric_parent = [&](int32_t f) {
    for (f = frames[f].parent; f > 0; f = frames[f].parent)
      if (object_of_frame[f] >= 0) return f;
    return -1;
  };
  struct Entry {
    uint32_t a, b;
    std::string reason;
  };
  std::vector<Entry> adjacent, never, sampled_never;
  std::vector<std::pair<uint32_t, uint32_t>> to_sample;
  for (uint32_t i = 0; i < objects.size(); ++i) {
    if (objects[i].kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
    for (uint32_t j = i + 1; j < objects.size(); ++j) {
      if (objects[j].kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      const int32_t fi = objects[i].frame, fj = objects[j].frame, c = ancestor(fi, fj);
      const auto it = candidate.find({i, j});
      if (it != candidate.end()) {
        if (it->second >= active) {
          never.push_back({i, j, "Never"});
        } else if (cells_cover(it->second)) {
          never.push_back({i, j, "Never"});
          ++never_cells;
        } else {
          to_sample.emplace_back(i, j);
        }
        continue;
      }
      if ((!moves_below(fi, c) && !moves_below(fj, c)) || geometric_parent(fi) == fj || geometric_parent(fj) == fi) {
        adjacent.push_back({i, j, "Adjacent"});
        continue;
      }
      // Not a candidate, not adjacent: culled by swept spheres, or disabled by the input. The
      // spheres certify a distance above epsilon only if their gap exceeds it.
      const double gap = (AsVec3(objects[i].swept_center) - AsVec3(objects[j].swept_center)).norm() -
                         objects[i].swept_radius - objects[j].swept_radius;
      if (gap > epsilon * (1.0 + 1e-12) + DistanceSlack(gap)) never.push_back({i, j, "Never"});
      else to_sample.emplace_back(i, j);
    }
  }
  if (sampled > 0) {
    std::mt19937 rng(12345);
    std::vector<char> close(to_sample.size(), 0);
    std::vector<Pose> X;
    DistanceWorkspace ws;
    CheckStats stats;
    Config q(scene.dof());
    for (int k = 0; k < sampled; ++k) {
      for (size_t d = 0; d < scene.dof(); ++d)
        q[d] = std::uniform_real_distribution<double>(scene.dofs()[d].lower, scene.dofs()[d].upper)(rng);
      ForwardKinematics(scene, q.data(), X);
      for (size_t s = 0; s < to_sample.size(); ++s) {
        if (close[s]) continue;
        const auto [i, j] = to_sample[s];
        const Pose X_AB = X[objects[i].frame].inverse() * X[objects[j].frame];
        if (ExactDistance(scene, i, j, X_AB, stats, ws) <= epsilon) close[s] = 1;
      }
    }
    for (size_t s = 0; s < to_sample.size(); ++s)
      if (!close[s]) sampled_never.push_back({to_sample[s].first, to_sample[s].second, "Never"});
  }
  const std::string robot_name = description.robots[0].robot.name.empty() ? "robot" : description.robots[0].robot.name;
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- Written by `adcc scene srdf` for " << XmlEscape(a.scene) << ".\n"
      << "     Adjacent: no joint moves the links relative to each other, or parent and child.\n"
      << "     Never: certified never within " << FormatNumber(epsilon)
      << " over the joint-limit box (swept spheres, or a\n"
      << "     proof by subdivision with adcc's distance and motion bounds, over the whole box or\n"
      << "     as a cell tree every box of which is certified).\n"
      << "     Pairs disabled by the input SRDF are not repeated. -->\n"
      << "<robot name=\"" << XmlEscape(robot_name) << "\">\n";
  auto line = [&](const Entry& e) {
    out << "  <disable_collisions link1=\"" << XmlEscape(std::string(scene.str(frames[objects[e.a].frame].link_name)))
        << "\" link2=\"" << XmlEscape(std::string(scene.str(frames[objects[e.b].frame].link_name))) << "\" reason=\""
        << e.reason << "\"/>\n";
  };
  for (const Entry& e : adjacent) line(e);
  for (const Entry& e : never) line(e);
  for (const Entry& e : sampled_never) {
    out << "  <!-- Never (sampled): NOT certified; never within " << FormatNumber(epsilon) << " at " << sampled
        << " random configurations -->\n";
    line(e);
  }
  out << "</robot>\n";
  std::ofstream file(output, std::ios::trunc);
  file << out.str();
  if (!file) throw InputError(output, "", "cannot write the SRDF");
  if (a.json) {
    std::cout << json{{"output", output},
                      {"epsilon", epsilon},
                      {"adjacent", adjacent.size()},
                      {"never", never.size()},
                      {"never_cells", never_cells},
                      {"never_sampled", sampled_never.size()}}
                     .dump()
              << "\n";
  } else {
    std::printf("wrote %s: %zu Adjacent, %zu Never (certified; %zu of them by cell trees), %zu Never (sampled, not "
                "certified)\n",
                output.c_str(), adjacent.size(), never.size(), never_cells, sampled_never.size());
  }
  return 0;
}

}  // namespace

void RegisterSceneCommands(CLI::App& app, Command& selected) {
  // Arguments live as long as the program: the parse fills them, the command reads them.
  struct Args {
    bool list_json = false;
    SceneArgs info, check, compile, exp, dist, srdf;
    std::string srdf_output;
    double srdf_epsilon = 0.01;
    int srdf_sampled = 0;
    uint32_t srdf_max_boxes = CompileOptions{}.prune_max_boxes;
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

  CLI::App* srdf = scene_cmd->add_subcommand("srdf", "write an SRDF of disabled collision pairs (MoveIt style)");
  AddSceneOptions(srdf, a.srdf);
  srdf->add_option("--epsilon", a.srdf_epsilon, "distance the Never pairs are certified to stay above")
      ->capture_default_str();
  srdf->add_option("--sampled", a.srdf_sampled,
                   "also list pairs never within epsilon at this many random configurations (NOT certified)");
  srdf->add_option("--max-boxes", a.srdf_max_boxes, "sub-boxes per pair before a proof gives up")
      ->capture_default_str();
  srdf->add_option("-o,--output", a.srdf_output, "output file (.srdf)")->required();
  CLI::App* dist = app.add_subcommand("distance", "distance bounds of every candidate pair at one configuration");
  AddSceneOptions(dist, a.dist);
  dist->add_option("--config", a.dist_config, "comma-separated joint values, in `scene info` order")->required();
  dist->add_option("--method", a.dist_method, "greedy (GREEDY-DIST), exact, approx (rel. error 0.2), collide (OBB)")
      ->check(CLI::IsMember({"greedy", "exact", "approx", "collide"}));
  dist->add_option("--epsilon", a.dist_epsilon, "clearance threshold for greedy (workspace units)");

  srdf->callback([&selected] {
    selected = [] { return SceneSrdf(a.srdf, a.srdf_epsilon, a.srdf_sampled, a.srdf_max_boxes, a.srdf_output); };
  });
  list->callback([&selected] { selected = [] { return SceneList(a.list_json); }; });
  info->callback([&selected] { selected = [] { return SceneInfo(a.info); }; });
  check->callback([&selected] { selected = [] { return SceneCheck(a.check, a.check_config); }; });
  comp->callback([&selected] { selected = [] { return SceneCompile(a.compile, a.compile_output); }; });
  exp->callback([&selected] { selected = [] { return SceneExport(a.exp, a.export_config, a.export_output); }; });
  dist->callback(
      [&selected] { selected = [] { return Distance(a.dist, a.dist_config, a.dist_method, a.dist_epsilon); }; });
}

}  // namespace adcc::cli
