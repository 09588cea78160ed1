// The daemon's request ledger (server/daemon/include/adcc/server/request_ledger.h): exactly one final per request,
// re-sends, client loss, and the bounds a peer cannot get around.
#include <gtest/gtest.h>

#include "adcc/server/request_ledger.h"

namespace adcc::server {
namespace {

struct Answer {
  size_t n = 0;
  size_t paths() const { return n; }
};
using Ledger = RequestLedger<Answer>;
using Outcome = Ledger::Outcome;

TEST(RequestLedger, ASecondSendIsADuplicateUntilSettledThenAnsweredFromMemory) {
  Ledger l;
  const auto a = l.Begin({"c", 1});
  ASSERT_EQ(a.outcome, Outcome::kNew);
  EXPECT_EQ(l.Begin({"c", 1}).outcome, Outcome::kDuplicate);
  EXPECT_TRUE(l.Check({"c", 1}, a.generation).current);
  EXPECT_TRUE(l.Settle({"c", 1}, a.generation, std::make_shared<Answer>(Answer{3})));
  EXPECT_FALSE(l.Settle({"c", 1}, a.generation, nullptr)) << "settled once";
  const auto again = l.Begin({"c", 1});
  ASSERT_EQ(again.outcome, Outcome::kAnswered);
  EXPECT_EQ(again.answer->n, 3u);
  EXPECT_FALSE(l.HasInFlight("c"));
}

TEST(RequestLedger, ARunCancelledForClientLossIsSupersededByAResendAndNeverRemembered) {
  Ledger l;
  const auto a = l.Begin({"c", 7});
  EXPECT_EQ(l.CancelLostClient("c"), 1u);
  EXPECT_TRUE(a.cancel->load());
  EXPECT_TRUE(l.Check({"c", 7}, a.generation).client_lost);
  // The client comes back (a pause, a partition) and re-sends: a new run, not a duplicate.
  const auto b = l.Begin({"c", 7});
  ASSERT_EQ(b.outcome, Outcome::kSuperseded);
  EXPECT_NE(b.generation, a.generation);
  EXPECT_FALSE(b.cancel->load());
  EXPECT_EQ(b.lane, a.lane);
  EXPECT_FALSE(l.Check({"c", 7}, a.generation).current) << "the old run's final is not written";
  EXPECT_FALSE(l.Settle({"c", 7}, a.generation, std::make_shared<Answer>(Answer{1})));
  EXPECT_TRUE(l.HasInFlight("c"));
  EXPECT_TRUE(l.Settle({"c", 7}, b.generation, std::make_shared<Answer>(Answer{5})));
  EXPECT_EQ(l.Begin({"c", 7}).answer->n, 5u);

  // Lost and not re-sent: its (error) final settles it, and nothing is remembered.
  const auto c = l.Begin({"c", 8});
  l.CancelLostClient("c");
  EXPECT_TRUE(l.Settle({"c", 8}, c.generation, std::make_shared<Answer>(Answer{2})));
  EXPECT_EQ(l.Begin({"c", 8}).outcome, Outcome::kNew) << "a cancelled run is no answer to remember";
}

TEST(RequestLedger, LanesAreOnePerClientNeverShared) {
  Ledger l;
  const auto a1 = l.Begin({"a", 1}), a2 = l.Begin({"a", 2}), b1 = l.Begin({"b", 1});
  EXPECT_EQ(a1.lane, a2.lane);
  EXPECT_NE(a1.lane, b1.lane);
  EXPECT_EQ(l.clients(), 2u);
}

TEST(RequestLedger, InFlightIsBoundedPerClientAndInAll) {
  LedgerLimits lim;
  lim.max_in_flight_per_client = 3;
  lim.max_in_flight = 5;
  Ledger l(lim);
  for (uint64_t i = 0; i < 3; ++i) EXPECT_EQ(l.Begin({"flood", i}).outcome, Outcome::kNew);
  const auto over = l.Begin({"flood", 3});
  EXPECT_EQ(over.outcome, Outcome::kTooMany);
  EXPECT_NE(over.why.find("limit 3"), std::string::npos) << over.why;
  EXPECT_EQ(l.Begin({"x", 1}).outcome, Outcome::kNew);
  EXPECT_EQ(l.Begin({"y", 1}).outcome, Outcome::kNew);
  EXPECT_EQ(l.Begin({"z", 1}).outcome, Outcome::kTooMany) << "5 in all";
  EXPECT_EQ(l.in_flight(), 5u);
}

TEST(RequestLedger, AnsweredMemoryIsBoundedEvenForRequestsWithoutPaths) {
  LedgerLimits lim;
  lim.max_answered = 100;
  lim.max_answered_paths = 1000;
  Ledger l(lim);
  // A million distinct ids with no paths: the memory stays at its bound.
  for (uint64_t i = 0; i < 1'000'000; ++i) {
    const auto b = l.Begin({"hostile", i});
    ASSERT_EQ(b.outcome, Outcome::kNew);
    l.Settle({"hostile", i}, b.generation, std::make_shared<Answer>(Answer{0}));
    ASSERT_LE(l.answered(), 100u);
  }
  EXPECT_EQ(l.answered(), 100u);
  EXPECT_EQ(l.answered_paths(), 100u) << "a request weighs at least one path";
  EXPECT_EQ(l.in_flight(), 0u);
  EXPECT_EQ(l.clients(), 0u);
  // And by paths: the oldest answers are forgotten first.
  for (uint64_t i = 0; i < 20; ++i) {
    const auto b = l.Begin({"big", i});
    l.Settle({"big", i}, b.generation, std::make_shared<Answer>(Answer{100}));
  }
  EXPECT_LE(l.answered_paths(), 1000u);
  EXPECT_EQ(l.Begin({"big", 0}).outcome, Outcome::kNew) << "forgotten";
  EXPECT_EQ(l.Begin({"big", 19}).outcome, Outcome::kAnswered) << "the newest is kept";
}

TEST(RequestLedger, CancelReachesOnlyItsRequest) {
  Ledger l;
  const auto a = l.Begin({"c", 1}), b = l.Begin({"c", 2});
  EXPECT_TRUE(l.Cancel({"c", 1}));
  EXPECT_TRUE(a.cancel->load());
  EXPECT_FALSE(b.cancel->load());
  EXPECT_FALSE(l.Cancel({"c", 3}));
  EXPECT_FALSE(l.Check({"c", 1}, a.generation).client_lost) << "a cancel is not a client loss";
  EXPECT_EQ(l.CancelAll(), 2u);
  EXPECT_TRUE(b.cancel->load());
}

}  // namespace
}  // namespace adcc::server
