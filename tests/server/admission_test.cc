// Per-client admission (server/daemon/include/adcc/server/admission.h): a flooding client is held to its share, a
// newcomer still gets in, and the global limit bounds the total.
#include <gtest/gtest.h>

#include "adcc/server/admission.h"

namespace adcc::server {
namespace {

TEST(Admission, AFloodingClientIsHeldToItsShareWhileANewcomerIsAdmitted) {
  Admission a({3000, 1'000'000});
  EXPECT_FALSE(a.Admit("flood", {1000, 1000})) << "a lone client's first request";
  EXPECT_TRUE(a.Admit("flood", {1000, 1000})) << "share 3000 / (1 + 1): 1500";
  EXPECT_FALSE(a.Admit("flood", {500, 500})) << "up to its share";
  const auto again = a.Admit("flood", {1, 1});
  ASSERT_TRUE(again);
  EXPECT_NE(again->find("share is 1500"), std::string::npos) << *again;
  // A prober with nothing queued: its share is 3000 / (2 + 1) = 1000.
  EXPECT_FALSE(a.Admit("probe", {10, 10}));
  EXPECT_EQ(a.clients(), 2u);
  EXPECT_EQ(a.total().paths, 1510u);
  EXPECT_EQ(a.ShareFor("third").paths, 750u);
  a.Release("probe", {10, 10});
  EXPECT_EQ(a.of("probe").paths, 0u);
  EXPECT_EQ(a.clients(), 1u);
}

TEST(Admission, TheGlobalLimitBoundsEveryoneTogether) {
  Admission a({100, 1'000'000});
  EXPECT_FALSE(a.Admit("a", {90, 0}));
  const auto no = a.Admit("b", {20, 0});
  ASSERT_TRUE(no);
  EXPECT_NE(no->find("paths queued (limit 100)"), std::string::npos) << *no;
  EXPECT_FALSE(a.Admit("b", {10, 0}));
  EXPECT_TRUE(a.Admit("c", {1, 0}));
  EXPECT_TRUE(a.Admit("a", {1, 0}) && a.Admit("d", {200, 0}));
}

TEST(Admission, ValuesAreLimitedLikePathsAndOverflowCannotWrap) {
  Admission a({1'000'000, 1000});
  EXPECT_FALSE(a.Admit("a", {1, 600}));
  EXPECT_TRUE(a.Admit("b", {1, 600}));
  EXPECT_TRUE(a.Admit("b", {1, UINT64_MAX}));
  EXPECT_TRUE(a.Admit("b", {UINT64_MAX, 1}));
  a.Release("a", {5, 5000});  // more than charged: clamped
  EXPECT_EQ(a.total().paths, 0u);
  EXPECT_EQ(a.total().values, 0u);
}

}  // namespace
}  // namespace adcc::server
