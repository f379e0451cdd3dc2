// The `swarmnav` command line as a user meets it: --version, --help, and the documented exit codes
// (0 success, 1 error, 2 mission failed, 64 usage error).
#include "../support/cli.hpp"
#include "swarmnav/tools/out_dir.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

using swarmnav::testing::run_swarmnav;

constexpr int kSuccess = 0;
constexpr int kError = 1;
constexpr int kMissionFailed = 2;
constexpr int kUsage = 64;

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(d);
  return d;
}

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
  // The default mission with a 20 s time limit: it runs to the limit, the formation (about 40 s)
  // is never reached, so the mission fails (timed out).
  const std::string dir = fresh_dir("cli_short");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/short.yaml";
  std::ofstream(file) << "mode: outdoor\nduration: 20\n";
  const auto r = run_swarmnav("run --inproc " + file + " --out " + dir + "/run");
  EXPECT_EQ(r.exit_code, kMissionFailed) << r.output;
}

TEST(Cli, MissionThatSucceedsExitsWithZero) {
  const auto r = run_swarmnav("run --inproc --out " + fresh_dir("cli_demo"));
  EXPECT_EQ(r.exit_code, kSuccess) << r.output;
}

TEST(CliOutDir, ANonEmptyRunFolderIsRefused) {
  const std::string d = fresh_dir("cli_reused");
  ASSERT_EQ(run_swarmnav("run --inproc --out " + d).exit_code, kSuccess);
  const auto r = run_swarmnav("run --inproc --out " + d);
  EXPECT_EQ(r.exit_code, kError) << r.output;
  EXPECT_NE(r.output.find(d), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
}

TEST(CliOutDir, ForceEmptiesTheFolderFirst) {
  const std::string d = fresh_dir("cli_forced");
  std::filesystem::create_directories(d);
  std::ofstream(d + "/edges.csv") << "stale file of an indoor run\n";
  const auto r = run_swarmnav("run --inproc --force --out " + d);
  EXPECT_EQ(r.exit_code, kSuccess) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d + "/edges.csv"));
  EXPECT_TRUE(std::filesystem::exists(d + "/summary.json"));
  EXPECT_FALSE(std::filesystem::exists(d + "/.swarmnav.lock"));  // removed at the end of the run
}

TEST(CliOutDir, AFolderInUseByAnotherRunIsRefused) {
  const std::string d = fresh_dir("cli_in_use");
  std::filesystem::create_directories(d);
  const int fd = ::open((d + "/.swarmnav.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running swarmnav holds it
  const auto r = run_swarmnav("run --inproc --force --out " + d);
  ::close(fd);
  EXPECT_EQ(r.exit_code, kError) << r.output;
  EXPECT_NE(r.output.find("in use"), std::string::npos) << r.output;
}

TEST(CliOutDir, ScenarioNamesBecomeOneSafeFolderName) {
  for (const char* name : {"../../x", "a b/c", ".hidden", ""}) {
    const std::string f = swarmnav::tools::folder_name(name);
    EXPECT_EQ(f.find('/'), std::string::npos) << name << " -> " << f;
    EXPECT_NE(f.front(), '.') << name << " -> " << f;
  }
  EXPECT_EQ(swarmnav::tools::folder_name("default_outdoor"), "default_outdoor");
}

}  // namespace
