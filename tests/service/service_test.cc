// Integration tests of adccd + adcc::Client on loopback: each test starts its own daemon
// with a private DDS domain id and shared-memory prefix, and stops it at the end.
#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <future>
#include <limits>
#include <map>
#include <random>
#include <thread>

#include "adcc/checker/checker_pool.h"
#include "adcc/checker/segment_sampler.h"
#include "adcc/core/errors.h"
#include "adcc/core/utf8.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "test_util.h"
#include "adcc/wire/convert.h"
#include "adcc/wire/dds.h"
#include "adcc/wire/scene_info.h"
#include "service/daemon_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;

std::shared_ptr<const CompiledScene> Builtin(const std::string& name) {
  return std::make_shared<const CompiledScene>(CompileScene(MakeBuiltinScene(name)));
}

std::vector<std::pair<Config, Config>> Segments(const std::shared_ptr<const CompiledScene>& scene, size_t n,
                                                uint64_t seed, SegmentKind kind = SegmentKind::kAny) {
  SegmentSamplerOptions so;
  so.seed = seed;
  so.kind = kind;
  return SampleSegments(DynamicChecker(scene), n, so);
}

void ExpectSameResults(const std::vector<CheckResult>& remote, const std::vector<CheckResult>& local) {
  ASSERT_EQ(remote.size(), local.size());
  for (size_t i = 0; i < local.size(); ++i) {
    EXPECT_EQ(remote[i].verdict, local[i].verdict) << "path " << i;
    EXPECT_EQ(remote[i].error, local[i].error) << "path " << i;
    EXPECT_EQ(remote[i].free_prefix, local[i].free_prefix) << "path " << i;
    EXPECT_EQ(remote[i].witness.has_value(), local[i].witness.has_value()) << "path " << i;
    if (remote[i].witness && local[i].witness) {
      EXPECT_EQ(remote[i].witness->t, local[i].witness->t);
      EXPECT_EQ(remote[i].witness->segment, local[i].witness->segment);
      EXPECT_EQ(remote[i].witness->a, local[i].witness->a);
      EXPECT_EQ(remote[i].witness->b, local[i].witness->b);
      EXPECT_EQ(remote[i].witness->q, local[i].witness->q);
    }
    EXPECT_EQ(remote[i].stats.bv_tests, local[i].stats.bv_tests) << "path " << i;
  }
}

/// Paths whose remote answer differs from the in-process one (thread-safe: no gtest asserts),
/// or 1 when the request failed as a whole.
int Mismatches(const BatchResult& remote, const std::vector<CheckResult>& local) {
  if (remote.error != ErrorCode::kOk || remote.paths.size() != local.size()) return 1;
  int n = 0;
  for (size_t i = 0; i < local.size(); ++i)
    n += remote.paths[i].verdict != local[i].verdict || remote.paths[i].stats.bv_tests != local[i].stats.bv_tests;
  return n;
}

struct ServiceTest : ::testing::Test {
  void TearDown() override {
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  std::unique_ptr<test::Daemon> daemon;
};

TEST_F(ServiceTest, RemoteVerdictsEqualInProcessForEveryMethod) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2"});
  Client client(daemon->client_options());
  const RemoteScene remote = client.UploadScene("builtin:demo");
  const auto scene = Builtin("demo");
  ASSERT_EQ(remote.id, scene->id()) << "the server compiles the same blob as this process";
  EXPECT_EQ(remote.dof(), scene->dof());
  EXPECT_EQ(remote.object_names.size(), scene->objects().size());

  auto segs = Segments(scene, 30, 3, SegmentKind::kAny);
  auto colliding = Segments(scene, 10, 4, SegmentKind::kColliding);
  segs.insert(segs.end(), colliding.begin(), colliding.end());
  CheckerPool pool({.threads = 1});
  for (CheckMethod m : {CheckMethod::kAdaptive, CheckMethod::kRefined, CheckMethod::kFixed}) {
    CheckOptions o;
    o.method = m;
    o.use_cache = false;
    CheckRequest request = SegmentRequest(segs, o, scene->id());
    // Two paths of several waypoints too.
    request.paths.push_back({segs[0].first, segs[0].second, segs[1].second, segs[2].second});
    request.paths.push_back({segs[31].first, segs[31].second, segs[32].first});
    const BatchResult r = client.Check(request);
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
    SCOPED_TRACE(CheckMethodName(m));
    ExpectSameResults(r.paths, pool.Check(scene, request));
    size_t coll = 0;
    for (const auto& p : r.paths) coll += p.verdict == Verdict::kColliding ? 1 : 0;
    EXPECT_GE(coll, 10u);
  }
}

TEST_F(ServiceTest, StreamsEachPathThenOneFinalMessage) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");
  CheckOptions o;
  o.use_cache = false;
  const CheckRequest request = SegmentRequest(Segments(scene, 40, 5), o, scene->id());
  std::mutex m;
  std::vector<int> seen(40, 0);
  CallOptions call;
  call.on_path = [&](size_t i, const CheckResult&) {
    std::lock_guard<std::mutex> lock(m);
    if (i < seen.size()) ++seen[i];
  };
  const BatchResult r = client.Check(request, call);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), 40u);
  // Streamed messages precede the final one on one reliable writer: all are in by now.
  std::lock_guard<std::mutex> lock(m);
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "path " << i;
}

// A share that nothing streams (here: refused, the scene unknown to the server; under load: paths
// the daemon shed) still reaches on_path once per path, from its final, before the result.
TEST_F(ServiceTest, OnPathSeesEveryPathOnceEvenWhenNothingWasStreamed) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");  // compiled here only: the daemon does not hold it
  const CheckRequest request = SegmentRequest(Segments(scene, 12, 7), {}, scene->id());
  std::mutex m;
  std::vector<int> seen(12, 0);
  std::vector<Verdict> verdicts(12, Verdict::kFree);
  CallOptions call;
  call.on_path = [&](size_t i, const CheckResult& r) {
    std::lock_guard<std::mutex> lock(m);
    if (i >= seen.size()) return;
    ++seen[i];
    verdicts[i] = r.verdict;
  };
  const BatchResult r = client.Check(request, call);
  EXPECT_EQ(r.error, ErrorCode::kUnknownScene) << r.message;
  std::lock_guard<std::mutex> lock(m);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i], 1) << "path " << i;
    EXPECT_EQ(verdicts[i], Verdict::kUndecided) << "path " << i;
  }
}

