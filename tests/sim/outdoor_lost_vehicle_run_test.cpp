// A killed vehicle that hovers where it failed (on_failure hover), right in the formation's path,
// in whole in-process missions of the default outdoor scenario: the swarm keeps it as an obstacle
// (outdoor.lost_vehicles obstacle, docs/FIDELITY.md "Failed vehicles as obstacles") and completes
// without a collision; with `forget` (the thesis) it flies into it, and summary.json counts the
// dead vehicle in the closest pair.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::core::AgentId;

constexpr int kAgents = 8;  // the thesis outdoor test (4.5.2)

struct Kill {
  double t;  // s
  AgentId agent;
};

// Kills that ended in a collision with the hovering vehicle before it was kept as an obstacle
// (min distance 0.009-0.18 m; the leader, agent 1, at 0.00-0.33 m, docs/RELIABILITY.md): followers
// behind it on the formation's way, the new lattice's node on the dead leader.
const Kill kInThePath[] = {{30.0, 6}, {40.0, 3}, {70.0, 2}, {20.0, 5}, {20.0, 1}, {50.0, 1}, {90.0, 1}};

sc::Scenario killing(const Kill& k, swarmnav::agent::LostVehicles lost) {
  sc::Scenario s = sc::default_outdoor_scenario(kAgents);
  s.on_failure = sc::FailurePolicy::Hover;
  s.outdoor.lost_vehicles = lost;
  s.faults.push_back({k.t, k.agent, "kill"});
  return s;
}

nlohmann::json run(const sc::Scenario& s) { return swarmnav::sim::run_inproc(sc::mission_config(s)).summary; }

class KillInThePath : public ::testing::TestWithParam<Kill> {};

TEST_P(KillInThePath, TheSwarmAvoidsTheHoveringVehicleAndCompletes) {
  const auto j = run(killing(GetParam(), swarmnav::agent::LostVehicles::Obstacle));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_GT(j["min_distance"]["overall"].get<double>(), j["d_q"].get<double>());
  EXPECT_EQ(j["waypoints_visited"], j["waypoints_total"]);
}

INSTANTIATE_TEST_SUITE_P(OutdoorLostVehicleRun, KillInThePath, ::testing::ValuesIn(kInThePath),
                         [](const ::testing::TestParamInfo<Kill>& i) {
                           return "agent" + std::to_string(i.param.agent) + "_at" +
                                  std::to_string(static_cast<int>(i.param.t)) + "s";
                         });

TEST(OutdoorLostVehicleRun, ForgottenTheVehicleIsHitAndCountedInTheClosestPair) {
  const Kill k{40.0, 3};
  const auto j = run(killing(k, swarmnav::agent::LostVehicles::Forget));
  EXPECT_FALSE(j["no_collision"].get<bool>());
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_LT(j["min_distance"]["overall"].get<double>(), j["d_q"].get<double>());
}

}  // namespace
