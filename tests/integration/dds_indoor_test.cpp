// Indoor swarms over Fast DDS processes (process/indoor_inproc.hpp, process/sim_process.hpp, transport/dds_bus.hpp): the lockstep
// DDS run of the w = 0.9 m straight corridor with N = 30 gives the same run folder as the in-process
// IndoorRunner (bit for bit) and completes, in both topologies (p2p: every agent reads its peers'
// entries; relay: the sim attaches the sensed agents' entries to each perception); 40 agent
// processes in p2p each hear all 39 peers (the 10-instance trap); the two relay modes deliver what
// they promise.
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/indoor_inproc.hpp"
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

Scenario corridor(swarmnav::scenario::Topology topology = swarmnav::scenario::Topology::P2p) {
  Scenario s = swarmnav::scenario::default_indoor_corridor("straight", kCorridorWidth, kCorridorAgents, kSeed);
  s.transport.topology = topology;
  return s;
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

// The text of a DDS run's JSON file without its "topology" key (which must be `topology`), in the
// run folder's format: what the in-process run wrote.
std::string without_topology(const fs::path& file, const std::string& topology) {
  nlohmann::json j = nlohmann::json::parse(slurp(file));
  EXPECT_EQ(j.value("topology", std::string("<none>")), topology) << file;
  j.erase("topology");
  return j.dump(2) + "\n";
}

// topology: "" = both in-process; else `got` is a DDS run of that topology.
void expect_same_run_folder(const fs::path& ref, const fs::path& got, const std::string& topology = "") {
  for (const char* f : {"ticks.csv", "edges.csv", "events.csv", "meta.json", "scenario.yaml"}) {
    const std::string a = slurp(ref / f);
    const std::string b =
        topology.empty() || f != std::string("meta.json") ? slurp(got / f) : without_topology(got / f, topology);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs, first at " << first_difference(a, b);
  }
  nlohmann::json sg = summary_without_wall(got);
  if (!topology.empty()) {
    EXPECT_EQ(sg.value("topology", std::string("<none>")), topology);
    sg.erase("topology");
  }
  EXPECT_EQ(summary_without_wall(ref), sg);
}

std::string log_tail(const fs::path& dir, const std::string& name) {
  return swarmnav::process::tail_file((dir / "logs" / (name + ".log")).string(), 20);
}

// The in-process reference: IndoorRunner's run folder, every tick recorded.
void run_reference(const Scenario& s, const fs::path& dir) {
  swarmnav::sim::IndoorRunOptions o;
  o.out_dir = dir.string();
  o.record_every = 1;
  o.threads = 1;
  swarmnav::sim::run_indoor(swarmnav::scenario::indoor_sim_config(s), o);
}

// The in-process reference (IndoorRunner) and the DDS run of the corridor, computed once.
class DdsIndoorCorridor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = new fs::path(temp_dir("ref"));
    run_ref(corridor(), *ref_);
  }
  static void run_ref(const Scenario& s, const fs::path& dir) { run_reference(s, dir); }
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
  // The lockstep DDS run with the default topology (p2p), run on first use.
  static const fs::path& dds_run() {
    if (!dds_) {
      dds_ = new fs::path(temp_dir("dds"));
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

// The three facts of one DDS run (ctest runs every test in its own process, and a 31-process
// corridor run costs ~10 s here): the run folder equals IndoorRunner's bit for bit, the run
// completes with success, and no agent released a tick by the hold timeout (an entry the
// SensedChannel would deliver did not arrive); relay: no perception went without a due entry.
void expect_equal_complete_run(const fs::path& ref, const fs::path& dir, int code, const std::string& topology) {
  // (1) bit for bit
  expect_same_run_folder(ref, dir, topology);
  // (2) completes
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_TRUE(s.at("success").get<bool>()) << s.dump(2);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(s.at("passed").get<int>(), kCorridorAgents);
  if (::testing::Test::HasFailure()) std::cerr << "--- sim log tail ---\n" << log_tail(dir, "sim");
  // (3) every entry a tick needed arrived
  const std::regex sim_stats("indoor stats: topology=" + topology + " .* heard_timeouts=(\\d+)");
  {
    const std::string log = slurp(dir / "logs" / "sim.log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, sim_stats)) << "sim wrote no stats line\n" << log_tail(dir, "sim");
    EXPECT_EQ(m[1].str(), "0") << "perceptions went out without a due entry\n" << log_tail(dir, "sim");
  }
  const std::regex stats("indoor stats: topology=" + topology +
                         " ticks=(\\d+) entries_taken=(\\d+) .* hold_timeouts=(\\d+)");
  for (int id = 1; id <= kCorridorAgents; ++id) {
    const std::string name = "agent-" + std::to_string(id);
    const std::string log = slurp(dir / "logs" / (name + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, stats)) << name << " wrote no stats line\n" << log_tail(dir, name);
    EXPECT_GT(std::stoi(m[1].str()), 0) << name << " stepped no tick\n" << log_tail(dir, name);
    EXPECT_EQ(m[3].str(), "0") << name << " released a tick by the hold timeout\n" << log_tail(dir, name);
  }
}

TEST_F(DdsIndoorCorridor, LockstepDdsRunEqualsInprocessBitForBitAndCompletes) {
  const fs::path& dir = dds_run();
  expect_equal_complete_run(*ref_, dir, dds_code_, "p2p");
}

TEST_F(DdsIndoorCorridor, RelayRunEqualsInprocessBitForBitAndCompletes) {
  const Scenario s = corridor(swarmnav::scenario::Topology::Relay);
  const fs::path ref = temp_dir("ref_relay"), dir = temp_dir("dds_relay");
  run_ref(s, ref);  // its scenario.yaml lists transport.topology: relay
  const int code = swarmnav::process::run_dds(s, dir.string(), true, launch_options());
  expect_equal_complete_run(ref, dir, code, "relay");
  if (!HasFailure()) {
    fs::remove_all(ref);
    fs::remove_all(dir);
  }
}

// Indoor leader failover (indoor.failover elect, the default) over DDS: the leader's process is
// killed with kill -9 at kLeaderKill; the claims travel in the entries (SwarmEntry claim_*), a
// successor leads the rest of the path, and the run folder is IndoorRunner's bit for bit.
constexpr double kLeaderKill = 5.0;  // s, mid-corridor (the run without faults ends at 14 s)
constexpr AgentId kCorridorLeader = kCorridorAgents;  // agent N (5.2)

Scenario corridor_leader_killed() {
  Scenario s = corridor();
  s.name = "corridor_leader_killed";
  swarmnav::scenario::FaultSpec f;
  f.t = kLeaderKill;
  f.agent = kCorridorLeader;
  f.kind = "kill";
  s.faults.push_back(f);
  return s;
}

TEST(DdsIndoorFailover, NodesOverMemoryBusEqualIndoorRunnerWithTheLeaderKilled) {
  const Scenario s = corridor_leader_killed();
  const fs::path ref = temp_dir("failover_ref"), dir = temp_dir("failover_mem");
  run_reference(s, ref);
  swarmnav::process::run_indoor_nodes_inproc(s, dir.string());
  expect_same_run_folder(ref, dir);
  if (!HasFailure()) {
    fs::remove_all(ref);
    fs::remove_all(dir);
  }
}

TEST(DdsIndoorFailover, LeaderKilledLockstepDdsRunEqualsInprocessAndASuccessorLeads) {
  const Scenario s = corridor_leader_killed();
  const fs::path ref = temp_dir("failover_ref_dds"), dir = temp_dir("failover_dds");
  run_reference(s, ref);
  const int code = swarmnav::process::run_dds(s, dir.string(), true, launch_options());
  expect_same_run_folder(ref, dir, "p2p");
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(2);
  EXPECT_EQ(code, 0);
  ASSERT_EQ(j.at("leaders").size(), 2u) << j.at("leaders").dump();
  EXPECT_NE(j["leaders"][1]["id"], kCorridorLeader);
  ASSERT_EQ(j.at("failover_s").size(), 1u);
  EXPECT_TRUE(j["failover_s"][0].is_number()) << j["failover_s"].dump();
  bool killed = false;
  std::istringstream log(slurp(dir / "logs" / "launcher.log"));
  for (std::string l; std::getline(log, l);)
    if (l.find("kill -9 agent-" + std::to_string(kCorridorLeader)) != std::string::npos) killed = true;
  EXPECT_TRUE(killed) << "no kill -9 of the leader's process in " << dir / "logs" / "launcher.log";
  if (HasFailure()) std::cerr << "kept: " << ref << " " << dir << "\n--- sim log tail ---\n" << log_tail(dir, "sim");
  else {
    fs::remove_all(ref);
    fs::remove_all(dir);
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
  cfg.topology = swarmnav::transport::DdsConfig::Topology::Relay;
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
  const int code = swarmnav::process::run_dds(s, dir.string(), true, launch_options());  // p2p
  EXPECT_EQ(code, 2);  // the time limit ends it: not a success, but a complete run
  const std::regex stats("indoor stats: topology=p2p ticks=(\\d+) .* senders_seen=(\\d+) peers=(\\d+)");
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
