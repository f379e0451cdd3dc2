// `swarmnav gains`: runs the built binary and parses its output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include "../support/cli.hpp"

namespace {

const std::string kBinary = SWARMNAV_BIN_DIR "/swarmnav";

using Result = swarmnav::testing::CliResult;
Result run(const std::string& args) { return swarmnav::testing::run_swarmnav("gains " + args); }

nlohmann::json run_json(const std::string& args) {
  const Result r = run(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

std::set<std::string> gain_keys(const nlohmann::json& j) {
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items())
    if (key.rfind("K_", 0) == 0) keys.insert(key);
  return keys;
}

double round_sig(double x, int digits) {
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
  return std::round(x * scale) / scale;
}

class GainsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kBinary)) GTEST_FAIL() << kBinary << " missing: build the swarmnav target";
  }
};

TEST_F(GainsCommand, VelocityJsonHasThesisGains) {
  const nlohmann::json j = run_json("--law velocity --ts 0.1 --poles 0.3,0.8");
  EXPECT_EQ(gain_keys(j), (std::set<std::string>{"K_P", "K_I", "K_F"}));
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_P").get<double>(), 2), 9.0);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_I").get<double>(), 2), 1.4);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_F").get<double>(), 2), 7.0);
}

TEST_F(GainsCommand, PositionJsonHasThesisGains) {
  const nlohmann::json j = run_json("--law position --omega 0.23 --xi 0.71");
  EXPECT_EQ(gain_keys(j), (std::set<std::string>{"K_P", "K_I", "K_D", "K_F"}));
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_P").get<double>(), 2), 0.10);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_I").get<double>(), 2), 0.00084);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_D").get<double>(), 2), 0.48);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_F").get<double>(), 2), 0.052);
}

TEST_F(GainsCommand, TrackerJsonHasThesisGainsAndNoFeedForward) {
  const nlohmann::json j = run_json("--law tracker --omega 1.5 --xi 0.71");
  EXPECT_EQ(gain_keys(j), (std::set<std::string>{"K_P", "K_I", "K_D"}));
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_P").get<double>(), 2), 4.1);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_I").get<double>(), 2), 0.20);
  EXPECT_DOUBLE_EQ(round_sig(j.at("K_D").get<double>(), 2), 2.9);
}

TEST_F(GainsCommand, AntiWindupGainIsPrintedWhenGiven) {
  constexpr double kKW = 50.0;
  const nlohmann::json j = run_json("--law position --omega 0.23 --xi 0.71 --kw 50");
  EXPECT_DOUBLE_EQ(j.at("K_W").get<double>(), kKW);
}

TEST_F(GainsCommand, JsonListsTheClosedLoopPoles) {
  const nlohmann::json j = run_json("--law velocity --poles 0.3,0.8");
  ASSERT_EQ(j.at("poles").size(), 2u);
  EXPECT_DOUBLE_EQ(j.at("poles")[0][0].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j.at("poles")[1][0].get<double>(), 0.8);
}

TEST_F(GainsCommand, PlainTextPrintsATable) {
  const Result r = run("--law tracker --omega 1.5 --xi 0.71");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* word : {"gain", "value", "unit", "K_P", "K_I", "K_D"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word << " missing in\n" << r.output;
  EXPECT_EQ(r.output.find("K_F"), std::string::npos);
}

/// Runs args, expects failure and a message naming every word of `names`.
void expect_error(const std::string& args, std::initializer_list<const char*> names) {
  const Result r = run(args);
  EXPECT_NE(r.exit_code, 0) << args;
  for (const char* name : names) EXPECT_NE(r.output.find(name), std::string::npos) << name << " not in: " << r.output;
}

TEST_F(GainsCommand, PoleOutsideUnitIntervalIsAnError) {
  expect_error("--law velocity --poles 0.3,1.2", {"--poles", "1.2"});
  expect_error("--law velocity --poles 0,0.8", {"--poles", "0"});
}

TEST_F(GainsCommand, DampingOutsideUnitIntervalIsAnError) {
  expect_error("--law tracker --omega 1.5 --xi 1.5", {"--xi", "1.5"});
}

TEST_F(GainsCommand, OmegaAboveNyquistIsAnError) {
  expect_error("--law position --omega 70 --xi 0.71", {"--omega", "70"});
  expect_error("--law position --omega -1 --xi 0.71", {"--omega", "-1"});
}

TEST_F(GainsCommand, MissingValuesAreErrors) {
  expect_error("--law velocity", {"--poles"});
  expect_error("--law position --omega 0.23", {"--xi"});
  expect_error("--law tracker --omega", {"--omega"});
  expect_error("--law velocity --poles 0.3", {"--poles"});
}

TEST_F(GainsCommand, UnknownLawIsAnError) { expect_error("--law attitude", {"--law", "attitude"}); }

}  // namespace
