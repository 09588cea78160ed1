#include "adcc/scene/scene_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/file_source.h"
#include "adcc/scene/urdf_loader.h"
#include "adcc/scene/world_compiler.h"
#include "scene/detail/load_context.h"
#include "scene/detail/yaml_fields.h"

namespace adcc {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Everything a field check needs: the file for messages and its folder for relative paths.
class SceneParser : private internal::YamlFields {
 public:
  SceneParser(std::string path, const LoadOptions& options)
      : YamlFields(std::move(path)), options_(options), files_(internal::FilesOf(options)) {
    base_dir_ = fs::path(path_).parent_path();
    if (base_dir_.empty()) base_dir_ = ".";
  }

  SceneDescription Parse(const YAML::Node& root);

 private:
  // xyz + rpy (URDF's convention) or xyz + quaternion [x, y, z, w] (ROS's), not both.
  Pose ParsePose(const YAML::Node& n, const std::string& field) const {
    CheckKeys(n, field, {"xyz", "rpy", "quaternion"});
    if (n["rpy"] && n["quaternion"])
      Fail(field, n, "give the rotation as rpy or as quaternion, not both");
    const Vec3 xyz = n["xyz"] ? Vector3(n["xyz"], field + ".xyz") : Vec3::Zero();
    if (n["quaternion"]) {
      Pose X = Pose::Identity();
      X.linear() = Quaternion(n["quaternion"], field + ".quaternion").toRotationMatrix();
      X.translation() = xyz;
      return X;
    }
    const Vec3 rpy = n["rpy"] ? Vector3(n["rpy"], field + ".rpy") : Vec3::Zero();
    return PoseFromXyzRpy(xyz, rpy);
  }

  // A path relative to the scene file's folder, which must name an existing file.
  std::string File(const YAML::Node& n, const std::string& field, const char* what) const {
    std::string s = String(n, field);
    if (s.rfind("file://", 0) == 0) s = s.substr(7);
    fs::path p(s);
    if (p.is_relative()) p = base_dir_ / p;
    if (!files_.Exists(p.string()))
      Fail(field, n,
           std::string(what) + " file '" + n.Scalar() + "' not found (looked for " +
               p.lexically_normal().string() + ")");
    return p.lexically_normal().string();
  }

  void Name(const std::string& name, const std::string& field, const YAML::Node& n) {
    if (name.find('/') != std::string::npos)
      Fail(field, n, "name '" + name + "' must not contain '/'");
    const auto [it, inserted] = names_.emplace(name, field);
    if (!inserted)
      Fail(field, n, "duplicate name '" + name + "' (already used by " + it->second + ")");
  }

  RobotInstance ParseRobot(const YAML::Node& n, const std::string& field, bool moving,
                           bool name_required);
  ObstacleDescription ParseObstacle(const YAML::Node& n, const std::string& field);
  SceneDescription ParseMoveIt(const YAML::Node& n, const std::string& field);

