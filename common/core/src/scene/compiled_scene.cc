#include "adcc/scene/compiled_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adcc/base/errors.h"
#include "adcc/geometry/primitive_shape.h"
#include "adcc/base/format.h"
#include "adcc/scene/detail/blob_id.h"
#include "adcc/scene/detail/checksum.h"

namespace adcc {
namespace {

constexpr const char* kBlob = "<compiled scene>";

[[noreturn]] void Fail(const std::string& what) { throw BlobError(kBlob, "", what); }

template <typename T>
void CheckSection(const flat::Header& h, flat::Section s, size_t size, const char* name) {
  const flat::SectionRef& r = h.sections[s];
  if (r.offset % alignof(T) != 0) Fail(std::string("section ") + name + " is misaligned");
  if (r.offset > size || r.count > (size - r.offset) / sizeof(T))
    Fail(std::string("section ") + name + " runs past the end of the blob");
}

}  // namespace

void CompiledScene::Validate(std::span<const std::byte> bytes) {
  if (reinterpret_cast<uintptr_t>(bytes.data()) % 8 != 0) Fail("blob is not 8-byte aligned");
  if (bytes.size() < sizeof(flat::Header)) Fail("blob is shorter than its header");
  flat::Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, flat::kMagic, sizeof h.magic) != 0) Fail("not a compiled adcc scene (bad magic)");
  if (h.version != flat::kVersion)
    Fail("compiled scene version " + std::to_string(h.version) + ", expected " + std::to_string(flat::kVersion));
  if (h.header_size != sizeof(flat::Header)) Fail("header size mismatch");
  if (h.total_size != bytes.size())
    Fail("blob size " + std::to_string(bytes.size()) + ", header says " + std::to_string(h.total_size));
  if (internal::BlobChecksum(bytes.subspan(h.header_size)) != h.checksum) Fail("checksum mismatch (corrupt blob)");
  const size_t n = bytes.size();
  CheckSection<flat::FrameRecord>(h, flat::kFrames, n, "frames");
  CheckSection<flat::DofRecord>(h, flat::kDofs, n, "dofs");
  CheckSection<flat::ObjectRecord>(h, flat::kObjects, n, "objects");
  CheckSection<flat::Vertex>(h, flat::kVertices, n, "vertices");
  CheckSection<flat::Triangle>(h, flat::kTriangles, n, "triangles");
  CheckSection<flat::RssNode>(h, flat::kRssNodes, n, "rss nodes");
  CheckSection<flat::ObbNode>(h, flat::kObbNodes, n, "obb nodes");
  CheckSection<flat::MotionTerm>(h, flat::kMotionTerms, n, "motion terms");
  CheckSection<flat::PairRecord>(h, flat::kPairs, n, "pairs");
  CheckSection<char>(h, flat::kStrings, n, "strings");
  CheckSection<double>(h, flat::kNodeAlphas, n, "node alphas");
  CheckSection<flat::CellTreeRecord>(h, flat::kCellTrees, n, "cell trees");
  CheckSection<flat::CellDim>(h, flat::kCellDims, n, "cell dims");
  CheckSection<flat::CellNode>(h, flat::kCellNodes, n, "cell nodes");
  CheckSection<flat::ShapeRecord>(h, flat::kShapes, n, "shapes");

  // Every index must stay in range, so that a corrupt or hostile blob cannot make a query
  // read out of bounds. The checksum catches accidents; this catches everything else.
  CompiledScene s;
  s.data_ = bytes.data();
  s.size_ = bytes.size();
  const uint64_t nstr = h.sections[flat::kStrings].count;
  auto name_ok = [&](flat::Name nm) { return nm.offset <= nstr && nm.length <= nstr - nm.offset; };
  if (!name_ok(h.scene_name) || !name_ok(h.scene_source)) Fail("scene name out of range");
  const auto frames = s.frames();
  const auto dofs = s.dofs();
  if (frames.empty() || frames[0].parent != -1) Fail("frame 0 must be the world");
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (i > 0 && (f.parent < 0 || static_cast<size_t>(f.parent) >= i)) Fail("frame parent order broken");
    if (f.joint_type < 0 || f.joint_type > static_cast<int>(JointType::kPrismatic)) Fail("bad joint type");
    if (f.dof < -1 || f.dof >= static_cast<int64_t>(dofs.size())) Fail("frame dof out of range");
    if ((f.dof < 0) != (f.joint_type == static_cast<int>(JointType::kFixed))) Fail("frame dof/type mismatch");
    if (i > 0 && f.depth != frames[f.parent].depth + 1) Fail("frame depth broken");
    if (!name_ok(f.joint_name) || !name_ok(f.link_name)) Fail("frame name out of range");
  }
  for (const auto& d : dofs)
    if (d.frame <= 0 || static_cast<size_t>(d.frame) >= frames.size() || !name_ok(d.name)) Fail("dof out of range");
  const auto& sec = h.sections;
  auto range_ok = [](uint32_t begin, uint32_t count, uint64_t total) { return begin <= total && count <= total - begin; };
  for (const auto& o : s.objects()) {
    if (o.frame < 0 || static_cast<size_t>(o.frame) >= frames.size() || !name_ok(o.name)) Fail("object frame out of range");
    if (!range_ok(o.vertex_begin, o.vertex_count, sec[flat::kVertices].count) ||
        !range_ok(o.triangle_begin, o.triangle_count, sec[flat::kTriangles].count) ||
        !range_ok(o.rss_begin, o.rss_count, sec[flat::kRssNodes].count) ||
        !range_ok(o.obb_begin, o.obb_count, sec[flat::kObbNodes].count) ||
        !range_ok(o.motion_begin, o.motion_count, sec[flat::kMotionTerms].count) ||
        !range_ok(o.shape_begin, o.shape_count, sec[flat::kShapes].count))
      Fail("object ranges out of range");
    // Triangles or shapes, never both (the leaves index one or the other).
    const uint32_t leaves = o.shape_count > 0 ? o.shape_count : o.triangle_count;
    if (leaves == 0 || o.rss_count == 0 || o.obb_count == 0) Fail("object without geometry");
    if (o.shape_count > 0 && (o.triangle_count > 0 || o.vertex_count > 0)) Fail("object with triangles and shapes");
    if (o.shape_count > 0 && o.kind != static_cast<int32_t>(flat::ObjectKind::kFixedObstacle))
      Fail("shapes on an object that moves");
    for (const auto& sh : s.shapes(o)) {
      const bool finite = std::isfinite(sh.radius) && std::isfinite(sh.half_length) &&
                          std::all_of(std::begin(sh.axis), std::end(sh.axis), [](double x) { return std::isfinite(x); }) &&
                          std::all_of(std::begin(sh.center), std::end(sh.center), [](double x) { return std::isfinite(x); }) &&
                          std::all_of(std::begin(sh.half), std::end(sh.half), [](double x) { return std::isfinite(x) && x >= 0.0; });
      if (sh.kind < static_cast<int32_t>(ShapeKind::kBox) || sh.kind > static_cast<int32_t>(ShapeKind::kCapsule) ||
          !finite || sh.radius < 0.0 || sh.half_length < 0.0)
        Fail("bad shape record");
    }
    for (const auto& t : s.triangles(o))
      for (uint32_t v : t.v)
        if (v >= o.vertex_count) Fail("triangle vertex out of range");
    // Children come after their parent (as FCL and BuildShapeHierarchies lay them out), so no
    // descent of a corrupt blob can cycle.
    auto check_child = [&](int32_t c, uint32_t count, size_t at) {
      if (flat::IsLeaf(c) ? flat::LeafTriangle(c) >= leaves
                          : static_cast<uint64_t>(c) + 1 >= count || static_cast<uint64_t>(c) <= at)
        Fail("bvh child out of range");
    };
    const auto rn = s.rss_nodes(o);
    const auto on = s.obb_nodes(o);
    for (size_t k = 0; k < rn.size(); ++k) check_child(rn[k].child, o.rss_count, k);
    for (size_t k = 0; k < on.size(); ++k) check_child(on[k].child, o.obb_count, k);
    if (o.motion_count > 0 && (o.node_alpha_begin > sec[flat::kNodeAlphas].count ||
                               uint64_t{o.rss_count} * o.motion_count > sec[flat::kNodeAlphas].count - o.node_alpha_begin))
      Fail("node alphas out of range");
    for (const auto& m : s.motion_terms(o))
      if (m.frame <= 0 || static_cast<size_t>(m.frame) >= frames.size() || m.dof < 0 ||
          static_cast<size_t>(m.dof) >= dofs.size())
        Fail("motion term out of range");
  }
  const auto nobj = sec[flat::kObjects].count;
  for (const auto& p : s.pairs())
    if (p.a >= nobj || p.b >= nobj || p.a == p.b || p.common_frame < 0 ||
        static_cast<size_t>(p.common_frame) >= frames.size())
      Fail("pair out of range");
  // Pruning: the unpruned pairs form a prefix, and the certificate's threshold is a distance.
  const auto pairs = s.pairs();
  if (h.active_pairs > pairs.size()) Fail("active pair count out of range");
  for (size_t i = 0; i < pairs.size(); ++i)
    if (pairs[i].pruned != (i < h.active_pairs ? 0u : 1u)) Fail("pruned pairs must follow the active ones");
  if (!(std::isfinite(h.prune_threshold) && h.prune_threshold >= 0.0)) Fail("prune threshold must be finite and >= 0");
  if (h.active_pairs == pairs.size() && h.prune_threshold != 0.0) Fail("prune threshold without pruned pairs");
  if (h.pair_counts.pruned + h.pair_counts.culled != pairs.size() - h.active_pairs) Fail("pruned pair count mismatch");
  ValidateCells(s, h);
}

