// Indoor leader failover over whole in-process corridor runs (indoor.failover elect, docs/FIDELITY.md
// "Indoor leader failover"): the leader killed mid-corridor, its successor killed too, the thesis'
// fixed leader (none), and elect leaving a run without faults unchanged bit for bit.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {
namespace sc = swarmnav::scenario;
namespace fs = std::filesystem;
using swarmnav::core::AgentId;

constexpr double kWidth = 0.9;        // m, the widest corridor of Fig. 5.13
constexpr int kAgents = 30;           // thesis 5.4
constexpr std::uint64_t kSeed = 1;    // random initial state of scenarios/corridor_straight_w0.9.yaml
constexpr AgentId kLeader = 30;       // agent N (5.2)
constexpr double kLeaderKill = 6.0;   // s, mid-corridor (the run without faults ends at 14 s)
constexpr double kSecondKill = 10.0;  // s, while the successor leads
constexpr AgentId kSuccessor = 3;     // lowest id among the former rank-1 agents at 6 s (seed 1)
// Failover bound (docs/FIDELITY.md "Indoor leader failover"): the ranks reach the cap within N ticks,
// T_lost later the candidates claim, T_settle later the best leads, and its rank-0 wave reaches
// every agent within N ticks: T_lost + T_settle + 2 N Ts.
const double kFailoverBound = [] {
  const swarmnav::agent::IndoorParams p;
  return p.T_lost + p.T_settle + 2.0 * kAgents * p.Ts;
}();

sc::Scenario corridor(std::initializer_list<std::pair<double, AgentId>> kills) {
  sc::Scenario s = sc::default_indoor_corridor("straight", kWidth, kAgents, kSeed);
  for (const auto& [t, id] : kills) s.faults.push_back({t, id, "kill"});
  return s;
}

nlohmann::json run(const sc::Scenario& s, const std::string& out_dir = "") {
  swarmnav::sim::IndoorRunOptions o;
  o.out_dir = out_dir;
  return nlohmann::json::parse(
      swarmnav::sim::indoor_summary_json(swarmnav::sim::run_indoor(sc::indoor_sim_config(s), o)));
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(IndoorFailoverRun, LeaderKilledInTheCorridorSuccessorLeadsEveryoneThrough) {
  const auto j = run(corridor({{kLeaderKill, kLeader}}));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  EXPECT_EQ(j["passed"], kAgents - 1);
  ASSERT_EQ(j["leaders"].size(), 2u) << j["leaders"].dump();
  EXPECT_EQ(j["leaders"][0]["id"], kLeader);
  EXPECT_DOUBLE_EQ(j["leaders"][0]["to"].get<double>(), kLeaderKill);
  EXPECT_EQ(j["leaders"][1]["id"], kSuccessor);
  ASSERT_EQ(j["failover_s"].size(), 1u);
  ASSERT_FALSE(j["failover_s"][0].is_null());
  EXPECT_LE(j["failover_s"][0].get<double>(), kFailoverBound);
  EXPECT_DOUBLE_EQ(j["two_leaders_s"].get<double>(), 0.0);
  EXPECT_EQ(j["waypoint_furthest"].get<std::size_t>() + 1, j["waypoints_total"].get<std::size_t>());
}

TEST(IndoorFailoverRun, SuccessorKilledTooAThirdLeaderTakesOver) {
  const auto j = run(corridor({{kLeaderKill, kLeader}, {kSecondKill, kSuccessor}}));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(1);
  ASSERT_EQ(j["leaders"].size(), 3u) << j["leaders"].dump();
  EXPECT_DOUBLE_EQ(j["leaders"][1]["to"].get<double>(), kSecondKill);
  ASSERT_EQ(j["failover_s"].size(), 2u);
  for (const auto& f : j["failover_s"]) {
    ASSERT_FALSE(f.is_null());
    EXPECT_LE(f.get<double>(), kFailoverBound);
  }
}

TEST(IndoorFailoverRun, NoneKeepsTheThesisFixedLeaderAndTheSwarmStops) {
  sc::Scenario s = corridor({{kLeaderKill, kLeader}});
  s.indoor.failover = swarmnav::agent::Failover::None;
  const auto j = run(s);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["failure_cause"], "time_limit");
  EXPECT_EQ(j["passed"], 0);
  EXPECT_FALSE(j.contains("leaders"));  // no failover metrics without elect
}

TEST(IndoorFailoverRun, ElectWithoutAFaultWritesTheSameRunFolderAsNone) {
  const fs::path root = fs::temp_directory_path() / ("swarmnav-indoorfo-" + std::to_string(::getpid()));
  sc::Scenario elect = corridor({});
  sc::Scenario none = elect;
  none.indoor.failover = swarmnav::agent::Failover::None;
  const auto je = run(elect, (root / "elect").string());
  const auto jn = run(none, (root / "none").string());
  EXPECT_TRUE(je["success"].get<bool>());
  for (const char* f : {"ticks.csv", "edges.csv", "events.csv"})
    EXPECT_EQ(slurp(root / "elect" / f), slurp(root / "none" / f)) << f;
  auto strip = [](nlohmann::json j) {
    j.erase("wall_seconds");
    return j;
  };
  EXPECT_EQ(strip(je), strip(jn));
  fs::remove_all(root);
}
