#include "adcc/wire/world_message.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/wire/dds.h"

namespace adcc::wire {
namespace {

constexpr char kSource[] = "world update";
// No coordinate of a world reaches past 10^6 (1000 km in metres): beyond it squared distances
// and bounding-volume fits lose the precision the bounds are proved for, and no robot cell is
// that large. A client that sends such numbers has made a mistake worth naming.
constexpr double kMaxCoordinate = 1e6;

std::string At(size_t i, const char* field) { return "world[" + std::to_string(i) + "]." + field; }

/// A name is a key (pairs and witnesses name objects by it): refused, not rewritten.
template <size_t N>
std::string Name(const char (&src)[N], const std::string& field) {
  std::string s = FromBounded(src);
  if (!IsValidUtf8(s)) throw InputError(kSource, field, "a name that is not valid UTF-8");
  return s;
}

}  // namespace

WorldMessage::WorldMessage(const WorldDescription& world) : name_(world.name), source_(world.source) {
  const size_t n = world.obstacles.size();
  obstacles_.resize(n);
  vertices_.resize(n);
  triangles_.resize(n);
  shapes_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const ObstacleDescription& o = world.obstacles[i];
    adcc_wire_WorldObstacle& w = obstacles_[i];
    CopyBounded(w.name, o.name);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) w.rotation[3 * r + c] = o.X_WO.linear()(r, c);
      w.position[r] = o.X_WO.translation()[r];
    }
    // An obstacle with triangles and shapes goes as triangles alone, its shapes tessellated into
    // them as the compiler would: a server that predates `shapes` would otherwise read the
    // triangles and drop the shapes unseen. Shape-only obstacles it refuses (no triangles).
    TriangleMesh mixed;
    const bool tessellate = !o.mesh.empty() && !o.shapes.empty();
    if (tessellate) {
      mixed = o.mesh;
      for (const PrimitiveShape& sh : o.shapes) mixed.Append(TessellateShape(sh));
    }
    const TriangleMesh& mesh = tessellate ? mixed : o.mesh;
    auto& v = vertices_[i];
    v.reserve(3 * mesh.vertices.size());
    for (const Vec3& p : mesh.vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
    auto& t = triangles_[i];
    t.reserve(3 * mesh.triangles.size());
    for (const auto& tri : mesh.triangles) t.insert(t.end(), tri.begin(), tri.end());
    w.vertices = {static_cast<uint32_t>(v.size()), static_cast<uint32_t>(v.size()), v.data(), false};
    w.triangles = {static_cast<uint32_t>(t.size()), static_cast<uint32_t>(t.size()), t.data(), false};
    auto& sh = shapes_[i];
    for (const PrimitiveShape& p : o.shapes) {
      if (tessellate) break;  // in the triangles already
      adcc_wire_WorldShape& ws = sh.emplace_back();
      ws.kind = static_cast<int32_t>(p.kind);
      for (int k = 0; k < 3; ++k) ws.size[k] = p.box_size[k];
      ws.radius = p.radius;
      ws.length = p.length;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) ws.rotation[3 * r + c] = p.X_OS.linear()(r, c);
        ws.position[r] = p.X_OS.translation()[r];
      }
    }
    w.shapes = {static_cast<uint32_t>(sh.size()), static_cast<uint32_t>(sh.size()), sh.data(), false};
  }
  for (const auto& [a, b] : world.disabled_pairs)
    for (const std::string* s : {&a, &b}) CopyBounded(pairs_.emplace_back().data(), 257, *s);
}

void WorldMessage::Fill(adcc_wire_SceneUpload& m, const SceneId& robot) const {
  CopyBounded(m.robot_scene_id, robot.hex());
  CopyBounded(m.world_name, name_);
  CopyBounded(m.world_source, source_);
  auto* obstacles = const_cast<adcc_wire_WorldObstacle*>(obstacles_.data());
  m.world = {static_cast<uint32_t>(obstacles_.size()), static_cast<uint32_t>(obstacles_.size()), obstacles, false};
  auto* pairs = reinterpret_cast<char(*)[257]>(const_cast<std::array<char, 257>*>(pairs_.data()));
  m.world_disabled_pairs = {static_cast<uint32_t>(pairs_.size()), static_cast<uint32_t>(pairs_.size()), pairs, false};
}

uint64_t WorldMessage::bytes() const {
  uint64_t b = 65 + 257 + 4097 + 16 + 257 * pairs_.size();
  for (size_t i = 0; i < obstacles_.size(); ++i)
    b += sizeof(adcc_wire_WorldObstacle) + 8 * vertices_[i].size() + 4 * triangles_[i].size() + 24 +
         sizeof(adcc_wire_WorldShape) * shapes_[i].size();
  return b;
}

