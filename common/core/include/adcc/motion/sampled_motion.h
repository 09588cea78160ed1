// The empirical side of Lemma 2: how far points really travel along a sampled motion. Used to
// measure the tightness of the motion bounds (Fig. 9) and to test that they hold.
#pragma once

#include <span>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/kinematics/forward_kinematics.h"

namespace adcc {

/// Forward kinematics along a motion: poses[k] = X_WF of every frame at the k-th sample.
using SampledPoses = std::vector<std::vector<Pose>>;

/// Forward kinematics at `poses.size()` evenly spaced configurations of the straight segment
/// q_a -> q_b (both ends included; poses.size() >= 2).
inline void SamplePoses(const CompiledScene& scene, const Config& q_a, const Config& q_b, SampledPoses& poses) {
  const size_t steps = poses.size() - 1;
  for (size_t k = 0; k <= steps; ++k) {
    const Config q = q_a + (q_b - q_a) * (double(k) / steps);
    ForwardKinematics(scene, q.data(), poses[k]);
  }
}

/// The longest polyline traced by any of `points` (fixed in frame `frame`) through the sampled
/// poses, measured in frame `measured_in` (0 = world). A polyline through samples is a lower
/// bound of the true curve length.
inline double LongestSampledCurve(const SampledPoses& poses, int frame, int measured_in,
                                  std::span<const Vec3> points) {
  double longest = 0.0;
  for (const Vec3& p : points) {
    double length = 0.0;
    Vec3 prev = poses[0][measured_in].inverse() * (poses[0][frame] * p);
    for (size_t k = 1; k < poses.size(); ++k) {
      const Vec3 cur = poses[k][measured_in].inverse() * (poses[k][frame] * p);
      length += (cur - prev).norm();
      prev = cur;
    }
    longest = std::max(longest, length);
  }
  return longest;
}

}  // namespace adcc
