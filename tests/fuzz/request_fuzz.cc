// Fuzz target: a CheckRequest as the DDS reader hands it to the daemon's intake
// (server/request_intake.h), every field from the input, then the checker and the result
// encoding, as adccd does. tests/service/intake_fuzz_test.cc draws messages from a seeded
// generator; this target lets coverage steer the fields instead. Input layout (little-endian,
// missing bytes read as 0, so any input is a message):
//   u8 flags (1 stream, 2 free_prefix, 4 use_cache, 8 scene id from the input)
//   i32 protocol version - PROTOCOL_VERSION, i32 method, u32 dof,
//   f64 epsilon, clearance, delta, max_seconds, deadline_s, u32 max_bv_tests,
//   [64 chars scene id when flag 8; else the builtin:demo scene's id],
//   then paths until the input ends: u16 value count, that many f64.
// Invariants: a message becomes a request-level error (never kOk, valid UTF-8 text) or one
// well-formed result per path, and the answer encodes.
// Cost (issue 19, perf): the builtin scene and the pool are built once (Fixture); per input the
// time is the checker and libFuzzer. Work is capped at 4,000 BV tests per path (kMaxBvTests): on
// an earlier corpus a checked path needed 564 on average and 3,931 at p90, so nine paths in
// ten still reach a free or colliding verdict. The earlier cap of 20,000 let the corpus fill with
// paths that ran to it, and the target ran at ~26 inputs/s, too slow for a 10^6 run; a path past
// the cap is answered undecided, which exercises that branch instead.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "adcc/checker/checker_pool.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/server/request_intake.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "fuzz_support.h"

namespace {


// The daemon's builtin scene, compiled with its defaults once. With cell certificates (issue 20)
// that compile takes over 10 s under ASan, so libFuzzer builds it in LLVMFuzzerInitialize,
// before any input runs against -timeout (the replay driver builds it at its first input).
struct Fixture {
  std::shared_ptr<const adcc::CompiledScene> scene =
      std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::MakeBuiltinScene("demo")));
  adcc::CheckerPool pool{{.threads = 1}};
  std::vector<std::string> names = [this] {
    std::vector<std::string> n;
    for (size_t i = 0; i < scene->objects().size(); ++i) n.emplace_back(scene->object_name(i));
    return n;
  }();
};

}  // namespace

ADCC_FUZZ_FIXTURE(Fixture)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adcc;
  Fixture& fixture = fuzz::Once<Fixture>();
  const std::shared_ptr<const CompiledScene>& scene = fixture.scene;
  CheckerPool& pool = fixture.pool;
  const std::vector<std::string>& names = fixture.names;
  server::IntakeLimits limits;  // small, so the limits are reached by short inputs
  limits.max_paths_per_request = 8;
  limits.max_waypoints_per_path = 16;
  limits.max_values_per_request = 400;

  fuzz::ByteReader in(data, size);
  adcc_wire_CheckRequest m{};
  wire::CopyBounded(m.client_id, "fuzz");
  m.request_id = 7;
  const uint8_t flags = in.Get<uint8_t>();
  m.stream = flags & 1;
  m.options.free_prefix = flags & 2;
  m.options.use_cache = flags & 4;
  m.protocol_version = static_cast<int32_t>(static_cast<uint32_t>(wire::kProtocolVersion) + in.Get<uint32_t>());
  m.options.method = in.Get<int32_t>();
  m.dof = in.Get<uint32_t>();
  m.options.epsilon = in.Get<double>();
  m.options.clearance = in.Get<double>();
  m.options.delta = in.Get<double>();
  m.options.max_seconds = in.Get<double>();
  m.deadline_s = in.Get<double>();
  // Bounded work per input (this target is about input handling, not long checks).
  constexpr uint32_t kMaxBvTests = 4'000;
  const uint32_t bv = in.Get<uint32_t>();
  m.options.max_bv_tests = bv == 0 || bv > kMaxBvTests ? kMaxBvTests : bv;
  std::string hex = scene->id().hex();
  if (flags & 8) {
    hex.clear();
    for (int i = 0; i < 64; ++i) hex.push_back(in.Get<char>());
  }
  wire::CopyBounded(m.scene_id, hex);
  std::vector<std::vector<double>> q;
  while (!in.empty() && q.size() < 64) {
    q.emplace_back(in.Get<uint16_t>() % 512);
    for (double& v : q.back()) v = in.Get<double>();
  }
  std::vector<adcc_wire_Path> paths(q.size());
  for (size_t i = 0; i < q.size(); ++i)
    paths[i].q = {static_cast<uint32_t>(q[i].size()), static_cast<uint32_t>(q[i].size()), q[i].data(), false};
  m.paths = {static_cast<uint32_t>(paths.size()), static_cast<uint32_t>(paths.size()), paths.data(), false};

  auto header = server::ParseHeader(m, "fuzz-server");
  if (auto* e = std::get_if<server::RequestError>(&header)) {
    FUZZ_CHECK(e->code != ErrorCode::kOk, e->message);
    FUZZ_CHECK(IsValidUtf8(e->message), e->message);
    return 0;
  }
  const server::RequestHeader& h = std::get<server::RequestHeader>(header);
  if (!(h.scene == scene->id())) return 0;  // the daemon answers unknown_scene
  auto decoded = server::DecodeRequest(m, h, *scene, limits);
  if (auto* e = std::get_if<server::RequestError>(&decoded)) {
    FUZZ_CHECK(e->code != ErrorCode::kOk, e->message);
    FUZZ_CHECK(!e->message.empty() && IsValidUtf8(e->message), e->message);
    return 0;
  }
  server::DecodedRequest& d = std::get<server::DecodedRequest>(decoded);
  FUZZ_CHECK(d.results.size() == m.paths._length, "one result per path");
  FUZZ_CHECK(d.index.size() == d.request.paths.size(), "index per checked path");
  FUZZ_CHECK(std::isfinite(d.deadline_s) && d.deadline_s > 0 && d.deadline_s <= limits.max_deadline_s, "deadline");
  const auto results = pool.Check(scene, d.request);
  FUZZ_CHECK(results.size() == d.request.paths.size(), "pool answers every path");
  for (size_t k = 0; k < results.size(); ++k) d.results[d.index[k]] = results[k];
  for (const CheckResult& r : d.results) {
    const int v = static_cast<int>(r.verdict);
    FUZZ_CHECK(v >= 0 && v <= 3, "verdict " + std::to_string(v));
    FUZZ_CHECK(IsValidUtf8(r.message), r.message);
    FUZZ_CHECK(r.witness.has_value() == (r.verdict == Verdict::kColliding), "witness iff colliding");
    if (r.verdict == Verdict::kInvalid)
      FUZZ_CHECK(r.error == ErrorCode::kInvalidArgument || r.error == ErrorCode::kTooLarge, r.message);
    if (r.verdict != Verdict::kFree && r.verdict != Verdict::kColliding)
      FUZZ_CHECK(!r.message.empty(), "an undecided path says why");
  }
  wire::ResultMessage out("fuzz", m.request_id, "fuzz-server", true);
  for (uint32_t i = 0; i < d.results.size(); ++i) out.AddPath(i, d.results[i], &names);
  FUZZ_CHECK(out.Finish() != nullptr, "result encodes");
  return 0;
}
