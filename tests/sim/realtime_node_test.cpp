// The real-time (asynchronous sampling, thesis 2.3.6) entry points of the nodes, over MemoryBus:
// SimNode::step_realtime (zero-order hold on each agent's newest command, hover before the first)
// and AgentNode::step_realtime (own period counter as entry seq and command tick, newest own state,
// killed by the alive list). The wall clock is the process's business, not tested here.
#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/sim/sim_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {
using namespace swarmnav;

constexpr double kTs = 0.1;  // s, Table 4.3 default of OutdoorParams::Ts

sim::MissionConfig small_mission(int n) {
  sim::MissionConfig m;
  for (int k = 0; k < n; ++k) {
    m.ids.push_back(static_cast<core::AgentId>(k + 1));
    m.homes_o.push_back(sim::Vec3(0.0, 1.5 * k, -4.0));
  }
  m.leader = 1;
  m.waypoints_o = {sim::Vec3(0, 0, -4), sim::Vec3(5, 0, -4), sim::Vec3(0, 0, -4)};
  m.duration = 300.0;
  return m;
}

core::Command command(core::AgentId id, std::uint64_t tick, double u_n) {
  return {id, tick, sim::Vec3(u_n, 0, 0), core::TaskState::Init, false};
}

TEST(SimNodeRealtime, IntegratesWithoutWaitingForAnyAgent) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  node.step_realtime();
  EXPECT_EQ(node.tick(), 1u);
}

TEST(SimNodeRealtime, AgentWithoutCommandHovers) {
  constexpr int kTicks = 5;
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::SimNode node(small_mission(2), sim_bus);
  const sim::Vec3 home = node.world().bodies()[1].r_o;
  node.start();
  for (int k = 0; k < kTicks; ++k) node.step_realtime();
  EXPECT_EQ(node.world().bodies()[1].r_o, home);
  EXPECT_EQ(node.world().bodies()[1].v_o, sim::Vec3::Zero());
}

TEST(SimNodeRealtime, HoldsTheLastCommandOverTicks) {
  constexpr double kU = 1.0;  // m/s^2 north, below u_sat
  constexpr int kTicks = 3;
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1));
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  a1.publish_command(command(1, 0, kU));
  for (int k = 0; k < kTicks; ++k) node.step_realtime();  // one command, three ticks
  // Constant acceleration for kTicks periods (3.21-3.22): v = u t, x = u t^2 / 2.
  const double t = kTicks * kTs;
  EXPECT_NEAR(node.world().bodies()[0].v_o.x(), kU * t, 1e-12);
  EXPECT_NEAR(node.world().bodies()[0].r_o.x(), 0.5 * kU * t * t, 1e-12);
}

TEST(SimNodeRealtime, NewestCommandWinsOverALateOlderOne) {
  constexpr double kNew = 1.0, kOld = -1.0;  // m/s^2
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1));
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  a1.publish_command(command(1, 7, kNew));
  a1.publish_command(command(1, 6, kOld));  // overtaken on the bus
  node.step_realtime();
  EXPECT_GT(node.world().bodies()[0].v_o.x(), 0.0);
}

TEST(SimNodeRealtime, PausedAgentsVehicleBrakesInsteadOfHoldingItsLastCommand) {
  constexpr double kU = 1.0;           // m/s^2 north, below u_sat
  constexpr int kAccelerate = 10;      // ticks with the command before the pause
  constexpr double kPause = 5.0;       // s, from the end of those ticks
  constexpr int kPausedTicks = 20;     // 2 s into the pause: long stopped (v/u_max < 1 s)
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1));
  sim::MissionConfig m = small_mission(2);
  m.faults.push_back({kAccelerate * kTs, 1, "pause", kPause});
  sim::SimNode node(m, sim_bus);
  node.start();
  a1.publish_command(command(1, 0, kU));
  for (int k = 0; k < kAccelerate; ++k) node.step_realtime();
  ASSERT_GT(node.world().bodies()[0].v_o.x(), 0.5 * kU * kAccelerate * kTs);  // moving before the pause
  for (int k = 0; k < kPausedTicks; ++k) node.step_realtime();
  // Frozen (a pause, not a kill): the last command is not held, the vehicle brakes to a hover.
  EXPECT_NEAR(node.world().bodies()[0].v_o.norm(), 0.0, 1e-9);
}

