// SimNode lockstep protocol and the in-process runner's determinism.
#include "swarmnav/sim/sim_node.hpp"
#include "swarmnav/sim/inproc_runner.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {
using namespace swarmnav;
using sim::MissionConfig;

MissionConfig small_mission(int n) {
  MissionConfig m;
  for (int k = 0; k < n; ++k) {
    m.ids.push_back(static_cast<core::AgentId>(k + 1));
    m.homes_o.push_back(sim::Vec3(0.0, 1.5 * k, -4.0));
  }
  m.leader = 1;
  m.waypoints_o = {sim::Vec3(0, 0, -4), sim::Vec3(5, 0, -4), sim::Vec3(0, 0, -4)};
  m.duration = 300.0;
  return m;
}

TEST(SimNode, PublishesStatesAndTickZeroOnStart) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1)), a2(hub, transport::BusRole::agent(2));
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  std::vector<core::Tick> ticks;
  std::vector<core::AgentState> states;
  a2.take_ticks(ticks);
  a2.take_states(states);
  ASSERT_EQ(ticks.size(), 1u);
  EXPECT_EQ(ticks[0].k, 0u);
  EXPECT_EQ(ticks[0].alive, (std::vector<core::AgentId>{1, 2}));
  ASSERT_EQ(states.size(), 1u);  // only its own state
  EXPECT_EQ(states[0].id, 2u);
}

TEST(SimNode, IntegratesOnlyWhenEveryLiveAgentAnswered) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1)), a2(hub, transport::BusRole::agent(2));
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  a1.publish_command({1, 0, sim::Vec3(1, 0, 0), core::TaskState::Lead, false});
  EXPECT_FALSE(node.poll());
  EXPECT_EQ(node.waiting_for(), (std::vector<core::AgentId>{2}));
  a2.publish_command({2, 0, sim::Vec3::Zero(), core::TaskState::Init, false});
  EXPECT_TRUE(node.poll());
  EXPECT_EQ(node.tick(), 1u);
  EXPECT_NEAR(node.world().bodies()[0].r_o.x(), 0.5 * 1.0 * 0.01, 1e-15);  // (3.21)
}

TEST(SimNode, KillFaultRemovesAgentFromAliveList) {
  auto m = small_mission(3);
  m.faults.push_back({0.2, 3, "kill"});
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a3(hub, transport::BusRole::agent(3));
  sim::SimNode node(m, sim_bus);
  node.start();
  for (std::uint64_t k = 0; k < 2; ++k) {
    for (core::AgentId id : {1u, 2u, 3u})
      sim_bus.publish_command({id, k, sim::Vec3::Zero(), core::TaskState::Init, false});
    ASSERT_TRUE(node.poll());
  }
  std::vector<core::Tick> ticks;
  a3.take_ticks(ticks);
  ASSERT_EQ(ticks.size(), 3u);
  EXPECT_EQ(ticks[2].alive, (std::vector<core::AgentId>{1, 2}));
  EXPECT_EQ(node.alive_count(), 2u);
}

TEST(SimNode, FailedAgentNoLongerBlocksTheTick) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::SimNode node(small_mission(2), sim_bus);
  node.start();
  sim_bus.publish_command({1, 0, sim::Vec3::Zero(), core::TaskState::Lead, false});
  EXPECT_FALSE(node.poll());
  node.fail_agent(2, "lockstep timeout");
  EXPECT_TRUE(node.poll());
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(InprocRunner, TwoRunsAreBitForBitIdentical) {
  const auto m = small_mission(4);
  const std::string a = ::testing::TempDir() + "/swarmnav_det_a", b = ::testing::TempDir() + "/swarmnav_det_b";
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
  const auto ra = sim::run_inproc(m, a);
  const auto rb = sim::run_inproc(m, b);
  EXPECT_TRUE(ra.summary["success"].get<bool>());
  const std::string ta = read(a + "/ticks.csv");
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_EQ(ta, read(b + "/ticks.csv"));
  EXPECT_EQ(read(a + "/events.csv"), read(b + "/events.csv"));
}

TEST(InprocRunner, StopsAtTheTimeLimit) {
  auto m = small_mission(3);
  m.duration = 3.0;  // far too short for the mission
  const auto r = sim::run_inproc(m);
  EXPECT_TRUE(r.summary["timed_out"].get<bool>());
  EXPECT_FALSE(r.summary["success"].get<bool>());
  EXPECT_NEAR(r.summary["sim_time"].get<double>(), 3.0, 1e-9);
}

}  // namespace

