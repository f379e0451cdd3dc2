#include "swarmnav/transport/memory_bus.hpp"

#include <stdexcept>
#include <string>

namespace swarmnav::transport {

MemoryHub::Inbox& MemoryHub::attach(const BusRole& role) {
  if (role.kind == BusRole::Kind::Sim) {
    if (sim_) throw std::invalid_argument("MemoryHub: a sim is already attached");
    sim_ = std::make_unique<Inbox>();
    return *sim_;
  }
  auto& slot = agents_[role.id];
  if (slot) throw std::invalid_argument("MemoryHub: agent id " + std::to_string(role.id) + " is already attached");
  slot = std::make_unique<Inbox>();
  return *slot;
}

void MemoryHub::detach(const BusRole& role) {
  if (role.kind == BusRole::Kind::Sim) {
    sim_.reset();
  } else {
    agents_.erase(role.id);
  }
}

void MemoryHub::broadcast_entry(const core::SwarmEntry& e) {
  for (auto& [id, inbox] : agents_) {
    if (id != e.agent_id) inbox->entries.push_back(e);
  }
}

void MemoryHub::send_state(const core::AgentState& s) {
  auto it = agents_.find(s.id);
  if (it != agents_.end()) it->second->states.push_back(s);
}

void MemoryHub::send_perception(const core::Perception& p) {
  auto it = agents_.find(p.id);
  if (it != agents_.end()) it->second->perceptions.push_back(p);
}

void MemoryHub::broadcast_tick(const core::Tick& t) {
  for (auto& [id, inbox] : agents_) inbox->ticks.push_back(t);
}

void MemoryHub::to_sim(const core::Command& c) {
  if (sim_) sim_->commands.push_back(c);
}

void MemoryHub::to_sim(const core::RunEvent& e) {
  if (sim_) sim_->events.push_back(e);
}

MemoryBus::MemoryBus(MemoryHub& hub, BusRole role) : hub_(hub), role_(role), inbox_(hub.attach(role)) {}

MemoryBus::~MemoryBus() { hub_.detach(role_); }

}  // namespace swarmnav::transport
