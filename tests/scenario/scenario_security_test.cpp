// The scenario key security.pki (docs/SCENARIO.md "Security"): absent by default and then not
// written, a relative path resolved against the scenario file's folder, a missing folder an error
// naming the key, security.peers a list of IPv4 addresses, and the emitted scenario loads back equal.
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace swarmnav::scenario {
namespace {

namespace fs = std::filesystem;

class SecurityKey : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarmnav-security-key-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "keys");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "mission.yaml";
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(SecurityKey, AbsentByDefaultAndNotWritten) {
  const Scenario s = default_outdoor_scenario(8);
  EXPECT_TRUE(s.security.pki.empty());
  EXPECT_EQ(to_yaml(s).find("security"), std::string::npos);
}

TEST_F(SecurityKey, RelativePathIsRelativeToTheFile) {
  const Scenario s = load_scenario_file(write("mode: outdoor\nsecurity:\n  pki: keys\n").string());
  EXPECT_EQ(s.security.pki, fs::absolute(dir_ / "keys").lexically_normal().string());
}

TEST_F(SecurityKey, MissingFolderNamesTheKey) {
  try {
    load_scenario_file(write("mode: outdoor\nsecurity:\n  pki: nowhere\n").string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "security.pki") << e.what();
    EXPECT_NE(e.value().find("nowhere"), std::string::npos) << e.what();
  }
}

TEST_F(SecurityKey, EmittedScenarioLoadsBackEqual) {
  const Scenario s = load_scenario_file(write("mode: outdoor\nsecurity:\n  pki: keys\n").string());
  const Scenario back = load_scenario_text(to_yaml(s), "back");
  EXPECT_EQ(back.security.pki, s.security.pki);
  EXPECT_TRUE(back == s);
}

TEST_F(SecurityKey, PeersLoadAndComeBack) {
  const Scenario s =
      load_scenario_file(write("mode: outdoor\nsecurity:\n  pki: keys\n  peers: [10.0.0.1, 10.0.0.2]\n").string());
  const std::vector<std::string> expected{"10.0.0.1", "10.0.0.2"};
  EXPECT_EQ(s.security.peers, expected);
  EXPECT_EQ(load_scenario_text(to_yaml(s), "back").security.peers, expected);
}

TEST_F(SecurityKey, PeerThatIsNotAnAddressNamesTheKey) {
  try {
    load_scenario_file(write("mode: outdoor\nsecurity:\n  pki: keys\n  peers: [groundstation]\n").string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "security.peers") << e.what();
    EXPECT_EQ(e.value(), "groundstation") << e.what();
  }
}

TEST_F(SecurityKey, UnknownKeyInSectionIsAnError) {
  EXPECT_THROW(load_scenario_file(write("mode: outdoor\nsecurity:\n  pkey: keys\n").string()), ScenarioError);
}

}  // namespace
}  // namespace swarmnav::scenario
