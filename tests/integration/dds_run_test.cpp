// Multi-process DDS runs through the launcher (tools/launcher.hpp): the lockstep DDS run of the
// default outdoor mission must equal the in-process run bit for bit, complete, survive a kill -9,
// and leave no process behind when it fails. Needs swarmnav-sim and swarmnav-agent in
// SWARMNAV_BIN_DIR (build them first). Every wait is bounded by the launcher's timeouts.
#include "../support/run_files.hpp"
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;

constexpr int kAgents = 8;           // the thesis outdoor test (4.5.2)
constexpr double kFaultTime = 30.0;  // s, during the mission
constexpr core::AgentId kVictim = 5;
constexpr double kLoss = 0.05;          // lossy channel: 5 % of the entries lost,
constexpr double kBurst = 3.0;          // in bursts of 3 on average,
constexpr double kJitter = 0.05;        // s, delay jitter
constexpr double kNoiseSigma = 0.1;     // m and m/s, own-state noise of Fig. 3.16
constexpr int kManyAgents = 40;         // > 10 instances (the keyed-reader trap) and far more peers than the 8 above
constexpr double kShortDuration = 1.0;  // s of sim time: 10 ticks
constexpr double kSimDeathTime = 30.0;  // s: the launcher kill -9s the sim then

fs::path temp_root() {
  static const fs::path root = fs::temp_directory_path() / ("swarmnav-ddsrun-" + std::to_string(getpid()));
  return root;
}

LaunchOptions quiet() {
  LaunchOptions o;
  o.bin_dir = SWARMNAV_BIN_DIR;
  o.progress = false;
  return o;
}

using swarmnav::testing::lines;
using swarmnav::testing::summary_of;

// The id column (3rd) of a ticks.csv row.
std::string id_of(const std::string& row) {
  std::stringstream ss(row);
  std::string f;
  for (int i = 0; i < 3 && std::getline(ss, f, ','); ++i) {
  }
  return f;
}

void expect_same_ticks(const fs::path& inproc, const fs::path& dds) {
  const auto a = lines(inproc / "ticks.csv");
  const auto b = lines(dds / "ticks.csv");
  ASSERT_GT(a.size(), 1u);
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] != b[i]) {
      const std::string id = id_of(a[i]);
      ADD_FAILURE() << "ticks.csv differs at line " << i + 1 << "\n in-process: " << a[i] << "\n DDS:        " << b[i]
                    << "\n--- log tail of agent-" << id << " ---\n"
                    << swarmnav::process::tail_file((dds / "logs" / ("agent-" + id + ".log")).string(), 15);
      return;
    }
  }
  EXPECT_EQ(a.size(), b.size()) << "--- sim log tail ---\n"
                                << swarmnav::process::tail_file((dds / "logs" / "sim.log").string(), 15);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// ticks.csv and events.csv of the DDS run equal the in-process run's, byte for byte.
