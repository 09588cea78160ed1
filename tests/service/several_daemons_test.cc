// Several daemons: one shared-memory segment for two daemons on a host, a batch spread over two
// daemons that survives losing one, a stopped server no longer offered.
// Each test starts its own daemon with a private DDS domain id and shared-memory prefix.
#include <gtest/gtest.h>

#include "service/service_fixture.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using namespace service_test;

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

TEST_F(ServiceTest, AStoppedServerIsNoLongerOffered) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  Client client(daemon->client_options());
  ASSERT_EQ(client.Servers().size(), 1u);
  daemon->Stop(SIGTERM);  // its last status and its disposal may arrive together
  const auto until = std::chrono::steady_clock::now() + 8s;
  while (!client.Servers().empty() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(client.Servers().empty());
}

}  // namespace
}  // namespace adcc
