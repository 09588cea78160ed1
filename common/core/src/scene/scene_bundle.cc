#include "adcc/scene/scene_bundle.h"

#include <filesystem>
#include <set>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/file_source.h"
#include "adcc/scene/scene_file.h"

namespace adcc {
namespace {

namespace fs = std::filesystem;

const char kBundleSource[] = "<bundle>";
// A file of the bundle holding the client's bundle root (an absolute folder): a scene file or
// URDF that names a file by an absolute path under it finds that file in the bundle.
const char kRootFile[] = ".adcc-bundle-root";

bool IsBuiltin(const std::string& s) { return s.rfind("builtin:", 0) == 0; }

// Whether the absolute, normal folder `dir` is a proper ancestor of `path`.
bool Holds(const std::string& dir, const std::string& path) {
  if (dir == "/") return path.size() > 1 && path[0] == '/';
  return path.size() > dir.size() + 1 && path.compare(0, dir.size(), dir) == 0 && path[dir.size()] == '/';
}

std::string Parent(const std::string& path) { return fs::path(path).parent_path().string(); }

std::string CommonFolder(std::string a, const std::string& b) {
  while (a != b && !Holds(a, b)) a = Parent(a);
  return a;
}

std::string Relative(const std::string& root, const std::string& path) {
  return root == "/" ? path.substr(1) : path.substr(root.size() + 1);
}

// An untrusted path of a bundle: relative, inside the root, named.
void CheckBundlePath(const std::string& path, const std::string& element) {
  auto fail = [&](const std::string& why) { throw SceneFileError(kBundleSource, element, why); };
  if (path.empty()) fail("empty file name");
  if (path.find('\0') != std::string::npos) fail("file name '" + path + "' contains a NUL byte");
  if (path.front() == '/') fail("absolute path '" + path + "' (bundle paths are relative to its root)");
  for (const auto& part : fs::path(path))
    if (part == "..") fail("path '" + path + "' has a '..' component (bundle paths stay inside its root)");
  const std::string normal = NormalizePath(path);
  if (normal.empty() || normal == ".") fail("empty file name '" + path + "'");
}

// The bundle's files, where an absolute path under the client's root names the file at its
// place in the bundle (the same bytes the client read from that path).
class RootedFileSource final : public FileSource {
 public:
  RootedFileSource(const MemoryFileSource& files, std::string root) : files_(files), root_(std::move(root)) {}
  std::optional<std::string> Read(const std::string& path) const override { return files_.Read(Map(path)); }
  bool Exists(const std::string& path) const override { return files_.Exists(Map(path)); }

