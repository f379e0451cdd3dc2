// `swarmnav sweep --dds` (tools/sweep.hpp DdsTrials): a fault campaign over real processes, the
// leader's process killed with kill -9 in each trial. In lockstep every row must be the in-process
// row (the DDS run equals the in-process run bit for bit), every run folder is kept with its logs,
// and the launcher's log shows the kill. Needs swarmnav-sim and swarmnav-agent in SWARMNAV_BIN_DIR.
#include "../support/processes.hpp"
#include "../support/run_files.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/sweep.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace swarmnav::tools {
namespace {

namespace fs = std::filesystem;

constexpr int kAgents = 8;            // the default mission (4.5.2)
constexpr core::AgentId kLeader = 1;  // its leader
constexpr int kTrials = 2;
constexpr double kT0 = 50.0;  // s, inside FLOW (formation 40.2 s, path done 93.4 s)
constexpr double kT1 = 80.0;  // s

fs::path temp_root() {
  static const fs::path root = fs::temp_directory_path() / ("swarmnav-ddssweep-" + std::to_string(getpid()));
  return root;
}

SweepOptions leader_campaign() {
  SweepOptions o;
  const auto s = scenario::default_outdoor_scenario(kAgents);
  o.tau = {s.channel.tau_com};
  o.loss = {s.channel.loss};
  FaultCampaign f;
  f.kind = FaultKind::Leader;
  f.trials = kTrials;
  f.t0 = kT0;
  f.t1 = kT1;
  o.fault = f;
  return o;
}

struct Campaign {
  std::vector<SweepRow> inproc, dds;
};

const Campaign& campaign() {
  static const Campaign c = [] {
    const auto s = scenario::default_outdoor_scenario(kAgents);
    Campaign r;
    r.inproc = run_sweep(s, leader_campaign());
    SweepOptions o = leader_campaign();
    DdsTrials d;
    d.runs_dir = temp_root() / "runs";
    d.clock = scenario::ClockMode::Lockstep;
    d.bin_dir = SWARMNAV_BIN_DIR;
    o.dds = d;
    r.dds = run_sweep(s, o);
    return r;
  }();
  return c;
}

class DdsSweep : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    if (::testing::UnitTest::GetInstance()->failed_test_count() == 0) fs::remove_all(temp_root());
  }
};

TEST_F(DdsSweep, LockstepLeaderCampaignRowsEqualTheInprocessRows) {
  const Campaign& c = campaign();
  ASSERT_EQ(c.dds.size(), static_cast<std::size_t>(kTrials));
  ASSERT_EQ(c.inproc.size(), c.dds.size());
  for (std::size_t i = 0; i < c.dds.size(); ++i) {
    EXPECT_EQ(c.dds[i].error, "") << "run folder " << c.dds[i].run_dir;
    EXPECT_EQ(fault_csv_line(c.dds[i]), fault_csv_line(c.inproc[i])) << "trial " << i << ", " << c.dds[i].run_dir;
  }
}

TEST_F(DdsSweep, EveryTrialKillsTheLeaderProcessAndASuccessorCompletes) {
  for (const SweepRow& r : campaign().dds) {
    EXPECT_EQ(r.fault_agent, kLeader);
    ASSERT_TRUE(r.summary.is_object()) << r.error;
    EXPECT_TRUE(r.success) << r.summary.dump(1);
    ASSERT_GE(r.summary["leaders"].size(), 2u) << r.summary["leaders"].dump();
    bool killed = false;
    for (const auto& l : swarmnav::testing::lines(fs::path(r.run_dir) / "logs" / "launcher.log"))
      if (l.find("kill -9") != std::string::npos && l.find("agent-1") != std::string::npos) killed = true;
    EXPECT_TRUE(killed) << "no kill -9 of agent-1 in " << r.run_dir << "/logs/launcher.log";
  }
}

// SIGTERM to `swarmnav sweep --dds` during its second trial (Ctrl-C alike) ends the campaign:
// exit status 130, faults.csv and faults.json hold the first trial, faults.json says it was
// interrupted, and every process of the interrupted trial was stopped and reaped by the sweep.
TEST_F(DdsSweep, SigtermEndsTheCampaignAndWritesTheTrialsRun) {
  using Clock = std::chrono::steady_clock;
  constexpr int kPlanned = 3;
  constexpr int kExitInterrupted = 130;                      // 128 + SIGINT, as a shell reports it
  constexpr std::chrono::seconds kSecondTrialTimeout{120};  // the first trial is ~5 s of lockstep run
  constexpr std::chrono::seconds kExitTimeout{30};
  const fs::path dir = temp_root() / "interrupted";
  fs::remove_all(dir);
  process::SpawnOptions o;
  o.argv = {std::string(SWARMNAV_BIN_DIR) + "/swarmnav", "sweep", "--fault", "leader", "--trials",
            std::to_string(kPlanned), "--at", "50,80", "--dds", "--quiet", "--out", dir.string()};
  o.log_file = (temp_root() / "interrupted.out").string();
  fs::create_directories(temp_root());
  const pid_t sweep = process::spawn(o);
  // Wait until the second trial's sim runs (its status file has a tick).
  const fs::path status = dir / "runs" / "0001" / "logs" / "sim.status";
  int st = 0;
  const auto t0 = Clock::now();
  bool exited = false;
  while (Clock::now() - t0 < kSecondTrialTimeout) {
    if (process::reap(sweep, st)) {
      exited = true;
      break;
    }
    if (swarmnav::testing::slurp(status).find("k=") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(exited) << "the sweep exited (" << st << ") before its second trial\n"
                       << process::tail_file(o.log_file, 20);
  if (Clock::now() - t0 >= kSecondTrialTimeout) {
    process::terminate(sweep, 0.0);
    FAIL() << "the second trial did not start within " << kSecondTrialTimeout.count() << " s\n"
           << process::tail_file(o.log_file, 20);
  }
  const std::vector<pid_t> trial = swarmnav::testing::children_of(sweep);  // sim, agents, server
  ASSERT_GE(trial.size(), static_cast<std::size_t>(kAgents + 2)) << "sim, agents, discovery server";
  ASSERT_EQ(::kill(sweep, SIGTERM), 0);
  const auto t1 = Clock::now();
  while (!(exited = process::reap(sweep, st)) && Clock::now() - t1 < kExitTimeout)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!exited) st = process::terminate(sweep, 0.0);
  ASSERT_TRUE(exited) << "the sweep did not end within " << kExitTimeout.count() << " s of SIGTERM";
  EXPECT_EQ(st, kExitInterrupted) << process::tail_file(o.log_file, 20);
  for (pid_t p : trial) EXPECT_NE(::kill(p, 0), 0) << "pid " << p << " of the interrupted trial is still there";

  const auto csv = swarmnav::testing::lines(dir / "faults.csv");
  ASSERT_EQ(csv.size(), 2u) << "the header and the first trial\n" << swarmnav::testing::slurp(dir / "faults.csv");
  const nlohmann::json j = nlohmann::json::parse(swarmnav::testing::slurp(dir / "faults.json"));
  ASSERT_TRUE(j.contains("interrupted")) << j.dump(1);
  EXPECT_EQ(j["interrupted"]["runs_done"].get<int>(), 1);
  EXPECT_EQ(j["interrupted"]["runs_planned"].get<int>(), kPlanned);
  EXPECT_EQ(j["total_runs"].get<int>(), 1);
  EXPECT_NE(process::tail_file(o.log_file, 5).find("interrupted"), std::string::npos);
}

}  // namespace
}  // namespace swarmnav::tools
