// assimp reads through a FileSource: an IOSystem whose streams hold the bytes the source served,
// so multi-file formats (OBJ + MTL, glTF + .bin) find their companions in the same source,
// recorded or in memory, and assimp itself never opens a file.
#pragma once

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>

#include <string>

#include "adcc/scene/file_source.h"

namespace adcc::internal {

class MemoryIOStream final : public Assimp::IOStream {
 public:
  explicit MemoryIOStream(std::string bytes) : bytes_(std::move(bytes)) {}
  size_t Read(void* buffer, size_t size, size_t count) override;
  size_t Write(const void*, size_t, size_t) override { return 0; }  // read-only
  aiReturn Seek(size_t offset, aiOrigin origin) override;
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

/// Owned by the Assimp::Importer it is given to (SetIOHandler); `files` must outlive it.
class FileSourceIOSystem final : public Assimp::IOSystem {
 public:
  explicit FileSourceIOSystem(const FileSource& files) : files_(files) {}
  bool Exists(const char* path) const override;
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* path, const char* mode = "rb") override;
  void Close(Assimp::IOStream* stream) override { delete stream; }
  bool ComparePaths(const char* a, const char* b) const override;

 private:
  const FileSource& files_;
};

}  // namespace adcc::internal