void expect_same_run(const fs::path& dir) {
  expect_same_ticks(dir / "inproc", dir / "dds");
  const std::string a = slurp(dir / "inproc" / "events.csv"), b = slurp(dir / "dds" / "events.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "events.csv differs";
}

bool no_children_left() {
  int st = 0;
  return waitpid(-1, &st, WNOHANG) == -1 && errno == ECHILD;
}

// Runs of the default mission, made on first use and shared by the tests of this process (ctest
// runs each test in its own process: a test then pays only for the runs it reads).
struct RunOutcome {
  fs::path dir;       // <dir>/inproc (not for "crash") and <dir>/dds
  int code = -1;      // run_dds's return, -1 if it threw
  std::string error;  // what it threw
};

class DdsRun : public ::testing::Test {
 protected:
  // "lossy": default mission over a channel with loss, bursts and jitter; "base": default mission; "kill": + scheduled
  // kill -9 of kVictim at kFaultTime (the sim applies it, then the launcher kills the process); "kill_leader": the
  // same for the leader; "crash": kill -9 at kFaultTime the sim is not told. Prefix "relay_": topology relay (the
  // in-process reference runs the same scenario). Default topology p2p.
  static const RunOutcome& run(const std::string& which_in) {
    static std::map<std::string, RunOutcome> cache;
    auto it = cache.find(which_in);
    if (it != cache.end()) return it->second;
    scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
    s.name = "default_" + which_in;
    std::string which = which_in;
    if (which.rfind("relay_", 0) == 0) {
      s.transport.topology = scenario::Topology::Relay;
      which = which.substr(6);
    }
    LaunchOptions o = quiet();
    if (which == "kill") s.faults.push_back({kFaultTime, kVictim, "kill"});
    if (which == "kill_leader") s.faults.push_back({kFaultTime, s.leader, "kill"});
    if (which == "crash") o.crashes.push_back({kFaultTime, kVictim, "kill"});
    if (which == "quadrotor") {  // the rigid-body vehicle and noisy own-state estimates (sigma of Fig. 3.16)
      s.vehicle = sim::Vehicle::Quadrotor;
      s.noise.position.sigma = sim::Vec3::Constant(kNoiseSigma);
      s.noise.velocity.sigma = sim::Vec3::Constant(kNoiseSigma);
      s.outdoor.control.eps_lim = 3.0 * kNoiseSigma;  // (3.2.6)
    }
    if (which == "lossy") {  // the channel model with every random part on
      s.channel.loss = kLoss;
      s.channel.burst_length = kBurst;
      s.channel.jitter = kJitter;
    }
    RunOutcome r;
    r.dir = temp_root() / s.name;
    fs::remove_all(r.dir);
    if (which != "crash") sim::run_inproc(scenario::mission_config(s), (r.dir / "inproc").string());
    try {
      r.code = run_dds(s, (r.dir / "dds").string(), false, o);
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    if (!r.error.empty()) ADD_FAILURE() << "run_dds threw: " << r.error;
    return cache.emplace(which_in, std::move(r)).first->second;
  }
  static void TearDownTestSuite() {
    // Keep the run folders (logs) when a test failed. (Test::HasFailure() here would see only the
    // suite-level result, never a test's.)
    if (::testing::UnitTest::GetInstance()->failed_test_count() == 0) fs::remove_all(temp_root());
  }
};

TEST_F(DdsRun, LockstepDdsEqualsInprocessBitForBit) { expect_same_run(run("base").dir); }

// Loss, bursts and jitter are drawn from (seed, receiver, sender, tick): the same over DDS.
TEST_F(DdsRun, LossyChannelRunEqualsInprocessBitForBit) { expect_same_run(run("lossy").dir); }

TEST_F(DdsRun, KilledLeaderRunEqualsInprocessBitForBit) { expect_same_run(run("kill_leader").dir); }

// The same scenarios over the relay topology: the channel model at the receiver gives the same
// delivery ticks whatever carries the entries.
TEST_F(DdsRun, RelayLockstepEqualsInprocessBitForBit) { expect_same_run(run("relay_base").dir); }
TEST_F(DdsRun, RelayLossyChannelRunEqualsInprocessBitForBit) { expect_same_run(run("relay_lossy").dir); }
TEST_F(DdsRun, RelayKilledAgentRunEqualsInprocessBitForBit) { expect_same_run(run("relay_kill").dir); }
TEST_F(DdsRun, RelayKilledLeaderRunEqualsInprocessBitForBit) { expect_same_run(run("relay_kill_leader").dir); }

// meta.json and summary.json of a DDS run name its topology; the in-process ones have no transport.
TEST_F(DdsRun, RunFolderRecordsTheTopology) {
  for (const auto& [which, topology] : {std::pair<std::string, std::string>{"base", "p2p"}, {"relay_base", "relay"}}) {
    const fs::path dir = run(which).dir;
    std::ifstream meta(dir / "dds" / "meta.json");
    EXPECT_EQ(nlohmann::json::parse(meta).value("topology", ""), topology) << which;
    EXPECT_EQ(summary_of(dir / "dds").value("topology", ""), topology) << which;
    EXPECT_FALSE(summary_of(dir / "inproc").contains("topology")) << which;
  }
}

// The vehicle lives in the sim only and the noise is drawn from (seed, agent, tick): the same over DDS.
TEST_F(DdsRun, QuadrotorNoisyRunEqualsInprocessBitForBit) {
  const fs::path dir = run("quadrotor").dir;
  expect_same_ticks(dir / "inproc", dir / "dds");
  const std::string a = slurp(dir / "inproc" / "vehicle.csv"), b = slurp(dir / "dds" / "vehicle.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "vehicle.csv differs (attitude, thrust, rotor speeds)";
}

TEST_F(DdsRun, DefaultMissionCompletesOverDds) {
  EXPECT_EQ(run("base").code, 0);
  const auto s = summary_of(run("base").dir / "dds");
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(2);
  EXPECT_FALSE(s["timed_out"].get<bool>());
}

TEST_F(DdsRun, EveryProcessLeftALog) {
  const fs::path logs = run("base").dir / "dds" / "logs";
  EXPECT_TRUE(fs::exists(logs / "sim.log"));
  for (int id = 1; id <= kAgents; ++id) EXPECT_TRUE(fs::exists(logs / ("agent-" + std::to_string(id) + ".log"))) << id;
}

TEST_F(DdsRun, KilledAgentRunEqualsInprocessBitForBit) { expect_same_run(run("kill").dir); }

TEST_F(DdsRun, KilledAgentProcessIsGoneAndRecorded) {
  bool recorded = false;
  for (const auto& l : lines(run("kill").dir / "dds" / "events.csv"))
    if (l.find(",killed,") != std::string::npos && l.find("," + std::to_string(kVictim) + ",") != std::string::npos)
      recorded = true;
  EXPECT_TRUE(recorded);
  // A SIGKILLed agent never writes its "stopping" line; the others do (SIGTERM at the end).
  const auto victim_log = lines(run("kill").dir / "dds" / "logs" / ("agent-" + std::to_string(kVictim) + ".log"));
  const bool stopped_cleanly = std::any_of(victim_log.begin(), victim_log.end(), [](const std::string& l) {
    return l.find("stopping after") != std::string::npos;
  });
  EXPECT_FALSE(stopped_cleanly);
}

// kill -9 the sim was not told about: it must notice through liveliness (MANUAL_BY_TOPIC, 0.5 s
// lease), before its 2 s lockstep timeout, declare the agent failed and finish the mission.
TEST_F(DdsRun, UnannouncedCrashDetectedByLiveliness) {
  ASSERT_NE(run("crash").code, -1);
  std::string failed;
  for (const auto& l : lines(run("crash").dir / "dds" / "events.csv"))
    if (l.find("," + std::to_string(kVictim) + ",failed,") != std::string::npos) failed = l;
  ASSERT_FALSE(failed.empty()) << "no failed event for agent " << kVictim << "\n--- sim log tail ---\n"
                               << swarmnav::process::tail_file((run("crash").dir / "dds" / "logs" / "sim.log").string(),
                                                               15);
  EXPECT_NE(failed.find("liveliness"), std::string::npos) << failed;
  // Detection latency (wall clock), reported, never asserted: kill line of launcher.log to the
  // sim's "liveliness lost" line.
  auto stamp_of = [](const fs::path& file, const std::string& needle) {
    for (const auto& l : lines(file))
      if (l.find(needle) != std::string::npos && l.size() > 23) {
        std::tm tm{};
        strptime(l.substr(0, 19).c_str(), "%Y-%m-%d %H:%M:%S", &tm);
        return static_cast<double>(mktime(&tm)) + std::stod(l.substr(20, 3)) / 1000.0;
      }
    return -1.0;
  };
  const fs::path logs = run("crash").dir / "dds" / "logs";
  const double t_kill = stamp_of(logs / "launcher.log", "kill -9");
  const double t_seen = stamp_of(logs / "sim.log", "liveliness lost");
  std::cout << "[ measured ] kill -9 -> liveliness lost at the sim: " << (t_seen - t_kill) << " s\n";
  const auto s = summary_of(run("crash").dir / "dds");
  EXPECT_FALSE(s["timed_out"].get<bool>());
  EXPECT_EQ(s["alive_at_end"].get<int>(), kAgents - 1);
}

// The sim is kill -9ed mid-run (p2p): every agent notices its world stopped, logs it, holds and
// exits by itself (kExitWorldStopped = 4); the launcher names the sim, leaves ticks.csv readable (whole
// rows of whole ticks up to the sim's last flush) and no process behind.
TEST(DdsRunSimDies, AgentsNoticeHoldAndExitAndTheLauncherNamesTheSim) {
  constexpr int kExitWorldStopped = 4;  // process/world_watch.hpp
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "sim_dies";
  LaunchOptions o = quiet();
  o.sim_crash_t = kSimDeathTime;
  const fs::path dir = temp_root() / s.name;
  fs::remove_all(dir);
  std::string error;
  try {
    run_dds(s, dir.string(), false, o);
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("swarmnav-sim (pid"), std::string::npos) << error;
  EXPECT_NE(error.find("killed by signal 9"), std::string::npos) << error;
  const std::string launcher = slurp(dir / "logs" / "launcher.log");
  for (int id = 1; id <= kAgents; ++id) {
    const std::string name = "agent-" + std::to_string(id);
    EXPECT_NE(slurp(dir / "logs" / (name + ".log")).find("world stopped"), std::string::npos) << name;
    EXPECT_NE(launcher.find(name + " exited by itself with status " + std::to_string(kExitWorldStopped)),
              std::string::npos)
        << name << "\n"
        << launcher;
  }
  // ticks.csv: every row whole, every tick with all kAgents rows, up to about the time of the kill.
  const auto rows = lines(dir / "ticks.csv");
  ASSERT_GT(rows.size(), 1u);
  const auto columns = std::count(rows[0].begin(), rows[0].end(), ',');
  for (const auto& r : rows) ASSERT_EQ(std::count(r.begin(), r.end(), ','), columns) << r;
  EXPECT_EQ((rows.size() - 1) % kAgents, 0u);
  EXPECT_TRUE(no_children_left());
  if (!HasFailure()) fs::remove_all(dir);
}

TEST_F(DdsRun, NoChildProcessLeftAfterRuns) {
  run("base");
  EXPECT_TRUE(no_children_left());
}

// 40 agent processes through the sim's relay: at the data level, every agent received every tick
// the entries of all 39 peers (channel "pushed" counts the entries an agent took from the bus, its
// own never among them; the tick hold waits for exactly these entries and reports a timeout when
// one is missing), and the run equals the in-process one.
TEST(DdsRunMany, FortyAgentProcessesEachReceiveAllPeers) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kManyAgents);
  s.name = "many";
  s.duration = kShortDuration;
  const fs::path dir = temp_root() / "many";
  fs::remove_all(dir);
  sim::run_inproc(scenario::mission_config(s), (dir / "inproc").string());
  const int code = run_dds(s, (dir / "dds").string(), false, quiet());
  EXPECT_EQ(code, 2);  // cut by the time limit: a complete run, not a success
  const std::regex stop_line("stopping after (\\d+) ticks; channel: pushed (\\d+) .*tick holds timed out (\\d+)");
  for (int id = 1; id <= kManyAgents; ++id) {
    const fs::path log = dir / "dds" / "logs" / ("agent-" + std::to_string(id) + ".log");
    std::string stop;
    for (const auto& l : lines(log))
      if (l.find("stopping after") != std::string::npos) stop = l;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(stop, m, stop_line)) << "agent " << id << " wrote no stop line\n"
                                                       << swarmnav::process::tail_file(log.string(), 10);
    const long ticks = std::stol(m[1].str()), pushed = std::stol(m[2].str()), holds = std::stol(m[3].str());
    EXPECT_GT(ticks, 1) << id;
    // Entries of ticks 0 .. ticks-2 were all taken before the last step; the last tick's may be.
    EXPECT_GE(pushed, (kManyAgents - 1) * (ticks - 1)) << "agent " << id;
    EXPECT_LE(pushed, (kManyAgents - 1) * ticks) << "agent " << id;
    EXPECT_EQ(holds, 0) << "agent " << id << ": a tick was released without all its entries";
  }
  expect_same_ticks(dir / "inproc", dir / "dds");
  if (!HasFailure()) fs::remove_all(dir);
}

