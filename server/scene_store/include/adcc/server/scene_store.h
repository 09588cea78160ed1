// The daemon's scene store: every compiled scene lives in a POSIX shared-memory segment
// named after its id (SHA-256 over its chunks), owner-only (0600), mapped read-only by the workers. A daemon
// that restarts re-attaches the segments it finds without compiling, and two daemons on one
// host map the same segment (its memory counted once). A segment is trusted only after its
// owner, mode, size, header, blob checksum and id all check out.
//
// Segment layout: a 64-byte header (magic "ADCCSHM1", layout version, ready flag written
// last, blob size, scene id), then the compiled scene's blob (flat_layout.h), 64-byte aligned.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_id.h"

namespace adcc::server {

struct SceneStoreOptions {
  std::string prefix = "adcc";               ///< segments are /dev/shm/<prefix>.<64 hex>
  size_t max_scene_bytes = size_t{1} << 30;  ///< one compiled scene
  size_t max_total_bytes = size_t{8} << 30;  ///< all scenes this daemon holds
};

/// A scene too large for the store's limits.
class SceneTooLarge : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StoredScene {
  std::shared_ptr<const CompiledScene> scene;  ///< a read-only view of the segment
  bool attached = false;                       ///< found in shared memory (not compiled here)
  std::string segment;                         ///< the segment's name ("/<prefix>.<hex>")
};

/// One segment as `adcc scenes list` shows it.
struct SegmentInfo {
  std::string name;  ///< without the leading '/'
  SceneId id;
  size_t bytes = 0;  ///< segment size
  bool valid = false;
  std::string problem;     ///< why it is not valid
  std::string scene_name;  ///< when valid
};

class SceneStore {
 public:
  explicit SceneStore(SceneStoreOptions options = {});

  /// Attaches every segment with this store's prefix that validates; returns one line per
  /// segment it rejected (never trusted, left in place for `adcc scenes remove`).
  std::vector<std::string> AttachExisting();

  /// Puts a freshly compiled scene into shared memory (or attaches the identical segment
  /// another daemon made) and returns the stored view. Throws SceneTooLarge over a limit,
  /// std::runtime_error when shared memory fails.
  StoredScene Publish(const CompiledScene& compiled);

  /// Forgets scene `id` and unlinks its segment, so that its memory is freed once the last view
  /// of it goes (checks still running on it finish on their mapping). Another daemon that
  /// mapped the segment keeps its mapping. False when this store does not hold `id`.
  bool Remove(const SceneId& id);

  /// The scene with id `id`, or nullopt.
  std::optional<StoredScene> Find(const SceneId& id) const;
  std::vector<StoredScene> All() const;
  size_t total_bytes() const;
  const SceneStoreOptions& options() const { return options_; }

  /// Segments of `prefix` on this host, validated (for `adcc scenes list`).
  static std::vector<SegmentInfo> ListSegments(const std::string& prefix);
  /// Unlinks segment `id` of `prefix`; false when there was none. Daemons that mapped it keep
  /// their mapping until they exit.
  static bool RemoveSegment(const std::string& prefix, const SceneId& id);
  static std::string SegmentName(const std::string& prefix, const SceneId& id);

 private:
  StoredScene Attach(const SceneId& id, std::string* problem) const;
  void AddLocked(const StoredScene& s);

  SceneStoreOptions options_;
  mutable std::mutex mutex_;
  std::unordered_map<SceneId, StoredScene, SceneIdHash> scenes_;
  size_t total_ = 0;
};

}  // namespace adcc::server
