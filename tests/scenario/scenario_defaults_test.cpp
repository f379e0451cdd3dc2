// Built-in scenarios: the thesis outdoor test (4.5.2, Tables 4.2-4.3) and the indoor tests (5.4).
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

namespace sc = swarmnav::scenario;

namespace {
constexpr int kDefaultAgents = 8;  // 4.5.2 text: N = 8
constexpr int kTable43Agents = 7;  // Table 4.3: N = 7
constexpr double kSpacing = 1.5;   // d_i, Table 4.3
constexpr double kAltitude = 4.0;  // Table 4.2, local altitude of every waypoint
constexpr double kTauCom = 0.2;    // s, 4.5.3
}  // namespace

TEST(DefaultOutdoor, HasEightAgentsWithIdsOneToN) {
  const auto s = sc::default_outdoor_scenario();
  ASSERT_EQ(s.agents_count(), kDefaultAgents);
  for (int k = 0; k < kDefaultAgents; ++k) EXPECT_EQ(s.agents[k].id, static_cast<swarmnav::core::AgentId>(k + 1));
  EXPECT_EQ(s.mode, sc::Mode::Outdoor);
}

TEST(DefaultOutdoor, SupportsTheSevenAgentsOfTable43) {
  const auto s = sc::default_outdoor_scenario(kTable43Agents);
  EXPECT_EQ(s.agents_count(), kTable43Agents);
}

TEST(DefaultOutdoor, HomesLieAlongEastSpacedByDiAtMissionAltitude) {
  const auto s = sc::default_outdoor_scenario();
  for (int k = 0; k < s.agents_count(); ++k) {
    EXPECT_DOUBLE_EQ(s.agents[k].home_o.x(), 0.0);
    EXPECT_DOUBLE_EQ(s.agents[k].home_o.y(), kSpacing * k);
    EXPECT_DOUBLE_EQ(s.agents[k].home_o.z(), -kAltitude);
  }
}

TEST(DefaultOutdoor, LeaderIsFirstInLineAtTheLocalOrigin) {
  const auto s = sc::default_outdoor_scenario();
  const auto* leader = s.find_agent(s.leader);
  ASSERT_NE(leader, nullptr);
  EXPECT_EQ(s.leader, s.agents.front().id);
  EXPECT_DOUBLE_EQ(leader->home_o.head<2>().norm(), 0.0);
}

TEST(DefaultOutdoor, WaypointsAreTable42InLocalNed) {
  const auto s = sc::default_outdoor_scenario();
  const std::vector<Eigen::Vector3d> table42 = {{0.0, 0.0, -kAltitude},
                                                {11.0, 0.0, -kAltitude},
                                                {11.0, -15.5, -kAltitude},
                                                {0.0, -15.5, -kAltitude},
                                                {0.0, 0.0, -kAltitude}};
  EXPECT_EQ(s.waypoints, table42);
}

TEST(DefaultOutdoor, ParametersAreTable43) {
  const auto s = sc::default_outdoor_scenario();
  const auto& o = s.outdoor;
  EXPECT_DOUBLE_EQ(o.Ts, 0.1);
  EXPECT_DOUBLE_EQ(o.d_q, 0.55);
  EXPECT_DOUBLE_EQ(o.d_i, 1.5);
  EXPECT_DOUBLE_EQ(o.d_c, 1.65);
  EXPECT_DOUBLE_EQ(o.d_r, 5.0);
  EXPECT_DOUBLE_EQ(o.alpha_deg, 0.0);
  EXPECT_DOUBLE_EQ(o.u_sat, 2.0);
  EXPECT_DOUBLE_EQ(o.v_sat, 0.5);
  EXPECT_DOUBLE_EQ(o.eps_r, 0.5);
  EXPECT_DOUBLE_EQ(o.delta_w_th, 2.0);
  EXPECT_DOUBLE_EQ(o.T_msg, 2.0);
  EXPECT_DOUBLE_EQ(o.T_ini, 5.0);
  EXPECT_DOUBLE_EQ(o.T_fol, 10.0);
  EXPECT_DOUBLE_EQ(o.T_led, 10.0);
  EXPECT_DOUBLE_EQ(o.T_del, 5.0);
  EXPECT_DOUBLE_EQ(o.T_for, 40.0);
  EXPECT_DOUBLE_EQ(o.T_end, 10.0);
}

TEST(DefaultOutdoor, ChannelDelayIsTheMeasuredOneHopDelay) {
  EXPECT_DOUBLE_EQ(sc::default_outdoor_scenario().channel.tau_com, kTauCom);
}

