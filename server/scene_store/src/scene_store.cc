#include "adcc/server/scene_store.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "adcc/base/errors.h"

namespace adcc::server {
namespace {

constexpr char kMagic[8] = {'A', 'D', 'C', 'C', 'S', 'H', 'M', '1'};
constexpr uint32_t kLayoutVersion = 1;
constexpr size_t kHeaderBytes = 64;  // the blob starts 64-byte aligned

struct SegmentHeader {
  char magic[8];
  uint32_t version;
  uint32_t ready;  ///< written last (release); 0 while the blob is being copied in
  uint64_t blob_bytes;
  uint8_t id[32];
  uint8_t reserved[8];
};
static_assert(sizeof(SegmentHeader) == kHeaderBytes);

std::string ErrnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

/// A read-only mapping, unmapped when the last scene view of it goes.
struct Mapping {
  void* base = MAP_FAILED;
  size_t size = 0;
  ~Mapping() {
    if (base != MAP_FAILED) munmap(base, size);
  }
};

/// Names of /dev/shm entries of `prefix`, with the id their name gives (if it parses).
std::vector<std::pair<std::string, std::optional<SceneId>>> ScanSegments(const std::string& prefix) {
  std::vector<std::pair<std::string, std::optional<SceneId>>> out;
  DIR* dir = opendir("/dev/shm");
  if (dir == nullptr) return out;
  const std::string lead = prefix + ".";
  while (dirent* e = readdir(dir)) {
    const std::string n = e->d_name;
    if (n.rfind(lead, 0) == 0) out.emplace_back(n, SceneId::FromHex(n.substr(lead.size())));
  }
  closedir(dir);
  return out;
}

uint32_t LoadReady(const SegmentHeader* h) {
  return std::atomic_ref<const uint32_t>(h->ready).load(std::memory_order_acquire);
}

}  // namespace

std::string SceneStore::SegmentName(const std::string& prefix, const SceneId& id) {
  return "/" + prefix + "." + id.hex();
}

SceneStore::SceneStore(SceneStoreOptions options) : options_(std::move(options)) {
  if (options_.prefix.empty() || options_.prefix.size() > 64 ||
      options_.prefix.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
          std::string::npos)
    throw InputError("shm prefix", "", "'" + options_.prefix + "' must be 1-64 characters of [A-Za-z0-9_-]");
}

StoredScene SceneStore::Attach(const SceneId& id, std::string* problem) const {
  const std::string name = SegmentName(options_.prefix, id);
  auto fail = [&](const std::string& why) {
    *problem = why;
    return StoredScene{};
  };
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) return fail(ErrnoText("shm_open"));
  struct stat st;
  if (fstat(fd, &st) != 0) {
    close(fd);
    return fail(ErrnoText("fstat"));
  }
  // Owned by us and private: a segment someone else could write is never trusted.
  if (st.st_uid != geteuid()) {
    close(fd);
    return fail("owned by uid " + std::to_string(st.st_uid) + ", not by this daemon's uid " +
                std::to_string(geteuid()));
  }
  if ((st.st_mode & 077) != 0) {
    close(fd);
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
    return fail(std::string("mode ") + mode + " is not owner-only (0600)");
  }
  if (static_cast<size_t>(st.st_size) < kHeaderBytes) {
    close(fd);
    return fail("shorter than its header (" + std::to_string(st.st_size) + " bytes)");
  }
  auto map = std::make_shared<Mapping>();
  map->size = static_cast<size_t>(st.st_size);
  map->base = mmap(nullptr, map->size, PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (map->base == MAP_FAILED) return fail(ErrnoText("mmap"));
  const auto* h = static_cast<const SegmentHeader*>(map->base);
  if (std::memcmp(h->magic, kMagic, sizeof kMagic) != 0) return fail("not an adcc scene segment (bad magic)");
  if (h->version != kLayoutVersion)
    return fail("segment layout " + std::to_string(h->version) + ", expected " + std::to_string(kLayoutVersion));
  if (LoadReady(h) != 1) return fail("incomplete (its writer has not finished, or died)");
  if (h->blob_bytes != map->size - kHeaderBytes)
    return fail("header says " + std::to_string(h->blob_bytes) + " blob bytes, segment holds " +
                std::to_string(map->size - kHeaderBytes));
  if (std::memcmp(h->id, id.bytes.data(), 32) != 0) return fail("header names another scene id than the segment");
  try {
    const auto* blob = static_cast<const std::byte*>(map->base) + kHeaderBytes;
    // View validates magic, version, size, checksum and every index, and hashes the blob.
    auto scene = std::make_shared<const CompiledScene>(
        CompiledScene::View({blob, static_cast<size_t>(h->blob_bytes)}, std::shared_ptr<const void>(map, map.get())));
    if (!(scene->id() == id)) return fail("the blob's id is " + scene->id().hex() + ", not the segment's name");
    return StoredScene{std::move(scene), true, name};
  } catch (const std::exception& e) {
    return fail(std::string("invalid blob: ") + e.what());
  }
}

void SceneStore::AddLocked(const StoredScene& s) {
  if (scenes_.count(s.scene->id()) != 0) return;
  scenes_.emplace(s.scene->id(), s);
  total_ += s.scene->bytes().size();
}

std::vector<std::string> SceneStore::AttachExisting() {
  std::vector<std::string> rejected;
  // Temporary segments of writers that died mid-copy (<prefix>-tmp.<pid>.<n>.<id>).
  if (DIR* dir = opendir("/dev/shm")) {
    const std::string lead = options_.prefix + "-tmp.";
    while (dirent* e = readdir(dir)) {
      const std::string n = e->d_name;
      if (n.rfind(lead, 0) != 0) continue;
      const long pid = std::strtol(n.c_str() + lead.size(), nullptr, 10);
      if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) shm_unlink(("/" + n).c_str());
    }
    closedir(dir);
  }
  for (const auto& [name, id] : ScanSegments(options_.prefix)) {
    if (!id) {
      rejected.push_back(name + ": name is not <prefix>.<64 hex digits>");
      continue;
    }
    std::string problem;
    StoredScene s = Attach(*id, &problem);
    if (s.scene == nullptr) {
      rejected.push_back(name + ": " + problem);
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.scene->bytes().size() > options_.max_scene_bytes ||
        total_ + s.scene->bytes().size() > options_.max_total_bytes) {
      rejected.push_back(name + ": over this daemon's scene byte limits");
      continue;
    }
    AddLocked(s);
  }
  return rejected;
}