TEST_F(ServiceTest, RestartedDaemonReattachesScenesWithoutCompiling) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  {
    Client client(daemon->client_options());
    const auto r = client.Check(SegmentRequest(Segments(scene, 5, 6), {}, scene->id()));
    ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  }
  ASSERT_TRUE(daemon->WaitForLog("scene_preloaded", 5s));
  daemon->Stop(SIGKILL);  // a crash: nothing is cleaned up
  // Restart without --preload: the scene must come from shared memory.
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "1"});
  Client client(daemon->client_options());
  ASSERT_TRUE(daemon->WaitForLog("\"event\":\"scene_attached\"", 10s)) << daemon->log();
  const std::string log = daemon->log();
  EXPECT_NE(log.find(scene->id().hex()), std::string::npos);
  // Asked by id alone (no upload), the restarted daemon answers.
  const auto r = client.Check(SegmentRequest(Segments(scene, 5, 7), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_EQ(r.paths.size(), 5u);
  // An upload of the same scene is recognised, not recompiled.
  const RemoteScene again = client.UploadScene("builtin:demo");
  EXPECT_EQ(again.id, scene->id());
  EXPECT_EQ(again.state, 1) << "attached from shared memory";
}

TEST_F(ServiceTest, CorruptOrForeignSegmentsAreNeverTrusted) {
  const auto scene = Builtin("demo");
  const std::string prefix = test::PrivatePrefix();
  // A segment named after the demo scene's id whose blob has one flipped byte, and a second
  // with the right bytes but world-readable.
  {
    server::SceneStore store({prefix});
    store.Publish(*scene);
  }
  const std::string name = server::SceneStore::SegmentName(prefix, scene->id());
  {
    const int fd = shm_open(name.c_str(), O_RDWR, 0);
    ASSERT_GE(fd, 0);
    struct stat st;
    fstat(fd, &st);
    auto* p = static_cast<unsigned char*>(mmap(nullptr, st.st_size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
    p[st.st_size - 10] ^= 0x5a;
    munmap(p, st.st_size);
    close(fd);
  }
  SceneId other = scene->id();
  other.bytes[0] ^= 1;
  const std::string wrong_name = server::SceneStore::SegmentName(prefix, other);
  {
    const int fd = shm_open(wrong_name.c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    fchmod(fd, 0644);
    ASSERT_EQ(ftruncate(fd, 4096), 0);
    close(fd);
  }
  const auto listed = server::SceneStore::ListSegments(prefix);
  ASSERT_EQ(listed.size(), 2u);
  for (const auto& s : listed) EXPECT_FALSE(s.valid) << s.name;

  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  ASSERT_TRUE(daemon->WaitForLog("segment_rejected", 5s));
  const std::string log = daemon->log();
  EXPECT_NE(log.find("not owner-only"), std::string::npos) << log;
  EXPECT_NE(log.find("invalid blob"), std::string::npos) << log;
  const auto r = client.Check(SegmentRequest(Segments(scene, 2, 8), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kUnknownScene) << "a corrupt segment must not be served";
  // An upload replaces the corrupt segment with a valid one.
  const RemoteScene up = client.UploadScene("builtin:demo");
  EXPECT_EQ(up.id, scene->id());
  EXPECT_EQ(client.Check(SegmentRequest(Segments(scene, 2, 9), {}, scene->id())).error, ErrorCode::kOk);
}

TEST_F(ServiceTest, BadInputGetsItsErrorAndTheDaemonKeepsServing) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo", "--max-paths", "50"});
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");
  const auto segs = Segments(scene, 4, 10);
  auto good = [&] {
    const auto r = client.Check(SegmentRequest(segs, {}, scene->id()));
    EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
    EXPECT_EQ(r.paths.size(), segs.size());
  };

  SceneId unknown = scene->id();
  unknown.bytes[5] ^= 0xff;
  auto r = client.Check(SegmentRequest(segs, {}, unknown));
  EXPECT_EQ(r.error, ErrorCode::kUnknownScene);
  EXPECT_NE(r.message.find(unknown.hex()), std::string::npos) << r.message;
  good();

  CheckRequest wrong_dof = SegmentRequest(segs, {}, scene->id());
  for (auto& p : wrong_dof.paths)
    for (auto& q : p) q.conservativeResize(q.size() + 1);
  r = client.Check(wrong_dof);
  EXPECT_EQ(r.error, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.message.find("dof"), std::string::npos) << r.message;
  good();

  CheckRequest per_path = SegmentRequest(segs, {}, scene->id());
  per_path.paths[1][0][2] = std::numeric_limits<double>::quiet_NaN();
  per_path.paths[2][1][0] = std::numeric_limits<double>::infinity();
  per_path.paths[3] = {per_path.paths[3][0]};  // one waypoint: not a path
  r = client.Check(per_path);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), 4u);
  EXPECT_NE(r.paths[0].verdict, Verdict::kInvalid);
  for (int i : {1, 2, 3}) {
    EXPECT_EQ(r.paths[i].verdict, Verdict::kInvalid) << i;
    EXPECT_EQ(r.paths[i].error, ErrorCode::kInvalidArgument) << i;
  }
  EXPECT_NE(r.paths[1].message.find("not finite"), std::string::npos) << r.paths[1].message;
  EXPECT_NE(r.paths[3].message.find("waypoint"), std::string::npos) << r.paths[3].message;
  good();

  r = client.Check(SegmentRequest(Segments(scene, 51, 11), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kTooLarge);
  EXPECT_NE(r.message.find("51"), std::string::npos) << r.message;
  good();

  CheckOptions bad_eps;
  bad_eps.epsilon = -1;
  r = client.Check(SegmentRequest(segs, bad_eps, scene->id()));
  ASSERT_EQ(r.error, ErrorCode::kOk);
  ASSERT_EQ(r.paths.size(), segs.size());
  for (const auto& p : r.paths) EXPECT_EQ(p.verdict, Verdict::kInvalid);
  good();

  CallOptions neg;
  neg.deadline = std::chrono::duration<double>(-1.0);
  r = client.Check(SegmentRequest(segs, {}, scene->id()), neg);
  EXPECT_EQ(r.error, ErrorCode::kInvalidArgument) << r.message;
  good();

  EXPECT_THROW(client.UploadScene("builtin:no_such_scene"), InputError) << "a local error, before anything is sent";
  // A bundle the server cannot load: a scene file naming a mesh whose bytes are garbage.
  SceneBundle garbage;
  garbage.entry = "cell/scene.yaml";
  garbage.files = {{"cell/scene.yaml", "obstacles:\n  - name: rock\n    mesh: {file: rock.stl}\n"},
                   {"cell/rock.stl", std::string(300, '\x7f')}};
  try {
    client.UploadBundle(garbage);
    ADD_FAILURE() << "a garbage mesh compiled";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kSceneInvalid) << e.what();
    EXPECT_NE(std::string(e.what()).find("rock.stl"), std::string::npos) << e.what();
  }
  SceneBundle escape = garbage;
  escape.files[1].path = "../etc/rock.stl";
  EXPECT_THROW(client.UploadBundle(escape), ClientError);
  good();
}

TEST_F(ServiceTest, RawPeerGetsVersionErrorsAndOneAnswerPerRequestId) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  Client client(daemon->client_options());  // waits for the daemon
  // A raw DDS peer speaking version 99.
  wire::Entity pp = wire::CreateParticipant(daemon->client_options().dds);  // the same process-wide domain
  wire::Entity t_req = wire::CreateTopic(pp, &adcc_wire_CheckRequest_desc, wire::topics::kCheckRequest);
  wire::Entity t_res = wire::CreateTopic(pp, &adcc_wire_CheckResult_desc, wire::topics::kCheckResult);
  const wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
  wire::Entity w(wire::Check(dds_create_writer(pp.get(), t_req.get(), q.get(), nullptr), "writer"));
  // Answers come in the client's answer partition (and, for a protocol mismatch, the default).
  wire::Entity sub = wire::CreateSubscriber(pp, std::vector<std::string>{wire::AnswerPartition("raw-peer", false), ""});
  wire::Entity rd(wire::Check(dds_create_reader(sub.get(), t_res.get(), q.get(), nullptr), "reader"));
  ASSERT_TRUE(wire::WaitMatched(w.get(), true, 1, 10s));
  ASSERT_TRUE(wire::WaitMatched(rd.get(), false, 1, 10s));
  const auto scene = Builtin("demo");
  wire::RequestMessage m("raw-peer", 42, "", SegmentRequest(Segments(scene, 2, 12), {}, scene->id()), 0, false);
  m.get()->protocol_version = 99;
  ASSERT_GE(dds_write(w.get(), m.get()), 0);
  bool answered = false;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!answered && std::chrono::steady_clock::now() < until) {
    void* buf[4] = {nullptr};
    dds_sample_info_t info[4];
    const int n = dds_take(rd.get(), buf, info, 4, 4);
    for (int i = 0; i < n; ++i) {
      const auto* s = static_cast<const adcc_wire_CheckResult*>(buf[i]);
      if (!info[i].valid_data || wire::FromBounded(s->client_id) != "raw-peer") continue;
      answered = true;
      EXPECT_TRUE(s->final);
      EXPECT_EQ(s->request_id, 42u);
      EXPECT_EQ(s->error, static_cast<int32_t>(ErrorCode::kProtocolMismatch));
      const std::string msg = s->message;
      EXPECT_NE(msg.find("99"), std::string::npos) << msg;
      EXPECT_NE(msg.find("version " + std::to_string(wire::kProtocolVersion)), std::string::npos) << msg;
    }
    if (n > 0) dds_return_loan(rd.get(), buf, n);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(answered);
  EXPECT_EQ(client.Check(SegmentRequest(Segments(scene, 2, 13), {}, scene->id())).error, ErrorCode::kOk);

  // A re-sent request id is answered with the same final message, not checked again.
  wire::RequestMessage ok("raw-peer", 43, "", SegmentRequest(Segments(scene, 4, 26), {}, scene->id()), 0, false);
  std::vector<std::vector<int32_t>> finals;  // verdicts of each final for request 43
  auto collect = [&](size_t want) {
    const auto stop = std::chrono::steady_clock::now() + 10s;
    while (finals.size() < want && std::chrono::steady_clock::now() < stop) {
      void* buf[4] = {nullptr};
      dds_sample_info_t info[4];
      const int n = dds_take(rd.get(), buf, info, 4, 4);
      for (int i = 0; i < n; ++i) {
        const auto* r = static_cast<const adcc_wire_CheckResult*>(buf[i]);
        if (!info[i].valid_data || r->request_id != 43 || !r->final) continue;
        std::vector<int32_t> v;
        for (uint32_t k = 0; k < r->paths._length; ++k) v.push_back(r->paths._buffer[k].verdict);
        finals.push_back(v);
      }
      if (n > 0) dds_return_loan(rd.get(), buf, n);
      std::this_thread::sleep_for(5ms);
    }
  };
  ASSERT_GE(dds_write(w.get(), ok.get()), 0);
  collect(1);
  ASSERT_GE(dds_write(w.get(), ok.get()), 0);
  collect(2);
  ASSERT_EQ(finals.size(), 2u);
  EXPECT_EQ(finals[0], finals[1]);
  EXPECT_EQ(finals[0].size(), 4u);
  ASSERT_TRUE(daemon->WaitForLog("\"answered\":true", 2s)) << daemon->log();
  const std::string log = daemon->log();
  size_t done_43 = 0;
  for (size_t at = log.find("\"request_done\""); at != std::string::npos; at = log.find("\"request_done\"", at + 1))
    done_43 += log.compare(log.find("\"request\":", at) + 10, 3, "43,") == 0 ? 1 : 0;
  EXPECT_EQ(done_43, 1u) << "checked once";
}

// Answers come from peers, which are not trusted. A peer that is not the server a share went
// to is not heard at all; the server's own final must account for every path it was sent, and
// one that answers "ok" while leaving paths out leaves them undecided, never free.
TEST_F(ServiceTest, AnswersFromOtherPeersOrLeavingPathsOutAreNeverFree) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  Client client(daemon->client_options());
  ASSERT_EQ(client.Servers().size(), 1u);
  const std::string server_id = client.Servers()[0].id;
  // A raw peer that reads requests (the default partition: no security) and forges finals.
  wire::Entity pp = wire::CreateParticipant(daemon->client_options().dds);
  wire::Entity t_req = wire::CreateTopic(pp, &adcc_wire_CheckRequest_desc, wire::topics::kCheckRequest);
  wire::Entity t_res = wire::CreateTopic(pp, &adcc_wire_CheckResult_desc, wire::topics::kCheckResult);
  const wire::Qos q = wire::MakeQos(wire::QosKind::kCommand);
  wire::Entity rd(wire::Check(dds_create_reader(pp.get(), t_req.get(), q.get(), nullptr), "reader"));
  std::atomic<bool> stop{false};
  std::atomic<int> forged{0};
  std::thread forger([&] {
    std::unique_ptr<wire::Entity> pub, w;  // in the client's answer partition
    while (!stop) {
      void* buf[4] = {nullptr};
      dds_sample_info_t info[4];
      const int n = dds_take(rd.get(), buf, info, 4, 4);
      for (int i = 0; i < n; ++i) {
        const auto* r = static_cast<const adcc_wire_CheckRequest*>(buf[i]);
        if (!info[i].valid_data || r->paths._length < 2) continue;
        const std::string client_id = wire::FromBounded(r->client_id);
        if (!w) {
          pub = std::make_unique<wire::Entity>(wire::CreatePublisher(pp, wire::AnswerPartition(client_id, false)));
          w = std::make_unique<wire::Entity>(
              wire::Check(dds_create_writer(pub->get(), t_res.get(), q.get(), nullptr), "writer"));
          wire::WaitMatched(w->get(), true, 1, 10s);
        }
        // First a peer that was not asked answers every path free ...
        CheckResult free;
        free.verdict = Verdict::kFree;
        free.error = ErrorCode::kOk;
        free.free_prefix = 1.0;
        free.message = "forged by a peer that was not asked";
        wire::ResultMessage impostor(client_id, r->request_id, "impostor", true);
        for (uint32_t k = 0; k < r->paths._length; ++k) impostor.AddPath(k, free, nullptr);
        impostor.SetTotals(r->paths._length, {});
        // ... then one posing as the server answers path 0 (colliding, so that it is recognisably
        // this peer's) and leaves the rest out.
        CheckResult hit;
        hit.verdict = Verdict::kColliding;
        hit.error = ErrorCode::kOk;
        hit.message = "forged";
        hit.witness = Witness{0.5, 0, Config::Zero(r->dof), 0, 1};
        wire::ResultMessage partial(client_id, r->request_id, server_id, true);
        partial.AddPath(0, hit, nullptr);
        partial.SetTotals(r->paths._length, {});
        if (dds_write(w->get(), impostor.Finish()) >= 0 && dds_write(w->get(), partial.Finish()) >= 0) ++forged;
      }
      if (n > 0) dds_return_loan(rd.get(), buf, n);
      std::this_thread::sleep_for(2ms);
    }
  });
  ASSERT_TRUE(wire::WaitMatched(rd.get(), false, 1, 10s));
  const auto scene = Builtin("demo");
  // Slow for the daemon (one thread, a fine fixed resolution), so that the forged finals come first.
  CheckOptions slow;
  slow.method = CheckMethod::kFixed;
  slow.delta = 1e-7;
  const BatchResult got = client.Check(SegmentRequest(Segments(scene, 6, 14), slow, scene->id()), {.deadline = 60s});
  stop = true;
  forger.join();
  ASSERT_EQ(forged.load(), 1);
  ASSERT_EQ(got.paths.size(), 6u);
  EXPECT_EQ(got.paths[0].verdict, Verdict::kColliding);
  EXPECT_EQ(got.paths[0].message, "forged") << "the daemon answered first: the test proves nothing";
  for (size_t i = 1; i < got.paths.size(); ++i) {
    EXPECT_EQ(got.paths[i].verdict, Verdict::kUndecided) << "path " << i << ": " << got.paths[i].message;
    EXPECT_EQ(got.paths[i].error, ErrorCode::kInternal) << "path " << i;
    EXPECT_NE(got.paths[i].message.find("left out"), std::string::npos) << got.paths[i].message;
    EXPECT_EQ(got.paths[i].free_prefix, 0.0);
  }
}

