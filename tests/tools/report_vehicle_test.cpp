// The report of a quadrotor run (vehicle: quadrotor): vehicle.csv read beside ticks.csv, and the
// attitude, thrust and rotor-speed plots built from it (docs/REPORT.md).
#include "report_fixture.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/report.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace rp = swarmnav::tools::report;
using swarmnav::testing::SyntheticRun;
using swarmnav::testing::write_synthetic_run;
using ::testing::HasSubstr;

constexpr int kAgents = 3;
constexpr int kTicks = 20;
constexpr double kRollPerTick = 0.01;  // rad
constexpr double kHoverThrust = 9.80665;
constexpr double kRotor = 639.2;  // rad/s

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("report_vehicle_" + name);
  fs::remove_all(dir);
  return dir;
}

// vehicle.csv for every row of ticks.csv, in the same order: roll = kRollPerTick * tick, rotor m
// at kRotor + m; `skip_row` >= 0 leaves that row out (to break the row-for-row rule).
void write_vehicle(const fs::path& dir, int skip_row = -1) {
  std::ifstream ticks(dir / "ticks.csv");
  std::ofstream v(dir / "vehicle.csv");
  v << "tick,t,id,roll,pitch,yaw,thrust,w1,w2,w3,w4\n";
  std::string line;
  std::getline(ticks, line);  // header
  for (int r = 0; std::getline(ticks, line); ++r) {
    if (r == skip_row) continue;
    std::istringstream f(line);
    std::string tick, t, id;
    std::getline(f, tick, ','), std::getline(f, t, ','), std::getline(f, id, ',');
    v << tick << ',' << t << ',' << id << ',' << kRollPerTick * std::stoi(tick) << ",0,0," << kHoverThrust << ','
      << kRotor << ',' << kRotor + 1 << ',' << kRotor + 2 << ',' << kRotor + 3 << '\n';
  }
}

fs::path quadrotor_run(const std::string& name) {
  const fs::path dir = scratch(name);
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks;
  write_synthetic_run(dir, s);
  write_vehicle(dir);
  return dir;
}

TEST(ReportVehicle, RunWithoutVehicleCsvHasNoVehiclePlots) {
  const fs::path dir = scratch("point");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks;
  write_synthetic_run(dir, s);
  const auto run = rp::load_run(dir);
  EXPECT_FALSE(run.has_vehicle);
  EXPECT_TRUE(std::isnan(run.ticks.front().front().thrust));
  const auto data = rp::run_report_data(run);
  for (const auto& f : data["figures"]) EXPECT_NE(f["id"], "attitude");
  EXPECT_FALSE(data["agent_series"]["agents"][0].contains("thrust"));
}

TEST(ReportVehicle, VehicleRowsJoinTheirTickRows) {
  const auto run = rp::load_run(quadrotor_run("join"));
  ASSERT_TRUE(run.has_vehicle);
  const auto& row = run.ticks.back().back();
  EXPECT_DOUBLE_EQ(row.roll, kRollPerTick * row.tick);
  EXPECT_DOUBLE_EQ(row.thrust, kHoverThrust);
  EXPECT_DOUBLE_EQ(row.rotor[3], kRotor + 3);
}

TEST(ReportVehicle, AttitudeThrustAndRotorFiguresWithDataInDegrees) {
  const auto data = rp::run_report_data(rp::load_run(quadrotor_run("figs")));
  std::set<std::string> ids;
  for (const auto& f : data["figures"]) ids.insert(f["id"].get<std::string>());
  EXPECT_TRUE(ids.count("attitude") && ids.count("thrust") && ids.count("rotors"));
  const auto& a = data["agent_series"]["agents"][0];
  const auto& t = data["agent_series"]["t"];
  ASSERT_EQ(a["roll"].size(), t.size());
  const double last_roll_deg = a["roll"].back().get<double>();
  EXPECT_NEAR(last_roll_deg, kRollPerTick * (kTicks - 1) * 180.0 / M_PI, 1e-3);
  EXPECT_NEAR(a["thrust"].front().get<double>(), kHoverThrust, 1e-4);
  EXPECT_NEAR(a["w2"].front().get<double>(), kRotor + 1, 1e-2);
}

