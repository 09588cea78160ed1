// Fuzz target: a world update as the DDS reader hands it to adccd (SceneUpload's world members,
// wire/world_message.h), every field from the input, then what the daemon does with it in its
// own process (no compile worker: scene_uploads.cc says why): WorldFromWire, CompileWorld into a
// robot, and a check of a segment in the new world. Input layout (little-endian, missing bytes
// read as 0, so any input is a message):
//   u8 obstacle count (at most 6), u8 disabled pair count (at most 4), then per obstacle:
//   u8 name length (at most 24) and the name's bytes, 9 f64 rotation (row-major), 3 f64
//   position, u16 vertex count (at most 64) and 3 f64 each, u16 index count (at most 192) and a
//   u32 each; then per pair two names as above; then 2 x dof f64: a segment's endpoints.
// Invariants: the world is refused with an InputError whose message is valid UTF-8 and names a
// field, or it compiles, the compiled scene holds the robot's objects and the world's, and the
// segment's check gives a well-formed result; nothing else escapes, nothing aborts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/world_compiler.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/world_message.h"
#include "fuzz_support.h"

namespace {

/// A name of at most 24 bytes (any bytes: the reader must refuse what is not UTF-8).
std::string Name(adcc::fuzz::ByteReader& in) {
  std::string s(in.Get<uint8_t>() % 25, '\0');
  for (char& c : s) c = in.Get<char>();
  return s;
}


// The demo scene's robot without its world, compiled once (LLVMFuzzerInitialize).
struct Fixture {
  std::shared_ptr<const adcc::CompiledScene> robot = std::make_shared<const adcc::CompiledScene>(
      adcc::CompileScene(adcc::SplitWorld(adcc::MakeBuiltinScene("demo")).first));
};

}  // namespace

ADCC_FUZZ_FIXTURE(Fixture)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adcc;
  const CompiledScene& robot = *fuzz::Once<Fixture>().robot;
  fuzz::ByteReader in(data, size);
  const size_t n_obstacles = in.Get<uint8_t>() % 7, n_pairs = in.Get<uint8_t>() % 5;
  std::vector<adcc_wire_WorldObstacle> obstacles(n_obstacles);
  std::vector<std::vector<double>> vertices(n_obstacles);
  std::vector<std::vector<uint32_t>> triangles(n_obstacles);
  std::vector<std::vector<adcc_wire_WorldShape>> shapes(n_obstacles);
  for (size_t i = 0; i < n_obstacles; ++i) {
    adcc_wire_WorldObstacle& o = obstacles[i];
    wire::CopyBounded(o.name, Name(in));
    for (double& v : o.rotation) v = in.Get<double>();
    for (double& v : o.position) v = in.Get<double>();
    vertices[i].resize(size_t{3} * (in.Get<uint16_t>() % 65));
    for (double& v : vertices[i]) v = in.Get<double>();
    triangles[i].resize(in.Get<uint16_t>() % 193);
    for (uint32_t& t : triangles[i]) t = in.Get<uint32_t>();
    o.vertices = {uint32_t(vertices[i].size()), uint32_t(vertices[i].size()), vertices[i].data(), false};
    o.triangles = {uint32_t(triangles[i].size()), uint32_t(triangles[i].size()), triangles[i].data(), false};
    // Exact primitives: any kind number, sizes and poses as they come (mostly near-valid, since
    // the kind byte is taken modulo 6 and the sizes from small integers when the byte says so).
    shapes[i].resize(in.Get<uint8_t>() % 3);
    for (adcc_wire_WorldShape& s : shapes[i]) {
      s.kind = int32_t(in.Get<uint8_t>() % 6);
      const bool tidy = in.Get<uint8_t>() % 2 == 0;
      for (double& v : s.size) v = tidy ? 0.01 * (1 + in.Get<uint8_t>()) : in.Get<double>();
      s.radius = tidy ? 0.01 * (1 + in.Get<uint8_t>()) : in.Get<double>();
      s.length = tidy ? 0.01 * in.Get<uint8_t>() : in.Get<double>();
      for (int k = 0; k < 9; ++k) s.rotation[k] = tidy ? double(k % 4 == 0) : in.Get<double>();
      for (double& v : s.position) v = tidy ? 0.01 * in.Get<int8_t>() : in.Get<double>();
    }
    o.shapes = {uint32_t(shapes[i].size()), uint32_t(shapes[i].size()), shapes[i].data(), false};
  }
  std::vector<std::array<char, 257>> pairs(2 * n_pairs);
  for (auto& p : pairs) wire::CopyBounded(p.data(), p.size(), Name(in));
  adcc_wire_SceneUpload m{};
  wire::CopyBounded(m.robot_scene_id, robot.id().hex());
  m.world = {uint32_t(obstacles.size()), uint32_t(obstacles.size()), obstacles.data(), false};
  m.world_disabled_pairs = {uint32_t(pairs.size()), uint32_t(pairs.size()),
                            reinterpret_cast<char(*)[257]>(pairs.data()), false};

  std::optional<CompiledScene> compiled;
  try {
    compiled.emplace(CompileWorld(robot, wire::WorldFromWire(m)));
  } catch (const InputError& e) {
    FUZZ_CHECK(IsValidUtf8(e.what()) && std::strlen(e.what()) > 0, e.what());
    return 0;
  }
  FUZZ_CHECK(compiled->objects().size() >= robot.objects().size() + n_obstacles, "objects lost");
  auto scene = std::make_shared<const CompiledScene>(std::move(*compiled));
  Config q_a(scene->dof()), q_b(scene->dof());
  for (size_t k = 0; k < scene->dof(); ++k) {
    const auto& d = scene->dofs()[k];
    const double lo = std::isfinite(d.lower) ? d.lower : -M_PI, hi = std::isfinite(d.upper) ? d.upper : M_PI;
    auto in_range = [&](double u) { return std::isfinite(u) ? lo + (hi - lo) * (0.5 + 0.5 * std::sin(u)) : lo; };
    q_a[k] = in_range(in.Get<double>());
    q_b[k] = in_range(in.Get<double>());
  }
  CheckOptions o;
  o.max_bv_tests = 4'000;  // bounded work per input: this target is about input handling
  o.use_cache = false;
  CheckerWorkspace ws;
  const CheckResult r = DynamicChecker(scene).CheckSegment(q_a, q_b, o, ws);
  FUZZ_CHECK(r.verdict != Verdict::kInvalid, r.message);
  FUZZ_CHECK(r.verdict != Verdict::kColliding || r.witness.has_value(), "a collision without a witness");
  return 0;
}
