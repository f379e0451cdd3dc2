// A rogue participant (tests/integration/rogue/swarmnav_rogue.cpp: the IDL types, no DdsBus, no
// security) joins a running lockstep mission through its discovery server, claims the leader's
// identity and publishes every forgery of issue 14 (docs/TRANSPORT.md section 10). The mission
// completes, ticks.csv and events.csv equal the in-process run's byte for byte (nothing forged was
// taken), and summary.json "rejected" names every cause the forgeries provoke.
#include "../support/rogue_run.hpp"
#include "../support/run_files.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"
#include "swarmnav/transport/dds_bus.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kAgents = 8;              // the thesis outdoor test (4.5.2)
constexpr core::AgentId kVictim = 5;    // a live follower whose id the rogue forges
constexpr double kStartTimeout = 90.0;  // s for the mission to start (discovery of 9 processes)
constexpr double kRogueSeconds = 3.0;   // s of wall time the rogue publishes
constexpr double kRogueTimeout = 60.0;  // s for the rogue to finish
constexpr int kMinTicksAhead = 1;       // the mission has started when the rogue joins
constexpr int kLaps = 3;                // the leader flies its path this many times: a mission long enough to attack

using swarmnav::testing::slurp;

// The discovery server's ip:port from logs/launcher.log ("discovery server I pid P on IP:PORT", the first one).
std::string locator(const fs::path& launcher_log) {
  const std::string s = slurp(launcher_log);
  std::smatch m;
  static const std::regex re("discovery server [0-9]+ pid [0-9]+ on ([0-9.]+:[0-9]+)");
  return std::regex_search(s, m, re) ? std::string(m[1]) : std::string();
}

// Waits for the mission to run, then runs the rogue once against it.
swarmnav::testing::RogueRun run_rogue(const fs::path& out) {
  return swarmnav::testing::run_rogue_once(
      out, kMinTicksAhead, kStartTimeout, kRogueTimeout,
      [](const fs::path& dir) -> std::vector<std::string> {
        const std::string loc = locator(dir / "logs" / "launcher.log");
        if (loc.empty()) return {};
        return {SWARMNAV_ROGUE,
                "--discovery",
                loc,
                "--profiles",
                transport::default_profiles_file(),
                "--leader",
                "1",
                "--victim",
                std::to_string(kVictim),
                "--agents",
                std::to_string(kAgents),
                "--duration",
                std::to_string(kRogueSeconds)};
      },
      out.parent_path() / "rogue.out");
}

// Runs the attack on the default mission in `topology`; `causes` must each be counted by some process.
void attack(scenario::Topology topology, const std::vector<transport::RejectCause>& causes) {
  const fs::path dir = fs::temp_directory_path() / ("swarmnav-rogue-" + std::string(scenario::to_string(topology)) +
                                                    "-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  scenario::Scenario s = swarmnav::testing::lapped_mission(kAgents, kLaps, "default_rogue", topology);
  sim::run_inproc(scenario::mission_config(s), (dir / "inproc").string());

  LaunchOptions opt;
  opt.bin_dir = SWARMNAV_BIN_DIR;
  opt.progress = false;
  swarmnav::testing::RogueRun rogue;
  std::thread attacker([&] { rogue = run_rogue(dir / "dds"); });
  int code = -1;
  std::string error;
  try {
    code = run_dds(s, (dir / "dds").string(), false, opt);
  } catch (const std::exception& e) {
    error = e.what();
  }
  attacker.join();
  const std::string rogue_out = slurp(dir / "rogue.out");
  ASSERT_TRUE(rogue.error.empty()) << rogue.error << "\n" << rogue_out;
  EXPECT_EQ(rogue.status, 0) << rogue_out;
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_EQ(code, 0) << "the mission did not succeed";

  // Nothing forged was taken: the same run as without the rogue (= the in-process run), and no
  // forged number in ticks.csv.
  const std::string ticks = slurp(dir / "dds" / "ticks.csv");
  EXPECT_TRUE(slurp(dir / "inproc" / "ticks.csv") == ticks) << "ticks.csv differs";
  EXPECT_TRUE(slurp(dir / "inproc" / "events.csv") == slurp(dir / "dds" / "events.csv")) << "events.csv differs";
  for (const char* forged : {"nan", "inf", "e+12"})
    EXPECT_EQ(ticks.find(forged), std::string::npos) << "ticks.csv holds \"" << forged << "\"";

  // Every cause the forgeries provoke is named by some process.
  const nlohmann::json summary = swarmnav::testing::summary_of(dir / "dds");
  ASSERT_TRUE(summary.contains("rejected")) << summary.dump(2);
  const nlohmann::json& rejected = summary["rejected"];
  EXPECT_TRUE(rejected.contains("sim")) << rejected.dump(2);
  EXPECT_TRUE(rejected.contains("agent-" + std::to_string(kVictim))) << rejected.dump(2);
  for (transport::RejectCause c : causes) {
    bool named = false;
    for (const auto& [process, counts] : rejected.items())
      if (counts.contains(transport::to_string(c)) && counts[transport::to_string(c)].get<int>() > 0) named = true;
    EXPECT_TRUE(named) << "no process counted " << transport::to_string(c) << ":\n" << rejected.dump(2);
  }
  // The numbers of docs/TRANSPORT.md section 10.
  std::cout << scenario::to_string(topology) << " rejected: " << rejected.dump() << "\n";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

using transport::RejectCause;

// p2p (default): the agents receive the forged entries themselves; every cause but wrong_writer
// (a bound participant speaking for another: unit tests).
TEST(DdsRogue, MissionCompletesUnchangedAndEveryCauseIsCounted) {
  attack(scenario::Topology::P2p,
         {RejectCause::NonFinite, RejectCause::Position, RejectCause::Velocity, RejectCause::Input,
          RejectCause::UnknownAgent, RejectCause::UnknownSwarm, RejectCause::Malformed, RejectCause::TickWindow,
          RejectCause::Backwards, RejectCause::FutureStamp, RejectCause::StaleStamp, RejectCause::UnboundWriter});
}

// relay: the sim's relay takes the forged entries and checks their content and writer only (their
// windows and stamps are the agents' business, and no forged entry reaches them), so no entry
// counts as stale; the rest as in p2p.
TEST(DdsRogue, RelayRunCompletesUnchangedAndCountsEveryCause) {
  attack(scenario::Topology::Relay,
         {RejectCause::NonFinite, RejectCause::Position, RejectCause::Velocity, RejectCause::Input,
          RejectCause::UnknownAgent, RejectCause::UnknownSwarm, RejectCause::Malformed, RejectCause::TickWindow,
          RejectCause::Backwards, RejectCause::FutureStamp, RejectCause::UnboundWriter});
}

}  // namespace
}  // namespace swarmnav::process