TEST(ReportVehicle, VehicleRowOutOfStepWithTicksNamesTheLine) {
  const fs::path dir = scratch("mismatch");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks;
  write_synthetic_run(dir, s);
  write_vehicle(dir, /*skip_row=*/4);
  try {
    rp::load_run(dir);
    FAIL() << "a vehicle.csv out of step with ticks.csv was read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("vehicle.csv:6"));  // header + 4 rows, then the 6th line
    EXPECT_THAT(e.what(), HasSubstr("row for row"));
  }
}

// End to end: a real quadrotor run (the sim writes vehicle.csv), then its report: every agent has
// attitude, thrust and rotor-speed series at every sampled tick, starting at the hover the
// quadrotor starts in, and the page carries the three figures.
TEST(ReportVehicle, QuadrotorRunReportHasAttitudeThrustAndRotorsOfEveryAgent) {
  constexpr int kMissionAgents = 8;
  constexpr double kSeconds = 6.0;  // s: past the start of FORM (5.2 s), so the agents tilt
  const fs::path dir = scratch("mission");
  auto sc = swarmnav::scenario::default_outdoor_scenario(kMissionAgents);
  sc.vehicle = swarmnav::sim::Vehicle::Quadrotor;
  sc.duration = kSeconds;
  swarmnav::tools::RunOptions opts;
  opts.out_dir = dir.string();
  swarmnav::tools::run_outdoor_inproc(sc, opts);
  ASSERT_TRUE(fs::exists(dir / "vehicle.csv"));

  const auto run = rp::load_run(dir);
  ASSERT_TRUE(run.has_vehicle);
  const auto data = rp::run_report_data(run);
  std::set<std::string> ids;
  for (const auto& f : data["figures"]) ids.insert(f["id"].get<std::string>());
  EXPECT_TRUE(ids.count("attitude") && ids.count("thrust") && ids.count("rotors"));

  const swarmnav::sim::Quadrotor q(sc.quadrotor, sc.outdoor.Ts, swarmnav::sim::Vec3::Zero());
  const double hover_thrust = sc.quadrotor.mass * swarmnav::sim::kGravity;
  const auto& agents = data["agent_series"]["agents"];
  const std::size_t samples = data["agent_series"]["t"].size();
  ASSERT_EQ(agents.size(), static_cast<std::size_t>(kMissionAgents));
  double max_tilt_deg = 0.0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& a = agents[i];
    for (const char* k : {"roll", "pitch", "yaw", "thrust", "w1", "w2", "w3", "w4"}) {
      ASSERT_TRUE(a.contains(k)) << "agent " << i << " has no " << k;
      ASSERT_EQ(a[k].size(), samples) << "agent " << i << " " << k;
      for (const auto& x : a[k]) ASSERT_TRUE(x.is_number()) << "agent " << i << " " << k;
    }
    EXPECT_NEAR(a["thrust"].front().get<double>(), hover_thrust, 1e-3) << "agent " << i;
    for (const char* k : {"w1", "w2", "w3", "w4"})
      EXPECT_NEAR(a[k].front().get<double>(), q.hover_rotor_speed(), 1e-2) << "agent " << i << " " << k;
    for (const char* k : {"roll", "pitch"})
      for (const auto& x : a[k]) max_tilt_deg = std::max(max_tilt_deg, std::abs(x.get<double>()));
  }
  EXPECT_GT(max_tilt_deg, 0.0);  // the series are the flight's, not a constant
  const std::string html = rp::render_html(data);
  EXPECT_THAT(html, HasSubstr("Rotor speeds w1..w4"));
  EXPECT_THAT(html, HasSubstr("\"attitude\""));
}

}  // namespace
