// The binary layout of a compiled scene: plain records in sections of one contiguous blob.
//
// Nothing here is a pointer or an owning container: every reference is an index into a
// section, and every record is trivially copyable with a fixed size, so a blob can be copied
// byte for byte, written to a file, or mapped into shared memory by another process and used
// in place. Bump kVersion whenever a record changes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "adcc/scene/joint_type.h"

namespace adcc::flat {

inline constexpr char kMagic[8] = {'A', 'D', 'C', 'C', 'S', 'C', 'N', '1'};
inline constexpr uint32_t kVersion = 7;  ///< 3: certified pair pruning; 4: culled pairs kept after the pruned ones;
                                         ///< 5: cell certificates; 6: the word-wise checksum (detail/checksum.h);
                                         ///< 7: primitive shapes (ShapeRecord)
inline constexpr size_t kSectionAlign = 64;  ///< every section starts on a cache line

/// A rigid transform X = [R | t], R row-major.
struct Rigid {
  double R[9];
  double t[3];
};

/// A string in the Strings section.
struct Name {
  uint32_t offset;
  uint32_t length;
};

/// A kinematic frame: the world (frame 0), or a link. Frames are stored parents-first, so
/// forward kinematics is one pass in index order. Its joint connects parent -> this frame:
/// X_PF = X_PJ * motion(joint value), joint value = multiplier * q[dof] + offset.
struct FrameRecord {
  int32_t parent;      ///< -1 for the world frame
  int32_t joint_type;  ///< adcc::JointType
  int32_t dof;         ///< configuration index driving the joint, -1 if fixed
  int32_t robot;       ///< robot index, -1 for the world frame
  int32_t depth;       ///< number of frames above this one (world: 0)
  int32_t reserved;
  double multiplier;  ///< mimic factor (1 for an ordinary joint)
  double offset;      ///< mimic offset (0 for an ordinary joint)
  Rigid X_PJ;         ///< joint frame in the parent frame (URDF <origin>)
  double axis[3];     ///< unit axis in the joint frame
  double reserved2;
  Name joint_name;
  Name link_name;
};

/// An active joint: one entry of the configuration vector.
struct DofRecord {
  Name name;
  int32_t joint_type;  ///< kRevolute, kContinuous or kPrismatic
  int32_t frame;       ///< the frame this dof drives (mimic followers refer to it too)
  double lower;        ///< continuous joints: -pi (sampling range only)
  double upper;        ///< continuous joints: +pi
  uint32_t continuous;
  uint32_t reserved;
};

enum class ObjectKind : int32_t { kRobotLink = 0, kFixedObstacle = 1, kMovingObstacle = 2 };

/// The kind's name in JSON and Python ("robot_link", "fixed_obstacle", "moving_obstacle").
inline const char* ObjectKindName(int32_t kind) {
  switch (static_cast<ObjectKind>(kind)) {
    case ObjectKind::kRobotLink: return "robot_link";
    case ObjectKind::kFixedObstacle: return "fixed_obstacle";
    case ObjectKind::kMovingObstacle: return "moving_obstacle";
  }
  return "unknown";
}

/// One rigid object: a robot link's merged collision geometry, or an obstacle. Its
/// geometry is expressed in its frame; fixed obstacles live in the world frame (0).
struct ObjectRecord {
  Name name;
  int32_t frame;
  int32_t kind;   ///< ObjectKind
  int32_t robot;  ///< -1 for fixed obstacles
  uint32_t node_alpha_begin;  ///< NodeAlphas section: rss_count x motion_count factors, if moving
  uint32_t vertex_begin, vertex_count;      ///< Vertices section
  uint32_t triangle_begin, triangle_count;  ///< Triangles section
  uint32_t rss_begin, rss_count;            ///< RssNodes section; node 0 of the range is the root
  uint32_t obb_begin, obb_count;            ///< ObbNodes section
  /// Shapes section. An object has triangles or shapes, never both: with shapes, its BVH
  /// leaves hold shape indices (relative to shape_begin) and it has no vertices or triangles.
  uint32_t shape_begin, shape_count;
  uint32_t motion_begin, motion_count;      ///< MotionTerms section (Lemma 2)
  double sphere_center[3];  ///< tight enclosing sphere, in the object's frame
  double sphere_radius;
  double swept_center[3];   ///< sphere enclosing everything the object can sweep, world frame
  double swept_radius;
};

/// A vertex, in its object's frame.
struct Vertex {
  double p[3];
};

/// A triangle: vertex indices relative to its object's vertex_begin.
struct Triangle {
  uint32_t v[3];
};

/// BVH child link shared by both hierarchies: `child >= 0` is an internal node whose
/// children are `child` and `child + 1`; `child < 0` is a leaf holding triangle (or, in an
/// object with shapes, shape) `-(child + 1)`. Both are relative to the object's ranges.
inline constexpr bool IsLeaf(int32_t child) { return child < 0; }
inline constexpr uint32_t LeafTriangle(int32_t child) { return static_cast<uint32_t>(-(child + 1)); }

/// Rectangle swept sphere (PQP/FCL): the rectangle spanned from `origin` along axis columns
/// 0 and 1 with side lengths l[0], l[1], grown by radius r. Axis column 2 is its normal.
struct RssNode {
  double axis[9];   ///< row-major R whose columns are the RSS axes, in the object frame
  double origin[3]; ///< rectangle corner (FCL's To)
  double l[2];
  double r;
  double size;      ///< FCL's RSS::size(), to choose which BV to descend
  int32_t child;
  int32_t reserved;
};

/// A solid primitive kept exact (geometry/primitive_shape.h): `kind` is adcc::ShapeKind. In
/// its own frame S (placed by `axis`, `center` in the object frame) it is centred at the
/// origin: a box of half sizes `half`; a sphere of `radius`; a cylinder of `radius` between
/// z = -half_length and +half_length; a capsule, the points within `radius` of the segment
/// z in [-half_length, half_length].
struct ShapeRecord {
  double axis[9];    ///< row-major R_OS (columns: the shape's axes in the object frame)
  double center[3];  ///< p_OS
  double half[3];    ///< half extents of the shape's tight box in S
  double radius;
  double half_length;
  int32_t kind;
  int32_t reserved;
};

/// Oriented bounding box, centred at `center` with half extents along the axis columns.
struct ObbNode {
  double axis[9];
  double center[3];
  double extent[3];
  double size;
  int32_t child;
  int32_t reserved;
};

/// One term of Lemma 2 for an object: joint `dof` (through `frame`, at `depth`) moves any
/// point of the object by at most `alpha * |dq|`; alpha already includes |mimic multiplier|.
/// An object's terms run from its own frame up to the base.
struct MotionTerm {
  int32_t frame;
  int32_t dof;
  int32_t depth;
  int32_t joint_type;
  double alpha;
};

/// An object pair that must be tested. `common_frame` is the deepest frame above both:
/// motion is measured there, so only joints below it count.
struct PairRecord {
  uint32_t a;
  uint32_t b;
  int32_t common_frame;
  uint32_t pruned;  ///< 1: certified never within Header::prune_threshold (such pairs come last)
};

/// Cell certificates (issue 20, motion/cell_certificate.h): per pair, a bisection tree over the box
/// of the joints between its two objects whose leaves are certified separated or not. One
/// record per PairRecord (same index); node_count 0: no tree.
struct CellTreeRecord {
  uint32_t node_begin, node_count;  ///< CellNodes section; node 0 of the range is the root box
  uint32_t dim_begin, dim_count;    ///< CellDims section: the tree's joints and its root box
  uint32_t boxes;                   ///< sub-boxes evaluated when it was built
  uint32_t reserved;
  double certified_volume[2];       ///< share of the root box certified at Header::cell_thresholds[i]
};

/// One joint of a cell tree: the dof and its range in the root box.
struct CellDim {
  int32_t dof;
  int32_t reserved;
  double lower, upper;
};

/// A node of a cell tree. Internal (`dim >= 0`): split at `split` along tree dimension `dim`;
/// children `child` (values <= split) and `child + 1` (values >= split), relative to the
/// tree's node_begin. Leaf (`dim < 0`): `level` is the largest of Header::cell_thresholds the
/// pair is certified separated by over the whole box (grown by Header::cell_margin per joint),
/// or -1 when it is not certified.
struct CellNode {
  double split;
  int32_t dim;
  int32_t child;
  double level;
};

enum Section : uint32_t {
  kFrames = 0,
  kDofs,
  kObjects,
  kVertices,
  kTriangles,
  kRssNodes,
  kObbNodes,
  kMotionTerms,
  kPairs,
  kStrings,
  kNodeAlphas,  ///< per-BV Lemma 2 factors (refined checker): double
  kCellTrees,   ///< one CellTreeRecord per PairRecord
  kCellDims,
  kCellNodes,
  kShapes,      ///< ShapeRecords of objects with shapes
  kNumSections
};

struct SectionRef {
  uint64_t offset;  ///< from the start of the blob
  uint64_t count;   ///< records
};

/// How the object pairs were filtered (issue 3: reported by `scene info`).
struct PairCounts {
  uint64_t all;          ///< n (n - 1) / 2
  uint64_t rigid;        ///< no joint moves one relative to the other (fixed-fixed, bolted links)
  uint64_t adjacent;     ///< parent and child links
  uint64_t disabled;     ///< SRDF or scene-file exclusions
  uint64_t culled;       ///< swept spheres farther apart than prune_threshold (PairRecords after the pruned ones)
  uint64_t candidates;   ///< what remains after exclusions and culling: the active and the pruned PairRecords
  uint64_t pruned;       ///< candidates certified never within prune_threshold (pair_pruning.h)
};

struct Header {
  char magic[8];
  uint32_t version;
  uint32_t header_size;  ///< sizeof(Header), checked on load
  uint64_t total_size;   ///< whole blob, header included
  uint64_t checksum;     ///< BlobChecksum (detail/checksum.h) over bytes [header_size, total_size)
  SectionRef sections[kNumSections];
  PairCounts pair_counts;
  double reference_length;
  Name scene_name;
  Name scene_source;
  uint32_t num_robots;
  uint32_t reserved;
  /// The PairRecords past the active ones (pruned, then culled) are certified never within
  /// this distance (epsilon + clearance) over the joint-limit box; 0 when there are none.
  double prune_threshold;
  uint64_t active_pairs;  ///< leading PairRecords that are not pruned
  /// Cell certificates: the separations leaves are certified at (ascending; 0 when unused), the
  /// margin every certified box was grown by (covers rounding of the joint values a checker
  /// computes), and the budgets they were built with.
  double cell_thresholds[2];
  double cell_margin;
  uint32_t cell_max_boxes_per_pair;
  uint32_t cell_max_dims;
  uint64_t cell_max_boxes;
  uint64_t cell_boxes;  ///< sub-boxes evaluated over all pairs
};

#define ADCC_FLAT_RECORD(T) \
  static_assert(std::is_trivially_copyable_v<T> && std::is_standard_layout_v<T>, #T)
ADCC_FLAT_RECORD(Rigid);
ADCC_FLAT_RECORD(FrameRecord);
ADCC_FLAT_RECORD(DofRecord);
ADCC_FLAT_RECORD(ObjectRecord);
ADCC_FLAT_RECORD(Vertex);
ADCC_FLAT_RECORD(Triangle);
ADCC_FLAT_RECORD(RssNode);
ADCC_FLAT_RECORD(ObbNode);
ADCC_FLAT_RECORD(ShapeRecord);
ADCC_FLAT_RECORD(MotionTerm);
ADCC_FLAT_RECORD(PairRecord);
ADCC_FLAT_RECORD(CellTreeRecord);
ADCC_FLAT_RECORD(CellDim);
ADCC_FLAT_RECORD(CellNode);
ADCC_FLAT_RECORD(Header);
#undef ADCC_FLAT_RECORD

}  // namespace adcc::flat
