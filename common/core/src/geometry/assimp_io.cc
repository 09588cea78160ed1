#include "geometry/detail/assimp_io.h"

#include <algorithm>
#include <cstring>

namespace adcc::internal {

size_t MemoryIOStream::Read(void* buffer, size_t size, size_t count) {
  if (size == 0 || count == 0 || pos_ >= bytes_.size()) return 0;
  const size_t items = std::min(count, (bytes_.size() - pos_) / size);  // whole items, as fread
  std::memcpy(buffer, bytes_.data() + pos_, items * size);
  pos_ += items * size;
  return items;
}

aiReturn MemoryIOStream::Seek(size_t offset, aiOrigin origin) {
  size_t target = 0;
  switch (origin) {
    case aiOrigin_SET:
      target = offset;
      break;
    case aiOrigin_CUR:
      target = pos_ + offset;
      break;
    case aiOrigin_END:
      // assimp passes the offset as an unsigned count back from the end.
      if (offset > bytes_.size()) return aiReturn_FAILURE;
      target = bytes_.size() - offset;
      break;
    default:
      return aiReturn_FAILURE;
  }
  if (target > bytes_.size()) return aiReturn_FAILURE;
  pos_ = target;
  return aiReturn_SUCCESS;
}

bool FileSourceIOSystem::Exists(const char* path) const { return path != nullptr && files_.Exists(path); }

Assimp::IOStream* FileSourceIOSystem::Open(const char* path, const char* mode) {
  if (path == nullptr || mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) return nullptr;
  std::optional<std::string> bytes = files_.Read(path);
  if (!bytes) return nullptr;
  return new MemoryIOStream(std::move(*bytes));
}

bool FileSourceIOSystem::ComparePaths(const char* a, const char* b) const {
  return NormalizePath(a) == NormalizePath(b);
}

}  // namespace adcc::internal
