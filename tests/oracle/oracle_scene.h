// An independent collision oracle (issue 19): a second, deliberately simple implementation of
// "does this configuration collide", sharing none of the code under test.
//
// - Kinematics: its own forward kinematics over a joint tree it builds itself, either straight
//   from urdfdom's parse of a URDF (AddUrdfRobot) or from a scene description's joint list
//   before compilation (AddDescriptionRobot, for the builtin scenes, which have no URDF).
// - Geometry: FCL objects of its own: the URDF's original meshes (read by its own binary-STL
//   reader, with the URDF scale) and exact primitives (fcl::Box, Sphere, Cylinder), or the
//   description's triangle meshes; never the compiled scene's vertices or hierarchies.
// - Pairs: every pair of links on different rigid bodies (some moving joint between them),
//   minus adjacent links (a link and its nearest ancestor link with geometry, on one robot) and
//   the disabled pairs (the oracle reads SRDF <disable_collisions> itself), computed without
//   the scene compiler.
// - Density: the test fixes it (a number of samples per segment), never the code under test.
//
// What it takes from the library: the configuration order (the compiled scene's dof names,
// which the oracle matches to its own joints by name) and, for builtin scenes, the description
// that the library's generators produce (the compiler's input, not its output).
#pragma once

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "adcc/scene/scene_description.h"

namespace adcc::oracle {

struct OracleShape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< shape pose in its link frame
};

struct OracleLink {
  std::string name;      ///< the object name the compiled scene gives it (robot prefix + link)
  int body = -1;         ///< robot index, -1 for a fixed obstacle
  int parent_joint = -1; ///< -1: a robot root or an obstacle (posed by X_W_root)
  Eigen::Isometry3d X_W_root = Eigen::Isometry3d::Identity();
  std::vector<OracleShape> shapes;
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();  ///< bounding sphere, link frame
  double sphere_radius = -1;                                ///< -1: no geometry
};

struct OracleJoint {
  enum Kind { kFixed, kRevolute, kPrismatic };
  std::string name;  ///< prefixed, as the compiled scene names its dof
  Kind kind = kFixed;
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0;
  std::string mimic;  ///< unprefixed name of the joint it copies, or ""
  int mimic_of = -1;
  double multiplier = 1, offset = 0;
  int config_index = -1;
};

class OracleScene {
 public:
  /// A robot from a URDF file (urdfdom's tree, meshes resolved relative to the file or as
  /// package://NAME/rest against the file's ancestors), and the SRDF's disabled pairs when
  /// `srdf` is not empty.
  void AddUrdfRobot(const std::string& urdf, const std::string& srdf, const std::string& prefix,
                    const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());
  /// A robot (or moving obstacle) from a scene description, its meshes as FCL BVH models.
  void AddDescriptionRobot(const RobotInstance& robot, const std::string& prefix);
  /// Fixed obstacles: a description mesh, or an exact box (size = full extents).
  void AddMeshObstacle(const std::string& name, const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO);
  void AddBoxObstacle(const std::string& name, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WO);
  /// Solid primitives as FCL's own shapes (fcl::Box, Sphere, Cylinder, Capsule), each at its
  /// pose in the obstacle frame.
  void AddShapeObstacle(const std::string& name, const std::vector<PrimitiveShape>& shapes,
                        const Eigen::Isometry3d& X_WO);
  /// A description's obstacle, as the compiler takes it: its shapes, or its mesh (with any
  /// shapes tessellated into it).
  void AddDescriptionObstacle(const ObstacleDescription& o);
  /// A pair excluded by object name (a scene file's disabled_pairs, or a test's own list).
  void DisablePair(const std::string& a, const std::string& b);
  void set_exclude_adjacent(bool on) { exclude_adjacent_ = on; }

  /// Binds configuration entry i to the joint named dof_names[i] and computes the pair list.
  /// Throws std::runtime_error when a name is unknown or an active joint is left unbound.
  void Finish(const std::vector<std::string>& dof_names);

  size_t dof() const { return config_joint_.size(); }
  const OracleJoint& config_joint(size_t i) const { return joints_[config_joint_[i]]; }
  const std::vector<OracleLink>& links() const { return links_; }
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  int find_link(const std::string& name) const;
  /// Active (non-fixed, non-mimic) joints in the oracle's own order, e.g. to place obstacles
  /// before the library has named the configuration.
  std::vector<std::string> ActiveJointNames() const;
  /// How many moving joints lie between `link` and the world.
  int MovingDepth(int link) const { return static_cast<int>(MovingJointsToRoot(link).size()); }

  /// World poses of every link at q (own forward kinematics).
  void LinkPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_WL) const;
  /// The first colliding pair of the pair list at q (FCL collide per shape pair), or nullopt.
  std::optional<std::pair<int, int>> Collision(const Eigen::VectorXd& q) const;
  /// Same, restricted to the pairs involving link `link`.
  bool LinkCollides(const Eigen::VectorXd& q, int link) const;

 private:
  int AddLink(OracleLink link);
  bool PairCollides(const std::vector<Eigen::Isometry3d>& X, int a, int b) const;
  std::vector<int> MovingJointsToRoot(int link) const;
  int GeometricParent(int link) const;

  std::vector<OracleLink> links_;
  std::vector<OracleJoint> joints_;
  std::vector<int> link_order_;  ///< parents before children
  std::vector<size_t> config_joint_;
  std::set<std::pair<std::string, std::string>> disabled_;
  std::vector<std::pair<int, int>> pairs_;
  // FCL objects per link and shape, posed per query (world AABBs first, then fcl::collide).
  // Queries are therefore not thread-safe: one OracleScene per thread.
  void PoseObjects(const std::vector<Eigen::Isometry3d>& X) const;
  mutable std::vector<std::vector<std::shared_ptr<fcl::CollisionObjectd>>> objects_;
  bool exclude_adjacent_ = true;
  int robots_ = 0;
};

/// A binary STL file's triangles (the oracle's own reader; ASCII STL throws).
TriangleMesh ReadBinaryStl(const std::string& path);

}  // namespace adcc::oracle
