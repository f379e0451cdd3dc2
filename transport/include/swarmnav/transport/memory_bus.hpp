#pragma once
// In-process Bus: every participant holds a MemoryBus bound to one shared MemoryHub. Not
// thread-safe by design: the in-process runner steps participants one after another (two-phase
// update), which keeps runs deterministic.
#include "swarmnav/transport/bus.hpp"

#include <map>
#include <memory>
#include <vector>

namespace swarmnav::transport {

class MemoryHub {
 public:
  struct Inbox {
    std::vector<core::SwarmEntry> entries;
    std::vector<core::Command> commands;
    std::vector<core::AgentState> states;
    std::vector<core::Perception> perceptions;
    std::vector<core::Tick> ticks;
    std::vector<core::RunEvent> events;
  };
  Inbox& attach(const BusRole& role);  ///< throws std::invalid_argument if the role is taken
  void detach(const BusRole& role);

  void broadcast_entry(const core::SwarmEntry& e);
  void send_state(const core::AgentState& s);
  void send_perception(const core::Perception& p);
  void broadcast_tick(const core::Tick& t);
  void to_sim(const core::Command& c);
  void to_sim(const core::RunEvent& e);

 private:
  std::map<core::AgentId, std::unique_ptr<Inbox>> agents_;  // ordered: delivery order is by id
  std::unique_ptr<Inbox> sim_;
};

class MemoryBus final : public Bus {
 public:
  MemoryBus(MemoryHub& hub, BusRole role);
  ~MemoryBus() override;
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  void publish_entry(const core::SwarmEntry& e) override { hub_.broadcast_entry(e); }
  void publish_command(const core::Command& c) override { hub_.to_sim(c); }
  void publish_state(const core::AgentState& s) override { hub_.send_state(s); }
  void publish_perception(const core::Perception& p) override { hub_.send_perception(p); }
  void publish_tick(const core::Tick& t) override { hub_.broadcast_tick(t); }
  void publish_event(const core::RunEvent& e) override { hub_.to_sim(e); }

  void take_entries(std::vector<core::SwarmEntry>& out) override { drain(inbox_.entries, out); }
  void take_commands(std::vector<core::Command>& out) override { drain(inbox_.commands, out); }
  void take_states(std::vector<core::AgentState>& out) override { drain(inbox_.states, out); }
  void take_perceptions(std::vector<core::Perception>& out) override { drain(inbox_.perceptions, out); }
  void take_ticks(std::vector<core::Tick>& out) override { drain(inbox_.ticks, out); }
  void take_events(std::vector<core::RunEvent>& out) override { drain(inbox_.events, out); }

 private:
  template <class T>
  static void drain(std::vector<T>& in, std::vector<T>& out) {
    out.insert(out.end(), std::make_move_iterator(in.begin()), std::make_move_iterator(in.end()));
    in.clear();
  }
  MemoryHub& hub_;
  BusRole role_;
  MemoryHub::Inbox& inbox_;
};

}  // namespace swarmnav::transport
