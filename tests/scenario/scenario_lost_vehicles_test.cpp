// The scenario key outdoor.lost_vehicles (obstacle | forget, docs/SCENARIO.md): default, loading,
// the emitted scenario.yaml (written only when not the default) and bad values.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::agent::LostVehicles;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kFile = "lost.yaml";

TEST(ScenarioLostVehicles, DefaultIsObstacle) {
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\n", kFile).outdoor.lost_vehicles, LostVehicles::Obstacle);
}

TEST(ScenarioLostVehicles, ForgetLoadsAndRoundTrips) {
  const auto s = sc::load_scenario_text("mode: outdoor\noutdoor: {lost_vehicles: forget}\n", kFile);
  EXPECT_EQ(s.outdoor.lost_vehicles, LostVehicles::Forget);
  const std::string yaml = sc::to_yaml(s);
  EXPECT_THAT(yaml, HasSubstr("  lost_vehicles: forget"));
  EXPECT_EQ(sc::load_scenario_text(yaml, kFile), s);
}

TEST(ScenarioLostVehicles, DefaultIsNotWrittenSoEarlierFilesStayTheSame) {
  EXPECT_THAT(sc::to_yaml(sc::default_outdoor_scenario()), Not(HasSubstr("lost_vehicles")));
}

TEST(ScenarioLostVehicles, BadValueNamesTheKey) {
  const auto e = swarmnav::testing::load_error("mode: outdoor\noutdoor:\n  lost_vehicles: ghost\n", kFile);
  EXPECT_EQ(e.key(), "outdoor.lost_vehicles");
  EXPECT_THAT(e.what(), HasSubstr("ghost"));
}

}  // namespace
