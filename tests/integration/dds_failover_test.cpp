// Leader failover over DDS (outdoor.failover elect, docs/FIDELITY.md "Leader failover"): real agent
// processes, the leader's process killed with kill -9 during FLOW (then its successor's), and the
// lossy two-leader case. Each lockstep DDS run must equal the in-process run bit for bit and give
// the same failover fields. Needs swarmnav-sim and swarmnav-agent in SWARMNAV_BIN_DIR.
#include "../support/run_files.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;

constexpr int kAgents = 8;            // the thesis outdoor test (4.5.2)
constexpr core::AgentId kLeader = 1;  // default outdoor leader
constexpr core::AgentId kSuccessor = 2;
constexpr core::AgentId kThird = 3;
constexpr double kLeaderKill = 90.0;   // s, during FLOW (outdoor_faults.yaml)
constexpr double kSecondKill = 140.0;  // s, the successor flying the path
constexpr double kLossyLoss = 0.3;     // the two-leader case of tests/sim/outdoor_failover_run_test.cpp:
constexpr double kLossyBurst = 3.0;    // 30 % loss in bursts of 3, tau_com 0.3 s, leader killed at
constexpr double kLossyTau = 0.3;      // 24 s while the followers form (seed 1: agents 5 and 4 lead)
constexpr double kLossyKill = 24.0;
constexpr double kTwoLeadersBound = 2.0;  // s, T_msg (docs/FIDELITY.md "Leader failover")

fs::path temp_root() {
  static const fs::path root = fs::temp_directory_path() / ("swarmnav-ddsfailover-" + std::to_string(getpid()));
  return root;
}

constexpr double kPartitionAt = 60.0;            // s, during FLOW
constexpr double kPartitionFor = 20.0;           // s, longer than T_elect (4 s)
constexpr std::uint64_t kSensedSeed = 46;        // proximity sensing: the campaign's seed 46,
constexpr double kSensedAt = 76.65188307994673;  // s, its partition time,
constexpr double kSensedRange = 10.0;            // m, and the range of the in-process test

using swarmnav::testing::lines;
using swarmnav::testing::summary_of;

struct Outcome {
  fs::path dir;  // <dir>/inproc and <dir>/dds
  int code = -1;
};

// Runs made on first use and shared by the tests of this process.
class DdsFailover : public ::testing::Test {
 protected:
  static const Outcome& run(const std::string& which) {
    static std::map<std::string, Outcome> cache;
    auto it = cache.find(which);
    if (it != cache.end()) return it->second;
    scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
    s.name = "failover_" + which;
    s.on_failure = scenario::FailurePolicy::Land;  // a dead vehicle hovering in the path is an unknown obstacle
    if (which == "sensed") {
      // The 20 s partition of the in-process campaign that collides without proximity sensing
      // (tests/sim/outdoor_partition_run_test.cpp), with it: the perceptions go over DDS too.
      s.seed = kSensedSeed;
      s.outdoor.proximity_range = kSensedRange;
      scenario::FaultSpec f;
      f.t = kSensedAt;
      f.kind = "partition";
      f.duration = kPartitionFor;
      f.group = {2, 4, 6, 8};
      f.agent = f.group.front();
      s.faults.push_back(f);
    } else if (which == "partition") {
      scenario::FaultSpec f;
      f.t = kPartitionAt;
      f.kind = "partition";
      f.duration = kPartitionFor;
      f.group = {5, 6, 7, 8};  // the rear half: it elects its own leader, 5
      f.agent = f.group.front();
      s.faults.push_back(f);
    } else if (which == "lossy") {
      s.channel.loss = kLossyLoss;
      s.channel.burst_length = kLossyBurst;
      s.channel.tau_com = kLossyTau;
      s.faults.push_back({kLossyKill, kLeader, "kill"});
    } else {
      s.faults.push_back({kLeaderKill, kLeader, "kill"});
      if (which == "twice") s.faults.push_back({kSecondKill, kSuccessor, "kill"});
    }
    Outcome r;
    r.dir = temp_root() / s.name;
    fs::remove_all(r.dir);
    sim::run_inproc(scenario::mission_config(s), (r.dir / "inproc").string());
    LaunchOptions o;
    o.bin_dir = SWARMNAV_BIN_DIR;
    o.progress = false;
    try {
      r.code = run_dds(s, (r.dir / "dds").string(), false, o);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "run_dds threw: " << e.what();
    }
    return cache.emplace(which, std::move(r)).first->second;
  }
  static void TearDownTestSuite() {
    if (::testing::UnitTest::GetInstance()->failed_test_count() == 0) fs::remove_all(temp_root());
  }
  static void expect_same_run(const Outcome& r) {
    const auto a = lines(r.dir / "inproc" / "ticks.csv");
    const auto b = lines(r.dir / "dds" / "ticks.csv");
    ASSERT_GT(a.size(), 1u);
    EXPECT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) ASSERT_EQ(a[i], b[i]) << "ticks.csv line " << i + 1;
    const auto ja = summary_of(r.dir / "inproc");
    const auto jb = summary_of(r.dir / "dds");
    for (const char* key : {"leaders", "failover_s", "two_leaders_s", "waypoints_visited", "success"})
      EXPECT_EQ(ja[key], jb[key]) << key;
  }
};

