// Procedural robots of the builtin scenes (scene/builtin_scenes.cc): the skinny linkage of
// Fig. 1a / 11c, a 6R arm with the IRB 2400's kinematics, and the shared IRB 2400 URDF when
// it is there.
#pragma once

#include <cmath>
#include <string>

#include "adcc/base/types.h"
#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc::internal::builtin {

// IRB 2400 kinematics (ros-industrial abb_irb2400_support), metres.
inline constexpr double kIrbJ2X = 0.1, kIrbJ2Z = 0.615, kIrbUpperArm = 0.705;
inline constexpr double kIrbJ4X = 0.258, kIrbJ4Z = 0.135, kIrbJ5X = 0.497, kIrbJ6X = 0.085;
/// Joint 3 to the wrist centre at scale 1.
inline const double kIrbForearm = std::hypot(kIrbJ4X + kIrbJ5X, kIrbJ4Z);

/// `n` links of `length` hanging along -z below a mounting block, joint axes alternating x, y,
/// limits [-limit, limit]; q = 0 is straight down.
RobotDescription MakeLinkage(const std::string& name, int n, double length, double radius, double limit);

/// kWeldingGun (Fig. 11b): a torch body on the flange, a swan neck bending 45 degrees off the
/// flange axis (toward link 6's -z) and a nozzle: five cylinders.
enum class Tool { kNone, kGripper, kThinTool, kGrazingTool, kWeldingGun };

struct Arm6Options {
  double scale = 1.0;  ///< multiplies the IRB 2400 dimensions (metres at 1)
  int segments = 24;   ///< circle segments of the link cylinders (sets the triangle count)
  Tool tool = Tool::kNone;
  double tool_length = 0.0;  ///< grazing tool only, in units of `scale`
};

/// A procedural 6R arm with the IRB 2400's kinematics and link frames.
RobotDescription MakeArm6(const std::string& name, const Arm6Options& o);

/// The arm used for the IRB 2400 scenes.
struct ArmChoice {
  RobotDescription robot;
  double scale = 1.0;    ///< scene units per IRB metre
  double forearm = 0.0;  ///< joint 3 to wrist centre, scene units (L_ref)
};

/// The shared URDF (+SRDF) from options.models_dir when present, else the procedural proxy with
/// about `procedural_triangles` triangles at `procedural_scale`.
ArmChoice IrbArm(const std::string& name, double procedural_scale, int procedural_triangles,
                 const LoadOptions& options);

/// The F 200 stand-in: the procedural arm with a tool, forearm `forearm`, ~2,502 triangles.
RobotDescription F200Arm(const std::string& name, double forearm, Tool tool, double tool_length = 0.0);

/// World pose of `link` with the robot's root at the origin and configuration `q` (in the
/// compiled scene's dof order), by the real forward kinematics (mimic joints honoured).
/// Throws ConfigurationError for a bad `q`, InputError for an unknown link.
Pose LinkPose(const RobotDescription& robot, const Config& q, const std::string& link);

}  // namespace adcc::internal::builtin
