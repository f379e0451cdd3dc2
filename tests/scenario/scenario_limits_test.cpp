// Careless input caught at load (docs/SCENARIO.md "Limits"): a swarm of one, too many agents, too
// many ticks, delays that would overflow the tick count, a directory given as a scenario,
// a second YAML document. Each error names the key (or the file) and the value.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sc = swarmnav::scenario;
using ::testing::HasSubstr;

namespace {

sc::ScenarioError load_error(const std::string& yaml) { return swarmnav::testing::load_error(yaml, "careless.yaml"); }

TEST(ScenarioLimits, OneAgentIsNotASwarm) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 1\n");
  EXPECT_EQ(e.key(), "agents.count");
  EXPECT_EQ(e.value(), "1");
}

TEST(ScenarioLimits, AgentCountAboveTheLimitIsRejectedBeforeAnyAgentIsMade) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 1000000000\n");
  EXPECT_EQ(e.key(), "agents.count");
  EXPECT_EQ(e.value(), "1000000000");
  EXPECT_THAT(e.what(), HasSubstr("10000"));
}

TEST(ScenarioLimits, TheLargestSwarmIsAccepted) {
  EXPECT_NO_THROW(sc::load_scenario_text("mode: indoor\nrandom_init:\n  count: 10000\n", "big.yaml"));
}

// A run folder of (duration / Ts + 1) x N rows of ticks.csv: 10,000 agents fly the default 300 s
// (3.0e7 rows), not 600 s (6.0e7 rows, beyond the 5e7 limit).
TEST(ScenarioLimits, RunFolderBeyondTheRowLimitNamesDurationAndTheSwarm) {
  constexpr int kLargest = 10000;
  constexpr double kTooLong = 600.0;  // s at Ts = 0.1 s
  sc::Scenario s = sc::default_outdoor_scenario(kLargest);
  EXPECT_NO_THROW(sc::check_run_folder_size(s));
  s.duration = kTooLong;
  try {
    sc::check_run_folder_size(s);
    FAIL() << "a run folder of 6e7 rows was accepted";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "duration");
    EXPECT_EQ(e.value(), "600");
    EXPECT_THAT(e.what(), HasSubstr("10000 agents"));
    EXPECT_THAT(e.what(), HasSubstr("rows of ticks.csv"));
  }
}

TEST(ScenarioLimits, TooManyTicksNamesDurationAndTs) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  Ts: 1.0e-9\n");
  EXPECT_EQ(e.key(), "duration");
  EXPECT_THAT(e.what(), HasSubstr("outdoor.Ts"));
}

TEST(ScenarioLimits, HugeDelayAndJitterAreRejectedNotWrapped) {
  EXPECT_EQ(load_error("mode: outdoor\nchannel:\n  tau_com: 1.0e300\n").key(), "channel.tau_com");
  EXPECT_EQ(load_error("mode: outdoor\nchannel:\n  jitter: 1.0e300\n").key(), "channel.jitter");
}

TEST(ScenarioLimits, ASecondYamlDocumentIsAnError) {
  const auto e = load_error("mode: outdoor\n---\nmode: indoor\n");
  EXPECT_EQ(e.line(), 2);  // the line of the "---" that starts the second document
  EXPECT_THAT(e.what(), HasSubstr("second YAML document"));
}

TEST(ScenarioLimits, ADirectoryIsNamedAsNotAScenarioFile) {
  const std::string dir = ::testing::TempDir() + "/a_folder_not_a_scenario";
  std::filesystem::create_directories(dir);
  try {
    sc::load_scenario_file(dir);
    FAIL() << "a directory was loaded";
  } catch (const sc::ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir));
    EXPECT_THAT(e.what(), HasSubstr("is a directory"));
  }
}

}  // namespace

// yaml-cpp 0.7's LoadAll never returns on a document that begins with ',' (found by
// tests/fuzz/scenario_fuzz): the loader must answer with an error, and soon.
TEST(ScenarioLimits, ADocumentStartingWithACommaIsAnErrorNotAHang) {
  const auto e = load_error(", leader path\nname: x\n");
  EXPECT_THAT(e.what(), HasSubstr("not valid YAML"));
}
