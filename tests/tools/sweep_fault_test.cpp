// `swarmnav sweep --fault` campaigns (tools/sweep.hpp): each trial draws its fault's time in the
// window and its agent from the trial's seed (the same rows every time), a leader campaign kills
// the leader and a follower campaign never does, a pause campaign pauses for the duration, the
// command writes faults.csv with one row per trial, and bad campaign options name the option.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>
#include "../support/cli.hpp"

namespace fs = std::filesystem;
namespace tl = swarmnav::tools;

namespace {

constexpr int kAgents = 8;  // the default mission (4.5.2)
constexpr swarmnav::core::AgentId kLeader = 1;
constexpr double kT0 = 40.0;  // s, FLOW of the default mission
constexpr double kT1 = 90.0;  // s
constexpr int kTrials = 3;
constexpr double kPause = 5.0;  // s

const swarmnav::scenario::Scenario& base() {
  static const auto s = swarmnav::scenario::default_outdoor_scenario(kAgents);
  return s;
}

tl::SweepOptions campaign(tl::FaultKind kind) {
  tl::SweepOptions o;
  o.tau = {base().channel.tau_com};
  o.loss = {0.0};
  o.threads = 2;
  tl::FaultCampaign f;
  f.kind = kind;
  f.trials = kTrials;
  f.t0 = kT0;
  f.t1 = kT1;
  f.duration = kPause;
  o.fault = f;
  return o;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepFault, LeaderCampaignKillsTheLeaderInTheWindowOncePerTrial) {
  const auto rows = tl::run_sweep(base(), campaign(tl::FaultKind::Leader));
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kTrials));
  for (const auto& r : rows) {
    EXPECT_EQ(r.fault, "leader");
    EXPECT_EQ(r.fault_agent, kLeader);
    EXPECT_GE(r.fault_t, kT0);
    EXPECT_LE(r.fault_t, kT1);
    ASSERT_TRUE(r.summary.is_object());
    EXPECT_EQ(r.summary["leaders"].size(), 2u) << r.summary["leaders"].dump();  // a successor took over
  }
}

TEST(SweepFault, DrawsDependOnlyOnTheSeed) {
  const auto a = tl::run_sweep(base(), campaign(tl::FaultKind::Follower));
  auto o = campaign(tl::FaultKind::Follower);
  o.threads = 1;
  const auto b = tl::run_sweep(base(), o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(tl::fault_csv_line(a[i]), tl::fault_csv_line(b[i]));
  EXPECT_NE(a[0].fault_t, a[1].fault_t);  // trial r has its own draw
}

TEST(SweepFault, FollowerCampaignNeverHitsTheLeader) {
  auto o = campaign(tl::FaultKind::Follower);
  o.fault->trials = 12;
  o.fault->t0 = o.fault->t1 = 200.0;  // after the mission's end: the draws only
  for (const auto& r : tl::run_sweep(base(), o)) EXPECT_NE(r.fault_agent, kLeader);
}

TEST(SweepFault, PauseCampaignPausesForTheDuration) {
  const auto rows = tl::run_sweep(base(), campaign(tl::FaultKind::Pause));
  for (const auto& r : rows) {
    EXPECT_EQ(r.fault, "pause");
    EXPECT_DOUBLE_EQ(r.fault_duration, kPause);
    EXPECT_TRUE(r.success) << r.summary.dump(1);
  }
}

TEST(SweepFault, BadCampaignOptionsNameTheOption) {
  auto o = campaign(tl::FaultKind::Leader);
  o.fault->t1 = base().duration + 1.0;
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--at"), std::string::npos);
  o = campaign(tl::FaultKind::Leader);
  o.fault->trials = 0;
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--trials"), std::string::npos);
  o = campaign(tl::FaultKind::Pause);
  o.fault->duration = 0.0;
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--duration"), std::string::npos);
  EXPECT_NE(message([&] { tl::parse_fault_kind("split"); }).find("--fault"), std::string::npos);
}

TEST(SweepFault, PartitionCampaignCutsHalfTheSwarmForTheDuration) {
  const auto rows = tl::run_sweep(base(), campaign(tl::FaultKind::Partition));
  for (const auto& r : rows) {
    EXPECT_EQ(r.fault, "partition");
    EXPECT_DOUBLE_EQ(r.fault_duration, kPause);
    ASSERT_EQ(r.fault_group.size(), static_cast<std::size_t>(kAgents / 2));
    EXPECT_TRUE(std::is_sorted(r.fault_group.begin(), r.fault_group.end()));
    EXPECT_EQ(std::adjacent_find(r.fault_group.begin(), r.fault_group.end()), r.fault_group.end());
    ASSERT_TRUE(r.summary.is_object()) << r.error;
    // faults.csv's agent column lists the group, separated by spaces.
    std::string ids;
    for (auto a : r.fault_group) ids += (ids.empty() ? "" : " ") + std::to_string(a);
    EXPECT_NE(tl::fault_csv_line(r).find("," + ids + ","), std::string::npos) << tl::fault_csv_line(r);
  }
}

TEST(SweepFault, PartitionGroupOutOfRangeNamesTheOption) {
  auto o = campaign(tl::FaultKind::Partition);
  o.fault->group = kAgents;
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--group"), std::string::npos);
}

// Indoor campaigns: the corridor of Fig. 5.13 (w = 0.9 m, 30 agents), kills mid-corridor.
constexpr double kCorridorWidth = 0.9;  // m
constexpr int kCorridorAgents = 30;
constexpr swarmnav::core::AgentId kCorridorLeader = 30;  // agent N (5.2)
constexpr double kCorridorT0 = 2.0, kCorridorT1 = 10.0;  // s (the run without faults ends at 14 s)

const swarmnav::scenario::Scenario& corridor() {
  static const auto s = swarmnav::scenario::default_indoor_corridor("straight", kCorridorWidth, kCorridorAgents, 1);
  return s;
}

tl::SweepOptions corridor_campaign(tl::FaultKind kind) {
  auto o = campaign(kind);
  o.tau = {corridor().channel.tau_com};
  o.fault->t0 = kCorridorT0;
  o.fault->t1 = kCorridorT1;
  return o;
}

TEST(SweepFault, CorridorLeaderCampaignElectsASuccessorInEveryTrial) {
  const auto rows = tl::run_sweep(corridor(), corridor_campaign(tl::FaultKind::Leader));
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kTrials));
  for (const auto& r : rows) {
    EXPECT_EQ(r.fault_agent, kCorridorLeader);
    ASSERT_TRUE(r.summary.is_object()) << r.error;
    EXPECT_TRUE(r.success) << r.summary.dump(1);
    EXPECT_EQ(r.summary["leaders"].size(), 2u) << r.summary["leaders"].dump();
    EXPECT_EQ(r.summary["mode"], "indoor");
  }
  // The closest pair column is the indoor summary's min_pair_distance.
  const std::string line = tl::fault_csv_line(rows[0]);
  EXPECT_NE(line.find(std::to_string(rows[0].summary["min_pair_distance"].get<double>()).substr(0, 6)),
            std::string::npos)
      << line;
}

