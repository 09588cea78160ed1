#include "adcc/scene/planning_group.h"

#include <tinyxml2.h>

#include <algorithm>
#include <functional>
#include <set>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"
#include "adcc/base/utf8.h"
#include "scene/detail/load_context.h"
#include "scene/detail/robot_xml.h"

namespace adcc {
namespace {

const JointDescription* JointNamed(const RobotDescription& robot, const std::string& name) {
  for (const JointDescription& j : robot.joints)
    if (j.name == name) return &j;
  return nullptr;
}

const JointDescription* JointWithChild(const RobotDescription& robot, const std::string& link) {
  for (const JointDescription& j : robot.joints)
    if (j.child_link == link) return &j;
  return nullptr;
}

bool HasLink(const RobotDescription& robot, const std::string& name) {
  return std::any_of(robot.links.begin(), robot.links.end(), [&](const LinkDescription& l) { return l.name == name; });
}

}  // namespace

std::vector<PlanningGroup> LoadSrdfGroups(const std::string& srdf_path, const RobotDescription& robot,
                                          const LoadOptions& options) {
  const std::string text = internal::ReadTextFile(internal::FilesOf(options), srdf_path, "SRDF");
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = internal::ParseRobotXml(doc, text, srdf_path);
  std::map<std::string, const tinyxml2::XMLElement*> elements;
  std::vector<std::string> order;
  for (const auto* g = root->FirstChildElement("group"); g; g = g->NextSiblingElement("group")) {
    const char* name = g->Attribute("name");
    const std::string where = "group at line " + std::to_string(g->GetLineNum());
    if (name == nullptr || *name == 0) throw RobotModelError(srdf_path, where, "expected attribute name");
    if (!elements.emplace(ValidUtf8(name), g).second)
      throw RobotModelError(srdf_path, "group '" + ValidUtf8(name) + "'", "defined twice");
    order.push_back(ValidUtf8(name));
  }

  std::map<std::string, std::set<std::string>> resolved;
  std::set<std::string> visiting;
  // A group's joints, its subgroups' included; `visiting` catches cycles.
  std::function<const std::set<std::string>&(const std::string&)> resolve =
      [&](const std::string& name) -> const std::set<std::string>& {
    if (auto it = resolved.find(name); it != resolved.end()) return it->second;
    const std::string where = "group '" + name + "'";
    if (!visiting.insert(name).second) throw RobotModelError(srdf_path, where, "groups include each other in a cycle");
    std::set<std::string> joints;
    auto attribute = [&](const tinyxml2::XMLElement* e, const char* key) {
      const char* v = e->Attribute(key);
      if (v == nullptr || *v == 0)
        throw RobotModelError(srdf_path, where + ", <" + e->Name() + "> at line " + std::to_string(e->GetLineNum()),
                              std::string("expected attribute ") + key);
      return ValidUtf8(v);
    };
    for (const auto* e = elements.at(name)->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      const std::string at = where + ", <" + tag + "> at line " + std::to_string(e->GetLineNum());
      if (tag == "joint") {
        const std::string j = attribute(e, "name");
        // MoveIt's groups may name the virtual joint, which is not in the URDF.
        if (JointNamed(robot, j) == nullptr) {
          bool virtual_joint = false;
          for (const auto* v = root->FirstChildElement("virtual_joint"); v; v = v->NextSiblingElement("virtual_joint"))
            virtual_joint = virtual_joint || (v->Attribute("name") && j == v->Attribute("name"));
          if (!virtual_joint) throw RobotModelError(srdf_path, at, "the URDF has no joint '" + j + "'");
          continue;
        }
        joints.insert(j);
      } else if (tag == "link") {
        const std::string l = attribute(e, "name");
        if (!HasLink(robot, l)) throw RobotModelError(srdf_path, at, "the URDF has no link '" + l + "'");
        if (const JointDescription* j = JointWithChild(robot, l)) joints.insert(j->name);
      } else if (tag == "chain") {
        const std::string base = attribute(e, "base_link"), tip = attribute(e, "tip_link");
        for (const std::string& l : {base, tip})
          if (!HasLink(robot, l)) throw RobotModelError(srdf_path, at, "the URDF has no link '" + l + "'");
        std::vector<std::string> chain;
        std::string link = tip;
        while (link != base) {
          const JointDescription* j = JointWithChild(robot, link);
          if (j == nullptr)
            throw RobotModelError(srdf_path, at, "link '" + base + "' is not an ancestor of link '" + tip + "'");
          chain.push_back(j->name);
          link = j->parent_link;
        }
        joints.insert(chain.begin(), chain.end());
      } else if (tag == "group") {
        const std::string sub = attribute(e, "name");
        if (!elements.count(sub)) throw RobotModelError(srdf_path, at, "no group '" + sub + "' in this SRDF");
        const std::set<std::string>& s = resolve(sub);
        joints.insert(s.begin(), s.end());
      } else if (tag == "passive_joint") {
        // A joint no actuator drives (some SRDFs list one inside a group): never planned for.
        continue;
      } else {
        throw RobotModelError(srdf_path, at,
                              "unknown element of a group (expected joint, link, chain, group or passive_joint)");
      }
    }
    visiting.erase(name);
    return resolved.emplace(name, std::move(joints)).first->second;
  };

  std::vector<PlanningGroup> groups;
  for (const std::string& name : order) {
    const std::set<std::string>& joints = resolve(name);
    PlanningGroup g;
    g.name = name;
    for (const JointDescription& j : robot.joints)
      if (joints.count(j.name)) g.joints.push_back(j.name);
    groups.push_back(std::move(g));
  }
  return groups;
}

const PlanningGroup& FindPlanningGroup(const std::vector<PlanningGroup>& groups, const std::string& name,
                                       const std::string& source) {
  for (const PlanningGroup& g : groups)
    if (g.name == name) return g;
  std::string list;
  for (const PlanningGroup& g : groups) list += (list.empty() ? "" : ", ") + g.name;
  throw InputError(source, "group_name", "no planning group '" + name + "' in the SRDF (it has: " +
                                             (list.empty() ? "none" : list) + ")");
}

double DefaultJointPosition(const JointDescription& joint) {
  if (joint.type == JointType::kContinuous || joint.type == JointType::kFixed) return 0.0;
  return joint.lower <= 0.0 && 0.0 <= joint.upper ? 0.0 : 0.5 * (joint.lower + joint.upper);
}

RobotDescription FixJointsOutsideGroup(const RobotDescription& robot, const PlanningGroup& group,
                                       const std::map<std::string, double>& positions, const std::string& source) {
  const std::set<std::string> in_group(group.joints.begin(), group.joints.end());
  auto value_of = [&](const JointDescription& j) {
    const auto it = positions.find(j.name);
    return it != positions.end() ? it->second : DefaultJointPosition(j);
  };
  RobotDescription out = robot;
  for (JointDescription& j : out.joints) {
    if (j.type == JointType::kFixed || in_group.count(j.name)) continue;
    double value = 0.0;
    if (j.mimic) {
      const JointDescription* leader = JointNamed(robot, j.mimic->joint);
      if (leader == nullptr || in_group.count(leader->name)) continue;  // follows a planned joint: stays a mimic
      value = j.mimic->multiplier * value_of(*leader) + j.mimic->offset;
    } else {
      value = value_of(j);
      if (j.type != JointType::kContinuous && (value < j.lower || value > j.upper))
        throw ConfigurationError(source, "joint '" + j.name + "'",
                                 "position " + FormatNumber(value) + " is outside its limits [" +
                                     FormatNumber(j.lower) + ", " + FormatNumber(j.upper) + "]");
    }
    Pose motion = Pose::Identity();
    if (j.type == JointType::kPrismatic)
      motion.translation() = value * j.axis;
    else
      motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    j.X_PJ = j.X_PJ * motion;
    j.type = JointType::kFixed;
    j.mimic.reset();
    j.lower = j.upper = 0.0;
  }
  return out;
}

}  // namespace adcc
