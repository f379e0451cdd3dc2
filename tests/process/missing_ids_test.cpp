// swarmnav::process::missing_ids: the agents a readiness error names (the first `limit` ids without "ready").
#include "swarmnav/process/run_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace st = swarmnav::process;
using swarmnav::core::AgentId;

namespace {
const std::vector<AgentId> kIds{1, 2, 3, 4, 5};
}

TEST(MissingIds, ListsTheIdsNotReadyInOrder) { EXPECT_EQ(st::missing_ids(kIds, {2, 4}), "1,3,5"); }
TEST(MissingIds, StopsAtTheLimit) { EXPECT_EQ(st::missing_ids(kIds, {2}, 2), "1,3"); }
TEST(MissingIds, EmptyWhenEveryAgentIsReady) { EXPECT_EQ(st::missing_ids(kIds, {1, 2, 3, 4, 5}), ""); }
TEST(MissingIds, DefaultLimitIsTwenty) {
  std::vector<AgentId> ids;
  for (AgentId i = 1; i <= 30; ++i) ids.push_back(i);
  const std::string s = st::missing_ids(ids, {});
  EXPECT_EQ(std::count(s.begin(), s.end(), ','), 19);
  EXPECT_EQ(s.substr(s.rfind(',') + 1), "20");
}
