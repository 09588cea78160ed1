// The FileSource a load reads through: LoadOptions::files, or the disk.
#pragma once

#include "adcc/scene/file_source.h"
#include "adcc/scene/load_options.h"

namespace adcc::internal {

inline const FileSource& FilesOf(const LoadOptions& options) {
  // A non-recording DiskFileSource has no mutable state: one instance serves every thread.
  static const DiskFileSource disk;
  return options.files != nullptr ? *options.files : disk;
}

}  // namespace adcc::internal
