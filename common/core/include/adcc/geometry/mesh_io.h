// Mesh files in and out, through assimp.
#pragma once

#include <string>
#include <vector>

#include "adcc/geometry/triangle_mesh.h"

namespace adcc {

class FileSource;  // adcc/scene/file_source.h

/// Loads every triangle of `path` (STL, DAE, OBJ, ... whatever assimp reads), node transforms
/// accumulated, Collada units honoured and its up axis ignored (as ROS tools do), then each
/// vertex scaled component-wise by `scale`. Throws MeshError naming the file when it is
/// missing, unreadable, or has no triangles.
TriangleMesh LoadMesh(const std::string& path, const Vec3& scale = Vec3::Ones());
/// Same, reading `path` and every file assimp opens beside it (MTL, glTF buffers) from `files`.
TriangleMesh LoadMesh(const FileSource& files, const std::string& path, const Vec3& scale = Vec3::Ones());

/// One named part of an exported scene.
struct ExportPart {
  std::string name;
  const TriangleMesh* mesh;  ///< vertices already in the world frame
};

/// Writes the parts as one file; the format follows the extension (obj, stl, ply, gltf, glb).
/// Throws InputError on an unknown extension or a write failure.
void ExportMeshes(const std::vector<ExportPart>& parts, const std::string& path);

}  // namespace adcc
