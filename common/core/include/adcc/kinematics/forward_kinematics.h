// Forward kinematics over a compiled scene: the world pose of every frame at a configuration,
// computed in one parents-first pass and kept for reuse by every object pair (METHOD.md
// section 3: FK once per configuration, shared by all pairs).
#pragma once

#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {

/// The joint's motion X_JF at joint value `value` (rotation about or translation along axis).
Pose JointMotion(const flat::FrameRecord& f, double value);

/// X_WF for every frame; `X_WF` is resized to frames().size(). No checks on q (the caller
/// validated it); allocation-free once X_WF has the right size.
void ForwardKinematics(const CompiledScene& scene, const double* q, std::vector<Pose>& X_WF);

/// The world pose of every object (X_WO = X_WF of its frame).
inline const Pose& ObjectPose(const CompiledScene& scene, const std::vector<Pose>& X_WF, size_t object) {
  return X_WF[scene.objects()[object].frame];
}

}  // namespace adcc
