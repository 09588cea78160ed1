// Scene bundles: what a server compiles from a bundle is byte for byte what the client would
// compile from its disk; untrusted bundles are rejected naming the offending path; loading a
// bundle never reads the disk.
#include "adcc/scene/scene_bundle.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "adcc/base/errors.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "test_util.h"

namespace adcc {
namespace {

using test::DataPath;
using test::ExpectThrowWith;

bool SameBytes(const CompiledScene& a, const CompiledScene& b) {
  return a.bytes().size() == b.bytes().size() && std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin());
}

// Runs a scope in a fresh empty folder: relative paths then find nothing on the disk.
class ScopedEmptyCwd {
 public:
  ScopedEmptyCwd() : old_(std::filesystem::current_path()) {
    dir_ = std::filesystem::temp_directory_path() / ("adcc_bundle_cwd_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
  }
  ~ScopedEmptyCwd() {
    std::filesystem::current_path(old_);
    std::filesystem::remove_all(dir_);
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path old_, dir_;
};

void ExpectPortable(const SceneBundle& b) {
  for (const BundleFile& f : b.files) {
    EXPECT_FALSE(f.path.empty());
    EXPECT_NE(f.path.front(), '/') << f.path;
    EXPECT_EQ(f.path.find(".."), std::string::npos) << f.path;
  }
}

SceneBundle ExpectRoundTrip(const std::string& scene, const std::string& srdf = "", const LoadOptions& options = {}) {
  SCOPED_TRACE(scene);
  const CompiledScene direct = CompileScene(LoadSceneArgument(scene, srdf, options));
  const SceneBundle bundle = BundleScene(scene, srdf, options);
  ExpectPortable(bundle);
  {
    ScopedEmptyCwd elsewhere;  // as on another host: no shared file system
    const CompiledScene remote = CompileScene(LoadSceneBundle(bundle));
    EXPECT_TRUE(SameBytes(direct, remote)) << "blob of the bundle differs";
  }
  return bundle;
}

std::vector<std::string> Paths(const SceneBundle& b) {
  std::vector<std::string> out;
  for (const BundleFile& f : b.files) out.push_back(f.path);
  return out;
}

TEST(SceneBundle, SceneFileRoundTrip) {
  const SceneBundle b = ExpectRoundTrip(DataPath("scenes/two_arms.yaml"));
  // The layout keeps the top folder's name and the relative paths between files.
  EXPECT_EQ(b.entry, "data/scenes/two_arms.yaml");
  const std::vector<std::string> paths = Paths(b);
  for (const char* p : {"data/scenes/two_arms.yaml", "data/urdf/arm3r.urdf", "data/urdf/arm3r.srdf",
                        "data/urdf/prismatic_mimic.urdf", "data/urdf/package_ref.urdf", "data/meshes/cube.obj"})
    EXPECT_NE(std::find(paths.begin(), paths.end(), p), paths.end()) << p;
  EXPECT_EQ(std::count(paths.begin(), paths.end(), "data/urdf/arm3r.urdf"), 1);  // read twice, shipped once
  EXPECT_EQ(LoadSceneBundle(b).source, LoadSceneArgument(DataPath("scenes/two_arms.yaml")).source);
}

TEST(SceneBundle, JsonSceneRoundTrip) { ExpectRoundTrip(DataPath("scenes/one_arm.json")); }

// A scene file that names its URDF and SRDF by absolute paths (docs/scene-format.md allows it)
// loads from its bundle on another host as it does on the client.
TEST(SceneBundle, AbsolutePathsInASceneFileRoundTrip) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("adcc_abs_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "abs.yaml").string();
  std::ofstream(scene) << "robots:\n  - urdf: " << std::filesystem::absolute(DataPath("urdf/arm3r.urdf")).string()
                       << "\n    srdf: file://" << std::filesystem::absolute(DataPath("urdf/arm3r.srdf")).string()
                       << "\nobstacles:\n  - name: post\n    box: [0.1, 0.1, 1]\n    pose: {xyz: [0.7, 0.7, 0]}\n";
  ExpectRoundTrip(scene);
  std::filesystem::remove_all(dir);
}

TEST(SceneBundle, RejectsARootThatIsNotAnAbsoluteFolder) {
  SceneBundle b = BundleScene(DataPath("scenes/two_arms.yaml"));
  for (BundleFile& f : b.files)
    if (f.path == ".adcc-bundle-root") f.bytes = "relative/root";
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {".adcc-bundle-root", "not an absolute, normal folder"});
}

TEST(SceneBundle, UrdfWithPackageMeshesRoundTrip) {
  ExpectRoundTrip(DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf"));
  // The same through an explicit package path, which the bundle carries relative to its root.
  LoadOptions o;
  o.package_paths = {DataPath("pkgs"), "/nonexistent/unused"};
  const SceneBundle b = ExpectRoundTrip(DataPath("urdf/package_ref.urdf"), "", o);
  ASSERT_EQ(b.package_paths.size(), 1u);  // the unused folder is dropped
  EXPECT_EQ(b.package_paths[0], "data/pkgs");
}

TEST(SceneBundle, UrdfWithSrdfRoundTrip) {
  const SceneBundle b = ExpectRoundTrip(DataPath("urdf/arm3r.urdf"), DataPath("urdf/arm3r.srdf"));
  EXPECT_EQ(b.entry, "urdf/arm3r.urdf");
  EXPECT_EQ(b.srdf, "urdf/arm3r.srdf");
  EXPECT_EQ(b.files.size(), 3u);  // the URDF, the SRDF and the bundle root
}

TEST(SceneBundle, ProceduralBuiltinNeedsNoFiles) {
  const SceneBundle b = ExpectRoundTrip("builtin:demo");
  EXPECT_EQ(b.entry, "builtin:demo");
  EXPECT_TRUE(b.files.empty());
  EXPECT_EQ(b.models_dir, "");
}

TEST(SceneBundle, BuiltinCarriesTheSharedModelItLoaded) {
  ADCC_REQUIRE_SHARED_MODEL(irb, "abb_irb2400");
  LoadOptions o;
  o.models_dir = std::filesystem::path(irb).parent_path().string();
  const SceneBundle b = ExpectRoundTrip("builtin:fig11a", "", o);
  EXPECT_EQ(b.models_dir, "models");
  const std::vector<std::string> paths = Paths(b);
  EXPECT_NE(std::find(paths.begin(), paths.end(), "models/abb_irb2400/robot.urdf"), paths.end());
  EXPECT_NE(std::find(paths.begin(), paths.end(), "models/abb_irb2400/robot.srdf"), paths.end());
  EXPECT_GT(paths.size(), 3u);  // and its meshes
  // The server compiles the URDF arm, not the procedural one it would build without the files.
  EXPECT_FALSE(SameBytes(CompileScene(LoadSceneBundle(b)), CompileScene(MakeBuiltinScene("fig11a"))));
  // A client without the model sends none, and the server builds the procedural arm as it would.
  o.models_dir = "/nonexistent";
  EXPECT_TRUE(ExpectRoundTrip("builtin:fig11a", "", o).files.empty());
}

// ---- untrusted bundles ----

// Three files: the URDF, the SRDF and the bundle root (.adcc-bundle-root); a file added is files[3].
SceneBundle Arm3r() { return BundleScene(DataPath("urdf/arm3r.urdf"), DataPath("urdf/arm3r.srdf")); }

TEST(SceneBundle, RejectsAbsolutePaths) {
  SceneBundle b = Arm3r();
  b.files.push_back({"/etc/passwd", "x"});
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"files[3]", "absolute path '/etc/passwd'"});
  b = Arm3r();
  b.entry = DataPath("urdf/arm3r.urdf");  // absolute on the client
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"entry", "absolute path", "arm3r.urdf"});
}

