// MoveIt's PlanningScene and MotionPlanRequest YAML files (moveit_planning_scene.h,
// moveit_request.h). Field names follow moveit_msgs; every field is either read, accepted as
// without effect on collisions (colors, velocities, stamps), or refused naming it.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/base/logger.h"
#include "adcc/base/utf8.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/file_source.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/urdf_loader.h"
#include "scene/detail/load_context.h"
#include "scene/detail/yaml_fields.h"

namespace adcc {
namespace {

std::string At(const std::string& field, size_t i) { return field + "[" + std::to_string(i) + "]"; }

class MoveItParser : public internal::YamlFields {
 public:
  using YamlFields::YamlFields;

  // A list field, or an empty list when absent or null.
  YAML::Node List(const YAML::Node& map, const std::string& key, const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Sequence);
    if (!n.IsSequence()) Expected(Join(field, key), n, "a list");
    return n;
  }
  // Fields adcc cannot honour: present and not empty is an error naming the field.
  void RefuseNonEmpty(const YAML::Node& map, const std::string& key, const std::string& field,
                      const std::string& why) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return;
    if ((n.IsSequence() || n.IsMap()) && n.size() == 0) return;
    Fail(Join(field, key), n, why);
  }

  Pose ParsePose(const YAML::Node& n, const std::string& field) const {
    CheckKeys(n, field, {"position", "orientation"});
    Pose X = Pose::Identity();
    if (n["position"]) X.translation() = Point(n["position"], field + ".position");
    if (n["orientation"]) X.linear() = Quaternion(n["orientation"], field + ".orientation").toRotationMatrix();
    return X;
  }
  Pose ParseTransform(const YAML::Node& n, const std::string& field) const {
    CheckKeys(n, field, {"translation", "rotation"});
    Pose X = Pose::Identity();
    if (n["translation"]) X.translation() = Point(n["translation"], field + ".translation");
    if (n["rotation"]) X.linear() = Quaternion(n["rotation"], field + ".rotation").toRotationMatrix();
    return X;
  }
  std::string FrameOf(const YAML::Node& header, const std::string& field) const {
    if (!header.IsDefined() || header.IsNull()) return "";
    CheckKeys(header, field, {"frame_id", "stamp", "seq"});
    if (!header["frame_id"] || header["frame_id"].IsNull()) return "";
    if (!header["frame_id"].IsScalar()) Expected(field + ".frame_id", header["frame_id"], "a frame name");
    std::string f = ValidUtf8(header["frame_id"].Scalar());
    if (!f.empty() && f[0] == '/') f = f.substr(1);  // ROS 1's leading slash
    return f;
  }

  // A shape_msgs/SolidPrimitive: a box, sphere or cylinder as an exact shape (true), a cone as
  // its circumscribed tessellation in `cone` (false).
  bool Primitive(const YAML::Node& n, const std::string& field, PrimitiveShape& shape, TriangleMesh& cone) const {
    CheckKeys(n, field, {"type", "dimensions"});
    const YAML::Node t = Require(n, "type", field);
    if (!t.IsScalar()) Expected(field + ".type", t, "a primitive type");
    std::string type = t.Scalar();
    std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
    // shape_msgs/SolidPrimitive's constants, for files that write the number.
    if (type == "1") type = "box";
    if (type == "2") type = "sphere";
    if (type == "3") type = "cylinder";
    if (type == "4") type = "cone";
    const YAML::Node d = Require(n, "dimensions", field);
    const std::string df = field + ".dimensions";
    auto dims = [&](size_t count, const char* what) {
      if (!d.IsSequence() || d.size() != count) Expected(df, d, what);
      std::vector<double> v;
      for (size_t i = 0; i < count; ++i) v.push_back(Positive(d[i], At(df, i)));
      return v;
    };
    if (type == "box") {
      const auto v = dims(3, "3 sizes [x, y, z]");
      shape = PrimitiveShape::Box(Vec3(v[0], v[1], v[2]));
      return true;
    }
    if (type == "sphere") {
      shape = PrimitiveShape::Sphere(dims(1, "1 radius [r]")[0]);
      return true;
    }
    if (type == "cylinder") {
      const auto v = dims(2, "[height, radius]");
      shape = PrimitiveShape::Cylinder(v[1], v[0]);
      return true;
    }
    if (type == "cone") {
      const auto v = dims(2, "[height, radius]");
      cone = MakeCone(v[1], v[0]);
      return false;
    }
    Fail(field + ".type", t, "unknown primitive type '" + t.Scalar() + "' (expected box, sphere, cylinder or cone)");
  }

