// scenario::sample_limits (scenario/sample_limits.hpp): the bounds of a run contain every genuine
// state of the default mission and follow the scenario's keys.
#include "swarmnav/scenario/sample_limits.hpp"

#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarmnav::scenario {
namespace {

namespace fs = std::filesystem;

TEST(SampleLimits, DefaultMissionStaysWithinItsBounds) {
  const Scenario s = default_outdoor_scenario();
  const transport::SampleLimits l = sample_limits(s);
  const fs::path dir = fs::temp_directory_path() / ("swarmnav-limits-" + std::to_string(getpid()));
  sim::run_inproc(mission_config(s), dir.string());
  std::ifstream in(dir / "ticks.csv");
  std::string row;
  std::getline(in, row);  // header: tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,...
  std::size_t rows = 0;
  while (std::getline(in, row)) {
    std::stringstream ss(row);
    std::vector<std::string> f;
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_GE(f.size(), 14u);
    for (int a = 0; a < 3; ++a) {
      const double r = std::stod(f[5 + a]), v = std::stod(f[8 + a]), u = std::stod(f[11 + a]);
      EXPECT_GE(r, l.box_min[a]) << row;
      EXPECT_LE(r, l.box_max[a]) << row;
      EXPECT_LE(std::abs(v), l.v_max) << row;
      EXPECT_LE(std::abs(u), l.u_max) << row;
    }
    EXPECT_LE(std::stoull(f[0]), l.last_tick) << row;
    ++rows;
  }
  EXPECT_GT(rows, 0u);
  fs::remove_all(dir);
}

TEST(SampleLimits, FollowTheScenario) {
  Scenario s = default_outdoor_scenario();
  s.outdoor.T_msg = 3.0;
  s.outdoor.u_sat = 1.0;
  s.duration = 50.0;
  const transport::SampleLimits l = sample_limits(s);
  EXPECT_DOUBLE_EQ(l.max_age, 3.0);
  EXPECT_EQ(l.window, 30u);  // T_msg / Ts ticks
  EXPECT_DOUBLE_EQ(l.u_max, kBoundFactor * 1.0);
  EXPECT_EQ(l.last_tick, 501u);  // duration / Ts + 1
  EXPECT_EQ(l.agents, s.ids());
  EXPECT_EQ(l.swarm_id, s.swarm_id);
}

TEST(SampleLimits, NoiseWidensTheBounds) {
  constexpr double kSigma = 0.5;  // m/s
  Scenario s = default_outdoor_scenario();
  const double quiet = sample_limits(s).v_max;
  s.noise.velocity.sigma = core::Vec3::Constant(kSigma);
  EXPECT_DOUBLE_EQ(sample_limits(s).v_max, quiet + 10 * kSigma);
}

}  // namespace
}  // namespace swarmnav::scenario
