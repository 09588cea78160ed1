// CompiledScene: the immutable, flat form of a scene that every checker queries.
//
// It is a view over one blob (see flat_layout.h) plus a keep-alive handle for the memory
// behind it: a heap buffer it owns, or a region mapped from shared memory by the server. Many
// threads may query one CompiledScene at once; all mutable query state lives in per-thread
// workspaces.
#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "adcc/base/types.h"
#include "adcc/geometry/primitive_shape.h"
#include "adcc/scene/flat_layout.h"
#include "adcc/scene/scene_id.h"

namespace adcc {
namespace internal {
struct BlobDigests;
}

class CompiledScene {
 public:
  CompiledScene() = default;

  /// Copies `bytes` into memory this scene owns, after validating them (throws BlobError).
  static CompiledScene FromBytes(std::span<const std::byte> bytes);
  /// Uses `bytes` in place (e.g. a shared-memory mapping) after validating them; `keep_alive`
  /// holds whatever keeps the memory valid. The memory must be 64-byte aligned.
  static CompiledScene View(std::span<const std::byte> bytes, std::shared_ptr<const void> keep_alive);
  /// Takes a freshly built blob (the compiler's output) without copying it. With `like` (the
  /// compiled robot a world was put into), the id reuses the digests of `like`'s regions whose
  /// bytes are equal (compared, not assumed: detail/blob_id.h).
  static CompiledScene Adopt(std::shared_ptr<std::byte[]> storage, size_t size, const CompiledScene* like = nullptr);
  /// Uses `copy`, a byte-for-byte copy of `original`'s blob that this process just made (e.g.
  /// into a shared-memory segment it created), without validating or hashing it again: the id
  /// and the checks are `original`'s. Sizes must match (std::invalid_argument otherwise); the
  /// memory must be 64-byte aligned.
  static CompiledScene ViewOfCopy(std::span<const std::byte> copy, std::shared_ptr<const void> keep_alive,
                                  const CompiledScene& original);

  bool valid() const { return data_ != nullptr; }
  /// The blob's id, computed once when the scene is made (FromBytes, View, Adopt): a SHA-256
  /// over the SHA-256s of its sections (detail/blob_id.h), as collision-proof as one over the blob.
  const SceneId& id() const { return id_; }
  std::span<const std::byte> bytes() const { return {data_, size_}; }
  const flat::Header& header() const { return *reinterpret_cast<const flat::Header*>(data_); }

  std::string_view name() const { return str(header().scene_name); }
  std::string_view source() const { return str(header().scene_source); }
  double reference_length() const { return header().reference_length; }
  const flat::PairCounts& pair_counts() const { return header().pair_counts; }
  size_t num_robots() const { return header().num_robots; }

  std::span<const flat::FrameRecord> frames() const { return section<flat::FrameRecord>(flat::kFrames); }
  std::span<const flat::DofRecord> dofs() const { return section<flat::DofRecord>(flat::kDofs); }
  std::span<const flat::ObjectRecord> objects() const { return section<flat::ObjectRecord>(flat::kObjects); }
  /// Every candidate pair, the pruned ones last.
  std::span<const flat::PairRecord> pairs() const { return section<flat::PairRecord>(flat::kPairs); }
  /// The pairs a query with epsilon + clearance = `threshold` must test: without the pruned
  /// ones when their certificate covers it (threshold <= prune_threshold()), else all. The
  /// indices agree with pairs(): the unpruned pairs are its prefix.
  std::span<const flat::PairRecord> pairs_for(double threshold) const {
    return threshold <= header().prune_threshold ? pairs().first(header().active_pairs) : pairs();
  }
  /// See flat::Header::prune_threshold.
  double prune_threshold() const { return header().prune_threshold; }
  size_t dof() const { return dofs().size(); }

  /// An object's geometry and hierarchies.
  std::span<const flat::Vertex> vertices(const flat::ObjectRecord& o) const {
    return section<flat::Vertex>(flat::kVertices).subspan(o.vertex_begin, o.vertex_count);
  }
  std::span<const flat::Triangle> triangles(const flat::ObjectRecord& o) const {
    return section<flat::Triangle>(flat::kTriangles).subspan(o.triangle_begin, o.triangle_count);
  }
  std::span<const flat::RssNode> rss_nodes(const flat::ObjectRecord& o) const {
    return section<flat::RssNode>(flat::kRssNodes).subspan(o.rss_begin, o.rss_count);
  }
  std::span<const flat::ObbNode> obb_nodes(const flat::ObjectRecord& o) const {
    return section<flat::ObbNode>(flat::kObbNodes).subspan(o.obb_begin, o.obb_count);
  }
  /// An object's primitive shapes (empty for an object of triangles).
  std::span<const flat::ShapeRecord> shapes(const flat::ObjectRecord& o) const {
    return section<flat::ShapeRecord>(flat::kShapes).subspan(o.shape_begin, o.shape_count);
  }
  /// Motion terms of every object together (an object's start at ObjectRecord::motion_begin).
  size_t motion_term_count() const { return section<flat::MotionTerm>(flat::kMotionTerms).size(); }
  std::span<const flat::MotionTerm> motion_terms(const flat::ObjectRecord& o) const {
    return section<flat::MotionTerm>(flat::kMotionTerms).subspan(o.motion_begin, o.motion_count);
  }