  TriangleMesh Mesh(const YAML::Node& n, const std::string& field) const {
    CheckKeys(n, field, {"triangles", "vertices"});
    TriangleMesh m;
    const YAML::Node vs = List(n, "vertices", field);
    for (size_t i = 0; i < vs.size(); ++i) m.vertices.push_back(Point(vs[i], At(field + ".vertices", i)));
    const YAML::Node ts = List(n, "triangles", field);
    for (size_t i = 0; i < ts.size(); ++i) {
      const std::string f = At(field + ".triangles", i);
      YAML::Node idx = ts[i];
      if (idx.IsMap()) {
        CheckKeys(idx, f, {"vertex_indices"});
        idx = Require(idx, "vertex_indices", f);
      }
      if (!idx.IsSequence() || idx.size() != 3) Expected(f, idx, "3 vertex indices");
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const double v = Number(idx[k], At(f, k), "a vertex index");
        if (v < 0 || v != std::floor(v) || v >= double(m.vertices.size()))
          Fail(At(f, k), idx[k],
               "vertex index " + FormatNumber(v) + " is not one of the " + std::to_string(m.vertices.size()) +
                   " vertices");
        tri[k] = static_cast<uint32_t>(v);
      }
      m.triangles.push_back(tri);
    }
    if (m.triangles.empty()) Fail(field, n, "a mesh without triangles");
    return m;
  }

  MoveItCollisionObject CollisionObject(const YAML::Node& n, const std::string& field) const {
    CheckKeys(n, field,
              {"header", "pose", "id", "type", "primitives", "primitive_poses", "meshes", "mesh_poses", "planes",
               "plane_poses", "subframe_names", "subframe_poses", "operation"});
    MoveItCollisionObject o;
    o.id = Text(Require(n, "id", field), field + ".id");
    o.frame_id = FrameOf(n["header"], field + ".header");
    if (n["pose"]) o.X_FO = ParsePose(n["pose"], field + ".pose");
    if (const YAML::Node op = n["operation"]; op.IsDefined() && !op.IsNull()) {
      // ADD (0) is what a full scene holds; REMOVE, APPEND and MOVE edit a previous one.
      const std::string s = op.IsScalar() ? op.Scalar() : "";
      if (!(s == "0" || s == "add" || s == "ADD" || s == std::string(1, '\0')))
        Fail(field + ".operation", op,
             "operation '" + s + "' edits an earlier scene (only ADD, 0, belongs in a full planning scene)");
    }
    RefuseNonEmpty(n, "planes", field, "planes are not supported (give a thin box instead)");
    for (const char* kind : {"primitives", "meshes"}) {
      const bool prim = std::string(kind) == "primitives";
      const std::string poses_key = prim ? "primitive_poses" : "mesh_poses";
      const YAML::Node shapes = List(n, kind, field);
      const YAML::Node poses = List(n, poses_key, field);
      if (shapes.size() != poses.size())
        Fail(Join(field, poses_key), n[poses_key],
             std::to_string(poses.size()) + " poses for " + std::to_string(shapes.size()) + " " + kind);
      for (size_t i = 0; i < shapes.size(); ++i) {
        const std::string f = At(Join(field, kind), i);
        const Pose X = ParsePose(poses[i], At(Join(field, poses_key), i));
        PrimitiveShape shape;
        TriangleMesh mesh;
        if (prim && Primitive(shapes[i], f, shape, mesh)) {
          shape.X_OS = X;
          o.shapes.push_back(shape);
        } else {
          o.mesh.Append(prim ? mesh : Mesh(shapes[i], f), X);
        }
      }
    }
    if (o.mesh.empty() && o.shapes.empty()) Fail(field, n, "collision object '" + o.id + "' has no primitives or meshes");
    return o;
  }

  MoveItRobotState RobotState(const YAML::Node& n, const std::string& field) const {
    MoveItRobotState s;
    if (!n.IsDefined() || n.IsNull()) return s;
    CheckKeys(n, field, {"joint_state", "multi_dof_joint_state", "attached_collision_objects", "is_diff"});
    if (const YAML::Node js = n["joint_state"]; js.IsDefined() && !js.IsNull()) {
      const std::string f = field + ".joint_state";
      CheckKeys(js, f, {"header", "name", "position", "velocity", "effort"});
      const YAML::Node names = List(js, "name", f), positions = List(js, "position", f);
      if (names.size() != positions.size())
        Fail(f + ".position", js["position"],
             std::to_string(positions.size()) + " positions for " + std::to_string(names.size()) + " joint names");
      for (size_t i = 0; i < names.size(); ++i)
        s.joint_positions.emplace_back(Text(names[i], At(f + ".name", i)), Number(positions[i], At(f + ".position", i)));
    }
    if (const YAML::Node md = n["multi_dof_joint_state"]; md.IsDefined() && !md.IsNull()) {
      const std::string f = field + ".multi_dof_joint_state";
      CheckKeys(md, f, {"header", "joint_names", "transforms", "twist", "wrench"});
      const YAML::Node names = List(md, "joint_names", f), transforms = List(md, "transforms", f);
      if (names.size() != transforms.size())
        Fail(f + ".transforms", md["transforms"],
             std::to_string(transforms.size()) + " transforms for " + std::to_string(names.size()) + " joints");
      if (names.size() > 1)
        Fail(f + ".joint_names", names, "more than one multi-DOF joint (adcc supports the virtual joint alone)");
      if (names.size() == 1) s.root_pose = ParseTransform(transforms[0], f + ".transforms[0]");
    }
    const YAML::Node att = List(n, "attached_collision_objects", field);
    for (size_t i = 0; i < att.size(); ++i) {
      const std::string f = At(field + ".attached_collision_objects", i);
      CheckKeys(att[i], f, {"link_name", "object", "touch_links", "detach_posture", "weight"});
      MoveItAttachedObject a;
      a.link_name = Text(Require(att[i], "link_name", f), f + ".link_name");
      a.object = CollisionObject(Require(att[i], "object", f), f + ".object");
      const YAML::Node touch = List(att[i], "touch_links", f);
      for (size_t k = 0; k < touch.size(); ++k) a.touch_links.push_back(Text(touch[k], At(f + ".touch_links", k)));
      s.attached.push_back(std::move(a));
    }
    return s;
  }
};

