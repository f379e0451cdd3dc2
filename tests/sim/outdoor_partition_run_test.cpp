// Partitions over whole in-process outdoor missions (fault kind partition, docs/RELIABILITY.md
// "Partitions"): the cut-off side elects its own leader, and when the partition heals the two-leader
// rule ends the second leadership at once, on a clean and on a lossy, delayed channel, and nobody
// collides; a partition that heals after the first leader finished the path ends the other's path.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::core::AgentId;

constexpr int kAgents = 8;      // the thesis outdoor test (4.5.2)
constexpr AgentId kLeader = 1;  // default outdoor leader
constexpr double kCut = 60.0;   // s, during FLOW
constexpr double kLong = 20.0;  // s, longer than T_elect: the cut side elects
const std::vector<AgentId> kRear{5, 6, 7, 8};
constexpr AgentId kRearLeader = 5;   // lowest FLOW id of the cut side
constexpr double kLossyLoss = 0.3;   // 30 % of the entries lost,
constexpr double kLossyBurst = 3.0;  // in bursts of 3 on average,
constexpr double kLossyTau = 0.3;    // s, tau_com
// Bound on the second leadership after the heal (docs/FIDELITY.md "Leader failover"): the higher id
// yields at the first LEAD entry of the lower one that reaches it; T_msg (2 s) bounds that gap.
constexpr double kHealBound = 2.0;  // s
constexpr double kDq = 0.55;        // m, quadrotor diameter (Table 4.3)
// The path is done at ~94 s without faults; a 5 s partition from 89.86 s of the leader's side
// lets the other side elect (4 s) right after the leader finished.
constexpr double kLateCut = 89.85696397438264, kShort = 5.0;
const std::vector<AgentId> kLeaderSide{1, 6, 7, 8};

nlohmann::json run(sc::Scenario s) { return swarmnav::sim::run_inproc(sc::mission_config(s)).summary; }

sc::Scenario partitioned(double t, double duration, const std::vector<AgentId>& group) {
  sc::Scenario s = sc::default_outdoor_scenario(kAgents);
  sc::FaultSpec f;
  f.t = t;
  f.kind = "partition";
  f.duration = duration;
  f.group = group;
  f.agent = group.front();
  s.faults.push_back(f);
  return s;
}

void expect_second_leader_ends_after_heal(const nlohmann::json& j, double heal) {
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][0]["id"], kLeader);
  EXPECT_EQ(j["leaders"][1]["id"], kRearLeader);
  ASSERT_FALSE(j["leaders"][1]["to"].is_null());
  const double end = j["leaders"][1]["to"].get<double>();
  EXPECT_GE(end, heal);
  EXPECT_LE(end, heal + kHealBound);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), kDq);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
}

}  // namespace

TEST(OutdoorPartitionRun, CutSideElectsItsLeaderWhichYieldsWhenThePartitionHeals) {
  expect_second_leader_ends_after_heal(run(partitioned(kCut, kLong, kRear)), kCut + kLong);
}

TEST(OutdoorPartitionRun, OnALossyDelayedChannelTheSecondLeaderEndsTooAndNobodyCollides) {
  sc::Scenario s = partitioned(kCut, kLong, kRear);
  s.channel.loss = kLossyLoss;
  s.channel.burst_length = kLossyBurst;
  s.channel.tau_com = kLossyTau;
  expect_second_leader_ends_after_heal(run(s), kCut + kLong);
}

TEST(OutdoorPartitionRun, SecondLeaderStopsWhenTheFirstHasFinishedThePath) {
  const auto j = run(partitioned(kLateCut, kShort, kLeaderSide));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), kDq);
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  ASSERT_FALSE(j["leaders"][1]["to"].is_null());
  EXPECT_LE(j["leaders"][1]["to"].get<double>(), kLateCut + kShort + kHealBound);
}

TEST(OutdoorPartitionRun, ShortPartitionChangesNoLeader) {
  constexpr double kBrief = 1.0;  // s, shorter than T_elect
  const auto j = run(partitioned(kCut, kBrief, kRear));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_EQ(j["leaders"].size(), 1u) << j["leaders"].dump();
}

// Proximity sensing (outdoor.proximity_range, docs/FIDELITY.md "Proximity sensing"): a 20 s
// partition of the in-process campaign (seed 46) in which the two blind sides collide, each keeping
// the other's vehicles at their last known positions, is flown without a collision when the agents
// sense the vehicles near them.
TEST(OutdoorPartitionRun, ProximitySensingKeepsTheBlindSidesApart) {
  constexpr std::uint64_t kSeed = 46;
  constexpr double kAt = 76.65188307994673;  // s, drawn by the campaign for that seed
  const std::vector<AgentId> kCutOff{2, 4, 6, 8};
  constexpr double kRange = 10.0;  // m, beyond the pass-over look-ahead (6.6 m)
  sc::Scenario s = partitioned(kAt, kLong, kCutOff);
  s.seed = kSeed;
  const auto blind = run(s);
  ASSERT_LT(blind["min_distance"]["overall"].get<double>(), kDq) << "the scene no longer collides without sensing";
  s.outdoor.proximity_range = kRange;
  const auto j = run(s);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), kDq) << j["closest_pair"].dump();
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
}