TEST(SimNodeRealtime, CountsMissedPeriodEventsPerAgent) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a2(hub, transport::BusRole::agent(2));
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  a2.publish_event({0.0, 2, "missed_period", "late"});
  a2.publish_event({0.1, 2, "missed_period", "late"});
  node.step_realtime();
  ASSERT_EQ(node.agent_missed_periods().count(2), 1u);
  EXPECT_EQ(node.agent_missed_periods().at(2), 2u);
  EXPECT_EQ(node.agent_missed_periods().count(1), 0u);
}

TEST(SimNodeRealtime, NotedSummaryKeysAreInTheSummary) {
  constexpr int kMissed = 3;
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::SimNode node(small_mission(2), sim_bus);
  node.note_summary("missed_periods", {{"sim", kMissed}});
  EXPECT_EQ(node.finish(0.0)["missed_periods"]["sim"], kMissed);
}

TEST(AgentNodeRealtime, DoesNothingBeforeTheFirstOwnState) {
  const sim::MissionConfig m = small_mission(2);
  transport::MemoryHub hub;
  transport::MemoryBus bus(hub, transport::BusRole::agent(2));
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  node::AgentNode node(sim::agent_node_config(m, 2), bus);
  EXPECT_FALSE(node.has_own_state());
  EXPECT_FALSE(node.step_realtime(0));
  std::vector<core::Command> cmds;
  sim_bus.take_commands(cmds);
  EXPECT_TRUE(cmds.empty());
}

TEST(AgentNodeRealtime, OwnPeriodCounterIsEntrySeqAndCommandTick) {
  constexpr std::uint64_t kSimTick = 3, kOwnPeriod = 11;  // the agent's counter is its own
  const sim::MissionConfig m = small_mission(2);
  transport::MemoryHub hub;
  transport::MemoryBus bus(hub, transport::BusRole::agent(2));
  transport::MemoryBus peer(hub, transport::BusRole::agent(1));
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  node::AgentNode node(sim::agent_node_config(m, 2), bus);
  sim_bus.publish_state({2, kSimTick, kSimTick * kTs, m.homes_o[1], sim::Vec3::Zero()});
  ASSERT_TRUE(node.step_realtime(kOwnPeriod));
  std::vector<core::Command> cmds;
  sim_bus.take_commands(cmds);
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(cmds[0].tick, kOwnPeriod);
  std::vector<core::SwarmEntry> entries;
  peer.take_entries(entries);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].seq, kOwnPeriod);
  EXPECT_DOUBLE_EQ(entries[0].stamp, kOwnPeriod * kTs);
  EXPECT_EQ(entries[0].r_o, m.homes_o[1]);  // the newest own state, whatever its sim tick
}

TEST(AgentNodeRealtime, TickWithoutItInTheAliveListStopsIt) {
  const sim::MissionConfig m = small_mission(2);
  transport::MemoryHub hub;
  transport::MemoryBus bus(hub, transport::BusRole::agent(2));
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  node::AgentNode node(sim::agent_node_config(m, 2), bus);
  sim_bus.publish_state({2, 0, 0.0, m.homes_o[1], sim::Vec3::Zero()});
  ASSERT_TRUE(node.step_realtime(0));
  core::Tick tick;
  tick.k = 1;
  tick.t = kTs;
  tick.alive = {1};
  sim_bus.publish_tick(tick);
  EXPECT_FALSE(node.step_realtime(1));
  EXPECT_FALSE(node.alive());
}

}  // namespace