WorldDescription WorldFromWire(const adcc_wire_SceneUpload& m) {
  WorldDescription world;
  world.name = PeerText(m.world_name);
  world.source = PeerText(m.world_source);
  std::unordered_set<std::string> names;
  world.obstacles.reserve(m.world._length);
  for (uint32_t i = 0; i < m.world._length; ++i) {
    const adcc_wire_WorldObstacle& w = m.world._buffer[i];
    ObstacleDescription& o = world.obstacles.emplace_back();
    o.name = Name(w.name, At(i, "name"));
    if (o.name.empty()) throw InputError(kSource, At(i, "name"), "an obstacle needs a name");
    if (!names.insert(o.name).second)
      throw InputError(kSource, At(i, "name"), "'" + o.name + "' names two obstacles");
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = w.rotation[3 * r + c];
      o.X_WO.translation()[r] = w.position[r];
    }
    if (!R.allFinite() || !o.X_WO.translation().allFinite())
      throw InputError(kSource, At(i, "rotation / position"), "the pose of '" + o.name + "' is not finite");
    if (o.X_WO.translation().cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw InputError(kSource, At(i, "position"), "'" + o.name + "' is placed beyond 1e6 from the origin");
    // A rigid pose only: a shear or a mirror is a client's mistake, not a world. (Triangles are
    // checked as the matrix maps them; shapes are stored with the nearest rotation and grown to
    // contain the matrix's reading too, compile_objects.cc.)
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() <= 0)
      throw InputError(kSource, At(i, "rotation"),
                       "the rotation of '" + o.name + "' is not a rotation (orthonormal, determinant +1)");
    o.X_WO.linear() = R;
    if (w.vertices._length % 3 != 0)
      throw InputError(kSource, At(i, "vertices"),
                       std::to_string(w.vertices._length) + " values are not x y z triples");
    if (w.triangles._length % 3 != 0 || (w.triangles._length == 0 && w.shapes._length == 0))
      throw InputError(kSource, At(i, "triangles"),
                       std::to_string(w.triangles._length) + " indices are not a list of triangles" +
                           (w.shapes._length == 0 ? " (and the obstacle has no shapes)" : ""));
    for (uint32_t k = 0; k < w.shapes._length; ++k) {
      const adcc_wire_WorldShape& ws = w.shapes._buffer[k];
      const std::string field = At(i, "shapes") + "[" + std::to_string(k) + "]";
      if (ws.kind < static_cast<int32_t>(ShapeKind::kBox) || ws.kind > static_cast<int32_t>(ShapeKind::kCapsule))
        throw InputError(kSource, field + ".kind",
                         "shape kind " + std::to_string(ws.kind) + " (expected 1 box, 2 sphere, 3 cylinder, 4 capsule)");
      PrimitiveShape p;
      p.kind = static_cast<ShapeKind>(ws.kind);
      p.box_size = Vec3(ws.size[0], ws.size[1], ws.size[2]);
      p.radius = ws.radius;
      p.length = ws.length;
      Eigen::Matrix3d Rs;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) Rs(r, c) = ws.rotation[3 * r + c];
        p.X_OS.translation()[r] = ws.position[r];
      }
      p.X_OS.linear() = Rs;
      if (p.X_OS.translation().allFinite() && p.X_OS.translation().cwiseAbs().maxCoeff() > kMaxCoordinate)
        throw InputError(kSource, field + ".position", "a shape placed beyond 1e6 from the obstacle's origin");
      if (std::max({p.box_size.cwiseAbs().maxCoeff(), std::abs(p.radius), std::abs(p.length)}) > kMaxCoordinate)
        throw InputError(kSource, field, "a shape larger than 1e6");
      try {
        ValidateShape(p, "'" + o.name + "'");
      } catch (const std::invalid_argument& e) {
        throw InputError(kSource, field, e.what());
      }
      o.shapes.push_back(p);
    }
    const uint32_t nv = w.vertices._length / 3;
    o.mesh.vertices.resize(nv);
    for (uint32_t k = 0; k < nv; ++k) {
      const Vec3 p(w.vertices._buffer[3 * k], w.vertices._buffer[3 * k + 1], w.vertices._buffer[3 * k + 2]);
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinate)
        throw InputError(kSource, At(i, "vertices") + "[" + std::to_string(k) + "]",
                         "a vertex is not finite or lies beyond 1e6 from the obstacle's origin");
      o.mesh.vertices[k] = p;
    }
    o.mesh.triangles.resize(w.triangles._length / 3);
    for (uint32_t k = 0; k < w.triangles._length; ++k) {
      const uint32_t v = w.triangles._buffer[k];
      if (v >= nv)
        throw InputError(kSource, At(i, "triangles") + "[" + std::to_string(k) + "]",
                         "vertex " + std::to_string(v) + " of '" + o.name + "', which has " + std::to_string(nv));
      o.mesh.triangles[k / 3][k % 3] = v;
    }
  }
  if (m.world_disabled_pairs._length % 2 != 0)
    throw InputError(kSource, "world_disabled_pairs",
                     std::to_string(m.world_disabled_pairs._length) + " names are not a list of pairs");
  for (uint32_t k = 0; k + 1 < m.world_disabled_pairs._length; k += 2)
    world.disabled_pairs.emplace_back(
        Name(m.world_disabled_pairs._buffer[k], "world_disabled_pairs[" + std::to_string(k) + "]"),
        Name(m.world_disabled_pairs._buffer[k + 1], "world_disabled_pairs[" + std::to_string(k + 1) + "]"));
  return world;
}

}  // namespace adcc::wire