TEST(SweepFault, CorridorTrialsDrawTheirOwnInitialState) {
  const auto rows = tl::run_sweep(corridor(), corridor_campaign(tl::FaultKind::Follower));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_NE(rows[0].summary["min_pair_distance"], rows[1].summary["min_pair_distance"]);
}

TEST(SweepFault, IndoorScenariosTakeKillCampaignsOnly) {
  EXPECT_NE(message([&] { tl::validated(corridor_campaign(tl::FaultKind::Pause), corridor()); }).find("--fault"),
            std::string::npos);
  auto o = corridor_campaign(tl::FaultKind::Leader);
  o.fault.reset();
  EXPECT_NE(message([&] { tl::validated(o, corridor()); }).find("not outdoor"), std::string::npos);
}

TEST(SweepFault, DdsCampaignNeedsARunsFolderAndAPositiveSpeed) {
  auto o = campaign(tl::FaultKind::Leader);
  o.dds = tl::DdsTrials{};
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--out"), std::string::npos);
  o.dds->runs_dir = fs::temp_directory_path() / "swarmnav_sweep_dds_unused";
  o.dds->speed = 0.0;
  EXPECT_NE(message([&] { tl::validated(o, base()); }).find("--speed"), std::string::npos);
  o.dds->speed = 1.0;
  EXPECT_EQ(tl::validated(o, base()).threads, 1);  // one DDS run (N + 2 processes) at a time
}

TEST(SweepFault, CommandRefusesDdsOptionsWithoutDds) {
  const auto r = swarmnav::testing::run_swarmnav("sweep --fault leader --trials 1 --clock realtime --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--clock realtime: applies to runs over DDS processes (--dds)"), std::string::npos)
      << r.output;
}

TEST(SweepFault, CommandWritesOneFaultsCsvRowPerTrial) {
  const fs::path dir = fs::temp_directory_path() / "swarmnav_sweep_fault_test";
  fs::remove_all(dir);
  const auto r =
      swarmnav::testing::run_swarmnav("sweep --fault follower --trials 2 --at 50,60 --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream f(dir / "faults.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("tau_com,loss,seed,fault,agent,t,", 0), 0u) << lines[0];
  EXPECT_TRUE(fs::exists(dir / "faults.json"));
  EXPECT_NE(r.output.find("follower faults"), std::string::npos) << r.output;
}

}  // namespace
