#include "adcc/motion/compute_sphere.h"

#include <algorithm>
#include <cmath>

#include "adcc/scene/compiled_scene.h"

namespace adcc {

// Walks from the frame to the world, sweeping the enclosing sphere about (along) each moving
// joint. Until the first moving joint the points are carried exactly, so the first alpha is
// the largest distance of the shape to its own axis (the paper's alpha_ii; distance to an axis
// is convex, so over a rectangle plus a ball it is a corner's plus the pad), and the first
// swept sphere is the exact enclosure of the rotated shape about a centre on the axis.
SphereSweep ComputeSphereSweep(const KinematicTree& tree, std::vector<Vec3> pts, double pad, int32_t frame) {
  SphereSweep out;
  Sphere s = MinimumEnclosingSphere(pts);
  s.radius += pad;
  bool exact = true;
  for (int32_t f = frame; f > 0; f = tree.frames[f].parent) {
    const flat::FrameRecord& fr = tree.frames[f];
    const Pose X_PJ = ToPose(fr.X_PJ);
    const auto type = static_cast<JointType>(fr.joint_type);
    if (type == JointType::kRevolute || type == JointType::kContinuous) {
      const Vec3 a = AsVec3(fr.axis);
      const Vec3 c_on_axis = a * a.dot(s.center);
      double alpha, radius;
      if (exact) {
        alpha = radius = 0.0;
        for (const Vec3& p : pts) {
          alpha = std::max(alpha, (p - a * a.dot(p)).norm());
          radius = std::max(radius, (p - c_on_axis).norm());
        }
        alpha += pad;
        radius += pad;
      } else {
        alpha = radius = s.radius + (s.center - c_on_axis).norm();
      }
      out.alpha.push_back(alpha * std::abs(fr.multiplier));
      s = {c_on_axis, radius};
      exact = false;
    } else if (type == JointType::kPrismatic) {
      const flat::DofRecord& d = tree.dofs[fr.dof];
      const double v0 = fr.multiplier * d.lower + fr.offset, v1 = fr.multiplier * d.upper + fr.offset;
      const Vec3 a = AsVec3(fr.axis);
      s.center += a * 0.5 * (v0 + v1);
      s.radius += 0.5 * std::abs(v1 - v0);
      out.alpha.push_back(std::abs(fr.multiplier));
      exact = false;
    }
    if (exact) {
      for (Vec3& p : pts) p = X_PJ * p;
    }
    s.center = X_PJ * s.center;
  }
  if (exact) {  // never moved: the tight sphere in the world
    s = MinimumEnclosingSphere(pts);
    s.radius += pad;
  }
  // Soundness: radii and factors only grow by rounding-level margins, never shrink.
  s.radius = s.radius * (1.0 + 1e-12) + 1e-12;
  for (double& al : out.alpha) al = al * (1.0 + 1e-12) + 1e-15;
  out.world = s;
  return out;
}

ObjectMotion ComputeObjectMotion(const KinematicTree& tree, const std::vector<Vec3>& vertices,
                                 std::span<const flat::RssNode> rss, int32_t frame) {
  ObjectMotion out;
  out.tight = MinimumEnclosingSphere(vertices);
  const SphereSweep sweep = ComputeSphereSweep(tree, vertices, 0.0, frame);
  size_t k = 0;
  for (int32_t f = frame; f > 0; f = tree.frames[f].parent) {
    const flat::FrameRecord& fr = tree.frames[f];
    if (fr.dof < 0) continue;
    out.terms.push_back({f, fr.dof, fr.depth, fr.joint_type, sweep.alpha[k++]});
  }
  out.swept = sweep.world;
  if (out.terms.empty()) return out;
  for (const flat::RssNode& n : rss) {
    const auto R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(n.axis);
    const Vec3 o = AsVec3(n.origin);
    const std::vector<Vec3> corners = {o, o + n.l[0] * R.col(0), o + n.l[1] * R.col(1),
                                       o + n.l[0] * R.col(0) + n.l[1] * R.col(1)};
    const SphereSweep node = ComputeSphereSweep(tree, corners, n.r, frame);
    for (size_t m = 0; m < out.terms.size(); ++m) out.node_alpha.push_back(std::min(node.alpha[m], out.terms[m].alpha));
  }
  return out;
}

}  // namespace adcc