// An agent whose handshake stalls re-creates its participant (agent_main.cpp, "rejoin"), and the
// new participant joins the run normally: here the sim (and the second agent) start only after
// agent 1's first rejoin.
TEST(DdsRunRejoin, AgentRejoinsAndTheRunCompletes) {
  constexpr double kReadyTimeout = 20.0;   // s: the agent rejoins after max(5, 20 / 3) = 6.7 s
  constexpr double kSimStartsAfter = 8.0;  // s: after the first rejoin, before the second
  constexpr double kSimTime = 1.0;         // s of sim time
  constexpr double kRunLimit = 60.0;       // s of wall time for the sim to finish
  const fs::path dir = temp_root() / "rejoin";
  fs::remove_all(dir);
  fs::create_directories(dir / "logs");
  scenario::Scenario s = scenario::default_outdoor_scenario(2);  // the mission needs 2
  s.duration = kSimTime;
  const std::string yaml = (dir / "scenario.yaml").string();
  std::ofstream(yaml) << scenario::to_yaml(s);
  swarmnav::process::DiscoveryServer server((dir / "logs").string());
  const std::string bin = SWARMNAV_BIN_DIR;
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), {"--scenario", yaml, "--discovery", server.locator(), "--log-dir", (dir / "logs").string(),
                       "--ready-timeout", std::to_string(kReadyTimeout)});
    return a;
  };
  swarmnav::process::SpawnOptions agent_opt;
  agent_opt.argv = args({bin + "/swarmnav-agent", "--id", "1", "--participant-id", "1"});
  agent_opt.log_file = (dir / "logs" / "agent-1.out").string();
  const pid_t agent = swarmnav::process::spawn(agent_opt);
  std::this_thread::sleep_for(std::chrono::duration<double>(kSimStartsAfter));
  swarmnav::process::SpawnOptions sim_opt;
  sim_opt.argv = args({bin + "/swarmnav-sim", "--out", dir.string(), "--participant-id", "0"});
  sim_opt.log_file = (dir / "logs" / "sim.out").string();
  const pid_t sim = swarmnav::process::spawn(sim_opt);
  swarmnav::process::SpawnOptions agent2_opt;
  agent2_opt.argv = args({bin + "/swarmnav-agent", "--id", "2", "--participant-id", "2"});
  agent2_opt.log_file = (dir / "logs" / "agent-2.out").string();
  const pid_t agent2 = swarmnav::process::spawn(agent2_opt);
  int sim_status = -1;
  const auto t0 = std::chrono::steady_clock::now();
  while (!swarmnav::process::reap(sim, sim_status) &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < kRunLimit)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (sim_status == -1) sim_status = swarmnav::process::terminate(sim, 1.0);
  swarmnav::process::terminate(agent, 3.0);
  swarmnav::process::terminate(agent2, 3.0);
  server.stop();
  const std::string agent_log = (dir / "logs" / "agent-1.log").string();
  EXPECT_EQ(sim_status, 0) << swarmnav::process::tail_file((dir / "logs" / "sim.log").string(), 10);
  bool rejoined = false, acknowledged = false;
  for (const auto& l : lines(agent_log)) {
    if (l.find("re-creating the participant (rejoin 1)") != std::string::npos) rejoined = true;
    if (l.find("ready acknowledged") != std::string::npos && l.find("1 rejoins") != std::string::npos)
      acknowledged = true;
  }
  EXPECT_TRUE(rejoined) << swarmnav::process::tail_file(agent_log, 10);
  EXPECT_TRUE(acknowledged) << swarmnav::process::tail_file(agent_log, 10);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(no_children_left());
  if (!HasFailure()) fs::remove_all(dir);
}

