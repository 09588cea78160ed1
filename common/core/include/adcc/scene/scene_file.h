// Scene files (YAML; schema in docs/scene-format.md) and the one entry point behind every
// `--scene` argument.
#pragma once

#include <string>

#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

/// Parses a YAML scene file. Relative paths inside it are relative to the file's folder; its
/// `package_paths` are searched before options.package_paths. Every file is read through
/// options.files (the disk when null). Names are made valid UTF-8. Throws SceneFileError
/// naming the file and field, or the loaders' errors for the files it references.
SceneDescription LoadSceneFile(const std::string& path, const LoadOptions& options = {});

/// `--scene` accepts `builtin:NAME`, a scene file (.yaml/.yml/.json), or a bare URDF file
/// (a robot alone, its root link at the world origin); `srdf` (optional) adds disabled pairs
/// to a bare URDF. Builtin scenes find shared robot models in options.models_dir.
SceneDescription LoadSceneArgument(const std::string& scene, const std::string& srdf = "",
                                   const LoadOptions& options = {});

}  // namespace adcc