TEST(SceneBundle, RejectsDotDotComponents) {
  for (const std::string bad : {"../secret.urdf", "urdf/../../x", "a/.."}) {
    SceneBundle b = Arm3r();
    b.files.push_back({bad, "x"});
    ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"files[3]", "'" + bad + "'", "'..'"});
  }
  SceneBundle b = Arm3r();
  b.package_paths = {"../pkgs"};
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"package_paths[0]", "'../pkgs'"});
  b = Arm3r();
  b.models_dir = "/work/shared/models";
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"models_dir", "absolute path"});
}

TEST(SceneBundle, RejectsEmptyNames) {
  for (const std::string bad : {"", ".", "./"}) {
    SceneBundle b = Arm3r();
    b.files.insert(b.files.begin(), {bad, "x"});
    ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"files[0]", "empty file name"});
  }
}

TEST(SceneBundle, RejectsDuplicatePaths) {
  SceneBundle b = Arm3r();
  b.files.push_back({"urdf/./arm3r.urdf", "<robot name='other'/>"});  // the same file, spelled differently
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"files[3]", "duplicate path 'urdf/./arm3r.urdf'"});
}

TEST(SceneBundle, RejectsAnEntryThatIsNotInTheBundle) {
  SceneBundle b = Arm3r();
  b.entry = "urdf/other.urdf";
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"entry", "'urdf/other.urdf'", "not among"});
  b = Arm3r();
  b.srdf = "urdf/other.srdf";
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"srdf", "'urdf/other.srdf'"});
}