// clock: realtime runs the sim and every agent on their own wall-clock timers at Ts (speed 1 by
// default, docs/TRANSPORT.md "Clock modes"), so the run lasts at least the simulated time.
TEST(DdsRunRealtime, WallClockPacesTheTicks) {
  constexpr double kDuration = 3.0;  // s of sim time: 30 ticks
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "realtime";
  s.clock = scenario::ClockMode::Realtime;
  s.duration = kDuration;
  const fs::path out = temp_root() / "realtime";
  const int code = run_dds(s, out.string(), false, quiet());
  EXPECT_EQ(code, 2);  // timed out: the mission needs ~130 s
  const auto summary = summary_of(out);
  EXPECT_TRUE(summary["timed_out"].get<bool>());
  EXPECT_GE(summary["wall_time"].get<double>(), summary["sim_time"].get<double>());
  std::ifstream meta(out / "meta.json");
  EXPECT_EQ(nlohmann::json::parse(meta)["clock"], "realtime");
}

// Ctrl-C in the middle of a run: run_dds stops every process it started and reports it.
TEST(DdsRunFailure, InterruptStopsEverything) {
  static constexpr double kInterruptAfter = 3.0;  // s of wall time: discovery done, mission running
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  // Real time at speed 1: the ~130 s mission cannot be over when the interrupt comes (a lockstep
  // run through the relay finishes the whole mission in ~3 s on an idle machine).
  s.clock = scenario::ClockMode::Realtime;
  const fs::path out = temp_root() / "interrupted";
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::duration<double>(kInterruptAfter));
    ::kill(getpid(), SIGINT);  // run_dds's handler catches it
  });
  std::string what;
  try {
    run_dds(s, out.string(), true, quiet());
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  interrupter.join();
  EXPECT_NE(what.find("interrupted"), std::string::npos) << what;
  EXPECT_TRUE(no_children_left());
  EXPECT_TRUE(fs::exists(out / "ticks.csv"));  // the partial run folder stays
}

