// Input adccd and the client must not trust: corrupt segments, bad requests, raw peers,
// foreign answers and scene announcements, oversized scenes, compile workers that crash or hang.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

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

// Uploads compile in a worker process (server/compile_sandbox/include/adcc/server/compile_sandbox.h): a worker that aborts, as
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

}  // namespace
}  // namespace adcc
