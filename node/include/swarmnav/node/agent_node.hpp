#pragma once
// One outdoor agent over any Bus (MemoryBus in one process, DdsBus in its own process): the adapter
// between the transport and the algorithm. All mission logic is in OutdoorAgent; the node only
// moves data, so an in-process run and a lockstep DDS run of the same scenario give the same
// trajectories.
//
// Per tick k received from the sim (lockstep):
//   1. every raw entry taken from the bus goes into the receiver channel (hop delay, loss: channel.hpp);
//   2. the own state of tick k (from the sim) sets the channel's own position of tick k;
//   3. entries due at k come out of the channel (sorted by send tick, then sender id);
//   4. OutdoorAgent::step(own state, entries, t_k) (with proximity sensing, the tick waits for the
//      own perception of tick k too, and its sensed vehicles go in);
//   5. publish the entry (first), the events, then the command for tick k.
// A tick whose alive list does not contain the agent means it was killed: it never answers again.
// A tick is handled only once its own state has arrived (buses need not order topics).
//
// Real time (asynchronous sampling, thesis 2.3.6): the agent process calls step_realtime(k) from
// its own timer, every Ts of wall time, k = its own period counter (0 at its first own state).
// The node then uses the newest own state received (whatever sim tick it belongs to), the tick
// counter k as the period counter broadcast as entry.seq and the time t = k Ts, and the channel
// model with send tick = the sender's seq and delivery tick = k: every agent starts counting at
// its first state of sim tick 0, so tick counts of different agents map to the same wall time to
// within one period (each agent has its own phase). The newest Tick's alive list tells a kill.
// poll() and step_realtime() are not meant to be mixed on one node.
#include "swarmnav/agent/outdoor_agent.hpp"
#include "swarmnav/transport/bus.hpp"
#include "swarmnav/transport/channel.hpp"

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

namespace swarmnav::node {

struct AgentNodeConfig {
  agent::OutdoorAgentConfig agent{};             ///< the algorithm's configuration
  core::ChannelParams channel{};                 ///< injected channel model at this receiver
  std::uint64_t seed = 1;                        ///< run seed (channel randomness)
  std::vector<transport::Partition> partitions;  ///< messages this receiver's channel cuts (partition faults)
  std::vector<transport::Pause> pauses;          ///< this agent's own pauses (pause faults; agent = its id)
};

class AgentNode {
 public:
  /// Throws std::invalid_argument on a bad configuration (OutdoorAgent, ReceiverChannel).
  AgentNode(const AgentNodeConfig& config, transport::Bus& bus);

  /// Handles everything received since the last call. Returns the number of ticks stepped.
  int poll();

  /// Real time: one sampling period with own period counter k (increasing by 1 per call; see the
  /// file comment). Returns false (nothing published) if no own state arrived yet or the agent
  /// was killed.
  bool step_realtime(std::uint64_t k);
  /// Real time: an own state has arrived (takes what the bus has; the agent's timer starts then).
  bool has_own_state();
  /// Real time: the sim tick of the newest own state received (valid once has_own_state()). The
  /// agent's first period counter: an agent that starts late (its handshake ended after the sim's
  /// tick 0) still counts on the sim's clock, so its entries' seq and stamps are comparable.
  std::uint64_t own_state_tick() const { return own_newest_.tick; }

  core::AgentId id() const { return agent_.config().id; }
  bool alive() const { return alive_; }
  bool finished() const { return agent_.finished(); }
  const agent::OutdoorAgent& agent() const { return agent_; }
  /// The last output of step() (debug: target, events of the last tick).
  const agent::AgentOutput& last_output() const { return last_; }
  const transport::ChannelStats& channel_stats() const { return channel_.stats(); }

 private:
  transport::Bus& bus_;
  agent::OutdoorAgent agent_;
  transport::ReceiverChannel channel_;
  std::vector<transport::Pause> pauses_;
  bool paused(std::uint64_t k) const;
  bool alive_ = true;
  bool have_last_tick_ = false;
  std::uint64_t last_tick_ = 0;
  std::deque<core::Tick> pending_ticks_;
  std::map<std::uint64_t, core::AgentState> states_;  // by tick
  std::vector<core::Tick> ticks_buf_;
  std::vector<core::AgentState> states_buf_;
  std::vector<core::SwarmEntry> entries_buf_;
  // Proximity sensing (OutdoorParams::proximity_range > 0): the own perceptions, by tick (lockstep),
  // and the newest (real time).
  bool sensing_ = false;
  std::vector<core::Perception> perceptions_buf_;
  std::map<std::uint64_t, std::vector<core::SensedAgent>> sensed_;
  std::uint64_t newest_perception_ = 0;
  std::vector<core::SensedAgent> sensed_newest_;
  void take_perceptions();
  agent::AgentOutput last_;
  bool have_own_ = false;  // real time: newest own state received
  core::AgentState own_newest_{};
  void take_realtime_inputs();
};

}  // namespace swarmnav::node
