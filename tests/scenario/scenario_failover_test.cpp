// The scenario keys outdoor.failover and indoor.failover (elect | none, leader failover,
// docs/SCENARIO.md): default, loading, the emitted scenario.yaml (written only when not the
// default) and bad values.
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {
namespace sc = swarmnav::scenario;
using swarmnav::agent::Failover;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kFile = "failover.yaml";

TEST(ScenarioFailover, DefaultIsElect) {
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\n", kFile).outdoor.failover, Failover::Elect);
}

TEST(ScenarioFailover, NoneLoadsAndRoundTrips) {
  const auto s = sc::load_scenario_text("mode: outdoor\noutdoor: {failover: none}\n", kFile);
  EXPECT_EQ(s.outdoor.failover, Failover::None);
  const std::string yaml = sc::to_yaml(s);
  EXPECT_THAT(yaml, HasSubstr("  failover: none"));
  EXPECT_EQ(sc::load_scenario_text(yaml, kFile), s);
}

TEST(ScenarioFailover, DefaultIsNotWrittenSoEarlierFilesStayTheSame) {
  EXPECT_THAT(sc::to_yaml(sc::default_outdoor_scenario()), Not(HasSubstr("failover")));
}

TEST(ScenarioFailover, BadValueNamesTheKey) {
  try {
    sc::load_scenario_text("mode: outdoor\noutdoor:\n  failover: vote\n", kFile);
    ADD_FAILURE() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "outdoor.failover");
    EXPECT_THAT(e.what(), HasSubstr("vote"));
  }
}

TEST(ScenarioFailover, ElectNeedsTmsgBelowTheElectionDelay) {
  try {
    sc::load_scenario_text("mode: outdoor\noutdoor:\n  T_msg: 5\n", kFile);
    ADD_FAILURE() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "outdoor.T_msg");
  }
  EXPECT_NO_THROW(sc::load_scenario_text("mode: outdoor\noutdoor:\n  T_msg: 5\n  failover: none\n", kFile));
}

TEST(ScenarioFailover, IndoorDefaultIsElectAndIsNotWritten) {
  const auto s = sc::load_scenario_text("mode: indoor\n", kFile);
  EXPECT_EQ(s.indoor.failover, Failover::Elect);
  EXPECT_THAT(sc::to_yaml(s), Not(HasSubstr("failover:")));  // the name is the file stem "failover"
}

TEST(ScenarioFailover, IndoorNoneLoadsAndRoundTripsApartFromOutdoor) {
  const auto s = sc::load_scenario_text("mode: indoor\nindoor: {failover: none}\n", kFile);
  EXPECT_EQ(s.indoor.failover, Failover::None);
  EXPECT_EQ(s.outdoor.failover, Failover::Elect);
  const auto back = sc::load_scenario_text(sc::to_yaml(s), kFile);
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.indoor.failover, Failover::None);
}

TEST(ScenarioFailover, IndoorBadValueNamesTheKey) {
  try {
    sc::load_scenario_text("mode: indoor\nindoor:\n  failover: vote\n", kFile);
    ADD_FAILURE() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "indoor.failover");
  }
}

}  // namespace
