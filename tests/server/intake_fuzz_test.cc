// Seeded fuzzing of what arrives from strangers: CheckRequest messages as the DDS reader hands
// them to the daemon's intake (any field, any length, any value), and scene bundles whose files
// are byte-mutated (scene files, URDF, SRDF, meshes, Latin-1 names). Nothing may crash or
// throw anything but a typed error; every accepted message yields one well-formed result per
// path. CI runs a bounded sample; ADCC_LONG_SAMPLES=N multiplies it (e.g. N=100 for a long run).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "adcc/checker/checker_pool.h"
#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_bundle.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/server/request_intake.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "test_util.h"

namespace adcc {
namespace {

using server::DecodedRequest;
using server::RequestError;
using server::RequestHeader;

double Nasty(std::mt19937_64& rng) {
  static const double kValues[] = {0.0,
                                   -0.0,
                                   1.0,
                                   -1.0,
                                   3.14159,
                                   1e308,
                                   -1e308,
                                   1e-320,
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::denorm_min()};
  if (rng() % 3 == 0) return kValues[rng() % std::size(kValues)];
  return std::uniform_real_distribution<double>(-4.0, 4.0)(rng);
}

// A CheckRequest as it could arrive: every field chosen by a stranger, with storage.
struct RandomMessage {
  adcc_wire_CheckRequest msg{};
  std::vector<adcc_wire_Path> paths;
  std::vector<std::vector<double>> q;

  RandomMessage(std::mt19937_64& rng, const CompiledScene& scene) {
    wire::CopyBounded(msg.client_id, "fuzz");
    msg.request_id = rng();
    msg.protocol_version = rng() % 8 == 0 ? static_cast<int32_t>(rng()) : wire::kProtocolVersion;
    std::string hex = scene.id().hex();
    if (rng() % 8 == 0) hex[rng() % hex.size()] = "0g-Z "[rng() % 5];
    if (rng() % 16 == 0) hex.resize(rng() % 64);
    wire::CopyBounded(msg.scene_id, hex);
    msg.options.method = rng() % 8 == 0 ? static_cast<int32_t>(rng()) : static_cast<int32_t>(rng() % 3);
    msg.options.epsilon = rng() % 6 == 0 ? Nasty(rng) : 1e-3;
    msg.options.clearance = rng() % 6 == 0 ? Nasty(rng) : 0.0;
    msg.options.delta = rng() % 6 == 0 ? Nasty(rng) : 0.05;
    msg.options.max_bv_tests = 20'000;  // bounded work: this is about input handling
    msg.options.max_seconds = rng() % 6 == 0 ? Nasty(rng) : 0.5;
    msg.options.free_prefix = rng() % 2;
    msg.options.use_cache = rng() % 2;
    msg.deadline_s = rng() % 6 == 0 ? Nasty(rng) : 0.0;
    msg.stream = rng() % 2;
    msg.dof = rng() % 8 == 0 ? static_cast<uint32_t>(rng() % 64) : static_cast<uint32_t>(scene.dof());
    const size_t npaths = rng() % 6;
    q.resize(npaths);
    paths.resize(npaths);
    for (size_t i = 0; i < npaths; ++i) {
      const size_t waypoints = rng() % 5;
      size_t len = waypoints * scene.dof();
      if (rng() % 6 == 0) len = rng() % 40;
      for (size_t k = 0; k < len; ++k)
        q[i].push_back(rng() % 4 == 0 ? Nasty(rng) : std::uniform_real_distribution<double>(-1, 1)(rng));
      paths[i].q = {static_cast<uint32_t>(q[i].size()), static_cast<uint32_t>(q[i].size()), q[i].data(), false};
    }
    msg.paths = {static_cast<uint32_t>(paths.size()), static_cast<uint32_t>(paths.size()), paths.data(), false};
  }
};

TEST(IntakeFuzz, StrangersMessagesBecomeErrorsOrWellFormedResults) {
  const auto scene = std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene("demo")));
  CheckerPool pool({.threads = 1});
  server::IntakeLimits limits;
  limits.max_paths_per_request = 4;
  limits.max_waypoints_per_path = 3;
  limits.max_values_per_request = 100;
  std::mt19937_64 rng(20261216);
  const int n = 400 * test::SampleScale();
  size_t rejected = 0, paths_checked = 0, paths_invalid = 0;
  for (int trial = 0; trial < n; ++trial) {
    RandomMessage m(rng, *scene);
    auto header = server::ParseHeader(m.msg, "fuzz-server");
    if (auto* e = std::get_if<RequestError>(&header)) {
      ASSERT_NE(e->code, ErrorCode::kOk);
      ASSERT_TRUE(IsValidUtf8(e->message));
      ++rejected;
      continue;
    }
    const RequestHeader& h = std::get<RequestHeader>(header);
    if (!(h.scene == scene->id())) {
      ++rejected;  // the daemon answers unknown_scene
      continue;
    }
    auto decoded = server::DecodeRequest(m.msg, h, *scene, limits);
    if (auto* e = std::get_if<RequestError>(&decoded)) {
      ASSERT_NE(e->code, ErrorCode::kOk) << trial;
      ASSERT_FALSE(e->message.empty()) << trial;
      ++rejected;
      continue;
    }
    DecodedRequest& d = std::get<DecodedRequest>(decoded);
    ASSERT_EQ(d.results.size(), m.msg.paths._length) << trial;
    ASSERT_EQ(d.index.size(), d.request.paths.size()) << trial;
    ASSERT_TRUE(std::isfinite(d.deadline_s) && d.deadline_s > 0 && d.deadline_s <= limits.max_deadline_s);
    const auto results = pool.Check(scene, d.request);
    ASSERT_EQ(results.size(), d.request.paths.size());
    for (size_t k = 0; k < results.size(); ++k) d.results[d.index[k]] = results[k];
    for (const CheckResult& r : d.results) {
      ASSERT_GE(static_cast<int>(r.verdict), 0);
      ASSERT_LE(static_cast<int>(r.verdict), 3);
      ASSERT_TRUE(IsValidUtf8(r.message));
      ASSERT_EQ(r.witness.has_value(), r.verdict == Verdict::kColliding) << trial;
      if (r.verdict == Verdict::kInvalid) {
        ASSERT_TRUE(r.error == ErrorCode::kInvalidArgument || r.error == ErrorCode::kTooLarge) << r.message;
      }
      if (r.verdict != Verdict::kFree && r.verdict != Verdict::kColliding) {
        ASSERT_FALSE(r.message.empty());
      }
      paths_checked += r.verdict != Verdict::kInvalid;
      paths_invalid += r.verdict == Verdict::kInvalid;
    }
    // The answer goes back out: it must encode.
    wire::ResultMessage out("fuzz", m.msg.request_id, "fuzz-server", true);
    std::vector<std::string> names;
    for (size_t i = 0; i < scene->objects().size(); ++i) names.emplace_back(scene->object_name(i));
    for (uint32_t i = 0; i < d.results.size(); ++i) out.AddPath(i, d.results[i], &names);
    ASSERT_NE(out.Finish(), nullptr);
  }
  std::printf("intake fuzz: %d messages, %zu rejected as a whole, %zu paths checked, %zu paths invalid, 0 crashes\n", n,
              rejected, paths_checked, paths_invalid);
  EXPECT_GT(rejected, 0u);
  EXPECT_GT(paths_checked, 0u);
  EXPECT_GT(paths_invalid, 0u);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Mutate(std::string& bytes, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !bytes.empty(); ++e) {
    const size_t at = rng() % bytes.size();
    switch (rng() % 5) {
      case 0:
        bytes[at] = static_cast<char>(rng());
        break;  // any byte
      case 1:
        bytes[at] = static_cast<char>(0x80 | (rng() & 0x7f));
        break;  // not UTF-8 alone
      case 2:
        bytes.erase(at, 1 + rng() % 16);
        break;  // cut
      case 3:
        bytes.insert(at, bytes.substr(rng() % bytes.size(), 1 + rng() % 24));
        break;  // repeat
      case 4:
        bytes.insert(at, "\xe9\xff\x00<>\"'&{}[]:-", 1 + rng() % 13);
        break;  // hostile tokens
    }
  }
}

