// Indoor swarms over Fast DDS processes (tools/indoor_dds.hpp, transport/dds_bus.hpp): the lockstep
// DDS run of the w = 0.9 m straight corridor with N = 30 (fan-out "sensed": the sim attaches the
// sensed agents' entries to each perception) gives the same run folder as the in-process
// IndoorRunner (bit for bit) and completes; 40 agent processes with the all-to-all relay each hear
// all 39 peers (the 10-instance trap); the two relay modes deliver what they promise.
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/indoor_dds.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using swarmnav::core::AgentId;
using swarmnav::scenario::Scenario;
using Vec2 = Eigen::Vector2d;

constexpr double kCorridorWidth = 0.9;  // m, Fig. 5.13
constexpr int kCorridorAgents = 30;     // N of Fig. 5.13
constexpr std::uint64_t kSeed = 1;      // random initial state of trial 1
constexpr int kManyAgents = 40;         // > 10 instances and > 4 initial peers
constexpr double kShortDuration = 0.3;  // s sim time: 30 ticks are enough to see every peer

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("swarmnav_dds_indoor_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Scenario corridor() {
  return swarmnav::scenario::default_indoor_corridor("straight", kCorridorWidth, kCorridorAgents, kSeed);
}

swarmnav::process::LaunchOptions launch_options() {
  swarmnav::process::LaunchOptions o;
  o.bin_dir = SWARMNAV_BIN_DIR;
  o.progress = false;
  return o;
}

// First differing line of two files' texts ("" when equal), for a readable failure.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(ia, la)), hb = static_cast<bool>(std::getline(ib, lb));
    if (!ha && !hb) return "";
    if (ha != hb || la != lb)
      return "line " + std::to_string(line) + ":\n  in-process: " + (ha ? la : "<end>") +
             "\n  over DDS:   " + (hb ? lb : "<end>");
  }
}

nlohmann::json summary_without_wall(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "summary.json"));
  j.erase("wall_seconds");
  return j;
}

void expect_same_run_folder(const fs::path& ref, const fs::path& got) {
  for (const char* f : {"ticks.csv", "edges.csv", "events.csv", "meta.json", "scenario.yaml"}) {
    const std::string a = slurp(ref / f), b = slurp(got / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs, first at " << first_difference(a, b);
  }
  EXPECT_EQ(summary_without_wall(ref), summary_without_wall(got));
}

std::string log_tail(const fs::path& dir, const std::string& name) {
  return swarmnav::process::tail_file((dir / "logs" / (name + ".log")).string(), 20);
}

// The in-process reference (IndoorRunner) and the DDS run of the corridor, computed once.
class DdsIndoorCorridor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = new fs::path(temp_dir("ref"));
    swarmnav::sim::IndoorRunOptions o;
    o.out_dir = ref_->string();
    o.record_every = 1;
    o.threads = 1;
    swarmnav::sim::run_indoor(swarmnav::scenario::indoor_sim_config(corridor()), o);
  }
  static void TearDownTestSuite() {
    // Folders of a failed suite stay for inspection (their paths are printed).
    const bool keep = ::testing::UnitTest::GetInstance()->failed_test_count() > 0;
    if (keep) std::cerr << "kept: " << *ref_ << (dds_ ? " " + dds_->string() : std::string()) << "\n";
    if (!keep) fs::remove_all(*ref_);
    delete ref_;
    if (dds_) {
      if (!keep) fs::remove_all(*dds_);
      delete dds_;
    }
  }
  // The lockstep DDS run with the default fan-out ("sensed"), run on first use.
  static const fs::path& dds_run() {
    if (!dds_) {
      dds_ = new fs::path(temp_dir("dds"));
      ::unsetenv("SWARMNAV_INDOOR_FANOUT");
      dds_code_ = swarmnav::process::run_dds(corridor(), dds_->string(), true, launch_options());
    }
    return *dds_;
  }
  static fs::path* ref_;
  static fs::path* dds_;
  static int dds_code_;
};
fs::path* DdsIndoorCorridor::ref_ = nullptr;
fs::path* DdsIndoorCorridor::dds_ = nullptr;
int DdsIndoorCorridor::dds_code_ = -1;

TEST_F(DdsIndoorCorridor, NodesOverMemoryBusEqualIndoorRunner) {
  const fs::path dir = temp_dir("mem");
  swarmnav::process::run_indoor_nodes_inproc(corridor(), dir.string());
  expect_same_run_folder(*ref_, dir);
  fs::remove_all(dir);
}

