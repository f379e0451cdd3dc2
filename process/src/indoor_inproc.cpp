#include "swarmnav/process/indoor_inproc.hpp"

#include "swarmnav/node/indoor_node.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

namespace swarmnav::process {

sim::IndoorResult run_indoor_nodes_inproc(const scenario::Scenario& s, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::IndoorSimNode sim(scenario::indoor_sim_config(s), sim_bus, out_dir);
  std::vector<std::unique_ptr<transport::MemoryBus>> buses;
  std::vector<std::unique_ptr<node::IndoorNode>> nodes;
  for (core::AgentId id : s.ids()) {
    buses.push_back(std::make_unique<transport::MemoryBus>(hub, transport::BusRole::agent(id)));
    nodes.push_back(std::make_unique<node::IndoorNode>(scenario::indoor_node_config(s, id), *buses.back()));
  }
  sim.start();
  while (!sim.done()) {
    for (auto& n : nodes) n->poll();  // phase 2: every agent from the tick-k messages
    if (!sim.poll())
      throw std::runtime_error("run_indoor_nodes_inproc: tick " + std::to_string(sim.tick()) + " incomplete");
  }
  return sim.finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace swarmnav::process
