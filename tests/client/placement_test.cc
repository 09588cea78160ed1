// Placement (client/include/adcc/client/detail/placement.h): which servers take a batch, which paths each.
#include <gtest/gtest.h>

#include "adcc/client/detail/placement.h"

namespace adcc::client_detail {
namespace {

TEST(Placement, HoldersOfTheSceneAreCandidatesElseEveryLiveServer) {
  std::vector<ServerLoad> s = {{"a", true, 4, 0, 0, false}, {"b", true, 2, 0, 0, true}, {"c", false, 8, 0, 0, true}};
  auto c = Candidates(s, {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].first, "b");
  EXPECT_EQ(Candidates(s, {"b"}).size(), 1u) << "b refused: every live server";
  EXPECT_EQ(Candidates(s, {"b"})[0].first, "a");
  EXPECT_EQ(Best(Candidates(s, {"a", "b"})), "") << "c is not alive";
}

TEST(Placement, CapacityFallsWithQueuedWork) {
  std::vector<ServerLoad> s = {{"idle", true, 2, 0, 0, true}, {"busy", true, 2, 100, 2, true}};
  EXPECT_EQ(Best(Candidates(s, {})), "idle");
}

TEST(Placement, SpreadIsProportionalAndInterleaved) {
  const auto a = Spread(9, {2.0, 1.0});
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].size(), 6u);
  EXPECT_EQ(a[1].size(), 3u);
  EXPECT_EQ(a[1], (std::vector<size_t>{1, 4, 7})) << "interleaved, not a block";
  size_t total = 0;
  for (const auto& v : Spread(1000, {0.3, 1.7, 5.0})) total += v.size();
  EXPECT_EQ(total, 1000u);
  EXPECT_TRUE(Spread(5, {}).empty());
}

}  // namespace
}  // namespace adcc::client_detail