TEST(SceneBundle, MissingMeshNamesTheMesh) {
  SceneBundle b = BundleScene(DataPath("scenes/two_arms.yaml"));
  std::erase_if(b.files, [](const BundleFile& f) { return f.path == "data/meshes/cube.obj"; });
  // As from the disk: a scene file's missing mesh is a SceneFileError of its field.
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"obstacles[3].mesh.file", "'../meshes/cube.obj'",
                                                                "data/meshes/cube.obj", "not found"});
  b = BundleScene(DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf"));
  std::erase_if(b.files, [](const BundleFile& f) { return f.path.find("square.stl") != std::string::npos; });
  ExpectThrowWith<MeshError>([&] { LoadSceneBundle(b); }, {"package://adcc_test_pkg/meshes/square.stl", "not found"});
}

TEST(SceneBundle, LoadingNeverReadsTheDisk) {
  SceneBundle b = BundleScene(DataPath("scenes/two_arms.yaml"));
  std::erase_if(b.files, [](const BundleFile& f) { return f.path == "data/urdf/prismatic_mimic.urdf"; });
  ScopedEmptyCwd cwd;
  // The missing file exists on this disk, at the very relative path and at its absolute one.
  std::filesystem::create_directories(cwd.dir() / "data/urdf");
  std::filesystem::copy_file(DataPath("urdf/prismatic_mimic.urdf"), cwd.dir() / "data/urdf/prismatic_mimic.urdf");
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(b); }, {"prismatic_mimic.urdf", "not found"});
  // A scene file naming an absolute path is not portable: the server does not follow it.
  SceneBundle abs;
  abs.entry = "s.yaml";
  abs.files = {{"s.yaml", "obstacles:\n  - {name: crate, mesh: {file: " + DataPath("meshes/cube.obj") + "}}\n"}};
  ExpectThrowWith<SceneFileError>([&] { LoadSceneBundle(abs); }, {DataPath("meshes/cube.obj"), "not found"});
}

// Loads on several threads at once: urdfdom's console_bridge capture is serialised, each load
// gets its own error text and warnings, and nothing reaches stderr.
TEST(SceneBundle, ConcurrentLoadsKeepTheirOwnMessages) {
  const SceneBundle good = BundleScene(DataPath("scenes/two_arms.yaml"));
  SceneBundle bad;
  bad.entry = "bad.urdf";
  bad.files = {{"bad.urdf",
                "<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>"
                "<child link='nope'/><limit lower='0' upper='1'/></joint></robot>"}};
  const CompiledScene expected = CompileScene(LoadSceneBundle(good));
  test::RecordingLogger logger;
  LoadOptions o;
  o.logger = &logger;
  std::atomic<int> mismatches{0}, wrong_errors{0};
  testing::internal::CaptureStderr();
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 6; ++i) {
        if ((t + i) % 2 == 0) {
          if (!SameBytes(CompileScene(LoadSceneBundle(good, o)), expected)) ++mismatches;
        } else {
          try {
            LoadSceneBundle(bad, o);
            ++wrong_errors;
          } catch (const RobotModelError& e) {
            if (std::string(e.what()).find("urdfdom rejected the robot") == std::string::npos) ++wrong_errors;
          }
        }
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_EQ(wrong_errors.load(), 0);
  // two_arms.yaml's SRDF names a link arm3r lacks: one warning per load of the good bundle.
  EXPECT_EQ(logger.lines().size(), 12u);
}

}  // namespace
}  // namespace adcc
