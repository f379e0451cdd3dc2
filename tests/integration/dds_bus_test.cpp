// DdsBus over a real Fast DDS discovery server on 127.0.0.1 (started by the test on a free port),
// several participants in this process. Label integration: spawns a process, takes seconds.
#include "swarmnav/transport/dds_bus.hpp"
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/spawn.hpp"

#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"

#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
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
    server_ = std::make_unique<process::DiscoveryServer>(dir_);
  }
  void TearDown() override {
    buses_.clear();
    sim_.reset();
    if (HasFailure()) std::cerr << "discovery server log:\n" << process::tail_file(server_->log_file(), 20);
    server_.reset();
    std::filesystem::remove_all(dir_);
  }
  // The tests of this fixture are those of the relay topology unless they say p2p.
  DdsConfig config(DdsConfig::Topology topology = DdsConfig::Topology::Relay) const {
    DdsConfig c;
    c.discovery_server = server_->locator();
    c.topology = topology;
    return c;
  }
  DdsBus& add_agent(core::AgentId id) {
    buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(id), config()));
    return *buses_.back();
  }
  DdsBus& add_sim() {
    DdsConfig c = config();
    for (const auto& b : buses_) c.agents.push_back(b->role().id);
    sim_ = std::make_unique<DdsBus>(BusRole::sim(), c);
    return *sim_;
  }
  // The readiness of swarmnav-agent/-sim: every agent matched the sim's endpoints, the sim matched
  // all n agents' (the sim relays the entries, so there is always one).
  bool all_matched(int n) const {
    if (!sim_) return false;
    for (const auto& b : buses_) {
      auto m = b->matched();
      if (m.entry_readers < 1 || m.relay_writers < 1 || m.tick_writers < 1 || m.state_writers < 1 ||
          m.command_readers < 1 || m.event_readers < 1)
        return false;
    }
    auto m = sim_->matched();
    return m.entry_writers >= n && m.relay_readers >= n && m.command_writers >= n && m.state_readers >= n &&
           m.tick_readers >= n;
  }

  std::string dir_;
  std::unique_ptr<process::DiscoveryServer> server_;
  std::vector<std::unique_ptr<DdsBus>> buses_;
  std::unique_ptr<DdsBus> sim_;
};

core::SwarmEntry entry(core::AgentId id, std::uint64_t seq) {
  core::SwarmEntry e;
  e.agent_id = id;
  e.seq = seq;
  e.stamp = 0.1 * static_cast<double>(seq);
  e.state = core::TaskState::Flow;
  e.r_o = core::Vec3(1.0 * id, 2.0, -3.0);
  e.v_o = core::Vec3(0.5, -0.25, 0.125);
  e.u_o = core::Vec3(0.01, 0.02, 0.03);
  e.rank = 7;
  return e;
}

