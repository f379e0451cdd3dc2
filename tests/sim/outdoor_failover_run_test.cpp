// Leader failover over whole in-process missions (outdoor.failover elect, docs/FIDELITY.md "Leader
// failover"): the leader killed during FLOW, then its successor too, and a lossy, delayed channel
// on which two agents lead at once for a while. Each test reads summary.json's failover fields.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::core::AgentId;

constexpr int kAgents = 8;             // the thesis outdoor test (4.5.2)
constexpr AgentId kLeader = 1;         // default outdoor leader
constexpr AgentId kSuccessor = 2;      // lowest FLOW follower id
constexpr AgentId kThird = 3;          // next one
constexpr double kLeaderKill = 90.0;   // s, during FLOW (outdoor_faults.yaml)
constexpr double kSecondKill = 140.0;  // s, the successor flying the path
constexpr double kLossyLoss = 0.3;     // the two-leader case: 30 % of the entries lost,
constexpr double kLossyBurst = 3.0;    // in bursts of 3 on average,
constexpr double kLossyTau = 0.3;      // s, tau_com;
constexpr double kLossyKill = 24.0;    // s: leader killed while the followers form; with seed 1
                                       // agents 5 and 4 both take the lead (found by a kill-time scan)
// Bound on the time with two leaders (docs/FIDELITY.md "Leader failover"): the higher id steps
// back at the first LEAD entry of the lower one that reaches it, tau_com + the losses in a row;
// T_msg (2 s) is the longest such gap after which the lower leader is still in its map.
constexpr double kTwoLeadersBound = 2.0;  // s

nlohmann::json run(sc::Scenario s) { return swarmnav::sim::run_inproc(sc::mission_config(s)).summary; }

// A killed agent lands (on_failure land): a dead vehicle hovering in the path is an obstacle no
// agent knows of (not handled by the failover; with `hover` the swarm can fly into it).
sc::Scenario killing(std::initializer_list<std::pair<double, AgentId>> kills) {
  sc::Scenario s = sc::default_outdoor_scenario(kAgents);
  s.on_failure = sc::FailurePolicy::Land;
  for (const auto& [t, id] : kills) s.faults.push_back({t, id, "kill"});
  return s;
}

TEST(OutdoorFailoverRun, LeaderKilledDuringFlowSuccessorCompletesTheMission) {
  const auto j = run(killing({{kLeaderKill, kLeader}}));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_EQ(j["waypoints_visited"], j["waypoints_total"]);
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][1]["id"], kSuccessor);
  EXPECT_DOUBLE_EQ(j["leaders"][0]["to"].get<double>(), kLeaderKill);
  ASSERT_EQ(j["failover_s"].size(), 1u);
  EXPECT_FALSE(j["failover_s"][0].is_null());
  EXPECT_DOUBLE_EQ(j["two_leaders_s"].get<double>(), 0.0);
}

TEST(OutdoorFailoverRun, SuccessorKilledTooAThirdLeaderTakesOver) {
  const auto j = run(killing({{kLeaderKill, kLeader}, {kSecondKill, kSuccessor}}));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  ASSERT_EQ(j["leaders"].size(), 3u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][2]["id"], kThird);
  ASSERT_EQ(j["failover_s"].size(), 2u);
  EXPECT_FALSE(j["failover_s"][1].is_null());
}

TEST(OutdoorFailoverRun, NoneKeepsTheThesisAbort) {
  sc::Scenario s = killing({{kLeaderKill, kLeader}});
  s.outdoor.failover = swarmnav::agent::Failover::None;
  const auto j = run(s);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_FALSE(j.contains("leaders"));  // the summary of the thesis runs is unchanged
}

TEST(OutdoorFailoverRun, TwoLeadersUnderLossEndWithinTheBoundWithoutCollision) {
  sc::Scenario s = killing({{kLossyKill, kLeader}});
  s.channel.loss = kLossyLoss;
  s.channel.tau_com = kLossyTau;
  s.channel.burst_length = kLossyBurst;
  const auto j = run(s);
  ASSERT_TRUE(j.contains("two_leaders_s"));
  // The case must happen for the test to mean anything: two agents LEAD at some tick.
  ASSERT_GT(j["two_leaders_s"].get<double>(), 0.0) << j["leaders"].dump();
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_LE(j["two_leaders_s"].get<double>(), kTwoLeadersBound) << j["leaders"].dump();
  EXPECT_TRUE(j["no_collision"].get<bool>()) << j["min_distance"].dump();
}

}  // namespace