// One test for the three facts of one DDS run (ctest runs every test in its own process, and a
// 31-process corridor run costs 1.5-2.5 min here): the run folder equals IndoorRunner's bit for bit,
// the run completes with success, and no agent released a tick by the hold timeout (an entry the
// SensedChannel would deliver did not arrive).
TEST_F(DdsIndoorCorridor, LockstepDdsRunEqualsInprocessBitForBitAndCompletes) {
  const fs::path& dir = dds_run();
  // (1) bit for bit
  expect_same_run_folder(*ref_, dir);
  // (2) completes
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_TRUE(s.at("success").get<bool>()) << s.dump(2);
  EXPECT_EQ(dds_code_, 0);
  EXPECT_EQ(s.at("passed").get<int>(), kCorridorAgents);
  if (HasFailure()) std::cerr << "--- sim log tail ---\n" << log_tail(dir, "sim");
  // (3) every entry a tick needed arrived: no perception went out without a due entry, no agent
  // released a tick by the hold timeout, and the fan-out was the sensed one
  const std::regex sim_stats("indoor stats: fanout=sensed .* heard_timeouts=(\\d+)");
  {
    const std::string log = slurp(dir / "logs" / "sim.log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, sim_stats)) << "sim wrote no sensed stats line\n" << log_tail(dir, "sim");
    EXPECT_EQ(m[1].str(), "0") << "perceptions went out without a due entry\n" << log_tail(dir, "sim");
  }
  const std::regex stats("indoor stats: fanout=sensed ticks=(\\d+) entries_taken=(\\d+) .* hold_timeouts=(\\d+)");
  for (int id = 1; id <= kCorridorAgents; ++id) {
    const std::string name = "agent-" + std::to_string(id);
    const std::string log = slurp(dir / "logs" / (name + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, stats)) << name << " wrote no stats line\n" << log_tail(dir, name);
    EXPECT_GT(std::stoi(m[1].str()), 0) << name << " stepped no tick\n" << log_tail(dir, name);
    EXPECT_EQ(m[3].str(), "0") << name << " released a tick by the hold timeout\n" << log_tail(dir, name);
  }
}

// Three agents on one participant each, and the sim: 1 and 2 sense each other, 3 senses nobody and
// nobody senses 3. With the relay mode Sensed each agent hears exactly the agents its perception
// lists (their entries ride on it); with the mode All everyone hears everyone (EntryBatch).
std::map<AgentId, std::set<AgentId>> heard_through_relay(swarmnav::transport::DdsConfig::Relay mode) {
  constexpr double kWaitSeconds = 4.0;  // discovery on a loaded machine, then a few ticks
  constexpr double kHoldTimeout = 0.2;  // s, how long a perception waits for a due entry
  const bool sensed = mode == swarmnav::transport::DdsConfig::Relay::Sensed;
  const fs::path dir = temp_dir(sensed ? "relay_sensed" : "relay_all");
  swarmnav::process::DiscoveryServer server(dir.string());
  swarmnav::transport::DdsConfig cfg;
  cfg.discovery_server = server.locator();
  cfg.relay = mode;
  cfg.expect_perception = true;
  cfg.hold_timeout = kHoldTimeout;
  const std::map<AgentId, std::vector<AgentId>> senses = {{1, {2}}, {2, {1}}, {3, {}}};
  cfg.agents = {1, 2, 3};
  swarmnav::transport::DdsBus sim(swarmnav::transport::BusRole::sim(), cfg);
  std::map<AgentId, std::unique_ptr<swarmnav::transport::DdsBus>> agents;
  for (const auto& [id, s] : senses)
    agents[id] = std::make_unique<swarmnav::transport::DdsBus>(swarmnav::transport::BusRole::agent(id), cfg);
  std::map<AgentId, std::set<AgentId>> heard;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < kWaitSeconds;
       ++k) {
    for (auto& [id, bus] : agents) {
      swarmnav::core::SwarmEntry e;
      e.agent_id = id;
      e.seq = k;
      bus->publish_entry(e);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& [id, list] : senses) {
      swarmnav::core::Perception p;
      p.id = id;
      p.tick = k + 1;
      for (AgentId j : list) p.agents.push_back({j, Vec2(1.5, 0.0)});
      sim.publish_perception(p);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (auto& [id, bus] : agents) {
      std::vector<swarmnav::core::SwarmEntry> got;
      bus->take_entries(got);
      for (const auto& e : got) heard[id].insert(e.agent_id);
    }
  }
  agents.clear();
  fs::remove_all(dir);
  return heard;
}

TEST(DdsIndoorRelay, SensedModeDeliversOnlyTheSensedAgentsEntries) {
  auto heard = heard_through_relay(swarmnav::transport::DdsConfig::Relay::Sensed);
  EXPECT_EQ(heard[1], (std::set<AgentId>{2}));
  EXPECT_EQ(heard[2], (std::set<AgentId>{1}));
  EXPECT_TRUE(heard[3].empty());
}

TEST(DdsIndoorRelay, AllModeDeliversEveryonesEntries) {
  auto heard = heard_through_relay(swarmnav::transport::DdsConfig::Relay::All);
  EXPECT_EQ(heard[1], (std::set<AgentId>{2, 3}));
  EXPECT_EQ(heard[3], (std::set<AgentId>{1, 2}));
}

TEST(DdsIndoorMany, FortyAgentProcessesEachHearAllPeers) {
  Scenario s = swarmnav::scenario::default_indoor_corridor("straight", kCorridorWidth, kManyAgents, kSeed);
  s.duration = kShortDuration;
  const fs::path dir = temp_dir("many");
  ::setenv("SWARMNAV_INDOOR_FANOUT", "all", 1);
  const int code = swarmnav::process::run_dds(s, dir.string(), true, launch_options());
  ::unsetenv("SWARMNAV_INDOOR_FANOUT");
  EXPECT_EQ(code, 2);  // the time limit ends it: not a success, but a complete run
  const std::regex stats("indoor stats: fanout=all ticks=(\\d+) .* senders_seen=(\\d+) peers=(\\d+)");
  for (int id = 1; id <= kManyAgents; ++id) {
    const std::string name = "agent-" + std::to_string(id);
    const std::string log = slurp(dir / "logs" / (name + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, stats)) << name << " wrote no stats line\n" << log_tail(dir, name);
    EXPECT_GT(std::stoi(m[1].str()), 0) << name;
    EXPECT_EQ(std::stoi(m[2].str()), kManyAgents - 1) << name << " heard " << m[2].str() << " peers\n"
                                                      << log_tail(dir, name);
  }
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