TEST_F(DdsBusTest, EntryReachesOtherAgentFieldForField) {
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  add_sim();  // the relay
  ASSERT_TRUE(eventually([&] { return all_matched(2); }, kMatchTimeout));
  const core::SwarmEntry sent = entry(1, 5);
  a.publish_entry(sent);
  std::vector<core::SwarmEntry> got_b, got_a;
  ASSERT_TRUE(eventually(
      [&] {
        b.take_entries(got_b);
        return !got_b.empty();
      },
      kDataTimeout));
  ASSERT_EQ(got_b.size(), 1u);
  const core::SwarmEntry& r = got_b[0];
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
  core::AgentState s;
  s.id = 2;
  s.tick = 3;
  s.t = 0.3;
  s.r_o = core::Vec3(1, 2, 3);
  s.v_o = core::Vec3(4, 5, 6);
  sim.publish_state(s);
  std::vector<core::AgentState> got_a, got_b;
  ASSERT_TRUE(eventually(
      [&] {
        b.take_states(got_b);
        return !got_b.empty();
      },
      kDataTimeout));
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
  core::Perception p;
  p.id = 4;
  p.tick = 9;
  p.agents = {{2, core::Vec2(0.5, -0.5)}, {7, core::Vec2(1.0, 0.25)}};
  p.has_obstacle = true;
  p.obstacle_rel = core::Vec2(-0.3, 0.1);
  sim.publish_perception(p);
  std::vector<core::Perception> got;
  ASSERT_TRUE(eventually(
      [&] {
        a.take_perceptions(got);
        return !got.empty();
      },
      kDataTimeout));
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
  core::Command c;
  c.id = 3;
  c.tick = 11;
  c.u_o = core::Vec3(0.1, -0.2, 0.3);
  c.state = core::TaskState::Lead;
  c.finished = true;
  a.publish_command(c);
  a.publish_event({1.5, 3, "state", "FORM -> FLOW"});
  std::vector<core::Command> cmds;
  std::vector<core::RunEvent> events;
  ASSERT_TRUE(eventually(
      [&] {
        sim.take_commands(cmds);
        return !cmds.empty();
      },
      kDataTimeout));
  EXPECT_EQ(cmds[0].id, 3u);
  EXPECT_EQ(cmds[0].tick, 11u);
  EXPECT_EQ(cmds[0].u_o, c.u_o);
  EXPECT_EQ(cmds[0].state, core::TaskState::Lead);
  EXPECT_TRUE(cmds[0].finished);
  ASSERT_TRUE(eventually(
      [&] {
        sim.take_events(events);
        return !events.empty();
      },
      kDataTimeout));
  EXPECT_EQ(events[0].kind, "state");
  EXPECT_EQ(events[0].detail, "FORM -> FLOW");
  EXPECT_EQ(events[0].t, 1.5);
}

// The agent's handshake check: once the sim's event reader matched the agent, the "ready" it
// publishes is acknowledged (swarmnav-agent re-creates its participant when it is not).
TEST_F(DdsBusTest, ReadyEventAcknowledgedByTheSim) {
  constexpr double kAckTimeout = 5.0;  // s
  DdsBus& a = add_agent(6);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(1) && a.matched().event_readers >= 1; }, kMatchTimeout));
  a.publish_event({0.0, 6, "ready", "test"});
  EXPECT_TRUE(a.events_acknowledged(kAckTimeout));
  std::vector<core::RunEvent> events;
  ASSERT_TRUE(eventually(
      [&] {
        sim.take_events(events);
        return !events.empty();
      },
      kDataTimeout));
  EXPECT_EQ(events[0].kind, "ready");
}

// More agents than Fast DDS's default max_instances (10): every one of them must be seen.
TEST_F(DdsBusTest, TwelveAgentsAllSeeEveryPeer) {
  constexpr int kAgents = 12;
  for (core::AgentId id = 1; id <= kAgents; ++id) add_agent(id);
  add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(kAgents); }, kMatchTimeout));
  for (auto& b : buses_) b->publish_entry(entry(b->role().id, 0));
  for (auto& b : buses_) {
    std::set<core::AgentId> seen;
    std::vector<core::SwarmEntry> got;
    eventually(
        [&] {
          b->take_entries(got);
          for (auto& e : got) seen.insert(e.agent_id);
          got.clear();
          return static_cast<int>(seen.size()) == kAgents - 1;
        },
        kDataTimeout);
    EXPECT_EQ(static_cast<int>(seen.size()), kAgents - 1) << "agent " << b->role().id;
    EXPECT_EQ(seen.count(b->role().id), 0u);
  }
}

