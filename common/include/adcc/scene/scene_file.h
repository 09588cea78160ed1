// Scene files (YAML; schema in docs/scene-format.md) and the one entry point behind every
// `--scene` argument.
#pragma once

#include <string>

#include "adcc/scene/scene_description.h"

namespace adcc {

/// Parses a YAML scene file. Relative paths inside it are relative to the file's folder.
/// Throws SceneFileError naming the file and field, or the loaders' errors for the files
/// it references.
SceneDescription LoadSceneFile(const std::string& path);

/// `--scene` accepts `builtin:NAME`, a scene file (.yaml/.yml/.json), or a bare URDF file
/// (a robot alone, its root link at the world origin); `srdf` (optional) adds disabled pairs
/// to a bare URDF.
SceneDescription LoadSceneArgument(const std::string& scene, const std::string& srdf = "");

}  // namespace adcc
