// Scene bundles: a scene description plus the bytes of every file it reads, so a remote server
// loads exactly the scene a client would, with no shared file system.
//
// Layout. Every file lives at a relative '/'-separated path under one bundle root: the parent of
// the deepest folder that holds all the files read (and the package and models folders that
// were used), so each file keeps its folder name and the paths between files are the ones on
// the client ("data/scenes/two_arms.yaml" refers to "../urdf/arm3r.urdf" = "data/urdf/...").
// `package://NAME/...` resolves inside the bundle the way it does on the disk: through the
// bundle's package_paths (the client's LoadOptions package folders that were used, rewritten
// relative to the root; unused ones are dropped, which changes no lookup) and through the
// URDF's ancestors up to the bundle root. Builtin scenes carry the shared robot model they
// loaded under models_dir (empty when they used a procedural robot).
//
// Absolute paths: a scene file or URDF may name a file by an absolute path (or file:///...). The
// bundle carries the client's root folder (the file .adcc-bundle-root), and on the server an
// absolute path under that root names the file at its place in the bundle: the same bytes the
// client read. (A path outside the root was not read on the client, so it is not in the bundle.)
#pragma once

#include <string>
#include <vector>

#include "adcc/scene/load_options.h"
#include "adcc/scene/scene_description.h"

namespace adcc {

struct BundleFile {
  std::string path;   ///< relative to the bundle root, '/'-separated, no "." or ".." parts
  std::string bytes;  ///< the file's content, exactly as read
};

struct SceneBundle {
  std::string entry;                       ///< "builtin:NAME", or the scene file (.yaml/.yml/.json) or URDF among files
  std::string srdf;                        ///< the SRDF among files for a bare URDF entry, or ""
  std::string source;                      ///< SceneDescription::source on the client (it is part of the compiled blob)
  std::string models_dir;                  ///< builtin entries: shared models folder, or ""
  std::vector<std::string> package_paths;  ///< LoadOptions::package_paths, in the bundle
  std::vector<std::string> fallback_package_paths;  ///< LoadOptions::fallback_package_paths, in the bundle
  std::vector<BundleFile> files;                    ///< in the order they were first read
};

/// Loads `scene_arg` (+ `srdf`) as LoadSceneArgument does, from the disk (options.files is
/// ignored) while recording every file read, and returns them with paths rewritten to the
/// bundle layout above. Throws what LoadSceneArgument throws.
SceneBundle BundleScene(const std::string& scene_arg, const std::string& srdf = "", const LoadOptions& options = {});

/// Loads a bundle from memory; it never touches the disk. Only options.logger is used: files,
/// models_dir and package paths come from the bundle. The bundle is untrusted input: an empty,
/// absolute or ".."-containing path, a duplicate path, or an entry that is not among the files
/// throws SceneFileError naming the path; otherwise it throws what LoadSceneArgument throws
/// (a missing mesh: MeshError naming the mesh).
SceneDescription LoadSceneBundle(const SceneBundle& bundle, const LoadOptions& options = {});

}  // namespace adcc
