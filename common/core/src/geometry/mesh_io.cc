#include "adcc/geometry/mesh_io.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <new>
#include <string_view>

#include "adcc/base/errors.h"
#include "adcc/scene/file_source.h"
#include "geometry/detail/assimp_io.h"

namespace adcc {
namespace {

void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& X_parent, TriangleMesh& out) {
  const aiMatrix4x4 X = X_parent * node->mTransformation;  // row-major, column vectors
  for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[mi]];
    const auto base = static_cast<uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(scene, node->mChildren[c], X, out);
}

// ".STL" -> ".stl": file extensions are matched in any case.
std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

constexpr std::string_view kMeshFormats[] = {".stl", ".obj", ".dae", ".ply", ".gltf", ".glb"};

std::string MeshFormatList() {
  std::string list;
  for (std::string_view f : kMeshFormats) list += (list.empty() ? "" : ", ") + std::string(f);
  return list;
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, const Vec3& scale) { return LoadMesh(DiskFileSource(), path, scale); }

TriangleMesh LoadMesh(const FileSource& files, const std::string& path, const Vec3& scale) {
  // A path with no file name ("meshes/arm.obj/", "meshes/.."): a memory source normalises it
  // to a file, but assimp takes the model name from after the last '/' and its OBJ importer
  // aborts on an empty one (Debian's build keeps ai_assert; found by fuzz_urdf).
  const std::string name = std::filesystem::path(path).filename().string();
  if (name.empty() || name == "." || name == "..") throw MeshError(path, "", "names a directory, not a mesh file");
  // Only the formats robot descriptions use reach assimp, chosen by extension: an upload's
  // meshes are parsed inside adccd, and each of assimp's ~50 importers is code a hostile file
  // can reach (Debian's build aborts on its internal asserts). Naming a supported format
  // also keeps assimp from sniffing the bytes for any other.
  const std::string ext = LowerExtension(name);
  if (std::find(std::begin(kMeshFormats), std::end(kMeshFormats), ext) == std::end(kMeshFormats))
    throw MeshError(path, "", "mesh format '" + ext + "' is not read (supported: " + MeshFormatList() + ")");
  if (!files.Exists(path)) throw MeshError(path, "", "mesh file not found");
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    throw MeshError(path, "scale", "mesh scale must be finite and non-zero");
  Assimp::Importer importer;
  // Every file assimp opens (the mesh and its companions) comes from `files`; the importer
  // owns the IOSystem.
  importer.SetIOHandler(new internal::FileSourceIOSystem(files));
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // ROS tools ignore Collada's up axis; the <unit> scale stays in the root transform.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    // assimp turns every exception of an import into its error string, std::bad_alloc too; an
    // allocation that failed (the compile worker's memory limit) is not the mesh's fault.
    if (std::string_view(importer.GetErrorString()) == std::bad_alloc().what()) throw std::bad_alloc();
    throw MeshError(path, "", std::string("assimp cannot read the mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  Collect(scene, scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.triangles.empty()) throw MeshError(path, "", "mesh has no triangles");
  for (Vec3& p : mesh.vertices) {
    p = p.cwiseProduct(scale);
    if (!p.allFinite()) throw MeshError(path, "", "mesh has a non-finite vertex");
  }
  return mesh;
}

void ExportMeshes(const std::vector<ExportPart>& parts, const std::string& path) {
  std::string ext = LowerExtension(path);
  if (!ext.empty()) ext = ext.substr(1);
  const std::string format = ext == "gltf" ? "gltf2" : ext == "glb" ? "glb2" : ext == "stl" ? "stlb" : ext;
  Assimp::Exporter exporter;
  bool known = false;
  for (size_t i = 0; i < exporter.GetExportFormatCount(); ++i)
    if (format == exporter.GetExportFormatDescription(i)->id) known = true;
  if (!known) throw InputError(path, "", "unknown export format '" + ext + "' (try .obj, .stl, .ply, .gltf, .glb)");

  // aiScene's destructor frees everything below it, so build it with new[] throughout.
  aiScene scene;
  scene.mRootNode = new aiNode("scene");
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMeshes = static_cast<unsigned>(parts.size());
  scene.mMeshes = new aiMesh*[parts.size()];
  scene.mRootNode->mNumChildren = static_cast<unsigned>(parts.size());
  scene.mRootNode->mChildren = new aiNode*[parts.size()];
  for (size_t i = 0; i < parts.size(); ++i) {
    const TriangleMesh& m = *parts[i].mesh;
    auto* mesh = new aiMesh();
    mesh->mName = parts[i].name;
    mesh->mMaterialIndex = 0;
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(m.vertices.size());
    mesh->mVertices = new aiVector3D[m.vertices.size()];
    for (size_t v = 0; v < m.vertices.size(); ++v)
      mesh->mVertices[v] = aiVector3D(static_cast<ai_real>(m.vertices[v].x()), static_cast<ai_real>(m.vertices[v].y()),
                                      static_cast<ai_real>(m.vertices[v].z()));
    mesh->mNumFaces = static_cast<unsigned>(m.triangles.size());
    mesh->mFaces = new aiFace[m.triangles.size()];
    for (size_t f = 0; f < m.triangles.size(); ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3]{m.triangles[f][0], m.triangles[f][1], m.triangles[f][2]};
    }
    scene.mMeshes[i] = mesh;
    auto* node = new aiNode(parts[i].name);
    node->mParent = scene.mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    scene.mRootNode->mChildren[i] = node;
  }
  if (exporter.Export(&scene, format, path) != AI_SUCCESS)
    throw InputError(path, "", std::string("export failed: ") + exporter.GetErrorString());
}

}  // namespace adcc