  const LoadOptions& options_;
  const FileSource& files_;
  fs::path base_dir_;
  LoadOptions search_;                        // options_ with the scene's package_paths first
  std::map<std::string, std::string> names_;  // object name -> field that defined it
};

RobotInstance SceneParser::ParseRobot(const YAML::Node& n, const std::string& field, bool moving,
                                      bool name_required) {
  CheckKeys(n, field, {"name", "urdf", "srdf", "base"});
  if (name_required && !n["name"])
    Fail(field + ".name", n,
         "missing required key 'name' (needed when robots and moving_obstacles hold more than one "
         "entry)");
  const std::string urdf = File(Require(n, "urdf", field), field + ".urdf", "URDF");
  RobotInstance instance;
  instance.robot = LoadUrdfFile(urdf, search_);
  if (n["srdf"]) ApplySrdfFile(File(n["srdf"], field + ".srdf", "SRDF"), instance.robot, search_);
  if (n["name"]) instance.robot.name = Text(n["name"], field + ".name");
  Name(instance.robot.name, n["name"] ? field + ".name" : field, n);
  if (n["base"]) instance.X_WB = ParsePose(n["base"], field + ".base");
  instance.moving_obstacle = moving;
  return instance;
}

ObstacleDescription SceneParser::ParseObstacle(const YAML::Node& n, const std::string& field) {
  CheckKeys(n, field, {"name", "box", "cylinder", "capsule", "sphere", "mesh", "pose"});
  ObstacleDescription ob;
  ob.name = Text(Require(n, "name", field), field + ".name");
  Name(ob.name, field + ".name", n["name"]);
  std::string shapes;
  int count = 0;
  for (const char* k : {"box", "cylinder", "capsule", "sphere", "mesh"})
    if (n[k]) shapes += (count++ ? ", " : "") + std::string(k);
  if (count != 1)
    Fail(field, n,
         "expected exactly one of box, cylinder, capsule, sphere, mesh, got " + (count ? shapes : "none"));
  // Primitives stay exact shapes (LoadOptions::exact_primitives), or are tessellated.
  auto primitive = [&](const PrimitiveShape& sh) {
    if (options_.exact_primitives)
      ob.shapes.push_back(sh);
    else
      ob.mesh = TessellateShape(sh);
  };
  if (n["box"]) {
    primitive(PrimitiveShape::Box(Vector3(n["box"], field + ".box", /*positive=*/true)));
  } else if (n["cylinder"] || n["capsule"]) {
    const char* key = n["cylinder"] ? "cylinder" : "capsule";
    const std::string f = field + "." + key;
    CheckKeys(n[key], f, {"radius", "length"});
    const double r = Positive(Require(n[key], "radius", f), f + ".radius");
    const double l = Positive(Require(n[key], "length", f), f + ".length");
    primitive(n["cylinder"] ? PrimitiveShape::Cylinder(r, l) : PrimitiveShape::Capsule(r, l));
  } else if (n["sphere"]) {
    const std::string f = field + ".sphere";
    CheckKeys(n["sphere"], f, {"radius"});
    primitive(PrimitiveShape::Sphere(Positive(Require(n["sphere"], "radius", f), f + ".radius")));
  } else {
    const std::string f = field + ".mesh";
    CheckKeys(n["mesh"], f, {"file", "scale"});
    const std::string file = File(Require(n["mesh"], "file", f), f + ".file", "mesh");
    Vec3 scale = Vec3::Ones();
    if (n["mesh"]["scale"]) {
      scale = Vector3(n["mesh"]["scale"], f + ".scale");
      if ((scale.array() == 0.0).any())
        Expected(f + ".scale", n["mesh"]["scale"], "non-zero scale factors");
    }
    try {
      ob.mesh = LoadMesh(files_, file, scale);
    } catch (const MeshError& e) {
      throw MeshError(path_, f + ".file", e.what());
    }
  }
  if (n["pose"]) ob.X_WO = ParsePose(n["pose"], field + ".pose");
  return ob;
}

// A MoveIt problem's robot and world (moveit_planning_scene.h): URDF + SRDF + group, and
// optionally a PlanningScene (world, robot state) and a MotionPlanRequest (its start_state fixes
// the joints outside the group, as MoveIt applies it to the scene's state).
SceneDescription SceneParser::ParseMoveIt(const YAML::Node& n, const std::string& field) {
  CheckKeys(n, field, {"urdf", "srdf", "group", "planning_scene", "request", "world"});
  const std::string urdf = File(Require(n, "urdf", field), field + ".urdf", "URDF");
  const std::string srdf = File(Require(n, "srdf", field), field + ".srdf", "SRDF");
  const MoveItRobot robot = LoadMoveItRobot(urdf, srdf, search_);
  MoveItPlanningScene world;
  world.source = path_;
  if (n["planning_scene"])
    world = LoadMoveItPlanningScene(File(n["planning_scene"], field + ".planning_scene", "planning scene"), search_);
  std::optional<MoveItRequest> request;
  if (n["request"]) request = LoadMoveItRequest(File(n["request"], field + ".request", "request"), search_);
  std::string group = n["group"] ? Text(n["group"], field + ".group") : "";
  if (group.empty() && request) group = request->group_name;
  if (group.empty()) Fail(field + ".group", n, "missing required key 'group' (or a request that names one)");
  SceneDescription scene = MakeMoveItScene(robot, group, world, request ? &request->start_state : nullptr,
                                           request ? request->source : "", search_);
  // world: false keeps the robot part only (its state, attached objects and the robot's own
  // allowed-collision entries): a robot compiled once, for world updates (world_compiler.h).
  if (n["world"] && !Bool(n["world"], field + ".world")) scene = SplitWorld(std::move(scene)).first;
  return scene;
}

SceneDescription SceneParser::Parse(const YAML::Node& root) {
  if (!root.IsMap()) Expected("", root, "a map of scene fields at the top level");
  CheckKeys(root, "",
            {"name", "reference_length", "package_paths", "exclude_adjacent", "robots",
             "moving_obstacles", "obstacles", "disabled_pairs", "moveit"});
  SceneDescription scene;
  scene.source = ValidUtf8(path_);
  scene.name = ValidUtf8(root["name"] ? String(root["name"], "name") : fs::path(path_).stem().string());
  if (root["reference_length"]) {
    scene.reference_length = Number(root["reference_length"], "reference_length");
    if (scene.reference_length < 0.0)
      Expected("reference_length", root["reference_length"], "a number >= 0");
  }
  if (root["exclude_adjacent"])
    scene.exclude_adjacent = Bool(root["exclude_adjacent"], "exclude_adjacent");
  search_ = options_;
  search_.package_paths.clear();
  if (const YAML::Node pp = root["package_paths"]) {
    if (!pp.IsSequence()) Expected("package_paths", pp, "a list of folders");
    for (size_t i = 0; i < pp.size(); ++i) {
      fs::path p(String(pp[i], "package_paths[" + std::to_string(i) + "]"));
      if (p.is_relative()) p = base_dir_ / p;
      search_.package_paths.push_back(p.lexically_normal().string());
    }
  }
  for (const std::string& p : options_.package_paths) search_.package_paths.push_back(p);

  // A list field, or an empty list when absent or null. (yaml-cpp throws when asked the type
  // of a missing key's node, so test IsDefined first.)
  auto list = [&](const char* key) {
    const YAML::Node n = root[key];
    const bool present = n.IsDefined() && !n.IsNull();
    if (present && !n.IsSequence()) Expected(key, n, "a list");
    return present ? n : YAML::Node(YAML::NodeType::Sequence);
  };
  const YAML::Node robots = list("robots");
  const YAML::Node moving = list("moving_obstacles");
  const YAML::Node obstacles = list("obstacles");
  const YAML::Node dp = list("disabled_pairs");
  const size_t trees = robots.size() + moving.size();
  if (const YAML::Node m = root["moveit"]; m.IsDefined() && !m.IsNull()) {
    if (robots.size() > 0 || moving.size() > 0)
      Fail("moveit", m, "a scene with a moveit robot has no robots or moving_obstacles of its own");
    SceneDescription moveit = ParseMoveIt(m, "moveit");
    moveit.source = scene.source;
    moveit.name = scene.name;
    moveit.reference_length = scene.reference_length;
    moveit.exclude_adjacent = scene.exclude_adjacent;
    for (const auto& r : moveit.robots)
      for (const auto& l : r.robot.links) names_.emplace(l.name, "moveit.urdf");
    for (const auto& o : moveit.obstacles) names_.emplace(o.name, "moveit.planning_scene");
    scene = std::move(moveit);
  }
  for (const auto& [key, n, is_moving] :
       {std::tuple{"robots", robots, false}, std::tuple{"moving_obstacles", moving, true}}) {
    for (size_t i = 0; i < n.size(); ++i)
      scene.robots.push_back(
          ParseRobot(n[i], std::string(key) + "[" + std::to_string(i) + "]", is_moving, trees > 1));
  }
  for (size_t i = 0; i < obstacles.size(); ++i)
    scene.obstacles.push_back(ParseObstacle(obstacles[i], "obstacles[" + std::to_string(i) + "]"));

  {
    for (size_t i = 0; i < dp.size(); ++i) {
      const std::string f = "disabled_pairs[" + std::to_string(i) + "]";
      if (!dp[i].IsSequence() || dp[i].size() != 2) Expected(f, dp[i], "a list of 2 object names");
      scene.disabled_pairs.emplace_back(Text(dp[i][0], f + "[0]"), Text(dp[i][1], f + "[1]"));
    }
  }
  return scene;
}

}  // namespace

