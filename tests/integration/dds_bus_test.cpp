// DdsBus over a real Fast DDS discovery server on 127.0.0.1 (started by the test on a free port),
// several participants in this process. Label integration: spawns a process, takes seconds.
#include "swarmnav/transport/dds_bus.hpp"
#include "swarmnav/transport/discovery_server.hpp"
#include "swarmnav/transport/process.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <thread>
#include <vector>

namespace swarmnav::transport {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMatchTimeout = 20.0;  // s, discovery of a dozen participants takes < 2 s here
constexpr double kDataTimeout = 5.0;    // s

std::string temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("swarmnav-" + name + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

bool eventually(const std::function<bool()>& pred, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

class DdsBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    server_ = std::make_unique<DiscoveryServer>(dir_);
  }
  void TearDown() override {
    buses_.clear();
    sim_.reset();
    if (HasFailure()) std::cerr << "discovery server log:\n" << tail_file(server_->log_file(), 20);
    server_.reset();
    std::filesystem::remove_all(dir_);
  }
  DdsConfig config() const {
    DdsConfig c;
    c.discovery_server = server_->locator();
    return c;
  }
  DdsBus& add_agent(AgentId id) {
    buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(id), config()));
    return *buses_.back();
  }
  DdsBus& add_sim() {
    DdsConfig c = config();
    for (const auto& b : buses_) c.agents.push_back(b->role().id);
    sim_ = std::make_unique<DdsBus>(BusRole::sim(), c);
    return *sim_;
  }
  // Every agent matched every agent's entry writer/reader (own included) and the sim.
  bool all_matched(int n) const {
    for (const auto& b : buses_) {
      auto m = b->matched();
      if (m.entry_writers < n || m.entry_readers < n) return false;
      if (sim_ && (m.tick_writers < 1 || m.state_writers < 1 || m.command_readers < 1)) return false;
    }
    if (sim_) {
      auto m = sim_->matched();
      if (m.command_writers < n || m.state_readers < n || m.tick_readers < n) return false;
    }
    return true;
  }

  std::string dir_;
  std::unique_ptr<DiscoveryServer> server_;
  std::vector<std::unique_ptr<DdsBus>> buses_;
  std::unique_ptr<DdsBus> sim_;
};

SwarmEntry entry(AgentId id, std::uint64_t seq) {
  SwarmEntry e;
  e.agent_id = id;
  e.seq = seq;
  e.stamp = 0.1 * static_cast<double>(seq);
  e.state = TaskState::Flow;
  e.r_o = Vec3(1.0 * id, 2.0, -3.0);
  e.v_o = Vec3(0.5, -0.25, 0.125);
  e.u_o = Vec3(0.01, 0.02, 0.03);
  e.rank = 7;
  return e;
}

TEST_F(DdsBusTest, EntryReachesOtherAgentFieldForField) {
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  ASSERT_TRUE(eventually([&] { return all_matched(2); }, kMatchTimeout));
  const SwarmEntry sent = entry(1, 5);
  a.publish_entry(sent);
  std::vector<SwarmEntry> got_b, got_a;
  ASSERT_TRUE(eventually([&] { b.take_entries(got_b); return !got_b.empty(); }, kDataTimeout));
  ASSERT_EQ(got_b.size(), 1u);
  const SwarmEntry& r = got_b[0];
  EXPECT_EQ(r.agent_id, sent.agent_id);
  EXPECT_EQ(r.seq, sent.seq);
  EXPECT_EQ(r.stamp, sent.stamp);
  EXPECT_EQ(r.state, sent.state);
  EXPECT_EQ(r.r_o, sent.r_o);
  EXPECT_EQ(r.v_o, sent.v_o);
  EXPECT_EQ(r.u_o, sent.u_o);
  EXPECT_EQ(r.rank, sent.rank);
  // The sender never receives its own entry.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_entries(got_a);
  EXPECT_TRUE(got_a.empty());
}