TEST(IntakeFuzz, MutatedBundlesLoadOrFailWithATypedError) {
  // Seed corpus: scene files with URDFs, SRDFs, meshes and package:// references, and the
  // Latin-1 inputs that once aborted the CLI (invalid UTF-8 in names and messages).
  std::vector<SceneBundle> corpus;
  for (const std::string f : {"scenes/two_arms.yaml", "scenes/one_arm.json", "urdf/arm3r.urdf",
                              "urdf/latin1_names.urdf", "urdf/bad_latin1_mesh.urdf", "urdf/prismatic_mimic.urdf"}) {
    try {
      corpus.push_back(BundleScene(test::DataPath(f), f == "urdf/arm3r.urdf" ? test::DataPath("urdf/arm3r.srdf") : ""));
    } catch (const InputError&) {
      // A bad seed (e.g. its mesh is missing): bundle its text alone.
      SceneBundle b;
      b.entry = "seed/" + f.substr(f.find('/') + 1);
      b.files.push_back({b.entry, ReadFile(test::DataPath(f))});
      corpus.push_back(b);
    }
  }
  std::mt19937_64 rng(42);
  const int n = 300 * test::SampleScale();
  size_t loaded = 0, typed_errors = 0;
  for (int trial = 0; trial < n; ++trial) {
    SceneBundle b = corpus[rng() % corpus.size()];
    BundleFile& f = b.files[rng() % b.files.size()];
    Mutate(f.bytes, rng);
    if (rng() % 10 == 0) Mutate(f.path, rng);  // hostile paths too
    try {
      const SceneDescription d = LoadSceneBundle(b);
      const CompiledScene c = CompileScene(d);
      ASSERT_TRUE(c.valid());
      for (size_t i = 0; i < c.objects().size(); ++i) ASSERT_TRUE(IsValidUtf8(c.object_name(i))) << trial;
      ++loaded;
    } catch (const InputError& e) {
      ASSERT_TRUE(IsValidUtf8(e.what())) << trial;
      ++typed_errors;
    }
    // Anything else (std::exception from deep inside a parser, a crash) fails the test.
  }
  std::printf("bundle fuzz: %d mutated bundles, %zu loaded, %zu typed errors, 0 crashes\n", n, loaded, typed_errors);
  EXPECT_GT(typed_errors, 0u);
}

}  // namespace
}  // namespace adcc
