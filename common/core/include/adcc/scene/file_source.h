// Where the loaders read files. Every file a scene needs (scene YAML/JSON, URDF, SRDF, meshes,
// the files assimp opens beside a mesh) and every existence test behind package:// lookups and
// relative paths goes through a FileSource, so one scene can be loaded from the disk, recorded
// while it loads (to ship it to a server, see scene_bundle.h), or loaded from memory with no
// file system at all.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace adcc {

/// Read-only access to files by path ('/'-separated). Implementations are thread safe.
class FileSource {
 public:
  virtual ~FileSource() = default;
  /// The bytes of the regular file `path`, or nullopt when it is missing or unreadable.
  virtual std::optional<std::string> Read(const std::string& path) const = 0;
  /// Whether `path` names a regular file that Read would serve.
  virtual bool Exists(const std::string& path) const = 0;
  /// `path` made absolute and lexically normal in this source's namespace: where the search
  /// for a package folder among a URDF's ancestors starts. The default is NormalizePath
  /// (memory sources have no current directory: their root is the top).
  virtual std::string Absolute(const std::string& path) const;
};

/// `path` lexically normalised ("a/./b/../c" -> "a/c", no trailing '/'); "" stays "".
std::string NormalizePath(const std::string& path);

/// The file system. With `record`, remembers every file Read served (by its absolute, lexically
/// normal path, in first-read order) with the bytes it served, for BundleScene.
class DiskFileSource final : public FileSource {
 public:
  explicit DiskFileSource(bool record = false) : record_(record) {}
  std::optional<std::string> Read(const std::string& path) const override;
  bool Exists(const std::string& path) const override;
  /// Current directory + path, lexically normal; symbolic links are kept as named, so the
  /// paths stay consistent with the lexical ones a MemoryFileSource resolves.
  std::string Absolute(const std::string& path) const override;
  /// Every file served so far, in first-read order (empty unless recording).
  std::vector<std::pair<std::string, std::string>> Recorded() const;

 private:
  bool record_;
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<std::string, std::string>> recorded_;
  mutable std::map<std::string, size_t> index_;  // path -> position in recorded_
};

/// Files held in memory, keyed by normalised relative path. Lookups of absolute paths or of
/// paths that leave the root ("../x") find nothing: a memory source never reaches the disk.
class MemoryFileSource final : public FileSource {
 public:
  /// Adds or replaces `path` (normalised). Returns false, adding nothing, when the path is
  /// empty, absolute or leaves the root.
  bool Add(const std::string& path, std::string bytes);
  std::optional<std::string> Read(const std::string& path) const override;
  bool Exists(const std::string& path) const override;
  size_t size() const { return files_.size(); }

 private:
  const std::string* Find(const std::string& path) const;
  std::map<std::string, std::string> files_;
};

}  // namespace adcc
