// Scalar, vector and pose aliases used across adcc (one header, as Coal/FCL do).
//
// Frame-carrying names follow Drake: X_AB is the pose of frame B in frame A, p_AQ is
// point Q measured in frame A. Lengths are in the workspace unit of the scene (metres for
// URDF robots), angles in radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace adcc {

using Scalar = double;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;
using VecX = Eigen::VectorXd;

/// A configuration: one value per active joint of the scene, in the scene's configuration
/// order (see `CompiledScene::dof_name`).
using Config = Eigen::VectorXd;

/// Builds a pose from a translation and roll-pitch-yaw angles (URDF convention: extrinsic
/// X, then Y, then Z, i.e. R = Rz(yaw) * Ry(pitch) * Rx(roll)).
inline Pose PoseFromXyzRpy(const Vec3& xyz, const Vec3& rpy) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

}  // namespace adcc
