// A scene as a server holds it: what a client knows of it without the compiled blob.
#pragma once

#include <string>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/scene_id.h"

namespace adcc {

struct RemoteScene {
  SceneId id;
  std::string server_id;
  int state = 0;  ///< 0 compiled from an upload, 1 attached from shared memory, 2 failed
  std::string name;
  std::vector<std::string> joint_names;   ///< configuration order
  VecX lower, upper;                      ///< joint limits (continuous joints: -inf, inf)
  std::vector<std::string> object_names;  ///< witnesses name objects by index into these
  uint32_t pairs = 0;
  uint64_t triangles = 0, bytes = 0;
  size_t dof() const { return joint_names.size(); }
};

}  // namespace adcc
