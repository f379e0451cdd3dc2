#pragma once
// The Bus: how agents and the simulator exchange messages, whatever carries them (MemoryBus in one
// process, DdsBus over Fast DDS). One Bus object per participant; its role decides what it
// receives. Receiving is by polling (take_*), so the caller owns threading and ordering.
//
// Delivery semantics every implementation keeps:
// - entries: every agent's entry reaches every other agent (never itself); the channel model
//   (channel.hpp) is applied by the receiver on top of the bus, identically for every bus;
// - states/perceptions: only the addressed agent receives them;
// - commands and events: only the sim (and the launcher) receive them;
// - ticks: every agent receives them.
#include "swarmnav/core/messages.hpp"

#include <vector>

namespace swarmnav::transport {

struct BusRole {
  enum class Kind { Agent, Sim } kind = Kind::Agent;
  core::AgentId id = 0;  ///< the agent's id (Agent role only)
  static BusRole agent(core::AgentId i) { return {Kind::Agent, i}; }
  static BusRole sim() { return {Kind::Sim, 0}; }
};

class Bus {
 public:
  virtual ~Bus() = default;

  // Agent side.
  virtual void publish_entry(const core::SwarmEntry& e) = 0;
  virtual void publish_command(const core::Command& c) = 0;
  // Sim side.
  virtual void publish_state(const core::AgentState& s) = 0;
  virtual void publish_perception(const core::Perception& p) = 0;
  virtual void publish_tick(const core::Tick& t) = 0;
  virtual void publish_event(const core::RunEvent& e) = 0;

  // Receiving: append everything received since the last call, in arrival order.
  virtual void take_entries(std::vector<core::SwarmEntry>& out) = 0;
  virtual void take_commands(std::vector<core::Command>& out) = 0;
  virtual void take_states(std::vector<core::AgentState>& out) = 0;
  virtual void take_perceptions(std::vector<core::Perception>& out) = 0;
  virtual void take_ticks(std::vector<core::Tick>& out) = 0;
  virtual void take_events(std::vector<core::RunEvent>& out) = 0;
};

}  // namespace swarmnav::transport
