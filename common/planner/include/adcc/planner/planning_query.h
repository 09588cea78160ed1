// Planning queries (docs/query-format.md): a scene and named start / goal configurations, the
// problems of the paper's planning tables (Tables IV, V: SBL / A-SBL; Table VII: random walk and
// smoothing), read from small YAML files under examples/queries/.
//
//   QueryFile f = LoadQueryFile("examples/queries/fig11a.yaml");        // f.scene = "builtin:fig11a"
//   CompiledScene scene = CompileScene(LoadSceneArgument(f.scene, "", options));
//   ValidateQueryFile(f, scene, "examples/queries/fig11a.yaml");        // dof and joint limits
//
// Loading checks the file's shape only (it knows no scene); validation checks every start and
// goal against the compiled scene. Neither checks collisions: that is the planner's job.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "adcc/base/types.h"

namespace adcc {

class CompiledScene;

/// One planning problem: from `start` to `goal` (configurations in the scene's dof order). A
/// query without a goal is a random-walk start (Table VII walks out of the rings / lattice).
struct PlanningQuery {
  std::string name, description;
  Config start;
  std::optional<Config> goal;
};

/// A query file: the scene every query is for (anything `--scene` accepts; a relative file path
/// is resolved against the query file's folder, builtin:NAME is kept as it is) and its queries.
struct QueryFile {
  std::string scene;
  std::vector<PlanningQuery> queries;
};

/// Reads and checks a query file. Throws InputError naming `path`, the query index (and name)
/// and the field: unreadable or malformed YAML, unknown or missing keys, an empty or duplicate
/// name, a configuration that is not a non-empty list of finite numbers, a goal whose length
/// differs from its start's, no queries.
QueryFile LoadQueryFile(const std::string& path);

/// Throws ConfigurationError (source `source`, element e.g. "queries[2] ('reach_out').goal
/// entry 3 (joint 'joint_4')") unless the query's start and goal have scene.dof() finite values
/// within the joint limits. `index` is the query's position in its file.
void ValidateQuery(const PlanningQuery& query, size_t index, const CompiledScene& scene,
                   const std::string& source = "<query>");

/// ValidateQuery for every query of `file`, in order.
void ValidateQueryFile(const QueryFile& file, const CompiledScene& scene, const std::string& source);

}  // namespace adcc