// Cell certificates: one tree per pair; every tree's dims name distinct dofs with a finite
// root box, its nodes form a tree (children after their parent, inside the range, splits
// inside the box) and every leaf level is -1 or one of the header's thresholds. A blob can
// still lie about what is certified (as about pruned pairs): the id (SHA-256) says whose
// compiler made it.
void CompiledScene::ValidateCells(const CompiledScene& s, const flat::Header& h) {
  const auto& sec = h.sections;
  if (sec[flat::kCellTrees].count != sec[flat::kPairs].count) Fail("cell trees: one record per pair expected");
  for (double t : h.cell_thresholds)
    if (!(std::isfinite(t) && t >= 0.0)) Fail("cell thresholds must be finite and >= 0");
  if (!(std::isfinite(h.cell_margin) && h.cell_margin >= 0.0)) Fail("cell margin must be finite and >= 0");
  const auto dofs = s.dofs();
  std::vector<double> lo, hi;
  std::vector<std::pair<uint32_t, uint32_t>> stack;  // node, depth
  for (uint32_t p = 0; p < sec[flat::kPairs].count; ++p) {
    const flat::CellTreeRecord& t = s.cell_tree(p);
    if (t.node_count == 0) continue;
    if (!(t.node_begin <= sec[flat::kCellNodes].count && t.node_count <= sec[flat::kCellNodes].count - t.node_begin) ||
        !(t.dim_begin <= sec[flat::kCellDims].count && t.dim_count <= sec[flat::kCellDims].count - t.dim_begin) ||
        t.dim_count == 0 || t.dim_count > 64)
      Fail("cell tree of pair " + std::to_string(p) + " out of range");
    const auto dims = s.cell_dims(t);
    lo.clear();
    hi.clear();
    for (size_t i = 0; i < dims.size(); ++i) {
      const flat::CellDim& d = dims[i];
      if (d.dof < 0 || static_cast<size_t>(d.dof) >= dofs.size() || !std::isfinite(d.lower) ||
          !std::isfinite(d.upper) || !(d.lower <= d.upper))  // lower == upper: a joint fixed by its limits
        Fail("cell tree of pair " + std::to_string(p) + ": bad dimension " + std::to_string(i));
      for (size_t j = 0; j < i; ++j)
        if (dims[j].dof == d.dof) Fail("cell tree of pair " + std::to_string(p) + ": repeated dof");
    }
    const auto nodes = s.cell_nodes(t);
    for (uint32_t i = 0; i < nodes.size(); ++i) {
      const flat::CellNode& nd = nodes[i];
      if (nd.dim >= 0) {
        if (static_cast<uint32_t>(nd.dim) >= t.dim_count || nd.child <= static_cast<int32_t>(i) ||
            static_cast<uint64_t>(nd.child) + 1 >= nodes.size() || !std::isfinite(nd.split))
          Fail("cell tree of pair " + std::to_string(p) + ": bad node " + std::to_string(i));
      } else if (!(nd.level == -1.0 || (nd.level > 0.0 && (nd.level == h.cell_thresholds[0] ||
                                                            nd.level == h.cell_thresholds[1])))) {
        Fail("cell tree of pair " + std::to_string(p) + ": leaf " + std::to_string(i) + " has an unknown level");
      }
    }
    // Children strictly after their parents bounds every walk; each node must have exactly one
    // parent (a DAG would certify one box twice, harmless, but it is not what we write).
    std::vector<uint8_t> seen(nodes.size(), 0);
    seen[0] = 1;
    for (uint32_t i = 0; i < nodes.size(); ++i) {
      if (!seen[i]) Fail("cell tree of pair " + std::to_string(p) + ": node " + std::to_string(i) + " unreachable");
      if (nodes[i].dim < 0) continue;
      for (int32_t c : {nodes[i].child, nodes[i].child + 1}) {
        if (seen[c]) Fail("cell tree of pair " + std::to_string(p) + ": node " + std::to_string(c) + " shared");
        seen[c] = 1;
      }
    }
  }
}

