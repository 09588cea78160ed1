// Planner test helpers: hard queries (free ends, colliding straight segment) and a dense
// oracle with a fixed density that does not depend on the planner or its checker's bounds.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "adcc/base/types.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/scene_description.h"

namespace adcc::test {

std::shared_ptr<const CompiledScene> CompileShared(const SceneDescription& d);

/// `n` queries: both ends certified free at epsilon 1e-3, the straight segment between them
/// not free (colliding), so a planner must go around.
std::vector<std::pair<Config, Config>> HardQueries(const std::shared_ptr<const CompiledScene>& scene, size_t n,
                                                   uint64_t seed);

/// A configuration that collides (a static check says so).
Config CollidingConfig(const std::shared_ptr<const CompiledScene>& scene, uint64_t seed);

/// Every segment of `path` sampled every 1e-3 of c-space length (64 to 4000 samples a segment)
/// and checked statically (OBB trees over the compiled pairs); fails the test at the first contact.
/// `epsilon` is reported, not used: contact means distance 0.
void ExpectDenseFree(const CompiledScene& scene, const std::vector<Config>& path, double epsilon);

}  // namespace adcc::test