// Without the sim nothing relays: agents never hear each other directly (they match only the
// sim's endpoints).
TEST_F(DdsBusTest, NoEntryWithoutTheRelay) {
  constexpr double kSettle = 1.0;  // s: long enough for two local participants to match
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  EXPECT_EQ(a.matched().entry_readers, 0);
  a.publish_entry(entry(1, 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<core::SwarmEntry> got;
  b.take_entries(got);
  EXPECT_TRUE(got.empty());
}

// Topology p2p: two agents hear each other with no sim at all (the sim is no part of the radio);
// the handshake's hellos show in peers_heard() and never as entries.
TEST_F(DdsBusTest, P2pAgentsHearEachOtherWithoutASim) {
  const DdsConfig c = config(DdsConfig::Topology::P2p);
  buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(1), c));
  buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(2), c));
  DdsBus& a = *buses_[0];
  DdsBus& b = *buses_[1];
  ASSERT_TRUE(eventually(
      [&] {
        a.publish_hello();
        b.publish_hello();
        return a.peers_heard() == std::vector<core::AgentId>{2} && b.peers_heard() == std::vector<core::AgentId>{1};
      },
      kMatchTimeout));
  const core::SwarmEntry sent = entry(1, 5);
  a.publish_entry(sent);
  std::vector<core::SwarmEntry> got_b, got_a;
  ASSERT_TRUE(eventually(
      [&] {
        b.take_entries(got_b);
        return !got_b.empty();
      },
      kDataTimeout));
  ASSERT_EQ(got_b.size(), 1u);  // the hellos before it are not entries
  EXPECT_EQ(got_b[0].agent_id, sent.agent_id);
  EXPECT_EQ(got_b[0].seq, sent.seq);
  EXPECT_EQ(got_b[0].r_o, sent.r_o);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_entries(got_a);
  EXPECT_TRUE(got_a.empty());  // neither its own entry nor hellos
}

// Topology p2p: the sim has no entry endpoint (it never reads or writes an entry), relays nothing.
TEST_F(DdsBusTest, P2pSimHasNoEntryEndpoint) {
  constexpr double kSettle = 1.0;  // s: long enough for two local participants to match
  const DdsConfig c = config(DdsConfig::Topology::P2p);
  buses_.push_back(std::make_unique<DdsBus>(BusRole::agent(1), c));
  DdsConfig cs = c;
  cs.agents = {1};
  sim_ = std::make_unique<DdsBus>(BusRole::sim(), cs);
  ASSERT_TRUE(eventually([&] { return sim_->matched().command_writers >= 1; }, kMatchTimeout));
  buses_[0]->publish_entry(entry(1, 0));
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  const auto m = sim_->matched();
  EXPECT_EQ(m.entry_writers, 0);
  EXPECT_EQ(m.relay_readers, 0);
  EXPECT_EQ(sim_->relay_stats().entries, 0u);
  EXPECT_EQ(buses_[0]->matched().relay_writers, 0);
}

// A burst far bigger than one tick (every agent writes kBurst entries back to back): the relay
// forwards every entry exactly once to every agent, whatever batches it formed (KEEP_ALL on the
// relay: no batch replaced before it was read).
TEST_F(DdsBusTest, RelayLosesNothingInABurst) {
  constexpr int kAgents = 12;
  constexpr int kBurst = 40;  // entries per agent: 480 in all, several hundred in flight at once
  for (core::AgentId id = 1; id <= kAgents; ++id) add_agent(id);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(kAgents); }, kMatchTimeout));
  for (int s = 0; s < kBurst; ++s)
    for (auto& b : buses_) b->publish_entry(entry(b->role().id, static_cast<std::uint64_t>(s)));
  for (auto& b : buses_) {
    std::map<core::AgentId, std::set<std::uint64_t>> seqs;
    std::size_t total = 0;
    std::vector<core::SwarmEntry> got;
    eventually(
        [&] {
          b->take_entries(got);
          for (auto& e : got) seqs[e.agent_id].insert(e.seq);
          total += got.size();
          got.clear();
          return total >= static_cast<std::size_t>((kAgents - 1) * kBurst);
        },
        kDataTimeout);
    EXPECT_EQ(total, static_cast<std::size_t>((kAgents - 1) * kBurst)) << "agent " << b->role().id;  // no duplicate
    EXPECT_EQ(seqs.size(), static_cast<std::size_t>(kAgents - 1)) << "agent " << b->role().id;
    for (const auto& [id, got_seqs] : seqs) EXPECT_EQ(got_seqs.size(), static_cast<std::size_t>(kBurst)) << id;
  }
  const auto r = sim.relay_stats();
  EXPECT_EQ(r.entries, static_cast<std::uint64_t>(kAgents * kBurst));
  EXPECT_EQ(r.failed, 0u);
  EXPECT_GE(r.max_batch, 1u);
  std::cout << "[ measured ] relay: " << r.entries << " entries in " << r.batches << " batches, largest " << r.max_batch
            << "\n";
}