// A run that cannot start (the agents are never ready in time): run_dds throws with the sim's log
// tail, and every process it started is gone.
TEST(DdsRunFailure, ChildrenReapedWhenTheRunFails) {
  constexpr double kTooShort = 0.05;  // s: discovery of 8 agents takes ~1 s
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  LaunchOptions o = quiet();
  o.ready_timeout = kTooShort;
  const fs::path out = temp_root() / "failing";
  try {
    run_dds(s, out.string(), true, o);
    FAIL() << "run_dds did not report the failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("log tail"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(no_children_left());
}

// A sim that has written its run (status "done", summary.json) but never finishes its teardown
// (seen once: DDS entity deletion on a loaded machine): the run counts, the stall is logged, and the
// sim is stopped with the agents. Fake swarmnav-sim / swarmnav-agent scripts stand in for the real
// ones (the discovery server is real): the sim ignores SIGTERM after "done", so only SIGKILL ends it.
TEST(DdsRunTeardown, SimStuckAfterDoneIsStoppedAndTheRunCounts) {
  constexpr double kHang = 1.0;  // s, hang_timeout
  const fs::path bin = temp_root() / "fake_bin";
  fs::create_directories(bin);
  auto script = [&](const std::string& name, const std::string& body) {
    const fs::path f = bin / name;
    std::ofstream(f) << "#!/bin/sh\n" << body;
    fs::permissions(f, fs::perms::owner_all);
  };
  script("swarmnav-agent", "exec sleep 60\n");
  script("swarmnav-sim",
         "while [ $# -gt 0 ]; do case \"$1\" in --out) out=\"$2\"; shift;; --status) st=\"$2\"; shift;; esac; "
         "shift; done\n"
         "status() { echo \"state=$1 k=1 t=0.1 alive=8 agents=8 ready=8 phase=FLOW wall=0.1\" > \"$st.tmp\"; "
         "mv \"$st.tmp\" \"$st\"; }\n"
         "status running\nsleep 0.3\n"
         "echo '{\"success\": true}' > \"$out/summary.json\"\n"
         "status done\ntrap '' TERM\nexec sleep 60\n");  // the ignored SIGTERM carries over exec
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  LaunchOptions o = quiet();
  o.bin_dir = bin.string();
  o.hang_timeout = kHang;
  const fs::path out = temp_root() / "stuck_teardown";
  int code = -1;
  try {
    code = run_dds(s, out.string(), true, o);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "run_dds threw: " << e.what();
  }
  EXPECT_EQ(code, 0);
  const auto log = lines(out / "logs" / "launcher.log");
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) {
    return l.find("wrote done but had not exited") != std::string::npos;
  })) << swarmnav::process::tail_file((out / "logs" / "launcher.log").string(), 10);
  EXPECT_TRUE(no_children_left());
}

}  // namespace
}  // namespace swarmnav::process
