// Fuzz target: a scene upload (SceneUpload on the wire = a SceneBundle, scene_bundle.h) as a
// stranger could send it. The input is a mutation-friendly text container:
//   header lines "entry X", "srdf X", "source X", "models_dir X", "package X", "fallback X",
//   then files, each "@@file PATH\n" followed by its bytes up to the next "\n@@file " or the end.
// LoadSceneBundle must load and compile it or throw a typed error whose text is valid UTF-8;
// the daemon does the same with every upload (server.cc LoadUpload).
// The scene compiles with fuzz::FuzzCompileOptions() (issue 19): the daemon's options with a
// pair-pruning budget of 16/128 sub-boxes instead of 256/50,000; that bisection was ~76% of
// each input's time (perf) and both of its outcomes still run: about 10x the inputs/s.
#include <cstddef>
#include <cstdint>

#include "adcc/scene/scene_bundle.h"
#include "adcc/scene/scene_compiler.h"
#include "fuzz_support.h"

namespace {

adcc::SceneBundle Parse(const std::string& in) {
  adcc::SceneBundle b;
  static const std::string kFile = "@@file ";
  size_t at = 0;
  while (at < in.size() && in.compare(at, kFile.size(), kFile) != 0) {
    size_t end = in.find('\n', at);
    if (end == std::string::npos) end = in.size();
    const std::string line = in.substr(at, end - at);
    at = end + 1;
    const size_t space = line.find(' ');
    const std::string key = line.substr(0, space), value = space == std::string::npos ? "" : line.substr(space + 1);
    if (key == "entry") b.entry = value;
    if (key == "srdf") b.srdf = value;
    if (key == "source") b.source = value;
    if (key == "models_dir") b.models_dir = value;
    if (key == "package") b.package_paths.push_back(value);
    if (key == "fallback") b.fallback_package_paths.push_back(value);
  }
  while (at < in.size()) {
    at += kFile.size();
    size_t end = in.find('\n', at);
    if (end == std::string::npos) end = in.size();
    adcc::BundleFile f;
    f.path = in.substr(at, end - at);
    const size_t body = std::min(in.size(), end + 1);
    size_t next = in.find("\n" + kFile, body);
    f.bytes = in.substr(body, (next == std::string::npos ? in.size() : next) - body);
    b.files.push_back(std::move(f));
    at = next == std::string::npos ? in.size() : next + 1;
  }
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adcc;
  const SceneBundle bundle = Parse(std::string(reinterpret_cast<const char*>(data), size));
  try {
    // A builtin entry's scene is generated here, not read from the input: generating and
    // compiling the paper's large environments measures nothing about hostile bytes, and
    // builtin:fig14_floor takes 35-41 s under ASan (the 2026-12-22 long run's two timeouts and 7
    // slow units were all that entry, mutated from builtin:demo); even generating it made the
    // CTest replay's mutations of that seed overrun. tests/scene builds every builtin; demo
    // still loads and compiles here.
    if (bundle.entry.rfind("builtin:", 0) == 0 && bundle.entry != "builtin:demo") return 0;
    const SceneDescription d = LoadSceneBundle(bundle);
    fuzz::CheckCompiled(CompileScene(d, fuzz::FuzzCompileOptions()));
  } catch (const InputError& e) {
    fuzz::CheckError(e);
  }
  return 0;
}
