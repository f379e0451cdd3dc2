// The indoor runner's performance paths must not change results: the perception made right after
// each step feeds both the monitor and the next step, it is redone when an agent is killed, and
// every tick's work is split over the threads; ticks.csv, edges.csv and the summary stay equal for
// 1 and 2 threads.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using swarmnav::scenario::Scenario;
using swarmnav::sim::IndoorResult;
using swarmnav::sim::IndoorRunOptions;
using swarmnav::sim::run_indoor;

namespace {

constexpr int kAgents = 90;         // above the pool's serial cut-off (64): both threads work
constexpr double kDuration = 0.6;   // s, 60 ticks at Ts = 10 ms
constexpr double kKillTime = 0.25;  // s, mid-run
constexpr int kSeed = 4;

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("swarmnav_indoor_perf_test_" + name);
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct RunOutput {
  IndoorResult result;
  std::string ticks, edges;
};

RunOutput run_with(const Scenario& s, int threads, const std::string& name) {
  const fs::path d = temp_dir(name);
  IndoorRunOptions o;
  o.out_dir = d.string();
  o.threads = threads;
  auto c = swarmnav::scenario::indoor_sim_config(s);
  c.stop_on_failure = false;
  RunOutput r{run_indoor(c, o), slurp(d / "ticks.csv"), slurp(d / "edges.csv")};
  fs::remove_all(d);
  return r;
}

Scenario building_with_kills() {
  Scenario s = swarmnav::scenario::default_indoor_building(kAgents, kSeed);
  s.duration = kDuration;
  // Two followers killed at the same tick: the perception made after the previous step is stale.
  s.faults.push_back({kKillTime, 2, "kill"});
  s.faults.push_back({kKillTime, 7, "kill"});
  return s;
}

TEST(IndoorRunPerf, KillsMidRunGiveTheSameTicksOnOneAndTwoThreads) {
  const Scenario s = building_with_kills();
  const RunOutput a = run_with(s, 1, "kill1"), b = run_with(s, 2, "kill2");
  ASSERT_FALSE(a.ticks.empty());
  EXPECT_TRUE(a.ticks == b.ticks) << "ticks.csv differs between 1 and 2 threads";
  EXPECT_TRUE(a.edges == b.edges) << "edges.csv differs between 1 and 2 threads";
  EXPECT_EQ(a.result.success, b.result.success);
  EXPECT_EQ(a.result.failure_cause, b.result.failure_cause);
  EXPECT_EQ(a.result.failure_tick, b.result.failure_tick);
  EXPECT_EQ(a.result.min_pair_distance, b.result.min_pair_distance);
  EXPECT_EQ(a.result.min_wall_distance, b.result.min_wall_distance);
  EXPECT_EQ(a.result.mean_neighbours, b.result.mean_neighbours);
  EXPECT_EQ(a.result.mean_neighbour_distance, b.result.mean_neighbour_distance);
  EXPECT_EQ(a.result.sigma_asymmetric, b.result.sigma_asymmetric);
}

TEST(IndoorRunPerf, KilledAgentIsNotSensedFromTheKillTickOn) {
  // A dead agent is sensed by nobody: from the kill tick its id appears in no edges.csv row.
  const Scenario s = building_with_kills();
  const RunOutput a = run_with(s, 2, "killed_not_sensed");
  const unsigned long long kill_tick = static_cast<unsigned long long>(kKillTime / s.indoor.Ts + 0.5);
  std::istringstream edges(a.edges);
  std::string line;
  std::getline(edges, line);  // header
  std::size_t after = 0;
  while (std::getline(edges, line)) {
    unsigned long long k = 0;
    unsigned i = 0, j = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%u,%u", &k, &i, &j), 3) << line;
    if (k < kill_tick) continue;
    ++after;
    EXPECT_NE(i, 2u) << line;
    EXPECT_NE(j, 2u) << line;
    EXPECT_NE(i, 7u) << line;
    EXPECT_NE(j, 7u) << line;
  }
  EXPECT_GT(after, 0u);  // the swarm still has edges after the kills: the check is exercised
}

}  // namespace