YAML::Node LoadYaml(const std::string& path, const LoadOptions& options, const char* what) {
  const FileSource& files = internal::FilesOf(options);
  if (!files.Exists(path)) throw SceneFileError(path, "", std::string(what) + " file not found");
  std::optional<std::string> text = files.Read(path);
  if (!text) throw SceneFileError(path, "", std::string(what) + " file cannot be read");
  try {
    YAML::Node root = YAML::Load(*text);
    if (!root.IsMap()) throw SceneFileError(path, "", std::string("expected a ") + what + " (a YAML map)");
    return root;
  } catch (const YAML::Exception& e) {
    throw SceneFileError(path, "",
                         "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

// yaml-cpp throws for some conversion corner cases instead of reporting: keep the file's name.
template <typename F>
auto Guarded(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const YAML::Exception& e) {
    throw SceneFileError(path, "", std::string("malformed file: ") + e.what());
  }
}

bool IsIdentity(const Pose& X) {
  return X.translation().norm() <= 1e-12 && (X.linear() - Mat3::Identity()).norm() <= 1e-12;
}

}  // namespace

MoveItPlanningScene LoadMoveItPlanningScene(const std::string& path, const LoadOptions& options) {
  const YAML::Node root = LoadYaml(path, options, "planning scene");
  return Guarded(path, [&] {
    MoveItParser p(path);
    p.CheckKeys(root, "",
                {"name", "robot_state", "robot_model_name", "fixed_frame_transforms", "allowed_collision_matrix",
                 "link_padding", "link_scale", "object_colors", "world", "is_diff"});
    MoveItPlanningScene s;
    s.source = ValidUtf8(path);
    if (root["name"] && root["name"].IsScalar()) s.name = ValidUtf8(root["name"].Scalar());
    if (root["is_diff"] && p.Bool(root["is_diff"], "is_diff"))
      p.Fail("is_diff", root["is_diff"], "a diff scene edits another one; give the full scene");
    s.robot_state = p.RobotState(root["robot_state"], "robot_state");
    const YAML::Node fixed = p.List(root, "fixed_frame_transforms", "");
    for (size_t i = 0; i < fixed.size(); ++i) {
      const std::string f = At("fixed_frame_transforms", i);
      p.CheckKeys(fixed[i], f, {"header", "child_frame_id", "transform"});
      const Pose X = fixed[i]["transform"] ? p.ParseTransform(fixed[i]["transform"], f + ".transform") : Pose::Identity();
      if (!IsIdentity(X))
        p.Fail(f + ".transform", fixed[i]["transform"],
               "a fixed frame away from the planning frame is not supported (objects must be given in the planning "
               "frame)");
      if (fixed[i]["child_frame_id"] && fixed[i]["child_frame_id"].IsScalar())
        s.planning_frames.push_back(ValidUtf8(fixed[i]["child_frame_id"].Scalar()));
    }
    for (const char* key : {"link_padding", "link_scale"}) {
      const YAML::Node l = p.List(root, key, "");
      const bool padding = std::string(key) == "link_padding";
      for (size_t i = 0; i < l.size(); ++i) {
        const std::string f = At(key, i);
        p.CheckKeys(l[i], f, {"link_name", padding ? "padding" : "scale"});
        const double v = p.Number(p.Require(l[i], padding ? "padding" : "scale", f), f);
        if (v != (padding ? 0.0 : 1.0))
          p.Fail(f, l[i], std::string("link ") + (padding ? "padding" : "scaling") +
                              " is not supported (check with a clearance instead: --clearance)");
      }
    }
    if (const YAML::Node acm = root["allowed_collision_matrix"]; acm.IsDefined() && !acm.IsNull()) {
      const std::string f = "allowed_collision_matrix";
      p.CheckKeys(acm, f, {"entry_names", "entry_values", "default_entry_names", "default_entry_values"});
      const YAML::Node names = p.List(acm, "entry_names", f), values = p.List(acm, "entry_values", f);
      if (values.size() != names.size())
        p.Fail(f + ".entry_values", acm["entry_values"],
               std::to_string(values.size()) + " rows for " + std::to_string(names.size()) + " entry names");
      std::vector<std::string> n;
      for (size_t i = 0; i < names.size(); ++i) n.push_back(p.Text(names[i], At(f + ".entry_names", i)));
      for (size_t i = 0; i < values.size(); ++i) {
        const std::string row = At(f + ".entry_values", i);
        YAML::Node r = values[i];
        if (r.IsMap() && r["enabled"]) r = r["enabled"];  // moveit_msgs/AllowedCollisionEntry
        if (!r.IsSequence() || r.size() != n.size()) p.Expected(row, r, "a list of " + std::to_string(n.size()) + " booleans");
        for (size_t k = i + 1; k < n.size(); ++k) s.allowed_pairs.emplace_back(n[i], n[k], p.Bool(r[k], At(row, k)));
      }
      const YAML::Node dn = p.List(acm, "default_entry_names", f), dv = p.List(acm, "default_entry_values", f);
      if (dn.size() != dv.size())
        p.Fail(f + ".default_entry_values", acm["default_entry_values"],
               std::to_string(dv.size()) + " values for " + std::to_string(dn.size()) + " names");
      for (size_t i = 0; i < dn.size(); ++i)
        s.allowed_default.emplace_back(p.Text(dn[i], At(f + ".default_entry_names", i)),
                                       p.Bool(dv[i], At(f + ".default_entry_values", i)));
    }
    if (const YAML::Node w = root["world"]; w.IsDefined() && !w.IsNull()) {
      p.CheckKeys(w, "world", {"collision_objects", "octomap"});
      if (const YAML::Node o = w["octomap"]; o.IsDefined() && !o.IsNull()) {
        const YAML::Node data = o["octomap"].IsDefined() && o["octomap"].IsMap() ? o["octomap"]["data"] : YAML::Node();
        if (!data.IsDefined() || !data.IsSequence() || data.size() > 0)
          p.Fail("world.octomap", o, "octomaps are not supported (give the occupied space as boxes or meshes)");
      }
      const YAML::Node objects = p.List(w, "collision_objects", "world");
      for (size_t i = 0; i < objects.size(); ++i)
        s.world.push_back(p.CollisionObject(objects[i], At("world.collision_objects", i)));
    }
    return s;
  });
}

MoveItRequest LoadMoveItRequest(const std::string& path, const LoadOptions& options) {
  const YAML::Node root = LoadYaml(path, options, "motion plan request");
  return Guarded(path, [&] {
    MoveItParser p(path);
    p.CheckKeys(root, "",
                {"workspace_parameters", "start_state", "goal_constraints", "path_constraints",
                 "trajectory_constraints", "reference_trajectories", "pipeline_id", "planner_id", "group_name",
                 "num_planning_attempts", "allowed_planning_time", "max_velocity_scaling_factor",
                 "max_acceleration_scaling_factor", "cartesian_speed_end_effector_link", "cartesian_speed_limited_link",
                 "max_cartesian_speed"});
    MoveItRequest r;
    r.source = ValidUtf8(path);
    r.group_name = p.Text(p.Require(root, "group_name", ""), "group_name");
    if (root["planner_id"] && root["planner_id"].IsScalar()) r.planner_id = ValidUtf8(root["planner_id"].Scalar());
    if (root["allowed_planning_time"]) {
      r.allowed_planning_time = p.Number(root["allowed_planning_time"], "allowed_planning_time");
      if (r.allowed_planning_time < 0) p.Expected("allowed_planning_time", root["allowed_planning_time"], "seconds >= 0");
    }
    r.start_state = p.RobotState(root["start_state"], "start_state");
    if (const YAML::Node pc = root["path_constraints"]; pc.IsDefined() && !pc.IsNull()) {
      for (const char* k : {"joint_constraints", "position_constraints", "orientation_constraints",
                            "visibility_constraints"})
        p.RefuseNonEmpty(pc, k, "path_constraints", "path constraints are not supported");
    }
    if (const YAML::Node tc = root["trajectory_constraints"]; tc.IsDefined() && !tc.IsNull())
      p.RefuseNonEmpty(tc, "constraints", "trajectory_constraints", "trajectory constraints are not supported");
    p.RefuseNonEmpty(root, "reference_trajectories", "", "reference trajectories are not supported");
    const YAML::Node goals = p.List(root, "goal_constraints", "");
    if (goals.size() != 1)
      p.Fail("goal_constraints", root["goal_constraints"],
             "expected one goal (a set of joint constraints), got " + std::to_string(goals.size()));
    const std::string gf = "goal_constraints[0]";
    p.CheckKeys(goals[0], gf,
                {"name", "joint_constraints", "position_constraints", "orientation_constraints", "visibility_constraints"});
    for (const char* k : {"position_constraints", "orientation_constraints", "visibility_constraints"})
      p.RefuseNonEmpty(goals[0], k, gf,
                       std::string(k) + " are not supported: adcc plans to a joint goal (solve the IK first)");
    const YAML::Node jc = p.List(goals[0], "joint_constraints", gf);
    if (jc.size() == 0) p.Fail(gf + ".joint_constraints", goals[0], "no joint constraints: the goal names no joint");
    std::set<std::string> seen;
    for (size_t i = 0; i < jc.size(); ++i) {
      const std::string f = At(gf + ".joint_constraints", i);
      p.CheckKeys(jc[i], f, {"joint_name", "position", "tolerance_above", "tolerance_below", "weight"});
      const std::string joint = p.Text(p.Require(jc[i], "joint_name", f), f + ".joint_name");
      if (!seen.insert(joint).second) p.Fail(f + ".joint_name", jc[i], "joint '" + joint + "' constrained twice");
      r.goal.emplace_back(joint, p.Number(p.Require(jc[i], "position", f), f + ".position"));
    }
    return r;
  });
}

MoveItRobot LoadMoveItRobot(const std::string& urdf, const std::string& srdf, const LoadOptions& options) {
  MoveItRobot r;
  r.urdf = urdf;
  r.srdf = srdf;
  r.robot = LoadUrdfFile(urdf, options);
  if (!srdf.empty()) {
    ApplySrdfFile(srdf, r.robot, options);
    r.groups = LoadSrdfGroups(srdf, r.robot, options);
  }
  return r;
}

namespace {

bool HasLink(const RobotDescription& robot, const std::string& name) {
  return std::any_of(robot.links.begin(), robot.links.end(), [&](const LinkDescription& l) { return l.name == name; });
}

// The frames a world object may be given in: the planning frame, by any of its names ("",
// "world", and the frames fixed_frame_transforms puts at it).
bool IsPlanningFrame(const std::string& frame, const MoveItPlanningScene& scene) {
  return frame.empty() || frame == "world" ||
         std::find(scene.planning_frames.begin(), scene.planning_frames.end(), frame) != scene.planning_frames.end();
}

}  // namespace

std::vector<ObstacleDescription> MoveItWorldObstacles(const MoveItPlanningScene& scene, const RobotDescription& robot,
                                                      bool exact_primitives) {
  std::vector<ObstacleDescription> out;
  std::set<std::string> ids;
  for (size_t i = 0; i < scene.world.size(); ++i) {
    const MoveItCollisionObject& o = scene.world[i];
    const std::string field = At("world.collision_objects", i);
    if (!IsPlanningFrame(o.frame_id, scene)) {
      if (HasLink(robot, o.frame_id))
        throw SceneFileError(scene.source, field + ".header.frame_id",
                             "an object placed relative to robot link '" + o.frame_id +
                                 "' is not supported (attach it with attached_collision_objects, or give its pose "
                                 "in the planning frame)");
      throw SceneFileError(scene.source, field + ".header.frame_id",
                           "unknown frame '" + o.frame_id + "' (expected the planning frame: '' or 'world')");
    }
    if (!ids.insert(o.id).second)
      throw SceneFileError(scene.source, field + ".id", "collision object id '" + o.id + "' used twice");
    if (HasLink(robot, o.id))
      throw SceneFileError(scene.source, field + ".id", "collision object id '" + o.id + "' is a robot link's name");
    ObstacleDescription ob;
    ob.name = o.id;
    ob.mesh = o.mesh;
    ob.X_WO = o.X_FO;
    if (exact_primitives)
      ob.shapes = o.shapes;
    else
      for (const PrimitiveShape& sh : o.shapes) ob.mesh.Append(TessellateShape(sh));
    out.push_back(std::move(ob));
  }
  return out;
}

SceneDescription MakeMoveItScene(const MoveItRobot& robot, const std::string& group, const MoveItPlanningScene& scene,
                                 const MoveItRobotState* start, const std::string& start_source,
                                 const LoadOptions& options) {
  const std::string& srdf_source = robot.srdf.empty() ? robot.urdf : robot.srdf;
  if (robot.groups.empty())
    throw InputError(srdf_source, "", "no planning groups: a MoveIt problem needs the robot's SRDF with its <group>s");
  const PlanningGroup& g = FindPlanningGroup(robot.groups, group, start_source.empty() ? scene.source : start_source);

  // Joint values: the scene's robot state, then the request's start state on top.
  std::map<std::string, double> positions;
  auto take = [&](const MoveItRobotState& s, const std::string& source, const std::string& field) {
    for (size_t i = 0; i < s.joint_positions.size(); ++i) {
      const auto& [name, value] = s.joint_positions[i];
      const bool known = std::any_of(robot.robot.joints.begin(), robot.robot.joints.end(),
                                     [&](const JointDescription& j) { return j.name == name; });
      if (!known) throw SceneFileError(source, At(field + ".joint_state.name", i), "the URDF has no joint '" + name + "'");
      positions[name] = value;
    }
  };
  take(scene.robot_state, scene.source, "robot_state");
  if (start != nullptr) take(*start, start_source, "start_state");

  RobotInstance inst;
  inst.robot = FixJointsOutsideGroup(robot.robot, g, positions, start_source.empty() ? scene.source : start_source);
  const MoveItRobotState& root_state = start != nullptr && start->root_pose ? *start : scene.robot_state;
  if (root_state.root_pose) inst.X_WB = *root_state.root_pose;

  // Attached objects (the start state's replace the scene's, as in MoveIt's diff of a state):
  // a link of their own on a fixed joint, so that their touch links are excluded by name.
  const bool start_attaches = start != nullptr && !start->attached.empty();
  const MoveItRobotState& attach_state = start_attaches ? *start : scene.robot_state;
  const std::string& attach_source = start_attaches ? start_source : scene.source;
  const std::string attach_field = start_attaches ? "start_state" : "robot_state";
  for (size_t i = 0; i < attach_state.attached.size(); ++i) {
    const MoveItAttachedObject& a = attach_state.attached[i];
    const std::string field = At(attach_field + ".attached_collision_objects", i);
    if (!HasLink(inst.robot, a.link_name))
      throw SceneFileError(attach_source, field + ".link_name", "the URDF has no link '" + a.link_name + "'");
    if (!a.object.frame_id.empty() && a.object.frame_id != a.link_name)
      throw SceneFileError(attach_source, field + ".object.header.frame_id",
                           "an attached object's pose must be in its link's frame ('" + a.link_name + "'), not '" +
                               a.object.frame_id + "'");
    if (HasLink(inst.robot, a.object.id))
      throw SceneFileError(attach_source, field + ".object.id", "the name '" + a.object.id + "' is taken");
    LinkDescription link;
    link.name = a.object.id;
    // Robot links are triangles: an attached object's primitives are tessellated (circumscribed).
    link.collision = a.object.mesh;
    for (const PrimitiveShape& sh : a.object.shapes) link.collision.Append(TessellateShape(sh));
    link.collision.Transform(a.object.X_FO);
    JointDescription joint;
    joint.name = "attached:" + a.object.id;
    joint.type = JointType::kFixed;
    joint.parent_link = a.link_name;
    joint.child_link = a.object.id;
    inst.robot.links.push_back(std::move(link));
    inst.robot.joints.push_back(std::move(joint));
    for (size_t k = 0; k < a.touch_links.size(); ++k) {
      if (!HasLink(inst.robot, a.touch_links[k]))
        throw SceneFileError(attach_source, At(field + ".touch_links", k), "the URDF has no link '" + a.touch_links[k] + "'");
      inst.robot.disabled_pairs.emplace_back(a.object.id, a.touch_links[k]);
    }
  }

  SceneDescription out;
  out.name = scene.name.empty() ? inst.robot.name : scene.name;
  out.source = scene.source;
  out.obstacles = MoveItWorldObstacles(scene, inst.robot, options.exact_primitives);

  // The allowed collision matrix: MoveIt's full matrix replaces the SRDF's, so an entry that
  // says "not allowed" checks a pair the SRDF disabled (checking more is always sound).
  // Only objects can collide: a link without collision geometry (a tool frame, "world") that
  // the matrix names is skipped as MoveIt would skip it; a name that is neither link nor object
  // is counted and warned about.
  std::set<std::string> names, links_without_geometry;
  for (const LinkDescription& l : inst.robot.links)
    (l.collision.empty() ? links_without_geometry : names).insert(l.name);
  for (const ObstacleDescription& o : out.obstacles) names.insert(o.name);
  size_t unknown = 0;
  auto skip = [&](const std::string& n) {
    if (names.count(n)) return false;
    if (!links_without_geometry.count(n)) ++unknown;
    return true;
  };
  auto drop_srdf_pair = [&](const std::string& a, const std::string& b) {
    auto& d = inst.robot.disabled_pairs;
    d.erase(std::remove_if(d.begin(), d.end(),
                           [&](const auto& p) { return (p.first == a && p.second == b) || (p.first == b && p.second == a); }),
            d.end());
  };
  for (const auto& [a, b, allowed] : scene.allowed_pairs) {
    const bool skip_a = skip(a), skip_b = skip(b);  // both names counted
    if (skip_a || skip_b) continue;
    if (allowed)
      out.disabled_pairs.emplace_back(a, b);
    else
      drop_srdf_pair(a, b);
  }
  for (const auto& [a, allowed] : scene.allowed_default) {
    if (skip(a)) continue;
    if (allowed)
      for (const std::string& b : names)
        if (b != a) out.disabled_pairs.emplace_back(a, b);
  }
  if (unknown > 0)
    Log(options.logger, LogLevel::kWarn,
        scene.source + ": " + std::to_string(unknown) +
            " allowed_collision_matrix entries name neither a link nor an object of this scene (skipped)");
  out.robots.push_back(std::move(inst));
  return out;
}

Config MoveItConfig(const CompiledScene& scene, const std::vector<std::pair<std::string, double>>& positions,
                    const std::string& source, const std::string& field) {
  Config q = Config::Zero(Eigen::Index(scene.dof()));
  std::vector<bool> set(scene.dof(), false);
  for (size_t i = 0; i < positions.size(); ++i) {
    const auto& [name, value] = positions[i];
    size_t d = 0;
    while (d < scene.dof() && scene.dof_name(d) != name) ++d;
    if (d == scene.dof())
      throw ConfigurationError(source, At(field, i), "joint '" + name + "' is not a joint of the planning group");
    q[Eigen::Index(d)] = value;
    set[d] = true;
  }
  for (size_t d = 0; d < scene.dof(); ++d)
    if (!set[d]) throw ConfigurationError(source, field, "no position for joint '" + std::string(scene.dof_name(d)) + "'");
  scene.ValidateConfig(q, source + ": " + field);
  return q;
}

Config MoveItStart(const CompiledScene& scene, const MoveItRobot& robot, const MoveItPlanningScene& planning_scene,
                   const MoveItRequest& request) {
  std::map<std::string, double> positions;
  for (const JointDescription& j : robot.robot.joints) positions[j.name] = DefaultJointPosition(j);
  for (const auto& [name, value] : planning_scene.robot_state.joint_positions) positions[name] = value;
  for (const auto& [name, value] : request.start_state.joint_positions) positions[name] = value;
  Config q = Config::Zero(Eigen::Index(scene.dof()));
  for (size_t d = 0; d < scene.dof(); ++d) {
    const auto it = positions.find(std::string(scene.dof_name(d)));
    if (it == positions.end())
      throw ConfigurationError(request.source, "start_state",
                               "no position for joint '" + std::string(scene.dof_name(d)) + "'");
    q[Eigen::Index(d)] = it->second;
  }
  scene.ValidateConfig(q, request.source + ": start_state");
  return q;
}

}  // namespace adcc
