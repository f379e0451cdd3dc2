// Acceptance of the outdoor swarm in one process (thesis 4.5.2-4.5.3): the default mission (8
// agents, Tables 4.2-4.3) and the 7-agent variant of Table 4.3 complete and meet the numbers of
// Figs 4.21-4.24.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include "../support/cli.hpp"

namespace {
using namespace swarmnav;

constexpr double kDr = 5.0;                // m, formation spacing d_r (Table 4.3)
constexpr double kMeanNeighbourTol = 0.3;  // m, mean neighbour distance within d_r +- 0.3 (Fig 4.21: "5 m")
constexpr double kNeighbourMin = 4.2;      // m, Fig 4.21: "always greater than 4.2 m"
constexpr double kNeighbourMax = 5.8;      // m, Fig 4.21: "never exceeds 5.8 m"
constexpr double kMaxMeanTracking = 0.8;   // m, Fig 4.24: average tracking error below 0.8 m
constexpr double kDq = 0.55;               // m, quadrotor diameter (Table 4.3)

const nlohmann::json& default_summary() {
  static const nlohmann::json s = tools::run_outdoor_inproc(scenario::default_outdoor_scenario(8), {}).summary;
  return s;
}

TEST(DefaultMission, Completes) {
  const auto& s = default_summary();
  EXPECT_TRUE(s["formation_reached"].get<bool>());
  EXPECT_TRUE(s["all_waypoints"].get<bool>());
  EXPECT_TRUE(s["all_home"].get<bool>());
  EXPECT_FALSE(s["timed_out"].get<bool>());
  EXPECT_TRUE(s["success"].get<bool>());
}

TEST(DefaultMission, MeanNeighbourDistanceIsFormationSpacingDuringFlow) {
  const auto& nd = default_summary()["flow"]["neighbour_distance"];
  ASSERT_GT(nd["samples"].get<std::uint64_t>(), 0u);
  EXPECT_NEAR(nd["mean"].get<double>(), kDr, kMeanNeighbourTol);
}

TEST(DefaultMission, NeighbourDistanceStaysWithinThesisBandDuringFlow) {
  const auto& nd = default_summary()["flow"]["neighbour_distance"];
  EXPECT_GE(nd["min"].get<double>(), kNeighbourMin);
  EXPECT_LE(nd["max"].get<double>(), kNeighbourMax);
}

TEST(DefaultMission, MeanTrackingErrorBelowThesisBound) {
  const auto& te = default_summary()["flow"]["tracking_error"];
  ASSERT_GT(te["samples"].get<std::uint64_t>(), 0u);
  EXPECT_LT(te["mean"].get<double>(), kMaxMeanTracking);
}

TEST(DefaultMission, NoTwoAgentsEverCloserThanTheirDiameter) {
  const auto& s = default_summary();
  EXPECT_TRUE(s["no_collision"].get<bool>());
  for (const char* phase : {"init", "form", "flow", "stop", "overall"})
    EXPECT_GE(s["min_distance"][phase].get<double>(), kDq) << phase;
}

TEST(DefaultMission, SevenAgentVariantOfTable43Completes) {
  scenario::Scenario sc = scenario::load_scenario_text("mode: outdoor\nagents:\n  count: 7\n", "seven.yaml");
  ASSERT_EQ(sc.agents_count(), 7);
  const auto s = tools::run_outdoor_inproc(sc, {}).summary;
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_GE(s["min_distance"]["overall"].get<double>(), kDq);
  EXPECT_NEAR(s["flow"]["neighbour_distance"]["mean"].get<double>(), kDr, kMeanNeighbourTol);
  EXPECT_LT(s["flow"]["tracking_error"]["mean"].get<double>(), kMaxMeanTracking);
}

TEST(DefaultMission, WritesTheRunFolder) {
  const std::string dir = ::testing::TempDir() + "/swarmnav_default_mission_run";
  std::filesystem::remove_all(dir);
  tools::RunOptions o;
  o.out_dir = dir;
  const auto r = tools::run_outdoor_inproc(scenario::default_outdoor_scenario(8), o);
  for (const char* f : {"scenario.yaml", "meta.json", "ticks.csv", "events.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::ifstream in(dir + "/summary.json");
  const auto written = nlohmann::json::parse(in);
  EXPECT_EQ(written["success"], r.summary["success"]);
  // The scenario as run loads back into the same scenario.
  EXPECT_EQ(scenario::load_scenario_file(dir + "/scenario.yaml"), scenario::default_outdoor_scenario(8));
}

using Cli = swarmnav::testing::CliResult;
Cli run_cli(const std::string& args) { return swarmnav::testing::run_swarmnav(args); }

TEST(RunCommand, InprocJsonPrintsTheSummary) {
  const std::string dir = ::testing::TempDir() + "/swarmnav_run_cli";
  std::filesystem::remove_all(dir);
  const Cli r = run_cli("run --inproc --json --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir + "/ticks.csv"));
}

TEST(RunCommand, PrintsTheTimeline) {
  const std::string dir = ::testing::TempDir() + "/swarmnav_run_cli_text";
  std::filesystem::remove_all(dir);
  const Cli r = run_cli("run --inproc --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"formation reached", "waypoint 5", "all home", "success yes"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line;
}

TEST(RunCommand, IndoorScenarioRunsInProcessIntoARunFolder) {
  // A small indoor corridor: `run --inproc` dispatches on the scenario's mode and writes the same
  // run folder layout (docs/RUN-FOLDER.md) plus edges.csv.
  constexpr int kAgents = 8;
  const std::string dir = ::testing::TempDir() + "/swarmnav_run_cli_indoor";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string yaml = dir + "/indoor.yaml";
  std::ofstream(yaml) << "name: cli_indoor\nmode: indoor\nduration: 120\n"
                      << "map: {builtin: corridor_straight, width: 0.9, length: 10.0}\n"
                      << "random_init: {enabled: true, count: " << kAgents << ", seed: 3}\n";
  const Cli r = run_cli("run --inproc --json " + yaml + " --out " + dir + "/run");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r.output;  // 2: ran, mission failed (reported, not an error)
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["mode"].get<std::string>(), "indoor") << r.output;
  for (const char* f : {"ticks.csv", "edges.csv", "events.csv", "summary.json", "meta.json", "scenario.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/run/" + f)) << f;
}

TEST(RunCommand, ReadyTimeoutIsForDdsRunsOnly) {
  // The discovery budget means nothing in one process: refused, naming the option and its value.
  const Cli inproc = run_cli("run --inproc --ready-timeout 12.5");
  EXPECT_EQ(inproc.exit_code, 1);
  EXPECT_NE(inproc.output.find("--ready-timeout 12.5"), std::string::npos) << inproc.output;
  EXPECT_NE(inproc.output.find("--inproc"), std::string::npos) << inproc.output;
  const Cli zero = run_cli("run --ready-timeout 0");  // must be > 0: refused before anything starts
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_NE(zero.output.find("--ready-timeout"), std::string::npos) << zero.output;
}

TEST(RunCommand, BadScenarioFileNamesIt) {
  const Cli r = run_cli("run --inproc /nonexistent/swarmnav.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/swarmnav.yaml"), std::string::npos) << r.output;
}

}  // namespace
