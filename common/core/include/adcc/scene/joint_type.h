// Joint types, shared by the description layer (URDF joints) and the compiled layer
// (flat::FrameRecord::joint_type), so that compiled-side code need not include the description.
#pragma once

#include <cstdint>

namespace adcc {

enum class JointType : int32_t { kFixed = 0, kRevolute = 1, kContinuous = 2, kPrismatic = 3 };

/// "fixed", "revolute", "continuous", "prismatic" (URDF spelling).
const char* JointTypeName(JointType type);

}  // namespace adcc