// The relay forwards each agent's entries in the order they arrived, also when its two paths (the
// receive thread when idle, the relay thread when busy) are both at work: rounds of entries with
// pauses just over the relay's idle gap between them. An agent's validator rejects an entry older
// than one it already has (`backwards`), so a reordered pair would lose an entry for good.
TEST_F(DdsBusTest, RelayKeepsEachAgentsEntriesInOrder) {
  constexpr int kAgents = 6;
  constexpr int kRounds = 300;                              // entries per agent
  constexpr auto kPause = std::chrono::microseconds(2500);  // > the relay's 2 ms idle gap
  for (core::AgentId id = 1; id <= kAgents; ++id) add_agent(id);
  add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(kAgents); }, kMatchTimeout));
  std::map<core::AgentId, std::map<core::AgentId, std::vector<std::uint64_t>>> order;  // receiver -> sender -> seqs
  auto take_all = [&] {
    std::vector<core::SwarmEntry> got;
    for (auto& b : buses_) {
      got.clear();
      b->take_entries(got);
      for (const auto& e : got) order[b->role().id][e.agent_id].push_back(e.seq);
    }
  };
  for (int s = 0; s < kRounds; ++s) {
    for (auto& b : buses_) b->publish_entry(entry(b->role().id, static_cast<std::uint64_t>(s)));
    if (s % 3 == 2) std::this_thread::sleep_for(kPause);
    take_all();
  }
  const auto expected = static_cast<std::size_t>((kAgents - 1) * kRounds);
  eventually(
      [&] {
        take_all();
        std::size_t n = 0;
        for (const auto& [rx, by_sender] : order)
          for (const auto& [tx, seqs] : by_sender) n += seqs.size();
        return n >= expected * kAgents;
      },
      kDataTimeout);
  for (const auto& [rx, by_sender] : order) {
    EXPECT_EQ(by_sender.size(), static_cast<std::size_t>(kAgents - 1)) << "agent " << rx;
    for (const auto& [tx, seqs] : by_sender) {
      EXPECT_EQ(seqs.size(), static_cast<std::size_t>(kRounds)) << "agent " << rx << " from " << tx;
      for (std::size_t i = 1; i < seqs.size(); ++i)
        ASSERT_LT(seqs[i - 1], seqs[i]) << "agent " << rx << " got entry " << seqs[i] << " of agent " << tx
                                        << " after entry " << seqs[i - 1];
    }
  }
}

// fastddsgen sizes an unbounded sequence for 100 elements (getMaxCdrSerializedSize); a batch of
// 150 agents' entries must still go through (payloads sized per sample, PREALLOCATED_WITH_REALLOC).
// Written here by a plain Fast DDS writer with the relay profile, as the sim's relay would.
TEST_F(DdsBusTest, BatchOfMoreThanAHundredEntriesArrives) {
  namespace dds = eprosima::fastdds::dds;
  constexpr int kEntries = 300;  // > 100, the generated size bound
  DdsBus& a = add_agent(1);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(default_profiles_file()), ReturnCode_t::RETCODE_OK);
  dds::DomainParticipantQos pqos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("swarmnav_participant", pqos), ReturnCode_t::RETCODE_OK);
  auto& server = pqos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.front();
  server.metatrafficUnicastLocatorList.begin()->port = server_->port();
  dds::DomainParticipant* p = factory->create_participant(0, pqos);
  ASSERT_NE(p, nullptr);
  dds::TypeSupport type(new idl::EntryBatchPubSubType());
  ASSERT_EQ(p->register_type(type), ReturnCode_t::RETCODE_OK);
  dds::Topic* topic = p->create_topic("swarmnav/relay", type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  dds::DataWriter* w = pub->create_datawriter_with_profile(topic, "relay_writer");
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(eventually([&] { return a.matched().relay_writers >= 1; }, kMatchTimeout));
  idl::EntryBatch batch;
  for (int i = 0; i < kEntries; ++i) {
    const core::SwarmEntry e = entry(static_cast<core::AgentId>(2 + i), 4);
    idl::SwarmEntry d;
    d.agent_id(e.agent_id);
    d.seq(e.seq);
    d.r_o({e.r_o.x(), e.r_o.y(), e.r_o.z()});
    batch.entries().push_back(d);
  }
  EXPECT_TRUE(w->write(&batch));
  std::vector<core::SwarmEntry> got;
  eventually(
      [&] {
        a.take_entries(got);
        return got.size() >= static_cast<std::size_t>(kEntries);
      },
      kDataTimeout);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kEntries));
  EXPECT_EQ(got.back().agent_id, static_cast<core::AgentId>(1 + kEntries));
  EXPECT_EQ(got.back().r_o, entry(static_cast<core::AgentId>(1 + kEntries), 4).r_o);
  p->delete_contained_entities();
  factory->delete_participant(p);
}

