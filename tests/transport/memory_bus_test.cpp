#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

using namespace swarmnav::transport;
namespace core = swarmnav::core;

TEST(MemoryBus, EntryReachesEveryOtherAgentButNotItself) {
  MemoryHub hub;
  MemoryBus a(hub, BusRole::agent(1)), b(hub, BusRole::agent(2)), c(hub, BusRole::agent(3));
  core::SwarmEntry e;
  e.agent_id = 2;
  b.publish_entry(e);
  std::vector<core::SwarmEntry> got_a, got_b, got_c;
  a.take_entries(got_a);
  b.take_entries(got_b);
  c.take_entries(got_c);
  EXPECT_EQ(got_a.size(), 1u);
  EXPECT_TRUE(got_b.empty());
  EXPECT_EQ(got_c.size(), 1u);
}

TEST(MemoryBus, StateGoesOnlyToTheAddressedAgent) {
  MemoryHub hub;
  MemoryBus sim(hub, BusRole::sim()), a(hub, BusRole::agent(1)), b(hub, BusRole::agent(2));
  core::AgentState s;
  s.id = 2;
  sim.publish_state(s);
  std::vector<core::AgentState> got_a, got_b;
  a.take_states(got_a);
  b.take_states(got_b);
  EXPECT_TRUE(got_a.empty());
  ASSERT_EQ(got_b.size(), 1u);
  EXPECT_EQ(got_b[0].id, 2u);
}

TEST(MemoryBus, CommandsReachTheSimOnly) {
  MemoryHub hub;
  MemoryBus sim(hub, BusRole::sim()), a(hub, BusRole::agent(1));
  core::Command c;
  c.id = 1;
  a.publish_command(c);
  std::vector<core::Command> got;
  sim.take_commands(got);
  EXPECT_EQ(got.size(), 1u);
}

TEST(MemoryBus, DuplicateRoleIsRejected) {
  MemoryHub hub;
  MemoryBus a(hub, BusRole::agent(1));
  EXPECT_THROW(MemoryBus(hub, BusRole::agent(1)), std::invalid_argument);
}