CompiledScene CompiledScene::FromBytes(std::span<const std::byte> bytes) {
  // Copy first (aligned), then validate the copy: what we check is what we keep.
  auto* raw = static_cast<std::byte*>(std::aligned_alloc(64, (bytes.size() + 63) / 64 * 64));
  if (raw == nullptr) throw std::bad_alloc();
  std::shared_ptr<std::byte[]> storage(raw, [](std::byte* p) { std::free(p); });
  std::memcpy(raw, bytes.data(), bytes.size());
  return Adopt(std::move(storage), bytes.size());
}

CompiledScene CompiledScene::View(std::span<const std::byte> bytes, std::shared_ptr<const void> keep_alive) {
  Validate(bytes);
  CompiledScene s;
  s.keep_alive_ = std::move(keep_alive);
  s.data_ = bytes.data();
  s.size_ = bytes.size();
  s.ComputeId(nullptr);
  return s;
}

CompiledScene CompiledScene::Adopt(std::shared_ptr<std::byte[]> storage, size_t size, const CompiledScene* like) {
  Validate({storage.get(), size});
  CompiledScene s;
  s.data_ = storage.get();
  s.size_ = size;
  s.keep_alive_ = std::shared_ptr<const void>(std::move(storage), storage.get());
  s.ComputeId(like);
  return s;
}

