// Procedural robots of the builtin scenes (internal/builtin_robots.h).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/file_source.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/urdf_loader.h"
#include "scene/detail/builtin_meshes.h"
#include "scene/detail/builtin_robots.h"
#include "scene/detail/load_context.h"

namespace adcc::internal::builtin {
namespace {

void AddLink(RobotDescription& r, const std::string& name, TriangleMesh mesh) {
  r.links.push_back({name, std::move(mesh)});
}

void AddRevolute(RobotDescription& r, const std::string& name, const std::string& parent, const std::string& child,
                 const Pose& X_PJ, const Vec3& axis, double lower, double upper) {
  JointDescription j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  r.joints.push_back(std::move(j));
}

// The welding gun of Fig. 11b (Tool::kWeldingGun), in link 6's frame at scale 1: a body, a
// swan neck of three chords around a bend of kGunBend radians, a nozzle.
constexpr int kWeldingGunCylinders = 5;
constexpr double kGunBodyEnd = 0.24, kGunBendRadius = 0.14, kGunBend = M_PI / 4, kGunNozzle = 0.10;

TriangleMesh MakeWeldingGun(double s, int n) {
  TriangleMesh m;
  auto at = [&](double x, double z) -> Vec3 { return Vec3(x, 0, z) * s; };
  m.Append(MakeRod(at(0.02, 0), at(kGunBodyEnd, 0), 0.035 * s, n));  // body, on the flange
  // The neck bends toward -z about a centre kGunBendRadius below the body's end.
  auto neck = [&](double phi) -> Vec3 {
    return at(kGunBodyEnd + kGunBendRadius * std::sin(phi), -kGunBendRadius * (1 - std::cos(phi)));
  };
  for (int i = 0; i < 3; ++i) m.Append(MakeRod(neck(kGunBend * i / 3), neck(kGunBend * (i + 1) / 3), 0.018 * s, n));
  const Vec3 tip = neck(kGunBend), dir(std::cos(kGunBend), 0, -std::sin(kGunBend));
  m.Append(MakeRod(tip, tip + kGunNozzle * s * dir, 0.022 * s, n));  // nozzle
  return m;
}

// Circle segments giving a procedural 6R arm of about `triangles` triangles: eight link
// cylinders (nine with the thin torch, thirteen with the welding gun) of 4n triangles, 36 in
// boxes, 96 in the flange.
int Arm6SegmentsFor(int triangles, Tool tool) {
  const int fixed = 36 + 96 + (tool == Tool::kGripper ? 36 : 0);
  const int cylinders = 8 + (tool == Tool::kThinTool ? 1 : 0) + (tool == Tool::kWeldingGun ? kWeldingGunCylinders : 0);
  return std::max(8, static_cast<int>(std::lround((triangles - fixed) / (4.0 * cylinders))));
}

}  // namespace

// A skinny serial linkage (Fig. 1a, 11c): a small mounting block `base`, then `n` links of
// `length` hanging along -z, each a square prism of 16 triangles; joint axes alternate x, y so
// the chain is spatial. At q = 0 the chain is a straight vertical line below its base.
RobotDescription MakeLinkage(const std::string& name, int n, double length, double radius, double limit) {
  RobotDescription r;
  r.name = name;
  r.source = "builtin:linkage";
  r.root_link = "base";
  AddLink(r, "base", MakeBox(Vec3(4 * radius, 4 * radius, 0.1 * length)));
  // MakeCylinder with 4 segments: a square prism, 8 side + 8 cap triangles.
  const TriangleMesh prism = Placed(MakeCylinder(radius, 0.9 * length, 4), T(0, 0, -0.5 * length));
  std::string parent = "base";
  for (int k = 1; k <= n; ++k) {
    const std::string link = "link_" + std::to_string(k);
    AddLink(r, link, prism);
    const Pose X_PJ = k == 1 ? T(0, 0, -0.05 * length) : T(0, 0, -length);
    AddRevolute(r, "joint_" + std::to_string(k), parent, link, X_PJ, k % 2 == 1 ? Vec3::UnitX() : Vec3::UnitY(), -limit,
                limit);
    parent = link;
  }
  return r;
}

// A procedural 6R arm with the IRB 2400's kinematics (same joint origins, axes and limits as
// the URDF, joints 4 and 6 clamped to [-pi, pi]) and links made of cylinders and boxes. Link
// frames coincide with the URDF's, so poses and configurations carry over.
RobotDescription MakeArm6(const std::string& name, const Arm6Options& o) {
  const double s = o.scale;
  const int n = o.segments;
  auto cyl = [&](double r, double len, const Pose& X) { return Placed(MakeCylinder(r * s, len * s, n), X); };
  auto box = [&](double x, double y, double z, const Pose& X) { return Placed(MakeBox(Vec3(x, y, z) * s), X); };
  RobotDescription r;
  r.name = name;
  r.source = "builtin:arm6";
  r.root_link = "base_link";

  AddLink(r, "base_link", cyl(0.30, 0.20, T(0, 0, 0.10 * s)));
  TriangleMesh l1 = cyl(0.22, 0.28, T(0, 0, 0.37 * s));
  l1.Append(box(0.30, 0.40, 0.16, T(kIrbJ2X * s, 0, 0.56 * s)));
  AddLink(r, "link_1", std::move(l1));
  TriangleMesh l2 = box(0.16, 0.16, kIrbUpperArm - 0.16, T(0, 0, 0.5 * kIrbUpperArm * s));
  l2.Append(cyl(0.10, 0.24, ZToY()));
  l2.Append(cyl(0.10, 0.24, T(0, 0, kIrbUpperArm * s) * ZToY()));
  AddLink(r, "link_2", std::move(l2));
  TriangleMesh l3 = box(0.28, 0.20, 0.22, T(0.12 * s, 0, kIrbJ4Z * s));
  l3.Append(cyl(0.11, 0.22, ZToY()));
  AddLink(r, "link_3", std::move(l3));
  AddLink(r, "link_4", cyl(0.07, 0.42, T(0.21 * s, 0, 0) * ZToX()));
  TriangleMesh l5 = cyl(0.06, 0.12, ZToY());
  l5.Append(cyl(0.045, 0.06, T(0.04 * s, 0, 0) * ZToX()));
  AddLink(r, "link_5", std::move(l5));
  TriangleMesh l6 =
      Placed(MakeCylinder(0.04 * s, 0.02 * s, std::min(n, 24)), T(0.01 * s, 0, 0) * ZToX());  // flange, x in [0, 0.02]
  switch (o.tool) {
    case Tool::kNone:
      break;
    case Tool::kGripper:  // two fingers
      l6.Append(box(0.04, 0.10, 0.03, T(0.04 * s, 0, 0)));
      l6.Append(box(0.08, 0.015, 0.03, T(0.10 * s, 0.04 * s, 0)));
      l6.Append(box(0.08, 0.015, 0.03, T(0.10 * s, -0.04 * s, 0)));
      break;
    case Tool::kThinTool:  // Fig. 12a's arc-welding gun: a long thin torch
      l6.Append(cyl(0.012, 0.50, T(0.27 * s, 0, 0) * ZToX()));
      break;
    case Tool::kWeldingGun:
      l6.Append(MakeWeldingGun(s, n));
      break;
    case Tool::kGrazingTool:  // Fig. 14's end-effector: a flat-bottomed rod, 1,080 triangles
      l6.Append(
          Placed(MakeCylinder(0.03 * s, o.tool_length * s, 246), T((0.02 + 0.5 * o.tool_length) * s, 0, 0) * ZToX()));
      break;
  }
  AddLink(r, "link_6", std::move(l6));

  AddRevolute(r, "joint_1", "base_link", "link_1", Pose::Identity(), Vec3::UnitZ(), -kPi, kPi);
  AddRevolute(r, "joint_2", "link_1", "link_2", T(kIrbJ2X * s, 0, kIrbJ2Z * s), Vec3::UnitY(), -1.7453, 1.9199);
  AddRevolute(r, "joint_3", "link_2", "link_3", T(0, 0, kIrbUpperArm * s), Vec3::UnitY(), -1.0472, 1.1345);
  AddRevolute(r, "joint_4", "link_3", "link_4", T(kIrbJ4X * s, 0, kIrbJ4Z * s), Vec3::UnitX(), -kPi, kPi);
  AddRevolute(r, "joint_5", "link_4", "link_5", T(kIrbJ5X * s, 0, 0), Vec3::UnitY(), -2.0944, 2.0944);
  AddRevolute(r, "joint_6", "link_5", "link_6", T(kIrbJ6X * s, 0, 0), Vec3::UnitX(), -kPi, kPi);
  return r;
}

ArmChoice IrbArm(const std::string& name, double procedural_scale, int procedural_triangles,
                 const LoadOptions& options) {
  ArmChoice c;
  const FileSource& files = FilesOf(options);
  const std::string& dir = options.models_dir;
  const std::string urdf = dir.empty() ? "" : dir + "/abb_irb2400/robot.urdf";
  if (!urdf.empty() && files.Exists(urdf)) {
    c.robot = LoadUrdfFile(urdf, options);
    const std::string srdf = dir + "/abb_irb2400/robot.srdf";
    if (files.Exists(srdf)) ApplySrdfFile(srdf, c.robot, options);
    c.scale = 1.0;
    // Measured, not assumed: joint 4 and joint 5 origins give the forearm.
    Vec3 p = Vec3::Zero();
    for (const JointDescription& j : c.robot.joints)
      if (j.name == "joint_4" || j.name == "joint_5") p += j.X_PJ.translation();
    c.forearm = p.norm() > 0 ? p.norm() : kIrbForearm;
  } else {
    Arm6Options o;
    o.scale = procedural_scale;
    o.segments = Arm6SegmentsFor(procedural_triangles, Tool::kNone);
    c.robot = MakeArm6(name, o);
    c.scale = procedural_scale;
    c.forearm = kIrbForearm * procedural_scale;
  }
  c.robot.name = name;
  return c;
}

// The F 200 stand-in (Fig. 11b, 12a, 12d, 14): the procedural 6R arm with a tool, scaled so its
// forearm is `forearm`, about 2,502 triangles as in the paper.
RobotDescription F200Arm(const std::string& name, double forearm, Tool tool, double tool_length) {
  Arm6Options o;
  o.scale = forearm / kIrbForearm;
  o.tool = tool;
  o.tool_length = tool_length;
  o.segments = tool == Tool::kGrazingTool ? 43 : Arm6SegmentsFor(2502, tool);
  return MakeArm6(name, o);
}

Pose LinkPose(const RobotDescription& robot, const Config& q, const std::string& link) {
  // The compiled kinematics (forward_kinematics.h), so mimic joints and the configuration
  // order are exactly the checkers'. The pair set is irrelevant here: no culling work.
  SceneDescription s;
  s.robots.push_back({robot, Pose::Identity(), false});
  CompileOptions options;
  options.cull_by_swept_spheres = false;
  const CompiledScene scene = CompileScene(s, options);
  scene.ValidateConfig(q, "configuration of robot '" + robot.name + "'");
  std::vector<Pose> X_WF;
  ForwardKinematics(scene, q.data(), X_WF);
  const auto frames = scene.frames();
  for (size_t f = 1; f < frames.size(); ++f)
    if (scene.str(frames[f].link_name) == link) return X_WF[f];
  throw InputError(robot.source, "link '" + link + "'", "no such link");
}

}  // namespace adcc::internal::builtin