// A scene status from a peer is believed only as far as it is consistent: its key must name the
// scene it describes (else its disposal, which is by key, would never remove it), a key in upper
// case is the same scene, a server id that is not valid UTF-8 is no server's (adccd refuses such
// ids; the client would send it back rewritten), and the text reaches the caller as valid UTF-8
// (Python's str).
TEST_F(ServiceTest, ScenesAPeerAnnouncesAreKeyedByWhatTheyDescribe) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  wire::Entity pp = wire::CreateParticipant(daemon->client_options().dds);
  wire::Entity topic = wire::CreateTopic(pp, &adcc_wire_SceneStatus_desc, wire::topics::kSceneStatus);
  wire::Entity w = wire::CreateWriter(pp, topic, wire::QosKind::kDurable);
  ASSERT_TRUE(wire::WaitMatched(w.get(), true, 1, 10s));
  const wire::SceneInfoMessage demo(*Builtin("demo"), 0);
  auto status = [&](const std::string& server, const std::string& key, const std::string& described) {
    adcc_wire_SceneStatus st{};
    wire::CopyBounded(st.server_id, server);
    wire::CopyBounded(st.scene_id, key);
    st.info = *demo.get();  // shallow: its sequences point into `demo`
    wire::CopyBounded(st.info.scene_id, described);
    wire::CopyBounded(st.info.name, std::string("named \xc0 badly"));
    return st;
  };
  const SceneId bad_server = *SceneId::FromHex(std::string(64, '3'));
  const SceneId other = *SceneId::FromHex(std::string(64, '2'));
  const SceneId announced = *SceneId::FromHex(std::string(64, 'a'));
  adcc_wire_SceneStatus from_bad_id = status("peer \xff", bad_server.hex(), bad_server.hex());
  adcc_wire_SceneStatus mismatched = status("peer", std::string(64, '1'), other.hex());
  adcc_wire_SceneStatus upper = status("peer", std::string(64, 'A'), announced.hex());
  ASSERT_GE(dds_write(w.get(), &from_bad_id), 0);
  ASSERT_GE(dds_write(w.get(), &mismatched), 0);
  ASSERT_GE(dds_write(w.get(), &upper), 0);
  auto wait_for = [&](bool present) {
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (client.FindScene(announced).has_value() != present && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(10ms);
    return client.FindScene(announced);
  };
  const std::optional<RemoteScene> got = wait_for(true);
  ASSERT_TRUE(got.has_value()) << "the consistent status never arrived";
  EXPECT_EQ(got->server_id, "peer");
  EXPECT_TRUE(IsValidUtf8(got->name)) << got->name;
  EXPECT_EQ(got->dof(), Builtin("demo")->dof());
  ASSERT_GE(dds_dispose(w.get(), &upper), 0);
  EXPECT_FALSE(wait_for(false).has_value()) << "disposed under its upper-case key, the scene stayed";
  // Written before the disposal, one writer's samples long read by now: refused, not late.
  EXPECT_FALSE(client.FindScene(other).has_value()) << "a status whose key names another scene was kept";
  EXPECT_FALSE(client.FindScene(bad_server).has_value()) << "a server id that is not UTF-8 was kept";
}

