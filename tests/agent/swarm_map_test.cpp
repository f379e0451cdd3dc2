// Swarm map of thesis 4.3.1: keyed by agent id, newest entry wins, expiry after T_msg.
#include "swarmnav/agent/swarm_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {
using swarmnav::agent::SwarmMap;
using swarmnav::core::SwarmEntry;

constexpr double kTmsg = 2.0;

SwarmEntry entry(std::uint32_t id, std::uint64_t seq, double stamp) {
  SwarmEntry e;
  e.agent_id = id;
  e.seq = seq;
  e.stamp = stamp;
  e.r_o = {double(id), double(seq), -4.0};
  return e;
}

TEST(SwarmMap, RejectsNonPositiveLifetime) {
  EXPECT_THROW(SwarmMap(0.0), std::invalid_argument);
  EXPECT_THROW(SwarmMap(std::nan("")), std::invalid_argument);
}

TEST(SwarmMap, ReportsNewAgentsOnly) {
  SwarmMap m(kTmsg);
  EXPECT_TRUE(m.update(entry(3, 1, 0.1)));
  EXPECT_FALSE(m.update(entry(3, 2, 0.2)));
  EXPECT_TRUE(m.update(entry(1, 2, 0.2)));
  EXPECT_EQ(m.size(), 2u);
}

TEST(SwarmMap, KeepsTheNewestEntry) {
  SwarmMap m(kTmsg);
  m.update(entry(3, 5, 0.5));
  m.update(entry(3, 4, 0.4));  // late arrival of an older entry
  ASSERT_NE(m.find(3), nullptr);
  EXPECT_EQ(m.find(3)->seq, 5u);
}

TEST(SwarmMap, ExpiresEntriesOlderThanTmsg) {
  SwarmMap m(kTmsg);
  m.update(entry(1, 0, 0.0));
  m.update(entry(2, 10, 1.0));
  EXPECT_EQ(m.expire(kTmsg), 0u);         // exactly T_msg old: kept
  EXPECT_EQ(m.expire(kTmsg + 0.01), 1u);  // agent 1 is gone
  EXPECT_EQ(m.find(1), nullptr);
  EXPECT_NE(m.find(2), nullptr);
}

TEST(SwarmMap, IteratesInIdOrder) {
  SwarmMap m(kTmsg);
  for (std::uint32_t id : {7u, 2u, 9u, 1u}) m.update(entry(id, 1, 0.1));
  std::uint32_t last = 0;
  for (const auto& [id, e] : m.entries()) {
    EXPECT_GT(id, last);
    last = id;
  }
}

TEST(SwarmMap, IgnoresNonFiniteEntries) {
  SwarmMap m(kTmsg);
  auto e = entry(1, 1, 0.1);
  e.r_o.x() = std::nan("");
  EXPECT_FALSE(m.update(e));
  EXPECT_TRUE(m.empty());
}

}  // namespace