// A segment is written under a private temporary name and then linked to its final name in
// one step (link(2) fails if the name exists), so the final name only ever refers to a
// complete segment: two daemons publishing the same scene at once cannot see each other's
// half-written copy, and the loser simply attaches the winner's.
StoredScene SceneStore::Publish(const CompiledScene& compiled) {
  const SceneId& id = compiled.id();
  const size_t blob = compiled.bytes().size();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = scenes_.find(id);
    if (it != scenes_.end()) return it->second;
    if (blob > options_.max_scene_bytes)
      throw SceneTooLarge("compiled scene is " + std::to_string(blob) + " bytes, the limit per scene is " +
                          std::to_string(options_.max_scene_bytes));
    if (total_ + blob > options_.max_total_bytes)
      throw SceneTooLarge("compiled scene of " + std::to_string(blob) + " bytes would exceed the store's limit of " +
                          std::to_string(options_.max_total_bytes) + " bytes (" + std::to_string(total_) + " held)");
  }
  const std::string name = SegmentName(options_.prefix, id);
  static std::atomic<uint64_t> counter{0};
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::string problem;
    StoredScene s = Attach(id, &problem);
    if (s.scene != nullptr) {  // another daemon (or our previous life) published it
      std::lock_guard<std::mutex> lock(mutex_);
      AddLocked(s);
      return scenes_.at(id);
    }
    if (problem.rfind("shm_open", 0) != 0) {
      // A complete segment under the final name that does not validate: corrupt or foreign,
      // never trusted, replaced by ours (unlink fails for another user's, and we stop there).
      if (shm_unlink(name.c_str()) != 0 && errno != ENOENT)
        throw std::runtime_error("segment " + name + " is invalid (" + problem +
                                 ") and cannot be removed: " + std::strerror(errno));
    }
    const std::string temp = "/" + options_.prefix + "-tmp." + std::to_string(getpid()) + "." +
                             std::to_string(counter++) + "." + id.hex().substr(0, 16);
    const int fd = shm_open(temp.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    if (fd < 0) throw std::runtime_error(ErrnoText(("shm_open " + temp).c_str()));
    fchmod(fd, 0600);  // whatever the umask
    const size_t size = kHeaderBytes + blob;
    // tmpfs takes ftruncate without reserving pages: writing the mapping of a segment /dev/shm
    // has no room for would be SIGBUS. posix_fallocate reserves them first, or says ENOSPC.
    const int reserved = posix_fallocate(fd, 0, static_cast<off_t>(size));
    if (reserved != 0) {
      close(fd);
      shm_unlink(temp.c_str());
      const std::string why = "cannot reserve " + std::to_string(size) +
                              " bytes of shared memory for the scene: " + std::strerror(reserved);
      if (reserved == ENOSPC)
        throw SceneTooLarge(why +
                            " (/dev/shm is full: remove unused scenes, lower --max-scenes-mb, or give the "
                            "host or container more shared memory, e.g. docker run --shm-size)");
      throw std::runtime_error(why);
    }
    void* base = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    // The workers' view: the same pages, read-only, mapped before the name can change hands.
    auto view = std::make_shared<Mapping>();
    view->size = size;
    if (base != MAP_FAILED) view->base = mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    close(fd);
    if (base == MAP_FAILED || view->base == MAP_FAILED) {
      const std::string err = ErrnoText("mmap");
      if (base != MAP_FAILED) munmap(base, size);
      shm_unlink(temp.c_str());
      throw std::runtime_error(err);
    }
    auto* h = static_cast<SegmentHeader*>(base);
    std::memcpy(h->magic, kMagic, sizeof kMagic);
    h->version = kLayoutVersion;
    h->blob_bytes = blob;
    std::memcpy(h->id, id.bytes.data(), 32);
    std::memcpy(static_cast<std::byte*>(base) + kHeaderBytes, compiled.bytes().data(), blob);
    std::atomic_ref<uint32_t>(h->ready).store(1, std::memory_order_release);
    munmap(base, size);
    const int linked = link(("/dev/shm" + temp).c_str(), ("/dev/shm" + name).c_str());
    const int link_errno = errno;
    shm_unlink(temp.c_str());
    if (linked != 0 && link_errno != EEXIST)
      throw std::runtime_error("cannot publish segment " + name + ": link: " + std::strerror(link_errno));
    if (linked != 0) continue;  // someone published it first: attach theirs
    // Not validated and hashed again: these are the bytes of `compiled`, copied by
    // this process into a segment only this uid can open. (A process of this uid could change
    // them later as well as now; validating at attach guards against what an earlier life or
    // a crash left behind, and that is not this segment.)
    const auto* copy = static_cast<const std::byte*>(view->base) + kHeaderBytes;
    s.scene = std::make_shared<const CompiledScene>(
        CompiledScene::ViewOfCopy({copy, blob}, std::shared_ptr<const void>(view, view.get()), compiled));
    s.segment = name;
    s.attached = false;
    std::lock_guard<std::mutex> lock(mutex_);
    AddLocked(s);
    return scenes_.at(id);
  }
  throw std::runtime_error("cannot publish segment " + name + ": it keeps changing under us");
}

