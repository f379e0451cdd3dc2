// The example scenario files in scenarios/ load and say what their names promise, and
// docs/SCENARIO.md documents every key the loader accepts.
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace sc = swarmnav::scenario;
namespace fs = std::filesystem;

namespace {
std::string path_of(const std::string& rel) { return std::string(SWARMNAV_SOURCE_DIR) + "/" + rel; }
}  // namespace

TEST(ScenarioFiles, EveryExampleLoads) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(path_of("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW(sc::load_scenario_file(entry.path().string())) << entry.path();
  }
  EXPECT_GE(n, 5);
}

TEST(ScenarioFiles, DefaultOutdoorFileIsTheBuiltInDefault) {
  EXPECT_EQ(sc::load_scenario_file(path_of("scenarios/default_outdoor.yaml")), sc::default_outdoor_scenario());
}

TEST(ScenarioFiles, OutdoorSevenIsTable43) {
  const auto s = sc::load_scenario_file(path_of("scenarios/outdoor_7.yaml"));
  auto expected = sc::default_outdoor_scenario(7);
  expected.name = s.name;
  EXPECT_EQ(s, expected);
}

TEST(ScenarioFiles, StraightCorridorIsFigure513Case) {
  const auto s = sc::load_scenario_file(path_of("scenarios/corridor_straight_w0.9.yaml"));
  auto expected = sc::default_indoor_corridor("straight", 0.9, 30, 1);
  expected.name = s.name;
  EXPECT_EQ(s, expected);
}

TEST(ScenarioFiles, LCorridorIsFigure513Case) {
  const auto s = sc::load_scenario_file(path_of("scenarios/corridor_L_w0.9.yaml"));
  auto expected = sc::default_indoor_corridor("L", 0.9, 30, 1);
  expected.name = s.name;
  EXPECT_EQ(s, expected);
}

TEST(ScenarioFiles, BuildingIsSection54Case) {
  const auto s = sc::load_scenario_file(path_of("scenarios/building_n100.yaml"));
  auto expected = sc::default_indoor_building(100, 1);
  expected.name = s.name;
  expected.transport.topology = sc::Topology::Relay;  // 100 processes over DDS: through the sim
  EXPECT_EQ(s, expected);
}

TEST(ScenarioDocs, EveryKeyIsDocumented) {
  std::ifstream in(path_of("docs/SCENARIO.md"));
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : sc::key_reference()) EXPECT_NE(doc.find("`" + k.key + "`"), std::string::npos) << k.key;
}
