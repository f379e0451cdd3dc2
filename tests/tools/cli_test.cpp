// The `swarmnav` command line as a user meets it: --version, --help, and the documented exit codes
// (0 success, 1 error, 2 mission failed, 64 usage error).
#include "../support/cli.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace {

using swarmnav::testing::run_swarmnav;

constexpr int kSuccess = 0;
constexpr int kError = 1;
constexpr int kMissionFailed = 2;
constexpr int kUsage = 64;

TEST(Cli, VersionPrintsTheVersionAndTheCommit) {
  const auto r = run_swarmnav("--version");
  EXPECT_EQ(r.exit_code, kSuccess) << r.output;
  EXPECT_TRUE(
      std::regex_search(r.output, std::regex(R"(^swarmnav [0-9]+\.[0-9]+\.[0-9]+ \([0-9a-f]+(-dirty)?|unknown\))")))
      << r.output;
}

TEST(Cli, HelpListsTheSubcommandsAndTheExitCodes) {
  const auto r = run_swarmnav("--help");
  EXPECT_EQ(r.exit_code, kSuccess) << r.output;
  for (const char* cmd : {"assign", "formation", "gains", "report", "run", "study", "sweep"})
    EXPECT_NE(r.output.find(cmd), std::string::npos) << cmd << " missing from:\n" << r.output;
  EXPECT_NE(r.output.find("64 usage error"), std::string::npos) << r.output;
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  const auto r = run_swarmnav("fly-to-the-moon");
  EXPECT_EQ(r.exit_code, kUsage) << r.output;
  EXPECT_NE(r.output.find("fly-to-the-moon"), std::string::npos) << r.output;
}

TEST(Cli, UnknownOptionIsAUsageError) {
  const auto r = run_swarmnav("formation --agents 7 --no-such-option");
  EXPECT_EQ(r.exit_code, kUsage) << r.output;
  EXPECT_NE(r.output.find("--no-such-option"), std::string::npos) << r.output;
}

TEST(Cli, MissingScenarioFileIsAnErrorNamingIt) {
  const auto r = run_swarmnav("run --inproc /nonexistent/scenario.yaml");
  EXPECT_EQ(r.exit_code, kError) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scenario.yaml"), std::string::npos) << r.output;
}

TEST(Cli, MissionThatRunsAndFailsExitsWithTwo) {
  // scenarios/outdoor_faults.yaml kills the leader at 90 s: the mission runs to its end and waypoint
  // 5 is never visited (the thesis aborts without its leader, 6.2).
  const auto r = run_swarmnav(std::string("run --inproc ") + SWARMNAV_SOURCE_DIR +
                              "/scenarios/outdoor_faults.yaml --out " + ::testing::TempDir() + "/cli_faults");
  EXPECT_EQ(r.exit_code, kMissionFailed) << r.output;
}

TEST(Cli, MissionThatSucceedsExitsWithZero) {
  const auto r = run_swarmnav(std::string("run --inproc --out ") + ::testing::TempDir() + "/cli_demo");
  EXPECT_EQ(r.exit_code, kSuccess) << r.output;
}

}  // namespace
