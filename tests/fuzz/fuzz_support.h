// Shared by the fuzz targets (tests/fuzz/*_fuzz.cc): the invariant check that aborts, the test
// data held in memory (so a target never touches the disk per input), and the checks every
// loaded scene must pass. Each target is one LLVMFuzzerTestOneInput, linked either with
// libFuzzer (ADCC_FUZZ=ON, clang) or with replay_main.cc (the CTest replay driver).
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/compiled_scene.h"
#include "adcc/scene/file_source.h"
#include "adcc/scene/scene_compiler.h"

/// An invariant of the target: print it and abort, so both drivers count it as a crash.
#define FUZZ_CHECK(cond, what)                                                                    \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::fprintf(stderr, "fuzz invariant failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, #cond, \
                   std::string(what).c_str());                                                    \
      std::abort();                                                                               \
    }                                                                                             \
  } while (0)

namespace adcc::fuzz {

/// A fuzz input read as fields, little-endian (x86-64, arm64): missing bytes read as 0, so that
/// any input is a message.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  template <typename T>
  T Get() {
    T v{};
    const size_t n = std::min(sizeof(T), size_ - at_);
    std::memcpy(&v, data_ + at_, n);
    at_ += n;
    return v;
  }
  bool empty() const { return at_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_, at_ = 0;
};

/// The target's fixture, built once: by LLVMFuzzerInitialize under libFuzzer (before any input
/// runs against -timeout), at the first input under the replay driver.
template <typename Fixture>
Fixture& Once() {
  static Fixture f;
  return f;
}

/// Defines the target's LLVMFuzzerInitialize: builds `Fixture` (Once) before the first input.
#define ADCC_FUZZ_FIXTURE(Fixture)                       \
  extern "C" int LLVMFuzzerInitialize(int*, char***) { \
    adcc::fuzz::Once<Fixture>();                        \
    return 0;                                           \
  }

/// tests/data, read once, under "data/" in a memory source: the URDFs, SRDFs, meshes and
/// packages a fuzzed scene file or URDF may reference ("../urdf/arm3r.urdf", package://...).
/// The fuzzed input is added beside them by the target (in a copy).
inline const MemoryFileSource& TestData() {
  static const MemoryFileSource files = [] {
    MemoryFileSource m;
    namespace fs = std::filesystem;
    for (const auto& e : fs::recursive_directory_iterator(ADCC_TEST_DATA_DIR)) {
      if (!e.is_regular_file()) continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      m.Add("data/" + fs::relative(e.path(), ADCC_TEST_DATA_DIR).generic_string(), ss.str());
    }
    FUZZ_CHECK(m.size() > 10, "test data at " ADCC_TEST_DATA_DIR);
    return m;
  }();
  return files;
}

/// TestData() with the fuzzed files laid over it: lookups try the input's own files first, then
/// the shared test data, as a copy of TestData() with the input added would answer. Built per
/// input in place of that copy (issue 19: the copy of every test file per input was setup, not
/// code under test).
class OverlayFileSource final : public FileSource {
 public:
  explicit OverlayFileSource(const FileSource& base = TestData()) : base_(base) {}
  void Add(const std::string& path, std::string bytes) { top_.Add(path, std::move(bytes)); }
  std::optional<std::string> Read(const std::string& path) const override {
    if (auto bytes = top_.Read(path)) return bytes;
    return base_.Read(path);
  }
  bool Exists(const std::string& path) const override { return top_.Exists(path) || base_.Exists(path); }

 private:
  const FileSource& base_;
  MemoryFileSource top_;
};

/// How the scene targets compile: the daemon's defaults except the budget of certified pair
/// pruning (motion/pair_pruning.h), which by default may bisect 256 sub-boxes per pair and
/// 50,000 per scene. That search is numeric work, the same code at every depth, and was 65-75%
/// of each input's time (perf, issue 19); 16 boxes per pair and 128 per scene still run both of
/// its outcomes (pairs certified, pairs given up on when the budget runs out) and every bound
/// it evaluates on every fuzzed scene. Pruning itself is tested in tests/motion/.
inline CompileOptions FuzzCompileOptions() {
  CompileOptions o;
  o.prune_max_boxes = 16;
  o.prune_max_total_boxes = 128;
  // Cell certificates (issue 20) run the same proof per sub-box: the same small budget keeps
  // trees (certified and not) in the blobs the targets build, at a fraction of the default cost.
  o.cell_max_boxes_per_pair = 16;
  o.cell_max_boxes = 128;
  return o;
}

/// A typed error escaped: its text reaches JSON replies and the wire, so it must be valid
/// UTF-8 and say something.
inline void CheckError(const InputError& e) {
  const std::string_view what = e.what();
  FUZZ_CHECK(!what.empty(), "empty error message");
  FUZZ_CHECK(IsValidUtf8(what), what);
  FUZZ_CHECK(IsValidUtf8(e.source()) && IsValidUtf8(e.element()), what);
}

/// A scene that compiled: every name is valid UTF-8 and what `adcc scene info --json` prints
/// from it (name, source, joints, objects, limits) serialises and parses back as JSON.
inline void CheckCompiled(const CompiledScene& scene) {
  FUZZ_CHECK(scene.valid(), "compiled scene not valid");
  nlohmann::json joints = nlohmann::json::array(), objects = nlohmann::json::array();
  for (size_t i = 0; i < scene.dof(); ++i) {
    FUZZ_CHECK(IsValidUtf8(scene.dof_name(i)), scene.dof_name(i));
    joints.push_back({{"name", scene.dof_name(i)}, {"lower", scene.dofs()[i].lower}, {"upper", scene.dofs()[i].upper}});
  }
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    FUZZ_CHECK(IsValidUtf8(scene.object_name(i)), scene.object_name(i));
    objects.push_back({{"name", scene.object_name(i)}, {"triangles", scene.objects()[i].triangle_count}});
  }
  const nlohmann::json doc = {{"name", scene.name()},
                              {"source", scene.source()},
                              {"dof", scene.dof()},
                              {"joints", joints},
                              {"objects", objects},
                              {"reference_length", scene.reference_length()}};
  std::string text;
  try {
    text = doc.dump();
  } catch (const nlohmann::json::exception& e) {
    FUZZ_CHECK(false, std::string("scene info JSON does not serialise: ") + e.what());
  }
  FUZZ_CHECK(nlohmann::json::accept(text), text);
}

}  // namespace adcc::fuzz
