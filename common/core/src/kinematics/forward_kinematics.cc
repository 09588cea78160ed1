#include "adcc/kinematics/forward_kinematics.h"


namespace adcc {

Pose JointMotion(const flat::FrameRecord& f, double value) {
  Pose X = Pose::Identity();
  switch (static_cast<JointType>(f.joint_type)) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(value, AsVec3(f.axis)).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = value * AsVec3(f.axis);
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

void ForwardKinematics(const CompiledScene& scene, const double* q, std::vector<Pose>& X_WF) {
  const auto frames = scene.frames();
  X_WF.resize(frames.size());
  X_WF[0] = Pose::Identity();
  for (size_t i = 1; i < frames.size(); ++i) {  // parents first (flat_layout.h)
    const flat::FrameRecord& f = frames[i];
    const Pose X_PJ = ToPose(f.X_PJ);
    if (f.dof < 0) {
      X_WF[i] = X_WF[f.parent] * X_PJ;
    } else {
      X_WF[i] = X_WF[f.parent] * X_PJ * JointMotion(f, f.multiplier * q[f.dof] + f.offset);
    }
  }
}

}  // namespace adcc