// Server ids are keys the clients compare byte for byte and drop when they are not valid UTF-8:
// adccd refuses to start under such an id, naming the option.
TEST(ServiceStartup, AServerIdThatIsNotUtf8IsRefusedNamingTheOption) {
  test::Daemon daemon({"--server-id", "adccd-\xff"});
  ASSERT_TRUE(daemon.WaitForLog("startup_failed", 10s)) << daemon.log();
  EXPECT_NE(daemon.log().find("--server-id: not valid UTF-8"), std::string::npos) << daemon.log();
  const int status = daemon.Stop(0);  // signal 0: none, it exits by itself; its status
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
}

// The server remembers answered (client id, request id) pairs past a client's life: a process
// restarted under the same client id must get answers to its own requests, not its predecessor's.
TEST_F(ServiceTest, AClientRestartedUnderItsIdGetsItsOwnAnswers) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  DynamicChecker local(scene);
  std::vector<CheckRequest> batches;
  std::vector<std::vector<Verdict>> expected;
  for (uint64_t seed : {21, 22}) {
    batches.push_back(SegmentRequest(Segments(scene, 24, seed), {}, scene->id()));
    expected.emplace_back();
    CheckerWorkspace ws;
    for (const auto& p : batches.back().paths) expected.back().push_back(local.CheckPath(p, {}, ws).verdict);
  }
  ASSERT_NE(expected[0], expected[1]) << "the two batches must tell their answers apart";
  ClientOptions o = daemon->client_options();
  o.client_id = "planner-with-a-fixed-id";
  for (size_t life = 0; life < 2; ++life) {
    Client client(o);
    const BatchResult got = client.Check(batches[life]);
    ASSERT_EQ(got.paths.size(), expected[life].size());
    for (size_t i = 0; i < got.paths.size(); ++i)
      EXPECT_EQ(got.paths[i].verdict, expected[life][i]) << "life " << life << ", path " << i;
  }
}

