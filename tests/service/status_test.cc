// `adcc status` tells the truth (issue 18): right after a batch it shows the batch done, not
// the server's durable last status sample from while the batch was queued; and `--servers N`
// waits for N daemons or says how many answered. Each test starts its own daemons on loopback.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <thread>

#include "service/daemon_fixture.h"
#include "test_util.h"

namespace adcc {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

struct StatusTest : ::testing::Test {
  void TearDown() override {
    if (daemon) {
      daemon->Stop();
      daemon->RemoveSegments();
    }
  }
  std::string Domain() const { return " --domain " + std::to_string(daemon->domain()); }
  std::unique_ptr<test::Daemon> daemon;
};

TEST_F(StatusTest, RightAfterEachBatchItShowsTheBatchDone) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--preload", "builtin:demo"});
  ASSERT_TRUE(daemon->WaitForLog("server_started", 20s)) << daemon->log();
  for (int batch = 1; batch <= 3; ++batch) {
    std::string out, err;
    ASSERT_EQ(test::RunCli("submit --scene builtin:demo --random 40 --seed " + std::to_string(batch) + " --json" +
                               Domain() + " --connect-timeout 15",
                           &out, &err),
              0)
        << err;
    // At once, as the demo does: every request answered, nothing queued, running or in flight.
    ASSERT_EQ(test::RunCli("status --json" + Domain() + " --connect-timeout 15", &out, &err), 0) << err;
    const json s = json::parse(out);
    ASSERT_EQ(s["servers"].size(), 1u) << out;
    const json& server = s["servers"][0];
    EXPECT_EQ(server["requests_done"], batch) << out;
    EXPECT_EQ(server["paths_done"], 40 * batch) << out;
    EXPECT_EQ(server["requests_in_flight"], 0) << out;
    EXPECT_EQ(server["queued_paths"], 0) << out;
    EXPECT_EQ(server["running_paths"], 0) << out;
    EXPECT_TRUE(server["status_current"].get<bool>()) << out;
    EXPECT_GE(server["status_age_s"].get<double>(), 0.0) << out;
    EXPECT_LT(server["status_age_s"].get<double>(), 60.0) << out;  // a timestamp, not garbage
  }
}

TEST_F(StatusTest, ServersWaitsForThatManyOrNamesHowManyAnswered) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1", "--server-id", "one"});
  test::Daemon second({"--threads", "1", "--server-id", "two"}, daemon->domain(), daemon->prefix());
  std::string out, err;
  ASSERT_EQ(test::RunCli("status --json --servers 2" + Domain() + " --connect-timeout 20", &out, &err), 0) << err;
  EXPECT_EQ(json::parse(out)["servers"].size(), 2u) << out;
  EXPECT_EQ(test::RunCli("status --servers 3" + Domain() + " --connect-timeout 2", &out, &err), 1);
  EXPECT_NE(err.find("2 of the 3 servers asked for (--servers) answered"), std::string::npos) << err;
  second.Stop();
}

// A clean exit disposes the server's status: clients drop it at once, not after its lease (30 s
// here), so a request is not placed on a daemon that has gone (before: a restarted daemon's
// first request waited for the old one's lease, bench/results/faults.md).
TEST_F(StatusTest, ACleanlyStoppedDaemonIsGoneAtOnceNotAfterItsLease) {
  daemon = std::make_unique<test::Daemon>(std::vector<std::string>{"--threads", "1"});
  daemon->Stop();
  daemon->Start({ADCCD_PATH, "--domain", std::to_string(daemon->domain()), "--shm-prefix", daemon->prefix(), "--lease",
                 "30", "--threads", "1", "--server-id", "leaving"});
  Client client(daemon->client_options());
  auto live = [&] {
    for (const ServerInfo& s : client.Servers())
      if (s.id == "leaving" && s.alive) return true;
    return false;
  };
  auto until = std::chrono::steady_clock::now() + 15s;
  while (!live() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(live());
  ASSERT_EQ(daemon->Stop(SIGTERM), 0);
  until = std::chrono::steady_clock::now() + 10s;  // a third of the lease
  while (live() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(live()) << "the client still lists the cleanly stopped daemon as live";
}

}  // namespace
}  // namespace adcc
