// Fuzz target: a scene file (docs/scene-format.md, YAML or JSON) as a user would write it,
// beside tests/data so its references (../urdf/arm3r.urdf, ../meshes/cube.obj, package paths)
// resolve. It must load and compile, or fail with a typed error whose text is valid UTF-8.
// Per input (issue 19): the input is laid over the shared test data (fuzz::OverlayFileSource)
// instead of copying all of it, and the scene compiles with fuzz::FuzzCompileOptions(), the
// daemon's options with a pair-pruning budget of 16/128 sub-boxes instead of 256/50,000 (that
// bisection was ~70% of each input's time; both of its outcomes still run): about 5x the inputs/s.
#include <cstddef>
#include <cstdint>

#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adcc;
  fuzz::OverlayFileSource files;
  // JSON is YAML 1.2 (one parser), but the extension picks the entry point: vary it.
  const bool json = size > 0 && data[0] == '{';
  const std::string path = json ? "data/scenes/fuzz.json" : "data/scenes/fuzz.yaml";
  files.Add(path, std::string(reinterpret_cast<const char*>(data), size));
  LoadOptions options;
  options.files = &files;
  try {
    const SceneDescription d = LoadSceneArgument(path, "", options);
    fuzz::CheckCompiled(CompileScene(d, fuzz::FuzzCompileOptions()));
  } catch (const InputError& e) {
    fuzz::CheckError(e);
  }
  return 0;
}