TEST_F(DdsBusTest, StateReachesOnlyItsAgent) {
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(2); }, kMatchTimeout));
  AgentState s;
  s.id = 2;
  s.tick = 3;
  s.t = 0.3;
  s.r_o = Vec3(1, 2, 3);
  s.v_o = Vec3(4, 5, 6);
  sim.publish_state(s);
  std::vector<AgentState> got_a, got_b;
  ASSERT_TRUE(eventually([&] { b.take_states(got_b); return !got_b.empty(); }, kDataTimeout));
  EXPECT_EQ(got_b[0].tick, 3u);
  EXPECT_EQ(got_b[0].r_o, s.r_o);
  EXPECT_EQ(got_b[0].v_o, s.v_o);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_states(got_a);
  EXPECT_TRUE(got_a.empty());
}

TEST_F(DdsBusTest, PerceptionRoundTrips) {
  DdsBus& a = add_agent(4);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(1); }, kMatchTimeout));
  Perception p;
  p.id = 4;
  p.tick = 9;
  p.agents = {{2, Vec2(0.5, -0.5)}, {7, Vec2(1.0, 0.25)}};
  p.has_obstacle = true;
  p.obstacle_rel = Vec2(-0.3, 0.1);
  sim.publish_perception(p);
  std::vector<Perception> got;
  ASSERT_TRUE(eventually([&] { a.take_perceptions(got); return !got.empty(); }, kDataTimeout));
  ASSERT_EQ(got[0].agents.size(), 2u);
  EXPECT_EQ(got[0].agents[1].id, 7u);
  EXPECT_EQ(got[0].agents[1].r_rel, p.agents[1].r_rel);
  EXPECT_TRUE(got[0].has_obstacle);
  EXPECT_EQ(got[0].obstacle_rel, p.obstacle_rel);
}

TEST_F(DdsBusTest, CommandsAndEventsReachTheSim) {
  DdsBus& a = add_agent(3);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(1) && a.matched().event_readers >= 1; }, kMatchTimeout));
  Command c;
  c.id = 3;
  c.tick = 11;
  c.u_o = Vec3(0.1, -0.2, 0.3);
  c.state = TaskState::Lead;
  c.finished = true;
  a.publish_command(c);
  a.publish_event({1.5, 3, "state", "FORM -> FLOW"});
  std::vector<Command> cmds;
  std::vector<RunEvent> events;
  ASSERT_TRUE(eventually([&] { sim.take_commands(cmds); return !cmds.empty(); }, kDataTimeout));
  EXPECT_EQ(cmds[0].id, 3u);
  EXPECT_EQ(cmds[0].tick, 11u);
  EXPECT_EQ(cmds[0].u_o, c.u_o);
  EXPECT_EQ(cmds[0].state, TaskState::Lead);
  EXPECT_TRUE(cmds[0].finished);
  ASSERT_TRUE(eventually([&] { sim.take_events(events); return !events.empty(); }, kDataTimeout));
  EXPECT_EQ(events[0].kind, "state");
  EXPECT_EQ(events[0].detail, "FORM -> FLOW");
  EXPECT_EQ(events[0].t, 1.5);
}

// More agents than Fast DDS's default max_instances (10): every one of them must be seen.
TEST_F(DdsBusTest, TwelveAgentsAllSeeEveryPeer) {
  constexpr int kAgents = 12;
  for (AgentId id = 1; id <= kAgents; ++id) add_agent(id);
  ASSERT_TRUE(eventually([&] { return all_matched(kAgents); }, kMatchTimeout));
  for (auto& b : buses_) b->publish_entry(entry(b->role().id, 0));
  for (auto& b : buses_) {
    std::set<AgentId> seen;
    std::vector<SwarmEntry> got;
    eventually([&] {
      b->take_entries(got);
      for (auto& e : got) seen.insert(e.agent_id);
      got.clear();
      return static_cast<int>(seen.size()) == kAgents - 1;
    }, kDataTimeout);
    EXPECT_EQ(static_cast<int>(seen.size()), kAgents - 1) << "agent " << b->role().id;
    EXPECT_EQ(seen.count(b->role().id), 0u);
  }
}