// vehicle: quadrotor writes vehicle.csv row for row with ticks.csv (same tick, id and order), the
// rigid body starting level at hover: thrust m g, every rotor at sqrt(m g / (4 k_T)) (3.9, 3.13).
TEST(InprocRunner, QuadrotorRunWritesVehicleRowsBesideTickRows) {
  constexpr double kG = 9.80665;  // m/s², as the quadrotor model
  auto m = small_mission(3);
  m.duration = 5.0;
  m.vehicle.kind = sim::Vehicle::Quadrotor;
  const std::string dir = ::testing::TempDir() + "/swarmnav_vehicle_rows";
  std::filesystem::remove_all(dir);
  sim::run_inproc(m, dir);
  std::istringstream ticks(read(dir + "/ticks.csv")), vehicle(read(dir + "/vehicle.csv"));
  std::string t, v;
  std::getline(ticks, t), std::getline(vehicle, v);
  EXPECT_EQ(v, "tick,t,id,roll,pitch,yaw,thrust,w1,w2,w3,w4");
  const sim::QuadrotorParams& q = m.vehicle.quadrotor;
  int rows = 0;
  while (std::getline(ticks, t)) {
    ASSERT_TRUE(std::getline(vehicle, v)) << "vehicle.csv ends before ticks.csv, at row " << rows;
    const auto key = [](const std::string& line) {
      return line.substr(0, line.find(',', line.find(',', line.find(',') + 1) + 1));
    };
    ASSERT_EQ(key(t), key(v)) << "row " << rows;  // tick,t,id
    if (rows == 0) {
      std::istringstream f(v);
      std::vector<double> x;
      for (std::string c; std::getline(f, c, ',');) x.push_back(std::stod(c));
      EXPECT_NEAR(x[6], q.mass * kG, 1e-9);                             // thrust
      EXPECT_NEAR(x[7], std::sqrt(q.mass * kG / (4.0 * q.k_T)), 1e-6);  // w1
    }
    ++rows;
  }
  EXPECT_GT(rows, 3 * 40);
  EXPECT_FALSE(std::getline(vehicle, v)) << "vehicle.csv has rows past ticks.csv";
}

TEST(InprocRunner, PointMassRunWritesNoVehicleCsv) {
  const std::string dir = ::testing::TempDir() + "/swarmnav_no_vehicle_rows";
  std::filesystem::remove_all(dir);
  auto m = small_mission(2);
  m.duration = 2.0;
  sim::run_inproc(m, dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/vehicle.csv"));
}

// Proximity sensing (MissionConfig::outdoor.proximity_range): each live agent's perception of the
// tick lists the vehicles within the range, failed ones included, with their relative positions.
namespace {
constexpr double kProximityRange = 2.0;  // m: neighbours 1.5 m apart in range, 3 m apart not

// The perceptions agents 1 and 2 have after the sim's start (tick 0) of mission m.
std::pair<std::vector<core::Perception>, std::vector<core::Perception>> perceptions_at_start(const MissionConfig& m) {
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a1(hub, transport::BusRole::agent(1)), a2(hub, transport::BusRole::agent(2));
  sim::SimNode node(m, sim_bus);
  node.start();
  std::pair<std::vector<core::Perception>, std::vector<core::Perception>> p;
  a1.take_perceptions(p.first);
  a2.take_perceptions(p.second);
  return p;
}
}  // namespace

TEST(SimNode, ProximityPerceptionListsTheVehiclesWithinTheRange) {
  auto m = small_mission(3);  // homes 1.5 m apart along east
  m.outdoor.proximity_range = kProximityRange;
  const auto [p1, p2] = perceptions_at_start(m);
  ASSERT_EQ(p1.size(), 1u);
  EXPECT_EQ(p1[0].id, 1u);
  EXPECT_EQ(p1[0].tick, 0u);
  ASSERT_EQ(p1[0].agents.size(), 1u);  // 2; 3 is 3 m away
  EXPECT_EQ(p1[0].agents[0].id, 2u);
  EXPECT_EQ(p1[0].agents[0].r_rel, core::Vec2(0.0, 1.5));
  EXPECT_EQ(p1[0].agents[0].down_rel, 0.0);
  ASSERT_EQ(p2.size(), 1u);
  ASSERT_EQ(p2[0].agents.size(), 2u);  // 1 and 3, both 1.5 m away, in id order
  EXPECT_EQ(p2[0].agents[0].id, 1u);
  EXPECT_EQ(p2[0].agents[1].id, 3u);
  EXPECT_EQ(p2[0].agents[1].r_rel, core::Vec2(0.0, 1.5));
}

TEST(SimNode, ProximityPerceptionKeepsAFailedVehicleAndNoneIsSentForIt) {
  auto m = small_mission(3);
  m.outdoor.proximity_range = kProximityRange;
  m.faults.push_back({0.0, 2, "kill"});  // agent 2 fails at once and hovers between 1 and 3
  const auto [p1, p2] = perceptions_at_start(m);
  ASSERT_EQ(p1.size(), 1u);
  ASSERT_EQ(p1[0].agents.size(), 1u);
  EXPECT_EQ(p1[0].agents[0].id, 2u);  // still in the world: still sensed
  EXPECT_TRUE(p2.empty());            // a failed agent perceives nothing
}

TEST(SimNode, NoProximityPerceptionWhenTheRangeIsZero) {
  const auto [p1, p2] = perceptions_at_start(small_mission(2));
  EXPECT_TRUE(p1.empty());
  EXPECT_TRUE(p2.empty());
}
