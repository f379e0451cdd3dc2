// The scenario key outdoor.proximity_range (m, docs/SCENARIO.md): default off, loading, the emitted
// scenario.yaml (written only when on) and bad values named by key.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {
namespace sc = swarmnav::scenario;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kFile = "proximity.yaml";

TEST(ScenarioProximity, DefaultIsOff) {
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\n", kFile).outdoor.proximity_range, 0.0);
  EXPECT_THAT(sc::to_yaml(sc::default_outdoor_scenario()), Not(HasSubstr("proximity_range")));
}

TEST(ScenarioProximity, ARangeLoadsAndRoundTrips) {
  const auto s = sc::load_scenario_text("mode: outdoor\noutdoor: {proximity_range: 12.5}\n", kFile);
  EXPECT_EQ(s.outdoor.proximity_range, 12.5);
  const std::string yaml = sc::to_yaml(s);
  EXPECT_THAT(yaml, HasSubstr("  proximity_range: 12.5"));
  EXPECT_EQ(sc::load_scenario_text(yaml, kFile), s);
}

TEST(ScenarioProximity, ANegativeRangeNamesTheKeyAndValue) {
  const auto e = swarmnav::testing::load_error("mode: outdoor\noutdoor:\n  proximity_range: -3\n", kFile);
  EXPECT_EQ(e.key(), "outdoor.proximity_range");
  EXPECT_THAT(e.what(), HasSubstr("-3"));
}

TEST(ScenarioProximity, SensingWithForgottenLostVehiclesIsRefused) {
  const auto e =
      swarmnav::testing::load_error("mode: outdoor\noutdoor:\n  proximity_range: 10\n  lost_vehicles: forget\n", kFile);
  EXPECT_EQ(e.key(), "outdoor.proximity_range");
  EXPECT_THAT(e.what(), HasSubstr("lost_vehicles"));
}

}  // namespace