// Lockstep: tick k is held until the own state of k and the entries of k-1 are there.
TEST_F(DdsBusTest, LockstepHoldsTickUntilItsInputsArrived) {
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(2); }, kMatchTimeout));
  Tick t1;
  t1.k = 1;
  t1.t = 0.1;
  t1.alive = {1, 2};
  sim.publish_tick(t1);
  std::vector<Tick> ticks;
  // Neither the state of tick 1 nor agent 2's entry of tick 0 is there: held.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());
  AgentState s;
  s.id = 1;
  s.tick = 1;
  sim.publish_state(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());  // still missing agent 2's entry of tick 0
  b.publish_entry(entry(2, 0));
  ASSERT_TRUE(eventually([&] { a.take_ticks(ticks); return !ticks.empty(); }, kDataTimeout));
  EXPECT_EQ(ticks[0].k, 1u);
  EXPECT_EQ(a.hold_timeouts(), 0u);
  std::vector<SwarmEntry> entries;
  a.take_entries(entries);  // the entry that released the tick is there for the step
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].agent_id, 2u);
}

TEST_F(DdsBusTest, LockstepHoldGivesUpAfterTimeout) {
  constexpr double kHold = 0.3;  // s
  DdsConfig c = config();
  c.hold_timeout = kHold;
  buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(1), c));
  DdsBus& a = *buses_.back();
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(1); }, kMatchTimeout));
  Tick t0;
  t0.k = 0;
  t0.alive = {1};
  sim.publish_tick(t0);  // no state of tick 0 ever comes
  std::vector<Tick> ticks;
  const auto start = Clock::now();
  ASSERT_TRUE(eventually([&] { a.take_ticks(ticks); return !ticks.empty(); }, kDataTimeout));
  EXPECT_GE(std::chrono::duration<double>(Clock::now() - start).count(), kHold * 0.9);
  EXPECT_EQ(a.hold_timeouts(), 1u);
}

TEST_F(DdsBusTest, IndoorHoldWaitsForThePerception) {
  DdsConfig c = config();
  c.expect_perception = true;
  buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(1), c));
  DdsBus& a = *buses_.back();
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(1); }, kMatchTimeout));
  Tick t0;
  t0.k = 0;
  t0.alive = {1};
  AgentState s;
  s.id = 1;
  s.tick = 0;
  sim.publish_state(s);
  sim.publish_tick(t0);
  std::vector<Tick> ticks;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());  // state there, perception of tick 0 not yet
  Perception p;
  p.id = 1;
  p.tick = 0;
  sim.publish_perception(p);
  ASSERT_TRUE(eventually([&] { a.take_ticks(ticks); return !ticks.empty(); }, kDataTimeout));
  EXPECT_EQ(a.hold_timeouts(), 0u);
}

// The shipped profiles parse and define the participant profile DdsBus asks for (no participant is
// created: lan.xml would talk to a LAN).
TEST(DdsBusConfig, ShippedProfilesParse) {
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  for (const std::string& file : {default_profiles_file(), lan_profiles_file()}) {
    EXPECT_EQ(factory->load_XML_profiles_file(file), ReturnCode_t::RETCODE_OK) << file;
    eprosima::fastdds::dds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile("swarmnav_participant", qos), ReturnCode_t::RETCODE_OK) << file;
    EXPECT_FALSE(qos.transport().use_builtin_transports) << file;
  }
}

TEST(DdsBusConfig, BadDiscoveryLocatorNamed) {
  DdsConfig c;
  c.discovery_server = "127.0.0.1";
  try {
    DdsBus bus(BusRole::agent(1), c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("discovery_server"), std::string::npos);
  }
}

TEST(DdsBusConfig, MissingProfileFileNamed) {
  DdsConfig c;
  c.profiles_file = "/nonexistent/profiles.xml";
  try {
    DdsBus bus(BusRole::agent(1), c);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarmnav::transport
