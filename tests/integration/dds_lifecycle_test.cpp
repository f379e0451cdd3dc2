// The launcher or the discovery server dies during a DDS run (docs/TRANSPORT.md section 11):
// - the launcher (`swarmnav run`) is kill -9ed: its children get SIGTERM (PR_SET_PDEATHSIG), the
//   sim closes the run folder (summary.json says why it ended, ticks.csv has whole ticks) and no
//   process leaves a shared-memory segment behind;
// - the discovery server is kill -9ed mid-run: the run goes on, the sim records the loss in
//   summary.json, and what the already matched swarm does is checked here.
// Every wait has a timeout; this test process is the subreaper of the launcher's children, so
// that it reaps them too once the launcher is gone.
#include "../support/processes.hpp"
#include "../support/run_files.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using swarmnav::testing::children_of;
using swarmnav::testing::lines;
using swarmnav::testing::summary_of;

constexpr int kAgents = 8;                 // the thesis outdoor test (4.5.2)
constexpr std::uint64_t kKillTick = 300;   // the launcher is killed once the sim passed this tick (t = 30 s)
constexpr double kStartTimeout = 120.0;    // s for the launcher to reach kKillTick
constexpr double kOrphanTimeout = 20.0;    // s for the orphaned children to end (sim: finish + teardown)
constexpr double kServerDeathTime = 30.0;  // s of sim time: the launcher kill -9s discovery server 0

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

fs::path temp_root() {
  static const fs::path root = fs::temp_directory_path() / ("swarmnav-lifecycle-" + std::to_string(getpid()));
  return root;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::uint64_t status_tick(const fs::path& status) {
  std::istringstream in(slurp(status));
  for (std::string tok; in >> tok;)
    if (tok.rfind("k=", 0) == 0) return std::stoull(tok.substr(2));
  return 0;
}


// The /dev/shm files a process has mapped.
std::set<std::string> shm_files(pid_t pid) {
  std::set<std::string> out;
  std::istringstream in(slurp("/proc/" + std::to_string(pid) + "/maps"));
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) out.insert(line.substr(at, line.find(' ', at) - at));
  }
  return out;
}

// run_dds, its exception's text kept for the assertions: {exit code (-1 if it threw), error}.
std::pair<int, std::string> run_caught(const scenario::Scenario& s, const fs::path& dir, const LaunchOptions& o) {
  try {
    return {run_dds(s, dir.string(), false, o), ""};
  } catch (const std::exception& e) {
    return {-1, e.what()};
  }
}

LaunchOptions quiet() {
  LaunchOptions o;
  o.bin_dir = SWARMNAV_BIN_DIR;
  o.progress = false;
  return o;
}