  /// Lemma 2 factors of RSS node `node` of `o`, one per motion term (empty for static objects).
  std::span<const double> node_alphas(const flat::ObjectRecord& o, uint32_t node) const {
    if (o.motion_count == 0) return {};
    return section<double>(flat::kNodeAlphas).subspan(o.node_alpha_begin + size_t{node} * o.motion_count, o.motion_count);
  }

  /// Cell certificates (motion/cell_certificate.h): pair p's tree, its joints and its nodes.
  const flat::CellTreeRecord& cell_tree(uint32_t p) const { return section<flat::CellTreeRecord>(flat::kCellTrees)[p]; }
  std::span<const flat::CellDim> cell_dims(const flat::CellTreeRecord& t) const {
    return section<flat::CellDim>(flat::kCellDims).subspan(t.dim_begin, t.dim_count);
  }
  std::span<const flat::CellNode> cell_nodes(const flat::CellTreeRecord& t) const {
    return section<flat::CellNode>(flat::kCellNodes).subspan(t.node_begin, t.node_count);
  }
  /// The largest separation a cell leaf is certified at (0 when the scene has no certificates).
  double cell_threshold() const { return std::max(header().cell_thresholds[0], header().cell_thresholds[1]); }

  /// A whole section (flat_layout.h), for code that rewrites a blob (CompileWorld).
  template <typename T>
  std::span<const T> raw_section(flat::Section s) const {
    return section<T>(s);
  }

  std::string_view str(flat::Name n) const {
    auto s = section<char>(flat::kStrings);
    return {s.data() + n.offset, n.length};
  }
  std::string_view object_name(size_t i) const { return str(objects()[i].name); }
  std::string_view dof_name(size_t i) const { return str(dofs()[i].name); }
  /// Index of the object called `name`, or -1.
  int find_object(std::string_view name) const;

  /// Throws ConfigurationError unless `q` has dof() finite entries within the joint limits
  /// (continuous joints accept any finite value). `what` names the configuration in messages.
  void ValidateConfig(const Config& q, const std::string& what = "configuration") const;
  /// Parses a comma- or space-separated configuration (throws ConfigurationError).
  Config ParseConfig(std::string_view text, const std::string& what = "configuration") const;

 private:
  template <typename T>
  std::span<const T> section(flat::Section s) const {
    const flat::SectionRef& r = header().sections[s];
    return {reinterpret_cast<const T*>(data_ + r.offset), static_cast<size_t>(r.count)};
  }
  static void Validate(std::span<const std::byte> bytes);
  static void ValidateCells(const CompiledScene& s, const flat::Header& h);
  void ComputeId(const CompiledScene* like);

  std::shared_ptr<const void> keep_alive_;
  const std::byte* data_ = nullptr;
  size_t size_ = 0;
  SceneId id_;
  std::shared_ptr<const internal::BlobDigests> digests_;  ///< the id's region digests, for reuse
};

/// Writes a compiled scene's blob to `path` (conventionally *.adccs). Throws InputError when the
/// file cannot be written.
void SaveCompiledScene(const CompiledScene& scene, const std::string& path);
/// Reads and validates a blob written by SaveCompiledScene; BlobError names the file when it is
/// truncated, corrupt or of another version.
CompiledScene LoadCompiledScene(const std::string& path);

/// Conversions between flat records and Eigen.
inline Pose ToPose(const flat::Rigid& X) {
  Pose P = Pose::Identity();
  P.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(X.R);
  P.translation() = Eigen::Map<const Vec3>(X.t);
  return P;
}
inline flat::Rigid ToRigid(const Pose& P) {
  flat::Rigid X;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(X.R) = P.linear();
  Eigen::Map<Vec3>(X.t) = P.translation();
  return X;
}
inline Eigen::Map<const Vec3> AsVec3(const double* p) { return Eigen::Map<const Vec3>(p); }

/// A compiled shape's axes (columns) and centre in its object's frame.
inline Mat3 ShapeAxes(const flat::ShapeRecord& s) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.axis);
}
inline Vec3 ShapeCenter(const flat::ShapeRecord& s) { return AsVec3(s.center); }

/// A compiled shape as a description (X_OS: its pose in its object's frame).
PrimitiveShape ShapeOfRecord(const flat::ShapeRecord& s);

}  // namespace adcc
