// Scenario keys of the indoor perception noise: noise.relative, noise.obstacle, noise.miss
// (docs/SCENARIO.md), what reaches the sim, and what is refused.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {
namespace sc = swarmnav::scenario;
using ::testing::HasSubstr;

constexpr double kSigma = 0.03;  // m
constexpr double kMiss = 0.1;

sc::ScenarioError load_error(const std::string& yaml) { return swarmnav::testing::load_error(yaml, "noise.yaml"); }

const char* kNoisyIndoor =
    "mode: indoor\nseed: 5\nnoise:\n  relative: {sigma: 0.03}\n  obstacle: {sigma: [0.03, 0.01], bias: 0.02}\n"
    "  miss: 0.1\n";

TEST(ScenarioPerceptionNoise, DefaultIsTheExactSensing) {
  EXPECT_FALSE(sc::default_indoor_corridor("straight", 0.9, 30, 1).perception_noise.active());
  EXPECT_EQ(sc::to_yaml(sc::default_indoor_corridor("straight", 0.9, 30, 1)).find("\nnoise:"), std::string::npos);
}

TEST(ScenarioPerceptionNoise, KeysReachTheSimWithTheRunSeed) {
  const sc::Scenario s = sc::load_scenario_text(kNoisyIndoor, "noisy.yaml");
  const auto c = sc::indoor_sim_config(s);
  EXPECT_DOUBLE_EQ(c.noise.relative.sigma.x(), kSigma);
  EXPECT_DOUBLE_EQ(c.noise.relative.sigma.y(), kSigma);
  EXPECT_DOUBLE_EQ(c.noise.obstacle.sigma.y(), 0.01);
  EXPECT_DOUBLE_EQ(c.noise.obstacle.bias.x(), 0.02);
  EXPECT_DOUBLE_EQ(c.noise.miss, kMiss);
  EXPECT_EQ(c.noise_seed, 5u);
}

TEST(ScenarioPerceptionNoise, RoundTripsThroughTheScenarioAsRun) {
  const sc::Scenario s = sc::load_scenario_text(kNoisyIndoor, "noisy.yaml");
  EXPECT_EQ(sc::load_scenario_text(sc::to_yaml(s), "again.yaml"), s);
}

TEST(ScenarioPerceptionNoise, OutdoorsIsAnErrorNamingTheKey) {
  EXPECT_EQ(load_error("mode: outdoor\nnoise:\n  miss: 0.1\n").key(), "noise.miss");
  EXPECT_EQ(load_error("mode: outdoor\nnoise:\n  relative: {sigma: 0.1}\n").key(), "noise.relative");
}

TEST(ScenarioPerceptionNoise, MissOfOneOrAThreeAxisSigmaIsAnError) {
  EXPECT_EQ(load_error("mode: indoor\nnoise:\n  miss: 1.0\n").key(), "noise.miss");
  const auto e = load_error("mode: indoor\nnoise:\n  obstacle: {sigma: [0.1, 0.1, 0.1]}\n");
  EXPECT_EQ(e.key(), "noise.obstacle.sigma");
  EXPECT_THAT(e.what(), HasSubstr("[n, e]"));
}

}  // namespace