// `swarmnav run ARGS` (p2p) is kill -9ed once the sim passed tick kill_tick: every process it
// started ends by itself within kOrphanTimeout, the sim's summary.json says why the run ended,
// ticks.csv has whole rows and whole ticks of `agents` rows, and none of the shared-memory files
// the processes had mapped is left in /dev/shm. Outdoors and indoors: one sim process body.
void expect_launcher_death_closes_the_run(const std::string& name, const std::vector<std::string>& args, int agents,
                                          std::uint64_t kill_tick) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // the launcher's orphans become ours to reap
  const fs::path dir = temp_root() / name;
  fs::remove_all(dir);
  SpawnOptions o;
  o.argv = {std::string(SWARMNAV_BIN_DIR) + "/swarmnav", "run"};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  o.argv.insert(o.argv.end(), {"--out", dir.string()});
  o.log_file = (temp_root() / (name + ".out")).string();
  fs::create_directories(temp_root());
  const pid_t launcher = spawn(o);
  const fs::path status = dir / "logs" / "sim.status";
  const auto t0 = Clock::now();
  int st = 0;
  bool launcher_exited = false;
  while (status_tick(status) < kill_tick && since(t0) < kStartTimeout) {
    if (reap(launcher, st)) {
      launcher_exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(launcher_exited) << "swarmnav run exited (" << st << ") before tick " << kill_tick << "\n"
                                << tail_file(o.log_file, 20);
  const std::vector<pid_t> orphans = children_of(launcher);  // sim, agents, discovery server
  std::set<std::string> shm;
  for (pid_t p : orphans) shm.merge(shm_files(p));
  ::kill(launcher, SIGKILL);
  terminate(launcher, 0.0);  // reaps it
  ASSERT_GE(orphans.size(), static_cast<std::size_t>(agents + 2)) << "sim, agents, server";
  EXPECT_FALSE(shm.empty()) << "the processes use shared memory on one host";

  // Every orphan ends by itself and is reaped here.
  std::set<pid_t> left(orphans.begin(), orphans.end());
  const auto t1 = Clock::now();
  while (!left.empty() && since(t1) < kOrphanTimeout) {
    for (auto it = left.begin(); it != left.end();) it = reap(*it, st) ? left.erase(it) : std::next(it);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t p : left) {
    ADD_FAILURE() << "pid " << p << " still running " << kOrphanTimeout << " s after the launcher died";
    ::kill(p, SIGKILL);
    terminate(p, 0.0);
  }

  ASSERT_TRUE(fs::exists(dir / "summary.json")) << tail_file((dir / "logs" / "sim.log").string(), 15);
  const auto summary = summary_of(dir);
  ASSERT_TRUE(summary.contains("interrupted")) << summary.dump(2);
  EXPECT_TRUE(summary["interrupted"]["parent_gone"].get<bool>()) << summary.dump(2);
  EXPECT_EQ(summary["interrupted"]["signal"].get<int>(), SIGTERM);
  EXPECT_GE(summary["interrupted"]["tick"].get<std::uint64_t>(), kill_tick);
  EXPECT_FALSE(summary["success"].get<bool>());
  const auto rows = lines(dir / "ticks.csv");
  ASSERT_GT(rows.size(), 1u);
  const auto columns = std::count(rows[0].begin(), rows[0].end(), ',');
  for (const auto& r : rows) ASSERT_EQ(std::count(r.begin(), r.end(), ','), columns) << r;
  EXPECT_EQ((rows.size() - 1) % static_cast<std::size_t>(agents), 0u) << "a tick with fewer than " << agents << " rows";
  for (const auto& f : shm) EXPECT_FALSE(fs::exists(f)) << f << " left in /dev/shm";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(DdsLauncherDies, SimClosesTheRunFolderAndNothingStaysInDevShm) {
  expect_launcher_death_closes_the_run("launcher_dies", {}, kAgents, kKillTick);
}

// The same indoors (a corridor of kIndoorAgents, w = 0.9 m): the indoor sim records the interruption too.
TEST(DdsLauncherDies, IndoorSimClosesTheRunFolderToo) {
  constexpr int kIndoorAgents = 6;
  constexpr std::uint64_t kIndoorKillTick = 40;
  constexpr double kWidth = 0.9;
  constexpr std::uint64_t kSeed = 1;
  const fs::path file = temp_root() / "launcher_dies_indoor.yaml";
  fs::create_directories(temp_root());
  std::ofstream(file) << scenario::to_yaml(scenario::default_indoor_corridor("straight", kWidth, kIndoorAgents, kSeed));
  expect_launcher_death_closes_the_run("launcher_dies_indoor", {file.string()}, kIndoorAgents, kIndoorKillTick);
}

// Discovery server 0 (the only one) is kill -9ed at t = 30 s in p2p, lockstep: the launcher goes
// on and the already matched swarm keeps flying: the mission completes and equals the in-process
// run, since every writer-reader pair was matched before tick 0 and talks directly. Whether the sim
// records the loss depends on the wall time left after the kill: the server's 2 s lease must expire
// first, and a lockstep run of the default mission here takes ~2.5 s in all (52x real time), so
// the recording is checked in real time below, where the run outlasts the lease by far.
TEST(DdsDiscoveryServerDies, MatchedLockstepP2pSwarmKeepsFlyingAndEqualsInprocess) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "server_dies";
  const fs::path dir = temp_root() / s.name;
  fs::remove_all(dir);
  sim::run_inproc(scenario::mission_config(s), (dir / "inproc").string());
  LaunchOptions o = quiet();
  o.server_crash_t = kServerDeathTime;
  const auto [code, error] = run_caught(s, dir / "dds", o);
  ASSERT_TRUE(error.empty()) << error;
  const std::string launcher = slurp(dir / "dds" / "logs" / "launcher.log");
  EXPECT_NE(launcher.find("kill -9 discovery server 0"), std::string::npos) << launcher;
  EXPECT_NE(launcher.find("the run goes on"), std::string::npos) << launcher;
  const auto summary = summary_of(dir / "dds");
  if (summary.contains("discovery_lost")) {  // the lease expired before the end (a slow machine)
    EXPECT_GE(summary["discovery_lost"][0]["t"].get<double>(), kServerDeathTime) << summary.dump(2);
  }
  EXPECT_EQ(code, 0) << summary.dump(2);
  EXPECT_EQ(slurp(dir / "inproc" / "ticks.csv"), slurp(dir / "dds" / "ticks.csv")) << "ticks.csv differs";
  EXPECT_EQ(slurp(dir / "inproc" / "events.csv"), slurp(dir / "dds" / "events.csv")) << "events.csv differs";
  if (!HasFailure()) fs::remove_all(dir);
}

// The launcher with two discovery servers (every process lists both), in real time (wall clock
// 8x, so the run outlasts the 2 s lease of the killed server): the sim knows both at the start,
// server 0 is kill -9ed at t = 30 s, only it is recorded lost, at or after the kill, and the
// mission succeeds with every agent alive.
TEST(DdsDiscoveryServerDies, WithTwoServersOnlyTheKilledOneIsRecordedLost) {
  constexpr double kSpeed = 8.0;
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "two_servers";
  s.clock = scenario::ClockMode::Realtime;
  const fs::path dir = temp_root() / s.name;
  fs::remove_all(dir);
  LaunchOptions o = quiet();
  o.discovery_servers = 2;
  o.server_crash_t = kServerDeathTime;
  o.speed = kSpeed;
  const auto [code, error] = run_caught(s, dir, o);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_NE(slurp(dir / "logs" / "sim.log").find("discovery servers known at the start: 2"), std::string::npos)
      << tail_file((dir / "logs" / "sim.log").string(), 10);
  const auto summary = summary_of(dir);
  ASSERT_TRUE(summary.contains("discovery_lost")) << summary.dump(2);
  ASSERT_EQ(summary["discovery_lost"].size(), 1u) << summary.dump(2);
  EXPECT_EQ(summary["discovery_lost"][0]["id"].get<int>(), 0);
  EXPECT_GE(summary["discovery_lost"][0]["t"].get<double>(), kServerDeathTime);
  EXPECT_EQ(code, 0) << summary.dump(2);
  EXPECT_EQ(summary["alive_at_end"].get<int>(), kAgents) << summary.dump(2);
  if (!HasFailure()) fs::remove_all(dir);
}

// The same in real time (wall clock 4x): the swarm flies on for ~25 s of wall time after the loss,
// far longer than the participants' 2 s lease, so a swarm that needed the server to keep its
// peers would have lost them: the mission succeeds with every agent alive, and every agent still
// knows all 9 other participants when it stops (the sim and its 7 peers, plus server 0 never again).
TEST(DdsDiscoveryServerDies, RealtimeP2pSwarmKeepsItsPeersLongAfterTheLease) {
  constexpr double kSpeed = 4.0;
  constexpr int kKnownAfter = kAgents;  // the sim + 7 peers; the dead server is gone
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "server_dies_rt";
  s.clock = scenario::ClockMode::Realtime;
  const fs::path dir = temp_root() / s.name;
  fs::remove_all(dir);
  LaunchOptions o = quiet();
  o.server_crash_t = kServerDeathTime;
  o.speed = kSpeed;
  const auto [code, error] = run_caught(s, dir, o);
  ASSERT_TRUE(error.empty()) << error;
  const auto summary = summary_of(dir);
  ASSERT_TRUE(summary.contains("discovery_lost")) << summary.dump(2);
  ASSERT_EQ(summary["discovery_lost"].size(), 1u) << summary.dump(2);
  EXPECT_EQ(summary["discovery_lost"][0]["id"].get<int>(), 0);
  EXPECT_GE(summary["discovery_lost"][0]["t"].get<double>(), kServerDeathTime);
  EXPECT_EQ(code, 0) << summary.dump(2);
  EXPECT_EQ(summary["alive_at_end"].get<int>(), kAgents) << summary.dump(2);
  for (int id = 1; id <= kAgents; ++id) {
    const fs::path log = dir / "logs" / ("agent-" + std::to_string(id) + ".log");
    const std::string text = slurp(log);
    const auto at = text.rfind("participants discovered ");
    ASSERT_NE(at, std::string::npos) << tail_file(log.string(), 10);
    EXPECT_EQ(std::stoi(text.substr(at + 24)), kKnownAfter) << "agent " << id << "\n" << tail_file(log.string(), 5);
  }
  if (!HasFailure()) fs::remove_all(dir);
}

// A user freezes agent 3 (SIGSTOP) for kFrozen s of wall time in a real-time run, then thaws it
// (SIGCONT): the launcher reports it stopped (frozen, not gone) and running again, and if the sim
// declared it failed meanwhile, the recorded reason does not claim the process is gone.
TEST(DdsFrozenAgent, LauncherReportsItStoppedNotGone) {
  constexpr const char* kSpeed = "8";
  constexpr std::uint64_t kFreezeTick = 150;  // t = 15 s (FORM)
  constexpr double kFrozen = 2.0;             // s of wall time
  constexpr double kRunTimeout = 120.0;       // s for the whole run
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  fs::create_directories(temp_root());
  const fs::path dir = temp_root() / "frozen";
  fs::remove_all(dir);
  const fs::path file = temp_root() / "frozen.yaml";
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.name = "frozen";
  s.clock = scenario::ClockMode::Realtime;
  std::ofstream(file) << scenario::to_yaml(s);
  SpawnOptions o;
  o.argv = {
      std::string(SWARMNAV_BIN_DIR) + "/swarmnav", "run", file.string(), "--speed", kSpeed, "--out", dir.string()};
  o.log_file = (temp_root() / "frozen.out").string();
  const pid_t launcher = spawn(o);
  const auto t0 = Clock::now();
  int st = 0;
  bool exited = false;
  while (status_tick(dir / "logs" / "sim.status") < kFreezeTick && since(t0) < kStartTimeout)
    if ((exited = reap(launcher, st))) break;
  ASSERT_FALSE(exited) << tail_file(o.log_file, 20);
  pid_t agent = -1;
  for (pid_t p : children_of(launcher))
    if (slurp("/proc/" + std::to_string(p) + "/cmdline").find(std::string("--id") + '\0' + "3" + '\0') !=
        std::string::npos)
      agent = p;
  ASSERT_GT(agent, 0) << "agent 3's process not found";
  ::kill(agent, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::duration<double>(kFrozen));
  ::kill(agent, SIGCONT);
  while (!exited && since(t0) < kRunTimeout) {
    exited = reap(launcher, st);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!exited) {
    ::kill(launcher, SIGTERM);
    terminate(launcher, 10.0);
  }
  for (pid_t p : children_of(::getpid())) terminate(p, 5.0);  // orphans of a launcher that died (none expected)
  ASSERT_TRUE(exited) << "the run did not end within " << kRunTimeout << " s";
  const std::string log = slurp(dir / "logs" / "launcher.log");
  const std::string pid = std::to_string(agent);
  EXPECT_NE(log.find("agent-3 (pid " + pid + ") is stopped by a signal (frozen, not gone)"), std::string::npos) << log;
  EXPECT_NE(log.find("agent-3 (pid " + pid + ") runs again"), std::string::npos) << log;
  const auto summary = summary_of(dir);
  EXPECT_EQ(summary.dump().find("gone"), std::string::npos) << summary.dump(2);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace swarmnav::process
