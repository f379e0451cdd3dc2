// AgentNode: one agent over a Bus (here MemoryBus), lockstep ticks, channel delay, killed agents.
#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

namespace {
using namespace swarmnav;
using core::AgentId;
using core::AgentState;
using core::Tick;
using core::Vec3;

constexpr double kTs = 0.1;
constexpr double kTauCom = 0.2;  // s: 2 ticks

node::AgentNodeConfig config(AgentId id) {
  node::AgentNodeConfig c;
  c.agent.id = id;
  c.agent.is_leader = id == 1;
  c.agent.waypoints_o = {Vec3(0, 0, -4)};
  c.channel.tau_com = kTauCom;
  return c;
}

AgentState state(AgentId id, std::uint64_t k) {
  AgentState s;
  s.id = id;
  s.tick = k;
  s.t = double(k) * kTs;
  s.r_o = Vec3(0.0, 1.5 * double(id), -4.0);
  return s;
}

struct Fixture {
  transport::MemoryHub hub;
  transport::MemoryBus sim{hub, transport::BusRole::sim()};
  transport::MemoryBus b1{hub, transport::BusRole::agent(1)}, b2{hub, transport::BusRole::agent(2)};
  node::AgentNode n1{config(1), b1}, n2{config(2), b2};
  void tick(std::uint64_t k, std::vector<AgentId> alive = {1, 2}) {
    for (AgentId id : alive) sim.publish_state(state(id, k));
    sim.publish_tick(Tick{k, double(k) * kTs, alive});
  }
  std::vector<core::Command> commands() {
    std::vector<core::Command> c;
    sim.take_commands(c);
    return c;
  }
};

TEST(AgentNode, AnswersEachTickWithOneCommand) {
  Fixture f;
  f.tick(0);
  EXPECT_EQ(f.n1.poll(), 1);
  EXPECT_EQ(f.n2.poll(), 1);
  const auto c = f.commands();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].tick, 0u);
  EXPECT_EQ(c[1].id, 2u);
  EXPECT_EQ(f.n1.poll(), 0);  // nothing new
}

TEST(AgentNode, WaitsForItsOwnStateBeforeStepping) {
  Fixture f;
  f.sim.publish_tick(Tick{0, 0.0, {1, 2}});
  EXPECT_EQ(f.n2.poll(), 0);
  f.sim.publish_state(state(2, 0));
  EXPECT_EQ(f.n2.poll(), 1);
}

TEST(AgentNode, PeerEntriesArriveAfterTheHopDelay) {
  Fixture f;
  for (std::uint64_t k = 0; k < 3; ++k) {
    f.tick(k);
    f.n1.poll();
    f.n2.poll();
    f.commands();
    // Entry of tick 0 due at tick 0 + tau_com / Ts = 2.
    EXPECT_EQ(f.n2.agent().map().size(), k >= 2 ? 1u : 0u) << k;
  }
}

TEST(AgentNode, KilledAgentNeverAnswersAgain) {
  Fixture f;
  f.tick(0);
  f.n1.poll();
  f.n2.poll();
  f.commands();
  f.tick(1, {1});
  EXPECT_EQ(f.n2.poll(), 0);
  EXPECT_FALSE(f.n2.alive());
  f.tick(2, {1, 2});  // even if listed again
  EXPECT_EQ(f.n2.poll(), 0);
  EXPECT_EQ(f.n1.poll(), 2);
}

}  // namespace