TEST_F(ServiceTest, ConcurrentClientsGetOnlyTheirOwnResults) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  CheckerPool pool({.threads = 1});
  constexpr int kClients = 3, kRequests = 4;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c)
    threads.emplace_back([&, c] {
      Client client(daemon->client_options());
      for (int k = 0; k < kRequests; ++k) {
        CheckOptions o;
        o.use_cache = false;
        // Distinct sizes per client and request, so a foreign result could not pass.
        const CheckRequest req = SegmentRequest(Segments(scene, 5 + 3 * c + k, 100 * c + k), o, scene->id());
        failures += Mismatches(client.Check(req), pool.Check(scene, req));
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
}

TEST_F(ServiceTest, OneClientServesManyThreads) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  CheckerPool pool({.threads = 1});
  std::atomic<int> failures{0}, streamed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) {
        CheckOptions o;
        o.use_cache = false;
        const CheckRequest req =
            SegmentRequest(Segments(scene, 1 + (t * 7 + k) % 9, 1000 + 10 * t + k), o, scene->id());
        CallOptions call;
        if (k % 2 == 0) call.on_path = [&](size_t, const CheckResult&) { ++streamed; };
        failures += Mismatches(client.Check(req, call), pool.Check(scene, req));
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GT(streamed.load(), 0);
}

// A batch heavy enough to outlast the deadline and the cancel below (2 workers).
CheckRequest HeavyRequest(const std::shared_ptr<const CompiledScene>& scene, size_t n) {
  CheckOptions o;
  o.epsilon = 0;
  o.use_cache = false;
  return SegmentRequest(Segments(scene, n, 14), o, scene->id());
}

TEST_F(ServiceTest, DeadlineReturnsWhatIsDecided) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  CallOptions call;
  call.deadline = std::chrono::duration<double>(0.3);
  const auto t0 = std::chrono::steady_clock::now();
  const BatchResult r = client.Check(HeavyRequest(scene, 3000), call);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), 3000u);
  size_t decided = 0, late = 0;
  for (const auto& p : r.paths) {
    if (p.verdict == Verdict::kFree || p.verdict == Verdict::kColliding) ++decided;
    if (p.error == ErrorCode::kDeadlineExceeded) {
      ++late;
      EXPECT_EQ(p.verdict, Verdict::kUndecided);
    }
  }
  EXPECT_GT(decided, 0u);
  EXPECT_GT(late, 0u);
  EXPECT_EQ(decided + late, r.paths.size());
  EXPECT_LT(took, 10.0) << "the final message comes soon after the deadline";
}

TEST_F(ServiceTest, CancelStopsTheRestOfARequest) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  auto pending = client.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(300ms);
  client.Cancel(pending.request_id);
  ASSERT_EQ(pending.result.wait_for(10s), std::future_status::ready);
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  size_t cancelled = 0;
  for (const auto& p : r.paths) cancelled += p.error == ErrorCode::kCancelled ? 1 : 0;
  EXPECT_GT(cancelled, 0u);
  EXPECT_TRUE(daemon->WaitForLog("request_cancelled", 2s));
}