bool SceneStore::Remove(const SceneId& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = scenes_.find(id);
  if (it == scenes_.end()) return false;
  total_ -= it->second.scene->bytes().size();
  scenes_.erase(it);
  shm_unlink(SegmentName(options_.prefix, id).c_str());  // ENOENT: someone removed it already
  return true;
}

std::optional<StoredScene> SceneStore::Find(const SceneId& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = scenes_.find(id);
  if (it == scenes_.end()) return std::nullopt;
  return it->second;
}

std::vector<StoredScene> SceneStore::All() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StoredScene> v;
  for (const auto& [id, s] : scenes_) v.push_back(s);
  return v;
}

size_t SceneStore::total_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

std::vector<SegmentInfo> SceneStore::ListSegments(const std::string& prefix) {
  std::vector<SegmentInfo> out;
  SceneStore probe(SceneStoreOptions{prefix});
  for (const auto& [name, id] : ScanSegments(prefix)) {
    SegmentInfo info;
    info.name = name;
    struct stat st;
    if (stat(("/dev/shm/" + name).c_str(), &st) == 0) info.bytes = static_cast<size_t>(st.st_size);
    if (!id) {
      info.problem = "name is not <prefix>.<64 hex digits>";
    } else {
      info.id = *id;
      StoredScene s = probe.Attach(*id, &info.problem);
      info.valid = s.scene != nullptr;
      if (info.valid) info.scene_name = std::string(s.scene->name());
    }
    out.push_back(std::move(info));
  }
  return out;
}

bool SceneStore::RemoveSegment(const std::string& prefix, const SceneId& id) {
  return shm_unlink(SegmentName(prefix, id).c_str()) == 0;
}

}  // namespace adcc::server
