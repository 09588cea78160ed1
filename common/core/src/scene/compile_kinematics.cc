// Stage 1 of the scene compiler (internal/scene_build.h): the kinematic tree.
#include <cmath>
#include <functional>
#include <string>
#include <unordered_map>
#include <utility>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "scene/detail/scene_build.h"

namespace adcc::internal {
namespace {

flat::FrameRecord MakeFrame(int32_t parent, int32_t depth, JointType type, const Pose& X_PJ, const Vec3& axis) {
  flat::FrameRecord f{};
  f.parent = parent;
  f.depth = depth;
  f.joint_type = static_cast<int32_t>(type);
  f.dof = -1;
  f.robot = -1;
  f.multiplier = 1.0;
  f.offset = 0.0;
  f.X_PJ = ToRigid(X_PJ);
  Eigen::Map<Vec3>(f.axis) = axis;
  return f;
}

bool IsMoving(JointType t) { return t != JointType::kFixed; }

}  // namespace

FrameIndex AddRobot(SceneBuild& b, const RobotInstance& inst, int32_t robot_index, const std::string& prefix) {
  const RobotDescription& rd = inst.robot;
  const std::string& src = rd.source.empty() ? std::string("robot '") + rd.name + "'" : rd.source;
  auto fail = [&](const std::string& element, const std::string& msg) { throw RobotModelError(src, element, msg); };

  std::unordered_map<std::string, const LinkDescription*> links;
  for (const auto& l : rd.links)
    if (!links.emplace(l.name, &l).second) fail("link '" + l.name + "'", "duplicate link name");
  std::unordered_map<std::string, std::vector<const JointDescription*>> children;
  std::unordered_map<std::string, const JointDescription*> parent_joint, joints;
  for (const auto& j : rd.joints) {
    const std::string el = "joint '" + j.name + "'";
    if (!joints.emplace(j.name, &j).second) fail(el, "duplicate joint name");
    if (!links.count(j.parent_link)) fail(el, "parent link '" + j.parent_link + "' does not exist");
    if (!links.count(j.child_link)) fail(el, "child link '" + j.child_link + "' does not exist");
    if (!parent_joint.emplace(j.child_link, &j).second)
      fail(el, "link '" + j.child_link + "' has two parent joints ('" + parent_joint[j.child_link]->name + "' and '" +
                   j.name + "')");
    children[j.parent_link].push_back(&j);
    if (IsMoving(j.type)) {
      if (!j.axis.allFinite() || j.axis.norm() < 1e-12) fail(el, "axis must be a non-zero finite vector");
      if (j.type != JointType::kContinuous && !(j.lower <= j.upper && std::isfinite(j.lower) && std::isfinite(j.upper)))
        fail(el, "limits must be finite with lower <= upper, got [" + FormatNumber(j.lower) + ", " +
                     FormatNumber(j.upper) + "]");
    }
    if (!j.X_PJ.matrix().allFinite()) fail(el, "origin is not finite");
  }
  std::string root = rd.root_link;
  if (root.empty()) {
    for (const auto& l : rd.links)
      if (!parent_joint.count(l.name)) {
        if (!root.empty()) fail("", "two root links ('" + root + "' and '" + l.name + "')");
        root = l.name;
      }
  }
  if (root.empty() || !links.count(root)) fail("", "no root link");
  if (parent_joint.count(root)) fail("link '" + root + "'", "root link has a parent joint");

  std::unordered_map<std::string, int32_t> frame_of;
  std::unordered_map<std::string, int32_t> dof_of_joint;
  std::vector<std::pair<int32_t, const JointDescription*>> mimics;
  auto object_name = [&](const std::string& link) { return prefix + link; };

  flat::FrameRecord base = MakeFrame(0, 1, JointType::kFixed, inst.X_WB, Vec3::UnitZ());
  base.robot = robot_index;
  base.joint_name = b.out.strings.Add(prefix + "<base>");
  base.link_name = b.out.strings.Add(object_name(root));
  b.out.frames.push_back(base);
  b.frame_link.push_back(links[root]);
  b.frame_object_name.push_back(object_name(root));
  frame_of[root] = static_cast<int32_t>(b.out.frames.size() - 1);

  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    const int32_t parent = frame_of[link];
    for (const JointDescription* j : children[link]) {
      if (frame_of.count(j->child_link)) fail("joint '" + j->name + "'", "kinematic loop");
      flat::FrameRecord f = MakeFrame(parent, b.out.frames[parent].depth + 1, j->type, j->X_PJ,
                                      IsMoving(j->type) ? Vec3(j->axis.normalized()) : Vec3::UnitZ());
      f.robot = robot_index;
      f.joint_name = b.out.strings.Add(prefix + j->name);
      f.link_name = b.out.strings.Add(object_name(j->child_link));
      const auto index = static_cast<int32_t>(b.out.frames.size());
      if (IsMoving(j->type)) {
        if (j->mimic) {
          mimics.emplace_back(index, j);
        } else {
          flat::DofRecord d{};
          d.name = f.joint_name;
          d.joint_type = f.joint_type;
          d.frame = index;
          d.continuous = j->type == JointType::kContinuous;
          d.lower = d.continuous ? -M_PI : j->lower;
          d.upper = d.continuous ? M_PI : j->upper;
          f.dof = static_cast<int32_t>(b.out.dofs.size());
          dof_of_joint[j->name] = f.dof;
          b.out.dofs.push_back(d);
        }
      }
      b.out.frames.push_back(f);
      b.frame_link.push_back(links[j->child_link]);
      b.frame_object_name.push_back(object_name(j->child_link));
      frame_of[j->child_link] = index;
      visit(j->child_link);
    }
  };
  visit(root);
  for (const auto& l : rd.links)
    if (!frame_of.count(l.name)) fail("link '" + l.name + "'", "not connected to the root link '" + root + "'");
  for (const auto& [frame, j] : mimics) {
    const std::string el = "joint '" + j->name + "' mimic";
    auto it = dof_of_joint.find(j->mimic->joint);
    if (it == dof_of_joint.end())
      fail(el, joints.count(j->mimic->joint) ? "mimics '" + j->mimic->joint + "', which is not an active joint"
                                             : "mimics unknown joint '" + j->mimic->joint + "'");
    if (!std::isfinite(j->mimic->multiplier) || !std::isfinite(j->mimic->offset))
      fail(el, "multiplier and offset must be finite");
    // A continuous joint takes any value, and every bound over its range (pair pruning, cell
    // certificates, swept spheres) covers one turn, [-pi, pi]: sound only when the follower's
    // pose repeats every turn of its leader too, i.e. a rotating follower with an integer
    // multiplier. Anything else (a prismatic follower, multiplier 0.5) would reach, past one
    // turn, poses no bound covered.
    const flat::DofRecord& leader = b.out.dofs[it->second];
    const double m = j->mimic->multiplier;
    if (leader.continuous && (j->type == JointType::kPrismatic || m != std::round(m)))
      fail(el, "follows continuous joint '" + j->mimic->joint + "' " +
                   (j->type == JointType::kPrismatic ? std::string("as a prismatic joint")
                                                     : "with multiplier " + FormatNumber(m)) +
                   ": its pose would not repeat every turn of the leader; give '" + j->mimic->joint +
                   "' limits (type revolute) or make the follower revolute with an integer multiplier");
    b.out.frames[frame].dof = it->second;
    b.out.frames[frame].multiplier = j->mimic->multiplier;
    b.out.frames[frame].offset = j->mimic->offset;
  }
  return frame_of;
}

void AddWorldFrame(SceneBuild& b) {
  flat::FrameRecord world = MakeFrame(-1, 0, JointType::kFixed, Pose::Identity(), Vec3::UnitZ());
  world.joint_name = b.out.strings.Add("");
  world.link_name = b.out.strings.Add("world");
  b.out.frames.push_back(world);
  b.frame_link.push_back(nullptr);
  b.frame_object_name.push_back("world");
}

}  // namespace adcc::internal