TEST_F(ServiceTest, OneSegmentIsNotQueuedBehindAnotherClientsBatch) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  Client big(daemon->client_options()), small(daemon->client_options());
  auto batch = big.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(200ms);
  CheckOptions o;
  o.use_cache = false;
  const auto t0 = std::chrono::steady_clock::now();
  const BatchResult probe = small.Check(SegmentRequest(Segments(scene, 1, 15), o, scene->id()));
  const double probe_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(probe.error, ErrorCode::kOk);
  const bool batch_still_running = batch.result.wait_for(0s) != std::future_status::ready;
  EXPECT_TRUE(batch_still_running) << "the probe must not wait for the batch (answered in " << probe_s << " s)";
  big.Cancel(batch.request_id);
  batch.result.wait_for(10s);
}

TEST_F(ServiceTest, KilledClientsWorkIsDroppedOthersAreServed) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c", "--log-level", "debug"});
  // The victim is another process: `adcc submit` of a long batch, killed mid-request.
  const std::string segfile = std::filesystem::temp_directory_path() / ("victim-" + std::to_string(getpid()) + ".txt");
  {
    const auto scene = Builtin("fig11c");
    std::ofstream f(segfile);
    for (const auto& [a, b] : Segments(scene, 6000, 16)) {
      for (int i = 0; i < a.size(); ++i) f << a[i] << ' ';
      for (int i = 0; i < b.size(); ++i) f << b[i] << ' ';
      f << '\n';
    }
  }
  const std::string cmd = std::string(ADCC_CLI_PATH) + " submit --scene builtin:fig11c --epsilon 0 --segments " +
                          segfile + " --domain " + std::to_string(daemon->domain()) +
                          " --lease 1 > /dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  int victim = 0;
  ASSERT_EQ(fscanf(p, "%d", &victim), 1);
  pclose(p);
  // Killed once its request is in (on a loaded machine that may be well after its upload).
  ASSERT_TRUE(daemon->WaitForLog("\"event\":\"request_accepted\"", 30s)) << daemon->log();
  std::this_thread::sleep_for(200ms);
  kill(victim, SIGKILL);
  // Its requests are cancelled once its lease (1 s, its own --lease) runs out.
  EXPECT_TRUE(daemon->WaitForLog("client_requests_cancelled", 8s)) << daemon->log();
  Client other(daemon->client_options());
  const auto scene = Builtin("fig11c");
  const auto r = other.Check(SegmentRequest(Segments(scene, 3, 17), {}, scene->id()));
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  std::filesystem::remove(segfile);
}

TEST_F(ServiceTest, CleanShutdownAnswersWhatIsInFlight) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  auto pending = client.CheckAsync(HeavyRequest(scene, 3000));
  std::this_thread::sleep_for(300ms);
  const int status = daemon->Stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  ASSERT_EQ(pending.result.wait_for(5s), std::future_status::ready) << "the final message was sent before exit";
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  size_t cancelled = 0;
  for (const auto& x : r.paths) cancelled += x.error == ErrorCode::kCancelled ? 1 : 0;
  EXPECT_GT(cancelled, 0u);
}

TEST_F(ServiceTest, KilledAndRestartedDaemonLosesNoVerdict) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  Client client(daemon->client_options());
  const CheckRequest heavy = HeavyRequest(scene, 3000);
  auto pending = client.CheckAsync(heavy);
  std::this_thread::sleep_for(300ms);
  daemon->Stop(SIGKILL);  // mid-request: no final message was sent
  // The kill landed mid-request (else this test would pass without any failover): the killed
  // daemon never logged the request done.
  const std::string killed_log = daemon->log();
  ASSERT_EQ(killed_log.find("request_done"), std::string::npos) << "the request was done before the kill";
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "2"});
  // The client notices the lost server (its lease), re-sends the request with the same id to
  // the restarted one, which re-attached the scene from shared memory.
  ASSERT_EQ(pending.result.wait_for(60s), std::future_status::ready);
  const BatchResult r = pending.result.get();
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  ASSERT_EQ(r.paths.size(), heavy.paths.size());
  CheckerPool pool({.threads = 2});
  ExpectSameResults(r.paths, pool.Check(scene, heavy));
  EXPECT_NE(daemon->log().find("scene_attached"), std::string::npos);
  EXPECT_NE(daemon->log().find("request_done", killed_log.size()), std::string::npos) << "the restarted daemon did it";
}

