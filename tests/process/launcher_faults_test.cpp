// run_dds refuses the faults it cannot apply to real processes before it starts any (launcher.hpp).
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(LauncherFaults, PauseOverDdsIsRefusedNamingTheFaultAndNothingIsWritten) {
  constexpr int kAgents = 8;
  constexpr double kPauseAt = 40.0;
  constexpr double kPauseFor = 5.0;
  constexpr swarmnav::core::AgentId kAgent = 3;
  swarmnav::scenario::Scenario s = swarmnav::scenario::default_outdoor_scenario(kAgents);
  swarmnav::scenario::FaultSpec f;
  f.t = kPauseAt;
  f.agent = kAgent;
  f.kind = "pause";
  f.duration = kPauseFor;
  s.faults.push_back(f);
  const fs::path dir = fs::temp_directory_path() / ("swarmnav-launcher-faults-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  try {
    swarmnav::process::run_dds(s, dir.string(), false);
    FAIL() << "a pause fault over DDS was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("faults[0].kind = pause"), std::string::npos) << what;
    EXPECT_NE(what.find("agent 3"), std::string::npos) << what;
    EXPECT_NE(what.find("--inproc"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir)) << "the run folder was created";
}

}  // namespace
