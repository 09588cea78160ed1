// What an upload carries: the scene argument and every file it references (scene_bundle.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace adcc::internal {

struct UploadBundle {
  std::string entry, srdf;
  std::vector<std::pair<std::string, std::string>> files;  ///< relative path, bytes
};

/// Collects `scene_arg` (and `srdf`) with the files it reads. Throws the loaders' errors.
UploadBundle MakeUploadBundle(const std::string& scene_arg, const std::string& srdf);

}  // namespace adcc::internal
