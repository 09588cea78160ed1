// Fuzz target: URDF text, optionally followed by SRDF text after a line "<!--SRDF-->", loaded
// as a bare-URDF scene (`adcc scene info robot.urdf --srdf robot.srdf`) beside tests/data, so
// relative and package:// meshes resolve (package path data/pkgs). It must load and compile,
// or fail with a typed error whose text is valid UTF-8.
// Per input (issue 19): the input is laid over the shared test data (fuzz::OverlayFileSource)
// instead of copying all of it, and the scene compiles with fuzz::FuzzCompileOptions() (a
// pair-pruning budget of 16/128 sub-boxes, see fuzz_support.h). Most of this target's time is
// the code under test itself (mesh BV hierarchies and swept spheres of the links), so its rate
// hardly changed.
#include <cstddef>
#include <cstdint>

#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adcc;
  const std::string input(reinterpret_cast<const char*>(data), size);
  static const std::string kSeparator = "<!--SRDF-->";
  const size_t cut = input.find(kSeparator);
  fuzz::OverlayFileSource files;
  files.Add("data/urdf/fuzz.urdf", input.substr(0, cut));
  std::string srdf;
  if (cut != std::string::npos) {
    srdf = "data/urdf/fuzz.srdf";
    files.Add(srdf, input.substr(cut + kSeparator.size()));
  }
  LoadOptions options;
  options.files = &files;
  options.package_paths = {"data/pkgs"};
  try {
    const SceneDescription d = LoadSceneArgument("data/urdf/fuzz.urdf", srdf, options);
    fuzz::CheckCompiled(CompileScene(d, fuzz::FuzzCompileOptions()));
  } catch (const InputError& e) {
    fuzz::CheckError(e);
  }
  return 0;
}
