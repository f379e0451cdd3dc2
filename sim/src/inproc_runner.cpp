#include "swarmnav/sim/inproc_runner.hpp"

#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace swarmnav::sim {

RunResult run_inproc(const MissionConfig& m, const std::string& out_dir,
                     const std::function<void(const Progress&)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  std::vector<std::unique_ptr<transport::MemoryBus>> buses;
  std::vector<std::unique_ptr<node::AgentNode>> agents;
  // Every follower of a lockstep run solves (4.12) on the same snapshot: one solve per period
  // serves them all (agent::SlotCache; same slots as solving each).
  agent::SlotCache slots;
  for (AgentId id : m.ids) {
    buses.push_back(std::make_unique<transport::MemoryBus>(hub, transport::BusRole::agent(id)));
    node::AgentNodeConfig c = agent_node_config(m, id);
    c.agent.slot_cache = &slots;
    agents.push_back(std::make_unique<node::AgentNode>(c, *buses.back()));
  }
  SimNode sim(m, sim_bus, out_dir);
  const auto tick_limit = static_cast<std::uint64_t>(std::ceil(m.duration / m.outdoor.Ts));
  sim.start();
  while (!sim.done()) {
    // Phase 1: every agent on the states of tick k (a paused one skips its step: AgentNodeConfig::pauses).
    for (auto& a : agents) a->poll();
    if (!sim.poll())  // phase 2: the sim integrates
      throw std::logic_error("in-process run stalled at tick " + std::to_string(sim.tick()));
    if (progress) progress({sim.tick(), tick_limit, sim.t(), sim.metrics().phase(), sim.alive_count(), m.ids.size()});
  }
  RunResult r;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.summary = sim.finish(r.wall_time);
  return r;
}

}  // namespace swarmnav::sim
