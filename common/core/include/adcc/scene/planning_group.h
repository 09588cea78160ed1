// Planning groups (SRDF `<group>`): the joints a MoveIt request plans for. The joints outside
// the group keep the values of the robot state, so adcc compiles them as fixed joints and
// the compiled scene's configuration is the group's joints alone, in URDF order.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

struct PlanningGroup {
  std::string name;
  /// Every joint of the group (fixed ones included), in URDF order.
  std::vector<std::string> joints;
};

/// Reads every `<group>` of an SRDF against `robot`: `<joint name>`, `<link name>` (the joint
/// whose child it is), `<chain base_link tip_link>` (the joints from base to tip) and
/// `<group name>` (another group's joints; cycles are an error). Throws RobotModelError naming
/// the file, the group and the element for a name the robot lacks or a malformed file.
std::vector<PlanningGroup> LoadSrdfGroups(const std::string& srdf_path, const RobotDescription& robot,
                                          const LoadOptions& options = {});

/// The group called `name` among `groups`; InputError naming `source` and listing the groups
/// when there is none.
const PlanningGroup& FindPlanningGroup(const std::vector<PlanningGroup>& groups, const std::string& name,
                                       const std::string& source);

/// MoveIt's default position of a joint: 0 when the limits allow it, else the middle of them.
double DefaultJointPosition(const JointDescription& joint);

/// `robot` with every movable joint outside `group` turned into a fixed joint at its value in
/// `positions` (DefaultJointPosition when absent): its motion is folded into the joint's
/// origin. Mimic joints follow the joint they copy, fixed or not. A value outside the joint's
/// limits throws ConfigurationError naming the joint and `source`.
RobotDescription FixJointsOutsideGroup(const RobotDescription& robot, const PlanningGroup& group,
                                       const std::map<std::string, double>& positions, const std::string& source);

}  // namespace adcc
