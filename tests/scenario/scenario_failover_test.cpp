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

// Fault kind partition (outdoor): `agents` names one side, `duration` its length.
TEST(ScenarioPartition, LoadsAndRoundTrips) {
  const auto s = sc::load_scenario_text(
      "mode: outdoor\nfaults:\n  - {t: 60, kind: partition, duration: 20, agents: [5, 6, 7, 8]}\n", kFile);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, "partition");
  EXPECT_EQ(s.faults[0].group, (std::vector<swarmnav::core::AgentId>{5, 6, 7, 8}));
  EXPECT_EQ(s.faults[0].agent, 5u);
  EXPECT_DOUBLE_EQ(s.faults[0].duration, 20.0);
  EXPECT_EQ(sc::load_scenario_text(sc::to_yaml(s), kFile), s);
}

std::string partition_error(const std::string& fault, const std::string& mode = "outdoor") {
  try {
    sc::load_scenario_text("mode: " + mode + "\nfaults:\n  - " + fault + "\n", kFile);
  } catch (const sc::ScenarioError& e) {
    return e.key();
  }
  return "";
}

TEST(ScenarioPartition, BadPartitionsNameTheKey) {
  EXPECT_EQ(partition_error("{t: 60, kind: partition, duration: 20}"), "faults[0].agents");
  EXPECT_EQ(partition_error("{t: 60, kind: partition, agents: [2]}"), "faults[0].duration");
  EXPECT_EQ(partition_error("{t: 60, kind: partition, duration: 5, agents: [2, 99]}"), "faults[0].agents[1]");
  EXPECT_EQ(partition_error("{t: 60, kind: partition, duration: 5, agents: [2, 2]}"), "faults[0].agents[1]");
  EXPECT_EQ(partition_error("{t: 60, kind: partition, duration: 5, agents: [1, 2, 3, 4, 5, 6, 7, 8]}"),
            "faults[0].agents");
  EXPECT_EQ(partition_error("{t: 60, agent: 2, kind: partition, duration: 5, agents: [2]}"), "faults[0].agent");
  EXPECT_EQ(partition_error("{t: 60, agent: 2, kind: kill, agents: [2]}"), "faults[0].agents");
  EXPECT_EQ(partition_error("{t: 6, kind: partition, duration: 5, agents: [2]}", "indoor"), "faults[0].kind");
}

}  // namespace