 private:
  std::string Map(const std::string& path) const {
    if (root_.empty() || path.empty() || path[0] != '/') return path;
    const std::string normal = NormalizePath(path);
    return Holds(root_, normal) ? Relative(root_, normal) : path;
  }
  const MemoryFileSource& files_;
  std::string root_;
};

}  // namespace

SceneBundle BundleScene(const std::string& scene_arg, const std::string& srdf, const LoadOptions& options) {
  DiskFileSource disk(/*record=*/true);
  LoadOptions o = options;
  o.files = &disk;
  const SceneDescription loaded = LoadSceneArgument(scene_arg, srdf, o);
  const auto recorded = disk.Recorded();  // absolute, lexically normal paths

  auto holds_any = [&](const std::string& dir) {
    for (const auto& [path, bytes] : recorded)
      if (Holds(dir, path)) return true;
    return false;
  };
  // Folders whose place relative to the files must survive: every file's folder, and the
  // package and models folders through which files were found. Unused ones are dropped: no
  // file under them was read, so no lookup through them succeeded on the client either.
  std::vector<std::string> anchors;
  for (const auto& [path, bytes] : recorded) anchors.push_back(Parent(path));
  auto used_folders = [&](const std::vector<std::string>& dirs) {
    std::vector<std::string> out;
    for (const std::string& d : dirs) {
      const std::string abs = disk.Absolute(d);
      if (!holds_any(abs)) continue;
      anchors.push_back(abs);
      out.push_back(abs);
    }
    return out;
  };
  const std::vector<std::string> packages = used_folders(o.package_paths);
  const std::vector<std::string> fallbacks = used_folders(o.fallback_package_paths);
  const bool builtin = IsBuiltin(scene_arg);
  const std::vector<std::string> models =
      builtin && !o.models_dir.empty() ? used_folders({o.models_dir}) : std::vector<std::string>{};

  SceneBundle b;
  b.source = loaded.source;
  if (anchors.empty()) {  // a procedural builtin: no files at all
    b.entry = scene_arg;
    return b;
  }
  std::string root = anchors.front();
  for (const std::string& a : anchors) root = CommonFolder(root, a);
  // One level up, so the top folder keeps its name: package://NAME matches folder names.
  if (root != "/") root = Parent(root);

  b.entry = builtin ? scene_arg : Relative(root, disk.Absolute(scene_arg));
  if (!srdf.empty()) b.srdf = Relative(root, disk.Absolute(srdf));
  if (!models.empty()) b.models_dir = Relative(root, models.front());
  for (const std::string& p : packages) b.package_paths.push_back(Relative(root, p));
  for (const std::string& p : fallbacks) b.fallback_package_paths.push_back(Relative(root, p));
  for (const auto& [path, bytes] : recorded) b.files.push_back({Relative(root, path), bytes});
  b.files.push_back({kRootFile, root});
  return b;
}

SceneDescription LoadSceneBundle(const SceneBundle& bundle, const LoadOptions& options) {
  MemoryFileSource files;
  std::set<std::string> seen;
  for (size_t i = 0; i < bundle.files.size(); ++i) {
    const std::string& path = bundle.files[i].path;
    const std::string element = "files[" + std::to_string(i) + "]";
    CheckBundlePath(path, element);
    if (!seen.insert(NormalizePath(path)).second)
      throw SceneFileError(kBundleSource, element, "duplicate path '" + path + "'");
    files.Add(path, bundle.files[i].bytes);
  }
  // The client's root, when the bundle says it: absolute, normal, no NUL (untrusted input).
  std::string root;
  if (const std::optional<std::string> r = files.Read(kRootFile)) {
    if (r->empty() || (*r)[0] != '/' || r->find('\0') != std::string::npos || NormalizePath(*r) != *r)
      throw SceneFileError(kBundleSource, kRootFile, "not an absolute, normal folder: '" + ValidUtf8WithoutNul(*r) + "'");
    root = *r;
  }
  const RootedFileSource rooted(files, root);
  LoadOptions o;
  o.files = &rooted;
  o.logger = options.logger;
  if (!bundle.models_dir.empty()) CheckBundlePath(bundle.models_dir, "models_dir");
  o.models_dir = bundle.models_dir;
  for (size_t i = 0; i < bundle.package_paths.size(); ++i)
    CheckBundlePath(bundle.package_paths[i], "package_paths[" + std::to_string(i) + "]");
  for (size_t i = 0; i < bundle.fallback_package_paths.size(); ++i)
    CheckBundlePath(bundle.fallback_package_paths[i], "fallback_package_paths[" + std::to_string(i) + "]");
  o.package_paths = bundle.package_paths;
  o.fallback_package_paths = bundle.fallback_package_paths;
  if (!IsBuiltin(bundle.entry)) {
    CheckBundlePath(bundle.entry, "entry");
    if (!rooted.Exists(bundle.entry))
      throw SceneFileError(kBundleSource, "entry", "'" + bundle.entry + "' is not among the bundle's files");
  }
  if (!bundle.srdf.empty()) {
    CheckBundlePath(bundle.srdf, "srdf");
    if (!rooted.Exists(bundle.srdf))
      throw SceneFileError(kBundleSource, "srdf", "'" + bundle.srdf + "' is not among the bundle's files");
  }
  SceneDescription scene = LoadSceneArgument(bundle.entry, bundle.srdf, o);
  if (!bundle.source.empty()) scene.source = ValidUtf8WithoutNul(bundle.source);  // a label the wire carries
  return scene;
}

}  // namespace adcc