TEST_F(DdsFailover, LeaderKilledDuringFlowRunEqualsInprocessBitForBit) { expect_same_run(run("once")); }

TEST_F(DdsFailover, LeaderKilledDuringFlowSuccessorCompletesTheMission) {
  EXPECT_EQ(run("once").code, 0);
  const auto j = summary_of(run("once").dir / "dds");
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][1]["id"], kSuccessor);
  EXPECT_FALSE(j["failover_s"][0].is_null());
  // The leader's process is gone: its log ends, the launcher's says kill -9.
  bool killed = false;
  for (const auto& l : lines(run("once").dir / "dds" / "logs" / "launcher.log"))
    if (l.find("kill -9") != std::string::npos) killed = true;
  EXPECT_TRUE(killed);
}

TEST_F(DdsFailover, SuccessorKilledTooRunEqualsInprocessBitForBit) { expect_same_run(run("twice")); }

TEST_F(DdsFailover, SuccessorKilledTooAThirdLeaderTakesOver) {
  const auto j = summary_of(run("twice").dir / "dds");
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  ASSERT_EQ(j["leaders"].size(), 3u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][2]["id"], kThird);
}

TEST_F(DdsFailover, TwoLeadersRunEqualsInprocessBitForBit) { expect_same_run(run("lossy")); }

TEST_F(DdsFailover, TwoLeadersEndWithinTheBoundWithoutCollision) {
  const auto j = summary_of(run("lossy").dir / "dds");
  ASSERT_GT(j["two_leaders_s"].get<double>(), 0.0) << j["leaders"].dump();
  EXPECT_LE(j["two_leaders_s"].get<double>(), kTwoLeadersBound);
  EXPECT_TRUE(j["no_collision"].get<bool>()) << j["min_distance"].dump();
}

// A partition over real processes: each agent's receiver channel drops what crosses it, nobody is
// killed, and the run is the in-process one bit for bit (two leaders, the second yields at the heal).
TEST_F(DdsFailover, PartitionRunEqualsInprocessBitForBit) { expect_same_run(run("partition")); }

TEST_F(DdsFailover, PartitionKillsNoProcessAndTheSecondLeaderYieldsAtTheHeal) {
  EXPECT_EQ(run("partition").code, 0);
  const auto j = summary_of(run("partition").dir / "dds");
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  ASSERT_FALSE(j["leaders"][1]["to"].is_null());
  EXPECT_LE(j["leaders"][1]["to"].get<double>(), kPartitionAt + kPartitionFor + kTwoLeadersBound);
  for (const auto& l : lines(run("partition").dir / "dds" / "logs" / "launcher.log"))
    EXPECT_EQ(l.find("kill -9"), std::string::npos) << l;
}

// Proximity sensing over DDS: the sim's perceptions reach each agent with its tick (the lockstep hold
// waits for them), so the run is the in-process one bit for bit, and the blind sides do not collide.
TEST_F(DdsFailover, ProximitySensingRunEqualsInprocessBitForBit) {
  expect_same_run(run("sensed"));
  EXPECT_TRUE(summary_of(run("sensed").dir / "dds")["success"].get<bool>());
}

}  // namespace
}  // namespace swarmnav::process
