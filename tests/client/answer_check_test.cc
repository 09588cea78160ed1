// What a client believes of peers (client/include/adcc/client/detail/answer_check.h, placement.h,
// wire::FromWire of scene info): a faulty or hostile server's answers are taken only as far
// as they are consistent, and never read free by accident.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "adcc/client/detail/answer_check.h"
#include "adcc/client/detail/placement.h"
#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/scene_info.h"

namespace adcc {
namespace {

using client_detail::CheckedAnswer;

std::vector<Config> Path3(Eigen::Index dof) {  // two segments
  return {Config::Zero(dof), Config::Constant(dof, 0.1), Config::Constant(dof, 0.2)};
}

CheckResult Decided(Verdict v) {
  CheckResult r;
  r.verdict = v;
  r.error = ErrorCode::kOk;
  if (v == Verdict::kColliding) r.witness = Witness{0.25, 1, Config::Constant(3, 0.125), 0, 1};
  return r;
}

void ExpectDistrusted(const CheckResult& r, const std::string& problem) {
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.error, ErrorCode::kInternal);
  EXPECT_EQ(r.free_prefix, 0.0);
  EXPECT_FALSE(r.witness.has_value());
  EXPECT_NE(r.message.find("server s1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(problem), std::string::npos) << r.message;
}

TEST(AnswerCheck, ConsistentAnswersPassWithTheirPrefixNormalised) {
  CheckResult free = Decided(Verdict::kFree);
  free.free_prefix = 0.5;  // a free path is certified in full, whatever the peer says
  EXPECT_EQ(CheckedAnswer(free, Path3(3), "s1").verdict, Verdict::kFree);
  EXPECT_EQ(CheckedAnswer(free, Path3(3), "s1").free_prefix, 2.0);
  CheckResult hit = Decided(Verdict::kColliding);
  hit.free_prefix = 1.2;  // up to the witness at 1.25
  const CheckResult got = CheckedAnswer(hit, Path3(3), "s1");
  EXPECT_EQ(got.verdict, Verdict::kColliding);
  EXPECT_EQ(got.free_prefix, 1.2);
  ASSERT_TRUE(got.witness.has_value());
  for (double claimed :
       {1.5, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    hit.free_prefix = claimed;  // past the witness, or not a number: nothing is certified
    EXPECT_EQ(CheckedAnswer(hit, Path3(3), "s1").free_prefix, 0.0) << claimed;
  }
  CheckResult undecided;
  undecided.error = ErrorCode::kBudgetExhausted;
  undecided.free_prefix = 2.0;
  EXPECT_EQ(CheckedAnswer(undecided, Path3(3), "s1").verdict, Verdict::kUndecided);
  EXPECT_EQ(CheckedAnswer(undecided, Path3(3), "s1").error, ErrorCode::kBudgetExhausted);
  EXPECT_EQ(CheckedAnswer(undecided, Path3(3), "s1").free_prefix, 0.0);
}

TEST(AnswerCheck, InconsistentAnswersAreUndecidedNeverFree) {
  CheckResult free_with_error = Decided(Verdict::kFree);
  free_with_error.error = ErrorCode::kBudgetExhausted;
  ExpectDistrusted(CheckedAnswer(free_with_error, Path3(3), "s1"), "error code");
  CheckResult free_with_witness = Decided(Verdict::kColliding);
  free_with_witness.verdict = Verdict::kFree;
  ExpectDistrusted(CheckedAnswer(free_with_witness, Path3(3), "s1"), "witness");
  CheckResult hit_without_witness = Decided(Verdict::kColliding);
  hit_without_witness.witness.reset();
  ExpectDistrusted(CheckedAnswer(hit_without_witness, Path3(3), "s1"), "witness");
  for (auto spoil : std::vector<std::function<void(Witness&)>>{
           [](Witness& w) { w.segment = 2; }, [](Witness& w) { w.segment = -1; }, [](Witness& w) { w.t = 1.5; },
           [](Witness& w) { w.t = std::numeric_limits<double>::quiet_NaN(); },
           [](Witness& w) { w.q = Config::Zero(2); },
           [](Witness& w) { w.q[1] = std::numeric_limits<double>::infinity(); }}) {
    CheckResult hit = Decided(Verdict::kColliding);
    spoil(*hit.witness);
    ExpectDistrusted(CheckedAnswer(hit, Path3(3), "s1"), "witness");
  }
  ExpectDistrusted(CheckedAnswer(Decided(Verdict::kFree), {Config::Zero(3)}, "s1"), "fewer than 2 waypoints");
  // An invalid path stays invalid (the server's message is kept).
  CheckResult invalid;
  invalid.verdict = Verdict::kInvalid;
  invalid.error = ErrorCode::kInvalidArgument;
  invalid.message = "path 0: 1 waypoint(s)";
  EXPECT_EQ(CheckedAnswer(invalid, {Config::Zero(3)}, "s1").verdict, Verdict::kInvalid);
  EXPECT_EQ(CheckedAnswer(invalid, {Config::Zero(3)}, "s1").message, invalid.message);
}

TEST(AnswerCheck, AnAbsurdCapacityDrawsNoMoreThanTheCap) {
  using client_detail::ServerLoad;
  const std::vector<ServerLoad> s = {{"real", true, 4, 0, 0, true}, {"absurd", true, 0xffffffffu, 0, 0, true}};
  const auto c = client_detail::Candidates(s, {});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].second, double(client_detail::kMaxWorkers));
  // Queued and running counts that would wrap a 32-bit sum read as a full queue, not an empty one.
  const std::vector<ServerLoad> wrap = {{"w", true, 2, 0xffffffffu, 1, true}};
  EXPECT_LT(client_detail::Candidates(wrap, {})[0].second, 1e-6);
}

TEST(AnswerCheck, SceneInfoWhoseLengthsDisagreeIsRefusedNamingTheField) {
  const CompiledScene scene = CompileScene(MakeBuiltinScene("demo"));
  const wire::SceneInfoMessage good(scene, 0);
  EXPECT_EQ(wire::FromWire(*good.get(), "s1").dof(), scene.dof());
  auto refused = [&](const std::function<void(adcc_wire_SceneInfo&)>& spoil, const std::string& field) {
    adcc_wire_SceneInfo w = *good.get();  // shallow: the sequences still point into `good`
    std::vector<double> lower(w.lower._buffer, w.lower._buffer + w.lower._length);
    std::vector<double> upper(w.upper._buffer, w.upper._buffer + w.upper._length);
    w.lower._buffer = lower.data();
    w.upper._buffer = upper.data();
    spoil(w);
    try {
      wire::FromWire(w, "s1");
      ADD_FAILURE() << field << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("server s1"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused([](adcc_wire_SceneInfo& w) { --w.joint_names._length; }, "joint_names");
  refused([](adcc_wire_SceneInfo& w) { --w.lower._length; }, "lower");
  refused([](adcc_wire_SceneInfo& w) { ++w.dof; }, "joint_names");
  refused([](adcc_wire_SceneInfo& w) { w.lower._buffer[0] = std::numeric_limits<double>::quiet_NaN(); },
          "lower/upper 0");
  refused(
      [](adcc_wire_SceneInfo& w) {
        w.lower._buffer[1] = 1.0;
        w.upper._buffer[1] = 0.5;
      },
      "lower/upper 1");
  refused([](adcc_wire_SceneInfo& w) { w.scene_id[0] = 'z'; }, "scene_id");
}

// A peer's text reaches Python's str (UnicodeDecodeError on invalid bytes) and JSON writers:
// it is made valid UTF-8 where the client reads it, and a valid text is kept as sent.
TEST(AnswerCheck, APeersTextIsReadAsValidUtf8) {
  std::string message = "bad \xff\xfe bytes, caf\xc3\xa9";
  adcc_wire_PathResult w{};
  w.verdict = static_cast<int32_t>(Verdict::kUndecided);
  w.error = static_cast<int32_t>(ErrorCode::kInternal);
  w.message = message.data();
  const CheckResult r = wire::FromWire(w);
  EXPECT_TRUE(IsValidUtf8(r.message)) << r.message;
  EXPECT_EQ(r.message.rfind("bad ", 0), 0u) << r.message;
  EXPECT_NE(r.message.find(" bytes, caf\xc3\xa9"), std::string::npos) << r.message;
  w.message = nullptr;
  EXPECT_EQ(wire::FromWire(w).message, "");
  EXPECT_EQ(wire::PeerString(nullptr), "");
  const char with_nul[8] = {'o', 'k', '\x80', '\0', 'x', 'x', 'x', 'x'};
  EXPECT_EQ(wire::PeerText(with_nul), "ok\xef\xbf\xbd");  // U+FFFD, up to the NUL
  const char full[4] = {'a', 'b', '\xff', 'c'};              // no NUL: read up to the bound
  EXPECT_EQ(wire::PeerText(full), "ab\xef\xbf\xbd" "c");
  // Ids are keys sent back byte for byte: kept exactly, or refused, never rewritten.
  const char id[6] = "s1-42";
  EXPECT_EQ(wire::PeerId(id), std::optional<std::string>("s1-42"));
  EXPECT_EQ(wire::PeerId(full), std::nullopt);

  const CompiledScene scene = CompileScene(MakeBuiltinScene("demo"));
  const wire::SceneInfoMessage good(scene, 0);
  adcc_wire_SceneInfo info = *good.get();  // shallow; only fixed-size arrays are changed below
  std::vector<std::array<char, sizeof(info.joint_names._buffer[0])>> joints(info.joint_names._length);
  std::memcpy(joints.data(), info.joint_names._buffer, joints.size() * joints[0].size());
  info.joint_names._buffer = reinterpret_cast<decltype(info.joint_names._buffer)>(joints.data());
  joints[0][0] = '\xc0';  // an overlong lead byte: never valid
  info.name[1] = '\xff';
  const RemoteScene remote = wire::FromWire(info, "s1");
  EXPECT_TRUE(IsValidUtf8(remote.name)) << remote.name;
  ASSERT_EQ(remote.joint_names.size(), static_cast<size_t>(scene.dof()));
  for (const std::string& n : remote.joint_names) EXPECT_TRUE(IsValidUtf8(n)) << n;
  EXPECT_EQ(remote.joint_names[1], scene.dof_name(1));  // valid names stay as they are
}

}  // namespace
}  // namespace adcc
