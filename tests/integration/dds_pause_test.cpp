// Pause faults over DDS (issue 13, "Other faults"): the launcher SIGSTOPs the agent's process at the
// fault's time and SIGCONTs it at its end, in sim time. Lockstep: the agent's node skips the pause's
// ticks by schedule (AgentNodeConfig::pauses), so the run equals the in-process run bit for bit.
// Real time: the process is truly frozen for the pause's wall time; it comes back, and nothing
// collides. Label integration: 9 processes per run.
#include "../support/run_files.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;
using swarmnav::testing::slurp;
using swarmnav::testing::summary_of;

constexpr int kAgents = 8;                 // the thesis outdoor test (4.5.2)
constexpr core::AgentId kLeader = 1;       // the default mission's leader
constexpr core::AgentId kFollower = 6;     // a follower of the default formation
constexpr double kLeaderPauseAt = 50.0;    // s, FLOW
constexpr double kLeaderPauseFor = 20.0;   // s, far longer than T_fol: the followers elect a successor
constexpr double kFollowerPauseAt = 45.0;  // s, FLOW
constexpr double kFollowerPauseFor = 5.0;  // s, the 5 s pause
constexpr double kLoss = 0.1;              // lossy, bursty channel
constexpr double kRealtimeSpeed = 4.0;     // wall clock 4x: a 5 s pause freezes the process 1.25 s
constexpr double kQuadrotorSize = 0.55;    // m, d_q (Table 4.3): closer is a collision
// Periods the frozen follower misses at least: the 5 s pause is 50 periods of Ts = 0.1 s; the
// launcher learns the sim's time from its status file, written every 0.2 s of wall time (0.8 s of
// sim time at speed 4), so it may stop the process up to 8 periods late and thaw it on time.
constexpr int kMinMissedPeriods = 42;

scenario::FaultSpec pause(double t, core::AgentId agent, double duration) {
  scenario::FaultSpec f;
  f.t = t;
  f.agent = agent;
  f.kind = "pause";
  f.duration = duration;
  return f;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("swarmnav-pause-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// events.csv has "t,<agent>,state,FORM" at t >= after.
bool rejoined_through_form(const std::string& events, core::AgentId agent, double after) {
  std::istringstream in(events);
  const std::string tail = "," + std::to_string(agent) + ",state,FORM";
  for (std::string line; std::getline(in, line);)
    if (line.size() > tail.size() && line.compare(line.find(','), tail.size(), tail) == 0 &&
        std::stod(line) >= after)
      return true;
  return false;
}

std::string log_tails(const fs::path& run) {
  std::string out;
  for (const std::string name : {"launcher", "sim", "agent-1", "agent-6"})
    out += "--- " + name + " ---\n" + tail_file((run / "logs" / (name + ".log")).string(), 15);
  return out;
}

// The leader frozen for 20 s and a follower for 5 s, over a lossy channel: the DDS run is the
// in-process run, and the launcher froze and thawed both processes.
TEST(DdsPause, LockstepPausesOfLeaderAndFollowerEqualInprocessBitForBit) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "pause_lockstep";
  s.channel.tau_com = 0.2;
  s.channel.loss = kLoss;
  s.channel.burst_length = 3;
  s.faults = {pause(kFollowerPauseAt, kFollower, kFollowerPauseFor), pause(kLeaderPauseAt, kLeader, kLeaderPauseFor)};
  const fs::path dir = fresh_dir("lockstep");
  sim::run_inproc(scenario::mission_config(s), (dir / "inproc").string());
  LaunchOptions opt;
  opt.bin_dir = SWARMNAV_BIN_DIR;
  opt.progress = false;
  EXPECT_EQ(run_dds(s, (dir / "dds").string(), false, opt), 0) << log_tails(dir / "dds");
  EXPECT_TRUE(slurp(dir / "inproc" / "ticks.csv") == slurp(dir / "dds" / "ticks.csv")) << "ticks.csv differs\n"
                                                                                       << log_tails(dir / "dds");
  EXPECT_TRUE(slurp(dir / "inproc" / "events.csv") == slurp(dir / "dds" / "events.csv")) << "events.csv differs";
  const std::string launcher = slurp(dir / "dds" / "logs" / "launcher.log");
  for (const char* agent : {"agent-1", "agent-6"}) {
    EXPECT_NE(launcher.find(std::string("SIGSTOP ") + agent), std::string::npos) << launcher;
    EXPECT_NE(launcher.find(std::string("SIGCONT ") + agent), std::string::npos) << launcher;
  }
  const std::string events = slurp(dir / "dds" / "events.csv");
  EXPECT_NE(events.find(",1,resumed,"), std::string::npos) << "the leader's pause did not end";
  EXPECT_EQ(events.find(",failed,"), std::string::npos) << "a paused agent was declared failed";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

// Real time: follower 6 frozen 5 s of sim time (1.25 s of wall time) during FLOW. It is not declared
// failed, answers again after its pause, and the mission completes without a collision.
TEST(DdsPause, RealtimePausedFollowerComesBackWithoutACollision) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "pause_realtime";
  s.clock = scenario::ClockMode::Realtime;
  s.faults = {pause(kFollowerPauseAt, kFollower, kFollowerPauseFor)};
  const fs::path dir = fresh_dir("realtime");
  LaunchOptions opt;
  opt.bin_dir = SWARMNAV_BIN_DIR;
  opt.progress = false;
  opt.speed = kRealtimeSpeed;
  EXPECT_EQ(run_dds(s, (dir / "dds").string(), false, opt), 0) << log_tails(dir / "dds");
  const std::string events = slurp(dir / "dds" / "events.csv");
  EXPECT_NE(events.find(",6,paused,"), std::string::npos) << events;
  EXPECT_NE(events.find(",6,resumed,"), std::string::npos) << events;
  EXPECT_EQ(events.find(",6,failed,"), std::string::npos) << "the paused follower was declared failed\n"
                                                          << log_tails(dir / "dds");
  // Thawed, it skips the periods it slept through (period_clock.hpp) instead of replaying them on
  // inputs that old: its clock jumps, it knows it was frozen, and rejoins through FORM, as in lockstep.
  // (Its own clock may stamp the FORM event a period before the sim's end of the pause.)
  EXPECT_TRUE(rejoined_through_form(events, kFollower, kFollowerPauseAt))
      << "the thawed follower did not go back to FORM\n"
      << events;
  const std::string launcher = slurp(dir / "dds" / "logs" / "launcher.log");
  EXPECT_NE(launcher.find("agent-6 (pid"), std::string::npos) << launcher;  // "is stopped by a signal"
  EXPECT_NE(launcher.find("runs again"), std::string::npos) << launcher;
  const nlohmann::json summary = summary_of(dir / "dds");
  EXPECT_GE(summary["missed_periods"]["per_agent"].value(std::to_string(kFollower), 0), kMinMissedPeriods)
      << summary["missed_periods"].dump();
  EXPECT_TRUE(summary.value("success", false)) << summary.dump(2);
  EXPECT_GE(summary["min_distance"]["overall"].get<double>(), kQuadrotorSize) << summary.dump(2);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace swarmnav::process
