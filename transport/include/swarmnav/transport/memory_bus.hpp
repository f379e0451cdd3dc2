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
    std::vector<SwarmEntry> entries;
    std::vector<Command> commands;
    std::vector<AgentState> states;
    std::vector<Perception> perceptions;
    std::vector<Tick> ticks;
    std::vector<RunEvent> events;
  };
  Inbox& attach(const BusRole& role);  ///< throws std::invalid_argument if the role is taken
  void detach(const BusRole& role);

  void broadcast_entry(const SwarmEntry& e);
  void send_state(const AgentState& s);
  void send_perception(const Perception& p);
  void broadcast_tick(const Tick& t);
  void to_sim(const Command& c);
  void to_sim(const RunEvent& e);

 private:
  std::map<AgentId, std::unique_ptr<Inbox>> agents_;  // ordered: delivery order is by id
  std::unique_ptr<Inbox> sim_;
};

class MemoryBus final : public Bus {
 public:
  MemoryBus(MemoryHub& hub, BusRole role);
  ~MemoryBus() override;
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  void publish_entry(const SwarmEntry& e) override { hub_.broadcast_entry(e); }
  void publish_command(const Command& c) override { hub_.to_sim(c); }
  void publish_state(const AgentState& s) override { hub_.send_state(s); }
  void publish_perception(const Perception& p) override { hub_.send_perception(p); }
  void publish_tick(const Tick& t) override { hub_.broadcast_tick(t); }
  void publish_event(const RunEvent& e) override { hub_.to_sim(e); }

  void take_entries(std::vector<SwarmEntry>& out) override { drain(inbox_.entries, out); }
  void take_commands(std::vector<Command>& out) override { drain(inbox_.commands, out); }
  void take_states(std::vector<AgentState>& out) override { drain(inbox_.states, out); }
  void take_perceptions(std::vector<Perception>& out) override { drain(inbox_.perceptions, out); }
  void take_ticks(std::vector<Tick>& out) override { drain(inbox_.ticks, out); }
  void take_events(std::vector<RunEvent>& out) override { drain(inbox_.events, out); }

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