// Any connected formation with neighbour spacing d_r spans at most (N-1)*d_r, and the homes span
// (N-1)*d_i: a range above both makes every pair one hop at all times.
TEST(DefaultOutdoor, CommunicationRangeMakesTheSwarmOneHop) {
  const auto s = sc::default_outdoor_scenario();
  const double n_minus_1 = s.agents_count() - 1;
  EXPECT_GT(s.channel.d_com, n_minus_1 * s.outdoor.d_r);
  for (const auto& a : s.agents)
    for (const auto& b : s.agents) EXPECT_LT((a.home_o - b.home_o).norm(), s.channel.d_com);
}

TEST(DefaultOutdoor, RejectsZeroAgents) { EXPECT_THROW(sc::default_outdoor_scenario(0), sc::ScenarioError); }

TEST(DefaultIndoorCorridor, StraightCorridorFollowsSection54) {
  constexpr double kWidth = 0.9;
  constexpr int kAgents = 30;
  constexpr std::uint64_t kSeed = 7;
  const auto s = sc::default_indoor_corridor("straight", kWidth, kAgents, kSeed);
  EXPECT_EQ(s.mode, sc::Mode::Indoor);
  EXPECT_EQ(s.map.builtin, "corridor_straight");
  EXPECT_DOUBLE_EQ(s.map.width, kWidth);
  EXPECT_DOUBLE_EQ(s.map.length, 10.0);
  EXPECT_EQ(s.agents_count(), kAgents);
  EXPECT_TRUE(s.random_init.enabled);
  EXPECT_EQ(s.random_init.count, kAgents);
  EXPECT_EQ(s.random_init.seed, kSeed);
  EXPECT_EQ(s.random_init.trials, 30);
}

TEST(DefaultIndoorCorridor, LeaderIsAgentN) {
  constexpr int kAgents = 12;
  const auto s = sc::default_indoor_corridor("L", 0.7, kAgents, 1);
  EXPECT_EQ(s.map.builtin, "corridor_L");
  EXPECT_EQ(s.leader, static_cast<swarmnav::core::AgentId>(kAgents));
}

TEST(DefaultIndoorCorridor, CommunicationFollowsSensing) {
  const auto s = sc::default_indoor_corridor("straight", 0.9, 30, 1);
  EXPECT_DOUBLE_EQ(s.channel.d_com, s.indoor.d_s);
  EXPECT_DOUBLE_EQ(s.channel.tau_com, 0.0);
}

TEST(DefaultIndoorCorridor, ParametersAreTable51) {
  const auto& p = sc::default_indoor_corridor("straight", 0.9, 30, 1).indoor;
  EXPECT_DOUBLE_EQ(p.Ts, 0.01);
  EXPECT_DOUBLE_EQ(p.u_max, 0.025);
  EXPECT_DOUBLE_EQ(p.d_c, 0.3);
  EXPECT_DOUBLE_EQ(p.d_o, 0.1);
  EXPECT_DOUBLE_EQ(p.d_s, 2.0);
  EXPECT_DOUBLE_EQ(p.d_l, 0.05);
  EXPECT_DOUBLE_EQ(p.d_n, 1.0);
  EXPECT_DOUBLE_EQ(p.phi_d, 0.2);
  EXPECT_DOUBLE_EQ(p.u_sat, 0.02);
  EXPECT_DOUBLE_EQ(p.K_obs, 200.0);
  EXPECT_DOUBLE_EQ(p.eps_obs, 0.0001);
  EXPECT_DOUBLE_EQ(p.l_o, 0.7);
  EXPECT_DOUBLE_EQ(p.K_col, 200.0);
  EXPECT_DOUBLE_EQ(p.eps_col, 0.0001);
  EXPECT_DOUBLE_EQ(p.l_c, 0.7);
  EXPECT_DOUBLE_EQ(p.K_con, 200.0);
  EXPECT_DOUBLE_EQ(p.eps_con, 0.0001);
  EXPECT_DOUBLE_EQ(p.l_n, 0.7);
  EXPECT_DOUBLE_EQ(p.K_com, 0.1);
  EXPECT_DOUBLE_EQ(p.alpha_com, 0.8);
  EXPECT_DOUBLE_EQ(p.K_led, 0.06);
  EXPECT_DOUBLE_EQ(p.alpha_lsat, 0.7);
  EXPECT_DOUBLE_EQ(p.alpha_lcon, 0.95);
}

TEST(DefaultIndoorCorridor, RejectsUnknownShape) {
  EXPECT_THROW(sc::default_indoor_corridor("zigzag", 0.9, 30, 1), sc::ScenarioError);
}

TEST(DefaultIndoorCorridor, RejectsNonPositiveWidth) {
  EXPECT_THROW(sc::default_indoor_corridor("straight", -0.9, 30, 1), sc::ScenarioError);
}

TEST(DefaultIndoorBuilding, HundredAgentsTenTrials) {
  const auto s = sc::default_indoor_building();
  EXPECT_EQ(s.map.builtin, "building");
  EXPECT_EQ(s.agents_count(), 100);
  EXPECT_EQ(s.random_init.trials, 10);
  EXPECT_EQ(s.leader, 100u);
}
