// `swarmnav formation` and `swarmnav assign`: run the built binary and parse its output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include "../support/cli.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kBinary = SWARMNAV_BIN_DIR "/swarmnav";
constexpr double kTol = 1e-9;

using Result = swarmnav::testing::CliResult;
Result run(const std::string& args) { return swarmnav::testing::run_swarmnav(args); }

nlohmann::json run_json(const std::string& args) {
  const Result r = run(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

class FormationAssignCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBinary)) GTEST_FAIL() << kBinary << " missing: build the swarmnav target";
    dir_ = fs::temp_directory_path() / ("swarmnav_cmd_assign_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

TEST_F(FormationAssignCommands, FormationJsonForFortyAgents) {
  const nlohmann::json j = run_json("formation --agents 40 --spacing 5 --yaw 0");
  EXPECT_EQ(j.at("rho_max"), 4);
  EXPECT_EQ(j.at("m_max"), 60);
  EXPECT_EQ(j.at("m"), 42);
  ASSERT_EQ(j.at("offsets").size(), 42u);
  std::set<std::pair<int, int>> nodes;
  for (const auto& o : j.at("offsets")) {
    const int a = o.at("a"), b = o.at("b");
    nodes.insert({a, b});
    // r_o = a x_h + b y_h with x_h = 5 (1, 0), y_h = 5 (1/2, sqrt(3)/2) at zero yaw (4.3).
    EXPECT_NEAR(o.at("north").get<double>(), 5.0 * (a + 0.5 * b), kTol);
    EXPECT_NEAR(o.at("east").get<double>(), 5.0 * std::sqrt(3.0) / 2.0 * b, kTol);
    EXPECT_EQ(o.at("rho").get<int>(), (std::abs(a) + std::abs(b) + std::abs(a + b)) / 2);
  }
  EXPECT_EQ(nodes.size(), 42u);
}

TEST_F(FormationAssignCommands, FormationYawRotatesOffsets) {
  const nlohmann::json j = run_json("formation --agents 10 --spacing 2 --yaw 90");
  const auto& first = j.at("offsets").at(0);  // (1, 0): x_h rotated to east
  EXPECT_NEAR(first.at("north").get<double>(), 0.0, kTol);
  EXPECT_NEAR(first.at("east").get<double>(), 2.0, kTol);
}

TEST_F(FormationAssignCommands, FormationTextListsEveryOffset) {
  const Result r = run("formation --agents 7");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rho_max = 1, M_max = 6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("M = 6"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, FormationRejectsTooFewAgents) {
  const Result r = run("formation --agents 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("n_agents"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignCostsSolvesTheThesisExample) {
  const std::string file = write("c.csv",
                                 "# (4.14) without its dummy row\n"
                                 "10,10,13,12,14\n19,18,16,19,17\n\n8, 7, 9, 8, 10\n15,17,14,18,19\n");
  const nlohmann::json j = run_json("assign --costs " + file);
  EXPECT_EQ(j.at("assignment"), nlohmann::json({0, 4, 1, 2}));
  EXPECT_DOUBLE_EQ(j.at("cost").get<double>(), 48.0);
}

TEST_F(FormationAssignCommands, AssignCostsNamesFileLineAndColumnOfBadValue) {
  const std::string file = write("bad.csv", "1,2,3\n# comment\n4,abc,6\n");
  const Result r = run("assign --costs " + file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(file + ": line 3, column 2"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignCostsRejectsNonFiniteValue) {
  const std::string file = write("nan.csv", "1,2\n3,nan\n");
  const Result r = run("assign --costs " + file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 2, column 2"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignCostsRejectsRaggedRows) {
  const std::string file = write("ragged.csv", "1,2,3\n4,5\n");
  const Result r = run("assign --costs " + file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 2"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignCostsRejectsMoreRowsThanColumns) {
  const std::string file = write("tall.csv", "1,2\n3,4\n5,6\n");
  const Result r = run("assign --costs " + file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("3 rows"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignCostsRejectsMissingFile) {
  const Result r = run("assign --costs " + (dir_ / "none.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignPositionsPutsFollowersOnTheirSlots) {
  // Leader first, followers exactly on the six ring-1 slots (listed out of id order).
  const std::string file = write("p.csv",
                                 "id,north,east\n"
                                 "7,100,200\n"
                                 "30,105,200\n"                    // slot 0 (1, 0)
                                 "4,102.5,195.66987298107781\n"    // slot 5 (1, -1)
                                 "12,97.5,204.33012701892219\n"    // slot 2 (-1, 1)
                                 "9,95,200\n"                      // slot 3 (-1, 0)
                                 "21,102.5,204.33012701892219\n"   // slot 1 (0, 1)
                                 "15,97.5,195.66987298107781\n");  // slot 4 (0, -1)
  const nlohmann::json j = run_json("assign --positions " + file + " --spacing 5");
  EXPECT_EQ(j.at("ids"), nlohmann::json({4, 9, 12, 15, 21, 30}));
  EXPECT_EQ(j.at("assignment"), nlohmann::json({5, 3, 2, 4, 1, 0}));
  EXPECT_EQ(j.at("m"), 6);
  // All six slots are on the rho_max = 1 ring: each costs the penalty 1 * d_r = 5 m (4.12).
  EXPECT_NEAR(j.at("cost").get<double>(), 6 * 5.0, kTol);
}

TEST_F(FormationAssignCommands, AssignPositionsNeedsSpacing) {
  const std::string file = write("p.csv", "0,0,0\n1,1,1\n");
  const Result r = run("assign --positions " + file);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--spacing"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignPositionsRejectsDuplicateIds) {
  const std::string file = write("dup.csv", "0,0,0\n1,1,1\n1,2,2\n");
  const Result r = run("assign --positions " + file + " --spacing 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 3, column 1"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignPositionsRejectsBadCoordinate) {
  const std::string file = write("badpos.csv", "id,north,east\n0,0,0\n1,1,east\n");
  const Result r = run("assign --positions " + file + " --spacing 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 3, column 3"), std::string::npos) << r.output;
}

TEST_F(FormationAssignCommands, AssignNeedsExactlyOneInput) {
  const Result r = run("assign");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--costs"), std::string::npos) << r.output;
}

}  // namespace
