// What the wire says about a compiled scene (SceneInfo in idl/adcc_service.idl): id, state,
// joints in configuration order with their limits, object names (witnesses name their
// objects by index into them), sizes.
#pragma once

#include <string>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_id.h"
#include "adcc/wire/remote_scene.h"
#include "adcc_service.h"

namespace adcc {

namespace wire {

/// An outgoing SceneInfo with the storage its sequences point into.
class SceneInfoMessage {
 public:
  SceneInfoMessage(const CompiledScene& scene, int state);
  SceneInfoMessage(const SceneInfoMessage&) = delete;
  SceneInfoMessage& operator=(const SceneInfoMessage&) = delete;
  const adcc_wire_SceneInfo* get() const { return &info_; }

 private:
  adcc_wire_SceneInfo info_{};
  std::vector<std::array<char, 257>> joints_, objects_;
  std::vector<double> lower_, upper_;
};

/// Throws InputError (naming the field) when the lengths disagree with dof, a limit is NaN or
/// lower > upper, or the scene id is not 64 hex digits: peers are not trusted.
RemoteScene FromWire(const adcc_wire_SceneInfo& w, const std::string& server_id);

}  // namespace wire
}  // namespace adcc
