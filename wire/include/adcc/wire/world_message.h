// World updates on the wire (SceneUpload's world members, idl/adcc_service.idl): a world of
// fixed obstacles written into an upload by the client, and read back and validated by the
// server, which puts it into a robot it already holds (world_compiler.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "adcc/scene/scene_id.h"
#include "adcc/scene/world_compiler.h"
#include "adcc_service.h"

namespace adcc::wire {

/// A world on its way out (client side): owns the storage the upload's sequences point into.
class WorldMessage {
 public:
  explicit WorldMessage(const WorldDescription& world);
  WorldMessage(const WorldMessage&) = delete;
  WorldMessage& operator=(const WorldMessage&) = delete;
  /// Points `m`'s world members at this message (valid while it lives) and names the robot.
  void Fill(adcc_wire_SceneUpload& m, const SceneId& robot) const;
  /// The world members' size on the wire, for the sample-size check.
  uint64_t bytes() const;

 private:
  std::string name_, source_;
  std::vector<adcc_wire_WorldObstacle> obstacles_;
  std::vector<std::vector<double>> vertices_;
  std::vector<std::vector<uint32_t>> triangles_;
  std::vector<std::vector<adcc_wire_WorldShape>> shapes_;
  std::vector<std::array<char, 257>> pairs_;
};

/// The world of upload `m`. Peers are not trusted: throws InputError naming the field and its
/// index ("world[3].triangles[12]") for a non-finite number, a rotation that is not one
/// (orthonormal, determinant +1), a vertex or triangle list whose length is not a multiple of 3, a triangle
/// index out of range, an obstacle without triangles or shapes or without a name, a shape of an
/// unknown kind or with a size that is not positive, or an odd pair list.
WorldDescription WorldFromWire(const adcc_wire_SceneUpload& m);

/// Whether `m` is a world update rather than a bundle upload.
inline bool IsWorldUpdate(const adcc_wire_SceneUpload& m) { return m.robot_scene_id[0] != '\0'; }

}  // namespace adcc::wire
