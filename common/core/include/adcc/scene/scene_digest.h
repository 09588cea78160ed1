// What a description compiles to, without compiling it: a digest of everything CompileScene
// turns into checks, so that a client holding a compiled (or uploaded) scene recognises a
// description that would compile to the same checks, e.g. the robot part of one MoveIt problem
// after another (one robot, many worlds), without paying the robot's compile to find out.
#pragma once

#include "adcc/scene/scene_description.h"
#include "adcc/scene/scene_id.h"

namespace adcc {

/// SHA-256 over the description's robots (names, links and their triangles, joints with their
/// frames, axes, limits and mimics, root poses, moving-obstacle flags), obstacles (names,
/// triangles, poses), disabled pairs, exclude_adjacent and reference_length: every input of
/// CompileScene (with the same CompileOptions) except the scene's `name` and the scene's and
/// robots' `source`, which reach messages only. Bit for bit: -0.0 and 0.0,
/// or one triangle listed with its vertices in another order, digest differently.
SceneId DescriptionDigest(const SceneDescription& scene);

}  // namespace adcc
