#pragma once
// One indoor agent over any Bus (MemoryBus in one process, DdsBus in its own
// process): the adapter between the transport and the indoor algorithm (agent::IndoorAgent: the
// thesis' IndoorLeader / IndoorFollower of 5.3, plus the leader failover with indoor.failover
// elect). It only moves data, so a lockstep run over DDS gives the same trajectories as the
// in-process IndoorRunner with the same seed.
//
// Per tick k received from the sim (lockstep; a tick is handled once its perception and own state
// of tick k have arrived, buses need not order topics):
//   1. every raw swarm-map entry taken from the bus goes into the indoor SensedChannel;
//   2. k >= 1: the channel is told the agents sensed in the perception of tick k and delivers the
//      entries of tick k-1 (one hop, sensed agents only, one tick delay, 5.2.1); their ranks are the
//      neighbours' ranks of (5.26). The set sensed at the tick the message is used decides delivery,
//      which is exactly what IndoorRunner does (rank_now[j] for every j sensed at k);
//      with failover elect their claims to the lead travel with the ranks (SwarmEntry claim_*);
//      k = 0: nothing was broadcast yet; every sensed agent is given its initial rank (5.26: N - 1,
//      the leader 0) and claim (IndoorAgent::initial_claim), common knowledge of the protocol, as
//      IndoorRunner does;
//   3. the algorithm steps from the perception, those ranks and claims, and its own position (read
//      only while it leads or takes the lead);
//   4. publishes its entry (rank of 5.26 and claim for tick k+1 of the others), a report event for
//      the recorder (kIndoorReportKind: rank, virtual leader, G_sigma neighbours, way-point index,
//      whether it led, leads, took the lead or stepped back), then the command (u of 5.1, m per
//      step, in u_o.x/y).
// A tick whose alive list does not contain the agent means it was killed: it never answers again.
// Followers never use their own state (indoor agents do not know their position, 5.2.4); the bus
// does not use it either (the sim relays entries by sensing), the leader uses it in
// Algorithm 1.
#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/transport/bus.hpp"
#include "swarmnav/transport/channel.hpp"

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace swarmnav::node {

struct IndoorNodeConfig {
  core::AgentId id = 0;            ///< this agent
  core::AgentId leader = 0;        ///< the leader's id (its initial rank is 0, 5.23)
  std::uint32_t swarm_id = 1;      ///< carried in every entry (4.3.1)
  std::size_t swarm_size = 2;      ///< N, >= 2 (initial rank N - 1 and the rank cap, 5.26)
  agent::IndoorParams params{};    ///< Table 5.1
  std::vector<core::Vec2> path_o;  ///< the path P in the world frame (Algorithm 1): the leader's; every agent's with failover elect
  core::ChannelParams channel{};   ///< loss model of the SensedChannel (tau_com, d_com unused)
  std::uint64_t seed = 1;          ///< run seed (channel randomness)
};

/// What an agent tells the recorder each tick besides its command (the columns of ticks.csv and
/// edges.csv that only the agent knows). Travels as RunEvent{kind = kIndoorReportKind}.
struct IndoorReport {
  core::AgentId id = 0;
  std::uint64_t tick = 0;
  std::int32_t rank = 0;                       ///< new estimate of step k (5.26), what it broadcasts
  bool has_target = false;                     ///< virtual leader (5.24) or way-point exists
  core::Vec2 target_rel = core::Vec2::Zero();  ///< m, world frame, relative to the agent
  std::uint64_t waypoint = 0;                  ///< leader: target way-point index after Algorithm 1
  std::vector<core::AgentId> sigma;            ///< G_sigma neighbours of step k, ascending
  bool led = false;                            ///< led during step k (ticks.csv state of row k)
  bool leads = false;                          ///< leads after step k
  bool took_lead = false;                      ///< step k made it a leader (failover elect)
  bool stepped_back = false;                   ///< step k made it a follower again (two leaders)
};
inline constexpr const char* kIndoorReportKind = "indoor_step";
/// Text form of a report (doubles as C99 hex floats, so decoding gives the same bits).
std::string encode_indoor_report(const IndoorReport& r);
/// Parses encode_indoor_report's text; false (r unspecified) on malformed text.
bool decode_indoor_report(const std::string& text, IndoorReport& r);

class IndoorNode {
 public:
  /// Throws std::invalid_argument on a bad configuration (parameters, empty leader path, N < 2).
  IndoorNode(const IndoorNodeConfig& config, transport::Bus& bus);

  /// Handles everything received since the last call. Returns the number of ticks stepped.
  int poll();

  core::AgentId id() const { return cfg_.id; }
  /// Whether it leads now (the initial leader until a failover changes it).
  bool is_leader() const { return agent_->leading(); }
  bool alive() const { return alive_; }
  std::int32_t rank() const { return rank_; }
  std::uint64_t ticks_stepped() const { return stepped_total_; }
  /// Raw entries taken from the bus (before the channel): the fan-out the transport delivered.
  std::uint64_t entries_received() const { return entries_received_; }
  /// Distinct senders whose entries reached this agent over the bus.
  std::size_t senders_seen() const { return senders_.size(); }
  const transport::ChannelStats& channel_stats() const { return channel_.stats(); }

 private:
  IndoorNodeConfig cfg_;
  transport::Bus& bus_;
  std::unique_ptr<agent::IndoorAgent> agent_;
  transport::SensedChannel channel_;
  std::int32_t rank_;
  bool alive_ = true;
  bool have_last_tick_ = false;
  std::uint64_t last_tick_ = 0;
  std::uint64_t stepped_total_ = 0;
  std::uint64_t entries_received_ = 0;
  std::map<core::AgentId, bool> senders_;
  std::deque<core::Tick> pending_ticks_;
  std::map<std::uint64_t, core::AgentState> states_;       // by tick
  std::map<std::uint64_t, core::Perception> perceptions_;  // by tick
  std::vector<core::Tick> ticks_buf_;
  std::vector<core::AgentState> states_buf_;
  std::vector<core::Perception> perc_buf_;
  std::vector<core::SwarmEntry> entries_buf_;
  std::vector<std::int32_t> ranks_;
  std::vector<agent::IndoorClaim> claims_;  // aligned with the perception: the sensed agents' claims of k - 1
  std::vector<std::uint8_t> peer_kept_;  // aligned with the perception: "that agent's own rules kept me" (k - 1)
  std::vector<core::AgentId> sensed_;
};

}  // namespace swarmnav::node