SceneDescription LoadSceneFile(const std::string& path, const LoadOptions& options) {
  const FileSource& files = internal::FilesOf(options);
  if (!files.Exists(path)) throw SceneFileError(path, "", "scene file not found");
  std::optional<std::string> read = files.Read(path);
  if (!read) throw SceneFileError(path, "", "scene file cannot be read");
  std::string text = std::move(*read);
  // JSON is YAML, except that yaml-cpp rejects tab indentation; JSON allows tabs only as
  // whitespace (a raw tab inside a string is invalid JSON), so mapping them to spaces is exact.
  if (EndsWith(Lower(path), ".json")) std::replace(text.begin(), text.end(), '\t', ' ');
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SceneFileError(path, "",
                         "YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                             ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  try {
    return SceneParser(path, options).Parse(root);
  } catch (const YAML::Exception& e) {
    // Conversion corner cases yaml-cpp throws for rather than reporting; keep the file name.
    throw SceneFileError(path, "", std::string("malformed scene: ") + e.what());
  }
}

SceneDescription LoadSceneArgument(const std::string& scene, const std::string& srdf, const LoadOptions& options) {
  static const std::string kBuiltin = "builtin:";
  const std::string lower = Lower(scene);
  const bool is_urdf = EndsWith(lower, ".urdf");
  const bool is_scene_file =
      EndsWith(lower, ".yaml") || EndsWith(lower, ".yml") || EndsWith(lower, ".json");
  if (!srdf.empty() && !is_urdf)
    throw InputError(scene, "",
                     "an SRDF file (" + srdf +
                         ") applies only to a bare .urdf scene; put it in the scene file's "
                         "robots[i].srdf instead");
  if (scene.rfind(kBuiltin, 0) == 0) return MakeBuiltinScene(scene.substr(kBuiltin.size()), options);
  if (!is_urdf && !is_scene_file)
    throw InputError(
        scene, "",
        "unrecognised scene; expected builtin:NAME, a scene file (.yaml, .yml, .json) or a "
        "URDF file (.urdf)");
  if (!internal::FilesOf(options).Exists(scene)) throw InputError(scene, "", "scene file not found");
  if (is_scene_file) return LoadSceneFile(scene, options);

  SceneDescription out;
  RobotInstance instance;
  instance.robot = LoadUrdfFile(scene, options);
  if (!srdf.empty()) ApplySrdfFile(srdf, instance.robot, options);
  out.name = instance.robot.name;
  out.source = ValidUtf8(scene);
  out.robots.push_back(std::move(instance));
  return out;
}

}  // namespace adcc
