// FileSource: memory sources stay inside their root, the disk source records what it served,
// and the loaders (assimp included, multi-file formats too) read through either.
#include "adcc/scene/file_source.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "adcc/base/errors.h"
#include "adcc/geometry/mesh_io.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/scene_file.h"
#include "adcc/scene/urdf_loader.h"
#include "test_util.h"

namespace adcc {
namespace {

using test::DataPath;
using test::ExpectThrowWith;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(FileSource, NormalizePath) {
  EXPECT_EQ(NormalizePath("a/./b/../c"), "a/c");
  EXPECT_EQ(NormalizePath("a//b/"), "a/b");
  EXPECT_EQ(NormalizePath("/x/../y"), "/y");
  EXPECT_EQ(NormalizePath(""), "");
}

TEST(FileSource, MemorySourceStaysInsideItsRoot) {
  MemoryFileSource files;
  EXPECT_TRUE(files.Add("dir/a.txt", "A"));
  EXPECT_FALSE(files.Add("/etc/passwd", "x"));
  EXPECT_FALSE(files.Add("../up.txt", "x"));
  EXPECT_FALSE(files.Add("", "x"));
  EXPECT_FALSE(files.Add(".", "x"));
  EXPECT_EQ(files.size(), 1u);
  EXPECT_TRUE(files.Exists("dir/a.txt"));
  EXPECT_TRUE(files.Exists("./dir/x/../a.txt"));
  EXPECT_EQ(files.Read("dir//a.txt"), std::optional<std::string>("A"));
  EXPECT_FALSE(files.Exists("/dir/a.txt"));
  EXPECT_FALSE(files.Exists("dir"));
  EXPECT_FALSE(files.Exists("../dir/a.txt"));
  EXPECT_EQ(files.Read("missing"), std::nullopt);
  EXPECT_EQ(files.Absolute("./dir/x/.."), "dir");
}

TEST(FileSource, DiskSourceRecordsWhatItServed) {
  DiskFileSource plain;
  EXPECT_TRUE(plain.Exists(DataPath("meshes/cube.obj")));
  EXPECT_FALSE(plain.Exists(DataPath("meshes")));  // folders are not files
  EXPECT_TRUE(plain.Read(DataPath("meshes/cube.obj")).has_value());
  EXPECT_TRUE(plain.Recorded().empty());

  DiskFileSource rec(/*record=*/true);
  const std::string obj = DataPath("meshes/../meshes/cube.obj");
  ASSERT_TRUE(rec.Read(obj).has_value());
  ASSERT_TRUE(rec.Read(obj).has_value());  // once in the record
  EXPECT_FALSE(rec.Read(DataPath("meshes/nope.obj")).has_value());
  const auto recorded = rec.Recorded();
  ASSERT_EQ(recorded.size(), 1u);
  EXPECT_EQ(recorded[0].first, NormalizePath(std::filesystem::absolute(DataPath("meshes/cube.obj")).string()));
  EXPECT_EQ(recorded[0].second, ReadAll(DataPath("meshes/cube.obj")));
}

TEST(FileSource, MeshesLoadFromMemory) {
  MemoryFileSource files;
  files.Add("m/cube.obj", ReadAll(DataPath("meshes/cube.obj")));
  files.Add("m/zup_mm.dae", ReadAll(DataPath("meshes/zup_mm.dae")));
  const TriangleMesh from_memory = LoadMesh(files, "m/cube.obj", Vec3(2, 3, 4));
  const TriangleMesh from_disk = LoadMesh(DataPath("meshes/cube.obj"), Vec3(2, 3, 4));
  EXPECT_EQ(from_memory.vertices, from_disk.vertices);
  EXPECT_EQ(from_memory.triangles, from_disk.triangles);
  EXPECT_EQ(LoadMesh(files, "m/zup_mm.dae").vertices, LoadMesh(DataPath("meshes/zup_mm.dae")).vertices);
  ExpectThrowWith<MeshError>([&] { LoadMesh(files, "m/nope.stl"); }, {"m/nope.stl", "not found"});
}

// glTF keeps its vertices in a separate .bin: assimp must find it through the FileSource.
TEST(FileSource, MultiFileMeshLoadsFromMemory) {
  const auto dir = std::filesystem::temp_directory_path() / ("adcc_fs_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const TriangleMesh box = MakeBox(Vec3(1, 2, 3));
  ExportMeshes({{"box", &box}}, (dir / "box.gltf").string());
  MemoryFileSource files;
  size_t added = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    files.Add("g/" + e.path().filename().string(), ReadAll(e.path().string()));
    ++added;
  }
  ASSERT_GE(added, 2u) << "expected box.gltf and its buffer";
  const TriangleMesh back = LoadMesh(files, "g/box.gltf");
  EXPECT_EQ(back.triangles.size(), box.triangles.size());
  // Without its buffer the glTF cannot load: the .bin really is read through the source.
  MemoryFileSource only_gltf;
  only_gltf.Add("g/box.gltf", ReadAll((dir / "box.gltf").string()));
  EXPECT_THROW(LoadMesh(only_gltf, "g/box.gltf"), MeshError);
  std::filesystem::remove_all(dir);
}

TEST(FileSource, UrdfAndSrdfLoadFromMemory) {
  MemoryFileSource files;
  files.Add("pkgs/adcc_test_pkg/urdf/multi_collision.urdf",
            ReadAll(DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf")));
  files.Add("pkgs/adcc_test_pkg/meshes/cube.obj", ReadAll(DataPath("pkgs/adcc_test_pkg/meshes/cube.obj")));
  files.Add("pkgs/adcc_test_pkg/meshes/square.stl", ReadAll(DataPath("pkgs/adcc_test_pkg/meshes/square.stl")));
  LoadOptions o;
  o.files = &files;
  // package://adcc_test_pkg resolves among the URDF's ancestors inside the memory tree.
  const RobotDescription mem = LoadUrdfFile("pkgs/adcc_test_pkg/urdf/multi_collision.urdf", o);
  const RobotDescription disk = LoadUrdfFile(DataPath("pkgs/adcc_test_pkg/urdf/multi_collision.urdf"));
  ASSERT_EQ(mem.links.size(), disk.links.size());
  for (size_t i = 0; i < mem.links.size(); ++i)
    EXPECT_EQ(mem.links[i].collision.vertices, disk.links[i].collision.vertices);

  files.Add("u/arm3r.urdf", ReadAll(DataPath("urdf/arm3r.urdf")));
  files.Add("u/arm3r.srdf", ReadAll(DataPath("urdf/arm3r.srdf")));
  const SceneDescription s = LoadSceneArgument("u/arm3r.urdf", "u/arm3r.srdf", o);
  EXPECT_EQ(s.robots.at(0).robot.disabled_pairs.size(), 2u);
  ExpectThrowWith<RobotModelError>([&] { LoadUrdfFile(DataPath("urdf/arm3r.urdf"), o); }, {"not found"});
}

}  // namespace
}  // namespace adcc