void CompiledScene::ComputeId(const CompiledScene* like) {
  auto digests = std::make_shared<internal::BlobDigests>();
  internal::BlobDigestSource reuse;
  if (like != nullptr && like->digests_) reuse = {like->bytes(), like->digests_.get()};
  id_ = internal::BlobId(bytes(), digests.get(), reuse);
  digests_ = std::move(digests);
}

CompiledScene CompiledScene::ViewOfCopy(std::span<const std::byte> copy, std::shared_ptr<const void> keep_alive,
                                        const CompiledScene& original) {
  if (copy.size() != original.size_ || reinterpret_cast<uintptr_t>(copy.data()) % 64 != 0)
    throw std::invalid_argument("ViewOfCopy: the copy is not the original's size, or not 64-byte aligned");
  CompiledScene s;
  s.keep_alive_ = std::move(keep_alive);
  s.data_ = copy.data();
  s.size_ = copy.size();
  s.id_ = original.id_;
  s.digests_ = original.digests_;
  return s;
}

int CompiledScene::find_object(std::string_view name) const {
  const auto objs = objects();
  for (size_t i = 0; i < objs.size(); ++i)
    if (str(objs[i].name) == name) return static_cast<int>(i);
  return -1;
}

void CompiledScene::ValidateConfig(const Config& q, const std::string& what) const {
  if (static_cast<size_t>(q.size()) != dof())
    throw ConfigurationError(what, "", "expected " + std::to_string(dof()) + " values, got " + std::to_string(q.size()));
  const auto d = dofs();
  // The entry's name is built only for an error: this runs on every state a planner checks.
  auto where = [&](size_t i) { return "entry " + std::to_string(i) + " (joint '" + std::string(str(d[i].name)) + "')"; };
  for (size_t i = 0; i < dof(); ++i) {
    if (!std::isfinite(q[i])) throw ConfigurationError(what, where(i), "value is not finite");
    if (!d[i].continuous && (q[i] < d[i].lower || q[i] > d[i].upper))
      throw ConfigurationError(what, where(i),
                               FormatNumber(q[i]) + " is outside the joint limits [" + FormatNumber(d[i].lower) + ", " +
                                   FormatNumber(d[i].upper) + "]");
  }
}

Config CompiledScene::ParseConfig(std::string_view text, const std::string& what) const {
  std::vector<double> values;
  size_t i = 0;
  auto sep = [](char c) { return c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < text.size()) {
    while (i < text.size() && sep(text[i])) ++i;
    if (i >= text.size()) break;
    size_t j = i;
    while (j < text.size() && !sep(text[j])) ++j;
    const std::string token(text.substr(i, j - i));
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size())
      throw ConfigurationError(what, "entry " + std::to_string(values.size()), "'" + token + "' is not a number");
    values.push_back(v);
    i = j;
  }
  Config q = Eigen::Map<const VecX>(values.data(), static_cast<Eigen::Index>(values.size()));
  ValidateConfig(q, what);
  return q;
}

void SaveCompiledScene(const CompiledScene& scene, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(scene.bytes().data()), static_cast<std::streamsize>(scene.bytes().size()));
  if (!out) throw InputError(path, "", "cannot write the compiled scene");
}

CompiledScene LoadCompiledScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the compiled scene");
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return CompiledScene::FromBytes({reinterpret_cast<const std::byte*>(data.data()), data.size()});
  } catch (const BlobError& e) {
    throw BlobError(path, "", e.what());
  }
}

}  // namespace adcc

namespace adcc {

PrimitiveShape ShapeOfRecord(const flat::ShapeRecord& s) {
  PrimitiveShape p;
  p.kind = static_cast<ShapeKind>(s.kind);
  p.box_size = 2.0 * AsVec3(s.half);
  p.radius = s.radius;
  p.length = 2.0 * s.half_length;
  p.X_OS.linear() = ShapeAxes(s);
  p.X_OS.translation() = ShapeCenter(s);
  return p;
}

}  // namespace adcc