// Discovery is O(N): through the discovery server an agent learns only of the participants it has
// matching endpoints with (the sim), not of its peers.
TEST_F(DdsBusTest, AgentsDiscoverTheSimNotEachOther) {
  constexpr int kAgents = 12;
  constexpr double kSettle = 1.0;  // s after the full match for late discovery data to arrive
  for (core::AgentId id = 1; id <= kAgents; ++id) add_agent(id);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(kAgents); }, kMatchTimeout));
  std::this_thread::sleep_for(std::chrono::duration<double>(kSettle));
  for (auto& b : buses_) {
    // The sim and the server itself; the other agents would make it kAgents + 1.
    EXPECT_LE(b->discovered_participants(), 2) << "agent " << b->role().id;
  }
  EXPECT_GE(sim.discovered_participants(), kAgents);
}

// Lockstep: tick k is held until the own state of k and the entries of k-1 are there.
TEST_F(DdsBusTest, LockstepHoldsTickUntilItsInputsArrived) {
  DdsBus& a = add_agent(1);
  DdsBus& b = add_agent(2);
  DdsBus& sim = add_sim();
  ASSERT_TRUE(eventually([&] { return all_matched(2); }, kMatchTimeout));
  core::Tick t1;
  t1.k = 1;
  t1.t = 0.1;
  t1.alive = {1, 2};
  sim.publish_tick(t1);
  std::vector<core::Tick> ticks;
  // Neither the state of tick 1 nor agent 2's entry of tick 0 is there: held.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());
  core::AgentState s;
  s.id = 1;
  s.tick = 1;
  sim.publish_state(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());  // still missing agent 2's entry of tick 0
  b.publish_entry(entry(2, 0));
  ASSERT_TRUE(eventually(
      [&] {
        a.take_ticks(ticks);
        return !ticks.empty();
      },
      kDataTimeout));
  EXPECT_EQ(ticks[0].k, 1u);
  EXPECT_EQ(a.hold_timeouts(), 0u);
  std::vector<core::SwarmEntry> entries;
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
  core::Tick t0;
  t0.k = 0;
  t0.alive = {1};
  sim.publish_tick(t0);  // no state of tick 0 ever comes
  std::vector<core::Tick> ticks;
  const auto start = Clock::now();
  ASSERT_TRUE(eventually(
      [&] {
        a.take_ticks(ticks);
        return !ticks.empty();
      },
      kDataTimeout));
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
  core::Tick t0;
  t0.k = 0;
  t0.alive = {1};
  core::AgentState s;
  s.id = 1;
  s.tick = 0;
  sim.publish_state(s);
  sim.publish_tick(t0);
  std::vector<core::Tick> ticks;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.take_ticks(ticks);
  EXPECT_TRUE(ticks.empty());  // state there, perception of tick 0 not yet
  core::Perception p;
  p.id = 1;
  p.tick = 0;
  sim.publish_perception(p);
  ASSERT_TRUE(eventually(
      [&] {
        a.take_ticks(ticks);
        return !ticks.empty();
      },
      kDataTimeout));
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

TEST(DdsBusConfig, BadParticipantIdNamed) {
  DdsConfig c;
  c.participant_id = max_participant_id(c.domain_id) + 1;
  try {
    DdsBus bus(BusRole::agent(1), c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("participant_id"), std::string::npos);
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
