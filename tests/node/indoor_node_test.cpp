// IndoorNode (agent/indoor_node.hpp): the report's text form is bit-exact, the neighbours' ranks of
// (5.26) come from the previous tick's entries of sensed agents only (one hop, one tick), tick 0
// uses the initial ranks, a tick missing from the alive list ends the node.
#include "swarmnav/node/indoor_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cstring>
#include <random>

namespace {

using swarmnav::agent::Vec2;
using swarmnav::node::IndoorNode;
using swarmnav::node::IndoorNodeConfig;
using swarmnav::node::IndoorReport;
using namespace swarmnav::transport;
namespace core = swarmnav::core;

constexpr int kRoundTrips = 2000;
constexpr std::size_t kSwarm = 5;  // N
constexpr core::AgentId kSelf = 2;
constexpr core::AgentId kLeader = 5;
constexpr core::AgentId kNeighbour = 3;  // sensed, within d_n
constexpr double kTs = 0.01;             // s, Table 5.1
constexpr double kPathLength = 10.0;     // m, a straight leader path

TEST(IndoorReport, TextRoundTripIsBitExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-10.0, 10.0);
  for (int n = 0; n < kRoundTrips; ++n) {
    IndoorReport r;
    r.id = static_cast<core::AgentId>(rng() % 1000);
    r.tick = rng();
    r.rank = static_cast<std::int32_t>(rng() % 200);
    r.has_target = (rng() & 1) != 0;
    if (r.has_target) r.target_rel = core::Vec2(d(rng) * 1e-3, d(rng));
    r.waypoint = rng() % 50;
    for (std::uint64_t k = rng() % 12; k > 0; --k) r.sigma.push_back(static_cast<core::AgentId>(rng() % 300));
    r.led = (rng() & 1) != 0;
    r.leads = (rng() & 1) != 0;
    r.took_lead = (rng() & 1) != 0;
    r.stepped_back = (rng() & 1) != 0;
    IndoorReport q;
    ASSERT_TRUE(swarmnav::node::decode_indoor_report(swarmnav::node::encode_indoor_report(r), q));
    EXPECT_EQ(q.id, r.id);
    EXPECT_EQ(q.tick, r.tick);
    EXPECT_EQ(q.rank, r.rank);
    EXPECT_EQ(q.has_target, r.has_target);
    EXPECT_EQ(std::memcmp(q.target_rel.data(), r.target_rel.data(), sizeof(double) * 2), 0);
    EXPECT_EQ(q.waypoint, r.waypoint);
    EXPECT_EQ(q.sigma, r.sigma);
    EXPECT_EQ(q.led, r.led);
    EXPECT_EQ(q.leads, r.leads);
    EXPECT_EQ(q.took_lead, r.took_lead);
    EXPECT_EQ(q.stepped_back, r.stepped_back);
  }
}

TEST(IndoorReport, MalformedTextIsRejected) {
  IndoorReport q;
  for (const char* bad : {"", "id=1", "id=1 k=2 rank=3 wp=0 tgt=0x1p0 sigma=", "id=x k=2 rank=3 wp=0 tgt=none sigma=",
                          "id=1 k=2 rank=3 wp=0 lead=0000 tgt=none sigma=1,,2",
                          "id=1 k=2 rank=3 wp=0 lead=0200 tgt=none sigma=1", "id=1 k=2 rank=3 wp=0 lead=01 tgt=none sigma="})
    EXPECT_FALSE(swarmnav::node::decode_indoor_report(bad, q)) << bad;
}

// A bench around one node: the test plays the sim and the neighbour.
struct NodeBench {
  MemoryHub hub;
  MemoryBus sim{hub, BusRole::sim()};
  MemoryBus other{hub, BusRole::agent(kNeighbour)};
  MemoryBus self_bus{hub, BusRole::agent(kSelf)};
  IndoorNode node;

  static IndoorNodeConfig config() {
    IndoorNodeConfig c;
    c.id = kSelf;
    c.leader = kLeader;
    c.swarm_size = kSwarm;
    c.params.Ts = kTs;
    c.path_o = {core::Vec2(0.0, 0.0), core::Vec2(kPathLength, 0.0)};  // failover elect: every agent holds the path
    return c;
  }
  NodeBench() : node(config(), self_bus) {}

