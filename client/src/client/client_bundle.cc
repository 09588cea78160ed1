#include "client_bundle.h"

#include "adcc/core/errors.h"

namespace adcc::internal {

UploadBundle MakeUploadBundle(const std::string& scene_arg, const std::string& srdf) {
  if (scene_arg.rfind("builtin:", 0) == 0 && srdf.empty()) return UploadBundle{scene_arg, "", {}};
  throw InputError(scene_arg, "", "uploading scene files needs scene bundles (not in this build yet)");
}

}  // namespace adcc::internal
