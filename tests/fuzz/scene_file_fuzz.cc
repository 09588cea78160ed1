// Fuzz target: a scene file (docs/scene-format.md, YAML or JSON) as a user would write it,
// beside tests/data so its references (../urdf/arm3r.urdf, ../meshes/cube.obj, package paths)
// resolve. It must load and compile, or fail with a typed error whose text is valid UTF-8.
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
