// `swarmnav sweep --dds` (tools/sweep.hpp DdsTrials): a fault campaign over real processes, the
// leader's process killed with kill -9 in each trial. In lockstep every row must be the in-process
// row (the DDS run equals the in-process run bit for bit), every run folder is kept with its logs,
// and the launcher's log shows the kill. Needs swarmnav-sim and swarmnav-agent in SWARMNAV_BIN_DIR.
#include "../support/run_files.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/sweep.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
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

}  // namespace
}  // namespace swarmnav::tools
