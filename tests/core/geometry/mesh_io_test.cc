#include "adcc/geometry/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "adcc/base/errors.h"
#include "adcc/scene/file_source.h"
#include "test_util.h"

namespace adcc {
namespace {

using test::DataPath;

// Expects `fn` to throw MeshError whose message contains every one of `parts`.
template <typename Fn>
void ExpectMeshError(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "expected MeshError";
  } catch (const MeshError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(MeshLoad, ObjQuadsAreTriangulated) {
  const TriangleMesh m = LoadMesh(DataPath("meshes/cube.obj"));
  EXPECT_EQ(m.num_triangles(), 12u);
  const auto [lo, hi] = m.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(-0.5, -0.5, -0.5)));
  EXPECT_TRUE(hi.isApprox(Vec3(0.5, 0.5, 0.5)));
}

TEST(MeshLoad, ScaleIsComponentWise) {
  const TriangleMesh m = LoadMesh(DataPath("meshes/cube.obj"), Vec3(2, 3, -4));
  const auto [lo, hi] = m.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(-1, -1.5, -2)));
  EXPECT_TRUE(hi.isApprox(Vec3(1, 1.5, 2)));
}

TEST(MeshLoad, AsciiStl) {
  const TriangleMesh m = LoadMesh(DataPath("meshes/square.stl"), Vec3(1, 1, 1));
  EXPECT_EQ(m.num_triangles(), 2u);
  const auto [lo, hi] = m.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(hi.isApprox(Vec3(2, 1, 0)));
}

TEST(MeshLoad, ColladaKeepsZUpAndAppliesUnit) {
  // The file is in millimetres with <up_axis>Z_UP</up_axis>: the triangle (0,0,0) (1000,0,0)
  // (0,0,2000) must come out in metres with z still up (no -90 degree turn about x).
  const TriangleMesh m = LoadMesh(DataPath("meshes/zup_mm.dae"));
  ASSERT_EQ(m.num_triangles(), 1u);
  const auto [lo, hi] = m.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(0, 0, 0), 1e-6)) << lo.transpose();
  EXPECT_NEAR(hi.x(), 1.0, 1e-6) << hi.transpose();
  EXPECT_NEAR(hi.y(), 0.0, 1e-6) << hi.transpose();
  EXPECT_NEAR(hi.z(), 2.0, 1e-6) << hi.transpose();
}

TEST(MeshLoad, MissingFileThrowsNamingIt) {
  ExpectMeshError([] { LoadMesh(DataPath("meshes/does_not_exist.stl")); }, {"does_not_exist.stl", "not found"});
}

// A memory source (a bundle, an upload) finds "cube.obj/" as "cube.obj"; the name must still
// be refused before assimp, whose OBJ importer aborts the process on an empty model name.
TEST(MeshLoad, APathWithoutAFileNameThrowsNamingIt) {
  MemoryFileSource files;
  ASSERT_TRUE(files.Add("meshes/cube.obj", *DiskFileSource().Read(DataPath("meshes/cube.obj"))));
  EXPECT_EQ(LoadMesh(files, "meshes/cube.obj").triangles.size(), 12u);
  for (const std::string bad : {"meshes/cube.obj/", "meshes/cube.obj/.", "meshes/cube.obj/x/.."})
    ExpectMeshError([&] { LoadMesh(files, bad); }, {bad, "directory"});
}

// Only the formats robot descriptions use reach assimp (an upload's meshes are parsed in the
// daemon); the extension decides, in any case.
TEST(MeshLoad, OnlyRobotMeshFormatsAreRead) {
  MemoryFileSource files;
  const std::string cube = *DiskFileSource().Read(DataPath("meshes/cube.obj"));
  for (const std::string name : {"m/cube.OBJ", "m/cube.3ds", "m/cube.x", "m/cube", "m/cube.obj.txt"})
    ASSERT_TRUE(files.Add(name, cube));
  EXPECT_EQ(LoadMesh(files, "m/cube.OBJ").triangles.size(), 12u);
  for (const std::string bad : {"m/cube.3ds", "m/cube.x", "m/cube", "m/cube.obj.txt"})
    ExpectMeshError([&] { LoadMesh(files, bad); }, {bad, "is not read", ".stl, .obj, .dae, .ply, .gltf, .glb"});
}

TEST(MeshLoad, NoTrianglesThrows) {
  ExpectMeshError([] { LoadMesh(DataPath("meshes/no_triangles.obj")); }, {"no_triangles.obj"});
}

TEST(MeshLoad, ZeroScaleThrows) {
  ExpectMeshError([] { LoadMesh(DataPath("meshes/cube.obj"), Vec3(1, 0, 1)); }, {"cube.obj", "scale"});
}

TEST(MeshExport, ObjRoundTrip) {
  const TriangleMesh cube = LoadMesh(DataPath("meshes/cube.obj"));
  TriangleMesh moved = cube;
  moved.Transform(PoseFromXyzRpy(Vec3(3, 0, 0), Vec3::Zero()));
  const std::string out =
      (std::filesystem::temp_directory_path() / ("adcc_mesh_io_test_" + std::to_string(::getpid()) + ".obj")).string();
  ExportMeshes({{"a", &cube}, {"b", &moved}}, out);
  const TriangleMesh back = LoadMesh(out);
  std::filesystem::remove(out);
  EXPECT_EQ(back.num_triangles(), 24u);
  const auto [lo, hi] = back.Bounds();
  EXPECT_TRUE(lo.isApprox(Vec3(-0.5, -0.5, -0.5)));
  EXPECT_TRUE(hi.isApprox(Vec3(3.5, 0.5, 0.5)));
}

TEST(MeshExport, UnknownExtensionThrows) {
  const TriangleMesh cube = LoadMesh(DataPath("meshes/cube.obj"));
  EXPECT_THROW(ExportMeshes({{"a", &cube}}, "/tmp/adcc_mesh.unknownext"), InputError);
}

}  // namespace
}  // namespace adcc
