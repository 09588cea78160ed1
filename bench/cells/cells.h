// Benchmark cells for the peer benchmarks (bench/cells/README.md): the shared robot models
// with seeded thin obstacles in their reach, variants without SRDF, and the paper's builtin
// scenes; seeded random segments with collision-free endpoints; export of a cell and its
// segments to files (an adcc scene file, URDF/SRDF, OBJ meshes, CSV) so that another peer
// loads the very same cell.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_description.h"

namespace adcc::bench::cells {

using Segments = std::vector<std::pair<Config, Config>>;

struct Cell {
  std::string name;         ///< e.g. "ur10_thin", "fetch_nosrdf_thin", "fig11a"
  std::string description;  ///< one line
  /// Every vertex of it is a float (links of procedural robots and all obstacles are rounded),
  /// so that OBJ/STL files written from it load back to the very same triangles.
  SceneDescription scene;
  /// Per robot of `scene`: the URDF/SRDF it was loaded from ("" for procedural robots, which
  /// the export writes as URDF).
  std::vector<std::string> urdf, srdf;
  bool thin = false;  ///< a shared-model cell with generated thin obstacles
};

/// Names of every cell, in a stable order: shared-model cells first (only when `models_dir`
/// holds the model), then the builtin scenes.
std::vector<std::string> CellNames(const std::string& models_dir);

/// Builds cell `name`; the obstacles of thin cells are placed from `seed`. `mbm_SCENARIO[_K]` is
/// problem K (default 1) of a MotionBenchMaker Panda scenario from its MoveIt files (not listed
/// by CellNames). Throws InputError for an unknown name or a missing model or data set.
Cell MakeCell(const std::string& name, const std::string& models_dir, uint64_t seed = 1);
/// MakeCell, or (unknown name, missing model) a "skipping NAME: why" line on stderr and nullopt.
std::optional<Cell> MakeCellOrSkip(const std::string& name, const std::string& models_dir, uint64_t seed = 1);

struct SegmentOptions {
  uint64_t seed = 1;
  double reach = 1.0;  ///< q_b = q_a + f (q_c - q_a), f uniform in (0, reach]; 1: mean 0.2 of the extent
  size_t max_attempts = 0;     ///< 0: 2000 per segment
};

/// `n` seeded segments of `scene` whose endpoints are free by a static check (q_a, q_c uniform
/// within the joint limits). Throws InputError when the attempts run out.
Segments MakeSegments(const CompiledScene& scene, size_t n, const SegmentOptions& options);

/// Writes DIR/<cell>/scene.yaml (+ obstacles/*.obj, generated robots' urdf/srdf and meshes),
/// pairs.csv (the compiled scene's candidate object pairs) and segments.csv (dof names
/// header; one segment per row: q_a then q_b, %.17g). Returns the scene file's path.
std::string ExportCell(const Cell& cell, const CompiledScene& compiled, const Segments& segments,
                       const std::string& dir);

/// Reads segments.csv back (throws InputError naming the file and line).
Segments ReadSegments(const std::string& path, size_t dof);

/// Differences between two compiled forms of a cell (frames within 1e-12, geometry exact, pairs
/// by name); empty when they are the same cell.
std::vector<std::string> CompareCompiled(const CompiledScene& a, const CompiledScene& b);

}  // namespace adcc::bench::cells
