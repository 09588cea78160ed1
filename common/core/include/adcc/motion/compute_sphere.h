// COMPUTE-SPHERE (Fig. 7, 8): the compile-time half of the motion bounds. From a compiled
// kinematic tree (frames and dofs, flat_layout.h) and a shape on one frame, the Lemma 2 factors
// alpha_k of every moving joint above it and a sphere enclosing everything the shape can sweep
// over the joint-limit box. The scene compiler stores these as motion terms; motion_bounds.h
// turns them into lambda at query time.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/geometry/enclosing_sphere.h"
#include "adcc/scene/flat_layout.h"

namespace adcc {

/// The compiled kinematic tree COMPUTE-SPHERE walks (parents-first frames, their dofs).
struct KinematicTree {
  std::span<const flat::FrameRecord> frames;
  std::span<const flat::DofRecord> dofs;
};

struct SphereSweep {
  std::vector<double> alpha;  ///< one per moving joint, from the shape's frame up to the world
  Sphere world;               ///< encloses everything the shape can sweep, world frame
};

/// COMPUTE-SPHERE for the points `pts` (in frame `frame`) grown by a ball of radius `pad`: an
/// object's vertices with pad 0, or an RSS node's rectangle corners with its radius. Each
/// moving joint k gives alpha_k: an upper bound on the distance of any point of the shape to
/// axis k over all configurations (revolute), or 1 (prismatic), both times |mimic multiplier|.
/// Radii and factors are rounded up, never down.
SphereSweep ComputeSphereSweep(const KinematicTree& tree, std::vector<Vec3> pts, double pad, int32_t frame);

/// An object's motion data, as stored in its ObjectRecord and the MotionTerms/NodeAlphas
/// sections.
struct ObjectMotion {
  Sphere tight;                         ///< minimum enclosing sphere, object frame
  Sphere swept;                         ///< COMPUTE-SPHERE's world sphere
  std::vector<flat::MotionTerm> terms;  ///< Lemma 2, from the object's frame up
  std::vector<double> node_alpha;       ///< rss.size() x terms.size(), empty if static
};

/// The motion terms of an object on `frame` with vertices `vertices` (Lemma 2) and the per-BV
/// factors of its RSS hierarchy `rss` (Section VI's lambda_c: the sweep of each node's own
/// volume, capped by the object's factor; both are upper bounds).
ObjectMotion ComputeObjectMotion(const KinematicTree& tree, const std::vector<Vec3>& vertices,
                                 std::span<const flat::RssNode> rss, int32_t frame);

}  // namespace adcc
