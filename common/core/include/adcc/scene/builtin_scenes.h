// The paper's environments, generated procedurally (METHOD.md section 6), so that adcc
// stands on its own. Each has roughly the paper's triangle counts.
#pragma once

#include <string>
#include <vector>

#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

struct BuiltinSceneInfo {
  std::string name;         ///< for `--scene builtin:NAME`
  std::string description;  ///< one line, naming the paper's figure
};

/// Every builtin scene, in a stable order. In the linkage scenes (fig1a, fig11c, fig11c_9)
/// q = 0 is a collision-free home configuration: every linkage hangs straight down through
/// the rings' or the lattice's holes.
std::vector<BuiltinSceneInfo> ListBuiltinScenes();

/// Builds builtin scene `name` (without the "builtin:" prefix). The IRB 2400 scenes (fig11a,
/// fig12b, fig12c) load `abb_irb2400/robot.urdf` (+ robot.srdf) from options.models_dir through
/// options.files when it is there, else they use a procedural 6R arm; the other scenes read no
/// files. Throws InputError listing the known names when it is unknown.
SceneDescription MakeBuiltinScene(const std::string& name, const LoadOptions& options = {});

/// Fig. 14 (Tables VIII-X), the bad case: a 6R arm (forearm 1.16, 2,502 triangles, the
/// end-effector link_6 1,080) whose joint 1 axis is vertical. At Fig14StartConfiguration()
/// q_a its end-effector points straight down and its lowest vertex is exactly `clearance`
/// above the obstacle's top; turning joint 1 by any angle (a full 2 pi) keeps that height, so
/// the tip traces a circle at constant clearance. `variant`: "floor" (VIII, a plane of 8,000
/// triangles under the whole circle), "box" (IX, the robot on a pedestal, the top of another
/// box, 8,000 triangles per face, grazed for part of the turn) or "narrow_box" (X, the same
/// box narrower across the circle). Throws InputError for an unknown variant or a clearance
/// that is not positive and finite.
SceneDescription MakeFig14Scene(const std::string& variant, double clearance);

/// The configuration q_a of the Fig. 14 scenes: (0, 0.8, 0.6, 0, pi/2 - 1.4, 0).
Config Fig14StartConfiguration();

/// Clearance of the builtin scenes fig14_floor, fig14_box and fig14_narrow_box.
inline constexpr double kFig14DefaultClearance = 0.01;

}  // namespace adcc