  // Tick k where the node senses kNeighbour (or nobody); returns the rank the node reported.
  std::int32_t tick(std::uint64_t k, bool senses, std::vector<core::AgentId> alive = {kSelf, kNeighbour}) {
    core::AgentState s;
    s.id = kSelf;
    s.tick = k;
    sim.publish_state(s);
    core::Perception p;
    p.id = kSelf;
    p.tick = k;
    if (senses) p.agents.push_back({kNeighbour, core::Vec2(0.6, 0.0)});
    sim.publish_perception(p);
    sim.publish_tick({k, static_cast<double>(k) * kTs, alive});
    node.poll();
    std::vector<core::RunEvent> ev;
    sim.take_events(ev);
    IndoorReport r;
    for (const auto& e : ev)
      if (e.kind == swarmnav::node::kIndoorReportKind && swarmnav::node::decode_indoor_report(e.detail, r) &&
          r.tick == k)
        return r.rank;
    return -100;  // no report
  }
  void neighbour_broadcasts(std::uint64_t s, std::int32_t rank) {
    core::SwarmEntry e;
    e.agent_id = kNeighbour;
    e.seq = s;
    e.rank = rank;
    other.publish_entry(e);
  }
};

TEST(IndoorNode, TickZeroUsesInitialRanks) {
  NodeBench b;
  // The neighbour's initial rank N - 1 (5.26): the node's estimate is min + 1 capped at N.
  EXPECT_EQ(b.tick(0, true), static_cast<std::int32_t>(kSwarm));
}

TEST(IndoorNode, RankComesFromTheSensedNeighboursPreviousEntry) {
  constexpr std::int32_t kNeighbourRank = 1;
  NodeBench b;
  b.tick(0, true);
  b.neighbour_broadcasts(0, kNeighbourRank);
  EXPECT_EQ(b.tick(1, true), kNeighbourRank + 1);  // (5.26) one hop further from the leader
}

TEST(IndoorNode, EntryOfANeighbourNotSensedNowIsNotUsed) {
  constexpr std::int32_t kNeighbourRank = 1;
  NodeBench b;
  b.tick(0, true);
  b.neighbour_broadcasts(0, kNeighbourRank);
  EXPECT_EQ(b.tick(1, false), static_cast<std::int32_t>(kSwarm));  // nobody sensed: not connected
}

TEST(IndoorNode, OlderEntryIsNotTheNeighboursRank) {
  constexpr std::int32_t kNeighbourRank = 1;
  NodeBench b;
  b.tick(0, true);
  b.neighbour_broadcasts(0, kNeighbourRank);
  b.tick(1, false);
  // No entry of tick 1: the rank of tick 0 is two ticks old and must not be used at tick 2.
  EXPECT_EQ(b.tick(2, true), static_cast<std::int32_t>(kSwarm));
}

TEST(IndoorNode, ElectFollowerWithoutThePathIsAConfigurationError) {
  MemoryHub hub;
  MemoryBus bus{hub, BusRole::agent(kSelf)};
  IndoorNodeConfig c = NodeBench::config();
  c.path_o.clear();
  try {
    IndoorNode node(c, bus);
    FAIL() << "a follower that may have to lead (failover elect) was built without the path";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no leader path"), std::string::npos) << e.what();
  }
}

TEST(IndoorNode, ElectNodeRelaysTheLeadersClaimOneHopFurther) {
  constexpr std::int32_t kHeardHops = 1;  // the neighbour relays the leader's claim (key 0)
  constexpr std::int32_t kWaypoint = 1;
  NodeBench b;
  b.tick(0, true);
  core::SwarmEntry e;
  e.agent_id = kNeighbour;
  e.seq = 0;
  e.rank = 1;
  e.claim_key = 0;
  e.claim_id = kLeader;
  e.claim_hops = kHeardHops;
  e.waypoint = kWaypoint;
  b.other.publish_entry(e);
  b.tick(1, true);
  std::vector<core::SwarmEntry> got;
  b.other.take_entries(got);
  const auto mine = std::find_if(got.begin(), got.end(),
                                 [](const core::SwarmEntry& x) { return x.agent_id == kSelf && x.seq == 1; });
  ASSERT_NE(mine, got.end()) << "no entry of tick 1 from the node";
  EXPECT_EQ(mine->claim_key, 0);
  EXPECT_EQ(mine->claim_id, kLeader);
  EXPECT_EQ(mine->claim_hops, kHeardHops + 1);
  EXPECT_EQ(mine->waypoint, kWaypoint);
}

TEST(IndoorNode, MissingFromAliveListEndsTheNode) {
  NodeBench b;
  b.tick(0, true);
  EXPECT_EQ(b.tick(1, true, {kNeighbour}), -100);
  EXPECT_FALSE(b.node.alive());
}

}  // namespace