TEST_F(ServiceTest, SubmitRidesOverADaemonKilledAndRestarted) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c"});
  const auto scene = Builtin("fig11c");
  const std::string dir = std::filesystem::temp_directory_path() / ("submit-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto segs = Segments(scene, 1200, 25);
  {
    std::ofstream f(dir + "/segments.txt");
    f.precision(17);
    for (const auto& [a, b] : segs) {
      for (int i = 0; i < a.size(); ++i) f << a[i] << ' ';
      for (int i = 0; i < b.size(); ++i) f << b[i] << ' ';
      f << '\n';
    }
  }
  const std::vector<std::string> args = {ADCC_CLI_PATH, "submit",
                                         "--scene",     "builtin:fig11c",
                                         "--epsilon",   "0",
                                         "--segments",  dir + "/segments.txt",
                                         "--domain",    std::to_string(daemon->domain()),
                                         "--lease",     "2",
                                         "--json"};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir + "/out.jsonl").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir + "/err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t submit = -1;
  ASSERT_EQ(posix_spawn(&submit, ADCC_CLI_PATH, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  ASSERT_TRUE(daemon->WaitForLog("upload_known", 15s)) << daemon->log();
  std::this_thread::sleep_for(400ms);
  daemon->Stop(SIGKILL);
  // The kill landed mid-run: the submit had not exited (it exits once every answer is in).
  ASSERT_EQ(waitpid(submit, nullptr, WNOHANG), 0) << "adcc submit was done before the kill: no failover tested";
  const size_t killed_log = daemon->log().size();
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "2", "--threads", "2"});
  int status = 0;
  for (int i = 0; i < 1200 && waitpid(submit, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(50ms);
  if (waitpid(submit, &status, WNOHANG) == 0) {
    kill(submit, SIGKILL);
    waitpid(submit, &status, 0);
    FAIL() << "adcc submit did not finish";
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << std::ifstream(dir + "/err.txt").rdbuf();
  std::ifstream out(dir + "/out.jsonl");
  std::string line;
  size_t lines = 0, decided = 0;
  while (std::getline(out, line)) {
    ++lines;
    decided += line.find("\"verdict\":\"free\"") != std::string::npos ||
                       line.find("\"verdict\":\"colliding\"") != std::string::npos
                   ? 1
                   : 0;
  }
  EXPECT_EQ(lines, segs.size()) << "every result printed";
  EXPECT_EQ(decided, segs.size()) << "and every one decided: no verdict lost to the crash";
  EXPECT_NE(daemon->log().find("request_done", killed_log), std::string::npos) << "the restarted daemon did work";
  std::filesystem::remove_all(dir);
}

TEST_F(ServiceTest, UploadsASceneFileWithEveryFileItReads) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  // Three URDFs, an SRDF, meshes and a package:// reference: none of it is on the server's
  // search path, all of it travels in the bundle.
  const std::string file = test::DataPath("scenes/two_arms.yaml");
  const RemoteScene remote = client.UploadScene(file);
  const auto local = std::make_shared<const CompiledScene>(CompileScene(LoadSceneArgument(file)));
  EXPECT_EQ(remote.id, local->id()) << "the server compiled exactly the blob this process compiles";
  ASSERT_EQ(remote.joint_names.size(), local->dof());
  for (size_t i = 0; i < local->dof(); ++i) EXPECT_EQ(remote.joint_names[i], local->dof_name(i));
  CheckOptions o;
  o.use_cache = false;
  // Random segments within the joint limits (endpoints may collide: the answers must agree).
  std::mt19937 rng(18);
  std::vector<std::pair<Config, Config>> segs;
  auto random_q = [&] {
    Config q(local->dof());
    for (size_t i = 0; i < local->dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(local->dofs()[i].lower, local->dofs()[i].upper)(rng);
    return q;
  };
  for (int k = 0; k < 20; ++k) segs.emplace_back(random_q(), random_q());
  const CheckRequest request = SegmentRequest(segs, o, local->id());
  const auto r = client.Check(request);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  CheckerPool pool({.threads = 1});
  ExpectSameResults(r.paths, pool.Check(local, request));
  // The same bundle again compiles nothing.
  EXPECT_EQ(client.UploadScene(file).id, remote.id);
  EXPECT_TRUE(daemon->WaitForLog("upload_known", 2s));
}

TEST_F(ServiceTest, TwoDaemonsOnOneHostShareOneSegment) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  test::Daemon second({"--threads", "1", "--preload", "builtin:demo", "--server-id", "second"}, daemon->domain(),
                      daemon->prefix());
  Client client(daemon->client_options());
  const auto scene = Builtin("demo");
  ASSERT_TRUE(second.WaitForLog("server_started", 10s)) << second.log();
  EXPECT_EQ(server::SceneStore::ListSegments(daemon->prefix()).size(), 1u) << "one segment, mapped by both";
  // Both answer, each when addressed.
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (client.Servers().size() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_EQ(client.Servers().size(), 2u);
  for (const ServerInfo& s : client.Servers()) {
    CallOptions call;
    call.server_id = s.id;
    const auto r = client.Check(SegmentRequest(Segments(scene, 3, 19), {}, scene->id()), call);
    EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
    EXPECT_EQ(r.server_id, s.id);
  }
  second.Stop();
}

TEST_F(ServiceTest, ABatchSpreadsOverTwoDaemonsAndSurvivesLosingOne) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--server-id", "first"});
  test::Daemon second({"--threads", "1", "--server-id", "second"}, daemon->domain(), daemon->prefix());
  Client client(daemon->client_options());
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (client.Servers().size() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_EQ(client.Servers().size(), 2u);
  const RemoteScene up = client.UploadScene("builtin:fig11c");  // to both
  const auto scene = Builtin("fig11c");
  ASSERT_EQ(up.id, scene->id());
  CheckerPool pool({.threads = 2});
  CheckOptions o;
  o.use_cache = false;
  const CheckRequest request = SegmentRequest(Segments(scene, 200, 21), o, scene->id());
  const BatchResult r = client.Check(request);
  ASSERT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_NE(r.server_id.find("first"), std::string::npos) << r.server_id;
  EXPECT_NE(r.server_id.find("second"), std::string::npos) << r.server_id;
  const auto local = pool.Check(scene, request);
  ExpectSameResults(r.paths, local);

  // One of the two dies mid-batch: its share goes to the other, no verdict is lost.
  const CheckRequest heavy = HeavyRequest(scene, 1500);
  auto pending = client.CheckAsync(heavy);
  std::this_thread::sleep_for(300ms);
  second.Stop(SIGKILL);
  ASSERT_EQ(pending.result.wait_for(60s), std::future_status::ready);
  const BatchResult h = pending.result.get();
  ASSERT_EQ(h.error, ErrorCode::kOk) << h.message;
  ExpectSameResults(h.paths, pool.Check(scene, heavy));
}

TEST_F(ServiceTest, FullAdmissionQueueAnswersBusyWithARetryHint) {
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--preload", "builtin:fig11c", "--max-queued-paths", "3100"});
  Client client(daemon->client_options());
  const auto scene = Builtin("fig11c");
  // Both built before either is sent, so the first has barely started when the second comes.
  const CheckRequest heavy = HeavyRequest(scene, 3000), more = HeavyRequest(scene, 1000);
  auto first = client.CheckAsync(heavy);
  std::this_thread::sleep_for(50ms);
  const BatchResult busy = client.Check(more);
  EXPECT_EQ(busy.error, ErrorCode::kBusy) << busy.message;
  EXPECT_GT(busy.retry_after_s, 0.0);
  EXPECT_NE(busy.message.find("limit 3100"), std::string::npos) << busy.message;
  client.Cancel(first.request_id);
  ASSERT_EQ(first.result.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(first.result.get().error, ErrorCode::kOk);
}

TEST_F(ServiceTest, ReadsItsOptionsFromAConfigFile) {
  const std::string cfg = std::filesystem::temp_directory_path() / ("adccd-" + std::to_string(getpid()) + ".toml");
  {
    std::ofstream f(cfg);
    f << "# adccd configuration\nthreads = 1\npreload = [\"builtin:demo\"]\nserver-id = \"from-config\"\n"
      << "log-level = \"debug\"\n";
  }
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--config", cfg});
  Client client(daemon->client_options());
  ASSERT_EQ(client.Servers().size(), 1u);
  EXPECT_EQ(client.Servers()[0].id, "from-config");
  EXPECT_EQ(client.Servers()[0].workers, 1u);
  const auto scene = Builtin("demo");
  EXPECT_EQ(client.Check(SegmentRequest(Segments(scene, 2, 20), {}, scene->id())).error, ErrorCode::kOk);
  EXPECT_TRUE(daemon->WaitForLog("request_accepted", 2s)) << "debug events are logged";
  std::filesystem::remove(cfg);
}

TEST_F(ServiceTest, ScenesOverTheByteLimitsAreRefused) {
  // 1.5 MB: the demo scene (1.2 MB with its cell certificates) fits, fig1a (11 MB) does not.
  daemon = std::make_unique<test::Daemon>(
      std::vector<std::string>{"--threads", "1", "--max-scene-mb", "1.5", "--max-upload-mb", "0.001"});
  Client client(daemon->client_options());
  try {
    client.UploadScene("builtin:fig1a");  // a compiled blob of several MB
    ADD_FAILURE() << "a scene over --max-scene-mb was stored";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTooLarge) << e.what();
    EXPECT_NE(std::string(e.what()).find("limit per scene"), std::string::npos) << e.what();
  }
  try {
    client.UploadScene(test::DataPath("scenes/two_arms.yaml"));  // its files exceed 1 kB
    ADD_FAILURE() << "an upload over --max-upload-mb was taken";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTooLarge) << e.what();
  }
  EXPECT_EQ(client.UploadScene("builtin:demo").name, "demo");  // and it keeps serving
}

// Uploads compile in a worker process (server/src/compile_sandbox.h): a worker that aborts, as
// Debian 12's assimp does on its internal asserts, or hangs, costs its upload an error answer
// and nothing else. ADCC_TEST_COMPILE_WORKER, which the daemon passes on to its workers, makes
// every worker of that daemon abort or hang once it has read its bundle.
TEST_F(ServiceTest, ACompileWorkerThatCrashesOrHangsLeavesTheDaemonServing) {
  const auto scene = Builtin("demo");
  const std::string upload = test::DataPath("scenes/two_arms.yaml");
  auto serves = [&](Client& client) {
    EXPECT_EQ(client.Check(SegmentRequest(Segments(scene, 2, 20), {}, scene->id())).error, ErrorCode::kOk);
  };
  auto start = [&](const char* mode, std::vector<std::string> args) {
    setenv("ADCC_TEST_COMPILE_WORKER", mode, 1);
    daemon = std::make_unique<test::Daemon>(args);
    unsetenv("ADCC_TEST_COMPILE_WORKER");
  };
  // The upload is answered `code`, with a message that says `says`.
  auto refused = [&](Client& client, ErrorCode code, const std::string& says) {
    try {
      client.UploadScene(upload);
      ADD_FAILURE() << "an upload compiled by a worker that cannot compile";
    } catch (const ClientError& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  {
    start("abort", {"--threads", "1", "--preload", "builtin:demo"});
    Client client(daemon->client_options());
    for (int k = 0; k < 2; ++k) refused(client, ErrorCode::kSceneInvalid, "SIGABRT");  // the next one too
    serves(client);
    EXPECT_TRUE(daemon->WaitForLog("\"status\":\"crashed\"", 2s)) << daemon->log();
  }
  {
    start("hang", {"--threads", "1", "--preload", "builtin:demo", "--compile-seconds", "1"});
    Client client(daemon->client_options());
    refused(client, ErrorCode::kTooLarge, "longer than its limit of 1 s");
    serves(client);
  }
  {
    // A shutdown does not wait for a compile: the worker is killed, the upload answered.
    start("hang", {"--threads", "1", "--compile-seconds", "600"});
    Client client(daemon->client_options());
    auto pending = std::async(std::launch::async, [&] {
      try {
        client.UploadScene(upload);
        return ErrorCode::kOk;
      } catch (const ClientError& e) {
        return e.code();
      }
    });
    ASSERT_TRUE(daemon->WaitForLog("upload_compiling", 20s)) << daemon->log();
    const int status = daemon->Stop(SIGTERM);  // SIGKILL after 5 s
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status << "\n" << daemon->log();
    ASSERT_EQ(pending.wait_for(60s), std::future_status::ready);
    EXPECT_EQ(pending.get(), ErrorCode::kUnavailable) << "answered as a shutdown, not timed out\n" << daemon->log();
  }
}

TEST_F(ServiceTest, AStoppedServerIsNoLongerOffered) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  ASSERT_EQ(client.Servers().size(), 1u);
  daemon->Stop(SIGTERM);  // its last status and its disposal may arrive together
  const auto until = std::chrono::steady_clock::now() + 8s;
  while (!client.Servers().empty() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(client.Servers().empty());
}

TEST_F(ServiceTest, AThrowingOrSlowCallbackHarmsOnlyItsCaller) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "2", "--preload", "builtin:demo"});
  const auto scene = Builtin("demo");
  Client client(daemon->client_options());
  CallOptions throwing;
  throwing.on_path = [](size_t, const CheckResult&) { throw std::runtime_error("the caller's bug"); };
  const auto r = client.Check(SegmentRequest(Segments(scene, 5, 22), {}, scene->id()), throwing);
  EXPECT_EQ(r.error, ErrorCode::kOk) << r.message;
  EXPECT_EQ(r.paths.size(), 5u);
  // A slow callback on one call does not hold back another call of the same client.
  CallOptions slow;
  slow.on_path = [](size_t, const CheckResult&) { std::this_thread::sleep_for(100ms); };
  auto slow_call = client.CheckAsync(SegmentRequest(Segments(scene, 20, 23), {}, scene->id()), slow);
  const auto t0 = std::chrono::steady_clock::now();
  const auto quick = client.Check(SegmentRequest(Segments(scene, 2, 24), {}, scene->id()));
  EXPECT_EQ(quick.error, ErrorCode::kOk);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  EXPECT_EQ(slow_call.result.get().paths.size(), 20u);
}

TEST(ClientTest, NoServerIsAClearError) {
  ClientOptions o;
  o.dds.domain = test::PrivateDomain();
  o.connect_timeout = std::chrono::milliseconds(500);
  try {
    Client client(o);
    ADD_FAILURE() << "connected to nothing";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnavailable);
    EXPECT_NE(std::string(e.what()).find("no adccd server"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adcc
