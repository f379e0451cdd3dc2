// The asynchronous real-time mode over DDS processes (clock: realtime, thesis 2.3.6): the sim
// integrates on the wall clock with the newest command of each agent, each agent steps on its own
// timer. Not deterministic, so nothing is compared bit for bit: the default outdoor mission
// (8 agents, tau_com = 0.2 s, 4.5.3) must complete, and the missed periods must be reported.
// The wall clock runs kSpeed times faster than real time (LaunchOptions::speed, each child's
// --speed) so that the ~130 s mission fits in the test budget; the protocol is the same.
// Every wait is bounded by the launcher's timeouts; run_dds reaps every child.
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;

constexpr int kAgents = 8;            // the thesis outdoor test (4.5.2)
constexpr double kTauCom = 0.2;       // s, hop delay of the thesis run (4.5.3)
constexpr double kSpeed = 4.0;        // wall clock 4x real time: ~33 s for the mission
constexpr double kMinSimTime = 60.0;  // s: the mission (5 waypoints, formation, return) takes far longer

fs::path temp_root() {
  static const fs::path root = fs::temp_directory_path() / ("swarmnav-ddsrt-" + std::to_string(getpid()));
  return root;
}

bool no_children_left() {
  int st = 0;
  return waitpid(-1, &st, WNOHANG) == -1 && errno == ECHILD;
}

// One run for the whole file (ctest runs the test in its own process).
TEST(DdsRealtime, DefaultMissionCompletesAndReportsMissedPeriods) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "realtime_async";
  s.clock = scenario::ClockMode::Realtime;
  s.channel.tau_com = kTauCom;
  LaunchOptions o;
  o.bin_dir = SWARMNAV_BIN_DIR;
  o.progress = false;
  o.speed = kSpeed;
  const fs::path out = temp_root() / "rt";
  const int code = run_dds(s, out.string(), true, o);
  EXPECT_TRUE(no_children_left());

  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in.good()) << out;
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(code, 0) << summary.dump(2);
  EXPECT_TRUE(summary["success"].get<bool>()) << summary.dump(2);
  EXPECT_FALSE(summary["timed_out"].get<bool>());
  EXPECT_GT(summary["sim_time"].get<double>(), kMinSimTime);
  // Real time really paced the run: the wall time covers the sim time at the chosen speed.
  EXPECT_GE(summary["wall_time"].get<double>(), summary["sim_time"].get<double>() / kSpeed);

  ASSERT_TRUE(summary.contains("missed_periods")) << summary.dump(2);
  const auto& mp = summary["missed_periods"];
  ASSERT_TRUE(mp.contains("sim") && mp.contains("agents") && mp.contains("per_agent") && mp.contains("sim_ticks"));
  EXPECT_LE(mp["sim"].get<std::uint64_t>(), mp["sim_ticks"].get<std::uint64_t>());
  std::uint64_t per_agent_sum = 0;
  for (const auto& [id, count] : mp["per_agent"].items()) per_agent_sum += count.get<std::uint64_t>();
  EXPECT_EQ(per_agent_sum, mp["agents"].get<std::uint64_t>());
  std::cout << "missed periods: " << mp.dump() << "\n";

  std::ifstream meta(out / "meta.json");
  EXPECT_EQ(nlohmann::json::parse(meta)["clock"], "realtime");
  if (!::testing::Test::HasFailure()) fs::remove_all(temp_root());
}

}  // namespace
}  // namespace swarmnav::process
