// Pause faults (a frozen companion computer) in whole in-process missions of the default outdoor
// scenario: the agent stops stepping and sending for the pause, its vehicle brakes to a hover
// (sim_node.hpp), and it comes back into the swarm (docs/RELIABILITY.md "Pauses").
#include "../support/run_files.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::core::AgentId;

constexpr int kAgents = 8;          // the thesis outdoor test (4.5.2)
constexpr AgentId kFollower = 4;    // a follower of the first ring
constexpr AgentId kLeader = 1;      // default outdoor leader
constexpr double kAt = 60.0;        // s, during FLOW (formation reached at 40.2 s)
constexpr double kShort = 5.0;      // s, longer than T_msg: its entry expires from every map
constexpr double kLong = 20.0;      // s, longer than T_elect and T_fol
constexpr double kJustAfter = 0.5;  // s after the pause: back in FORM to rejoin
constexpr double kRejoined = 30.0;  // s after the pause: FLOW again (measured 20.5 s, APF at v_sat)

sc::Scenario pausing(AgentId id, double duration) {
  sc::Scenario s = sc::default_outdoor_scenario(kAgents);
  s.faults.push_back({kAt, id, "pause", duration});
  return s;
}

// The task state agent `id` reported at time t (ticks.csv).
std::string state_at(const std::filesystem::path& dir, AgentId id, double t) {
  const long tick = static_cast<long>(t / 0.1 + 0.5);
  for (const auto& l : swarmnav::testing::lines(dir / "ticks.csv")) {
    std::stringstream ss(l);
    std::string k, tt, a, st;
    std::getline(ss, k, ',');
    std::getline(ss, tt, ',');
    std::getline(ss, a, ',');
    std::getline(ss, st, ',');
    if (k == std::to_string(tick) && a == std::to_string(id)) return st;
  }
  return "";
}

TEST(OutdoorPauseRun, FollowerPausedFiveSecondsRejoinsThroughFormWithoutCollision) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "outdoor_pause_follower";
  std::filesystem::remove_all(dir);
  const auto j = swarmnav::sim::run_inproc(sc::mission_config(pausing(kFollower, kShort)), dir.string()).summary;
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), j["d_q"].get<double>());
  EXPECT_EQ(state_at(dir, kFollower, kAt - 1.0), "FLOW");
  EXPECT_EQ(state_at(dir, kFollower, kAt + kShort + kJustAfter), "FORM");
  EXPECT_EQ(state_at(dir, kFollower, kAt + kShort + kRejoined), "FLOW");
  ASSERT_EQ(j["leaders"].size(), 1u) << j["leaders"].dump();  // nobody took the lead
}

// Follower 5 paused 5 s at 70.9 s (seed 38 of the 5 s pause campaign): follower 6 behind it passes
// over it as a lost vehicle and is right above it when it thaws and climbs to its FORM flight
// level. Follower 6 stays above it until it is clear (before: it descended onto it, 0.35 m).
TEST(OutdoorPauseRun, FollowerThawedUnderAPassingFollowerIsNotDescendedOnto) {
  constexpr AgentId kPaused = 5;
  constexpr double kPausedAt = 70.9;  // s
  sc::Scenario s = sc::default_outdoor_scenario(kAgents);
  s.faults.push_back({kPausedAt, kPaused, "pause", kShort});
  const auto j = swarmnav::sim::run_inproc(sc::mission_config(s)).summary;
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_GT(j["min_distance"]["flow"].get<double>(), j["d_q"].get<double>()) << j["closest_pair"].dump();
}

TEST(OutdoorPauseRun, LeaderPausedTwentySecondsIsReplacedThenLeadsAgain) {
  const auto j = swarmnav::sim::run_inproc(sc::mission_config(pausing(kLeader, kLong))).summary;
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), j["d_q"].get<double>());
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  // The successor leads from T_elect after the pause until the resumed leader's first entry
  // reaches it (it yields to the lower id); the leader keeps leading to the end of the path.
  EXPECT_NE(j["leaders"][1]["id"].get<AgentId>(), kLeader);
  EXPECT_LT(j["leaders"][1]["to"].get<double>(), kAt + kLong + 1.0);
  EXPECT_GT(j["leaders"][0]["to"].get<double>(), kAt + kLong);
}

}  // namespace
