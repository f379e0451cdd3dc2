// The fault kind `pause` with its duration (docs/SCENARIO.md "Faults"): loading, the emitted
// scenario.yaml and the errors (no duration, a duration on a kill, indoors).
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {
namespace sc = swarmnav::scenario;
using ::testing::HasSubstr;

constexpr const char* kFile = "pause.yaml";

TEST(ScenarioPause, LoadsAndRoundTrips) {
  const auto s =
      sc::load_scenario_text("mode: outdoor\nfaults: [{t: 60, agent: 4, kind: pause, duration: 5}]\n", kFile);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, "pause");
  EXPECT_DOUBLE_EQ(s.faults[0].duration, 5.0);
  const std::string yaml = sc::to_yaml(s);
  EXPECT_THAT(yaml, HasSubstr("duration: 5"));
  EXPECT_EQ(sc::load_scenario_text(yaml, kFile), s);
}

TEST(ScenarioPause, NeedsADuration) {
  const auto e = swarmnav::testing::load_error("mode: outdoor\nfaults: [{t: 60, agent: 4, kind: pause}]\n", kFile);
  EXPECT_EQ(e.key(), "faults[0].duration");
}

TEST(ScenarioPause, DurationMustBePositive) {
  const auto e =
      swarmnav::testing::load_error("mode: outdoor\nfaults: [{t: 60, agent: 4, kind: pause, duration: 0}]\n", kFile);
  EXPECT_EQ(e.key(), "faults[0].duration");
}

TEST(ScenarioPause, AKillHasNoDuration) {
  const auto e =
      swarmnav::testing::load_error("mode: outdoor\nfaults: [{t: 60, agent: 4, kind: kill, duration: 5}]\n", kFile);
  EXPECT_EQ(e.key(), "faults[0].duration");
}

TEST(ScenarioPause, IsOutdoorOnly) {
  const auto e =
      swarmnav::testing::load_error("mode: indoor\nfaults: [{t: 10, agent: 3, kind: pause, duration: 5}]\n", kFile);
  EXPECT_EQ(e.key(), "faults[0].kind");
}

}  // namespace
