#pragma once
// From a scenario to the scenario-independent configurations the runners, the sim nodes and the agent
// nodes are built from. One function per configuration, used by the in-process runners and by the
// processes alike, so that every way of running a scenario starts from the same values.
#include "swarmnav/node/indoor_node.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/sim_node.hpp"

#include <vector>

#include <Eigen/Core>

namespace swarmnav::scenario {

/// The outdoor mission (throws std::invalid_argument if the scenario is not outdoor).
sim::MissionConfig mission_config(const Scenario& s);

/// The scenario's map (built-in or from segments / polygons).
sim::Map scenario_map(const Scenario& s);

/// The indoor world: map, initial positions (random_init with its seed, else the agents' homes),
/// leader path, faults (throws std::invalid_argument if not indoor, and whatever the map / random
/// initial state throw).
sim::IndoorSimConfig indoor_sim_config(const Scenario& s);

/// The node of agent `id` (throws std::invalid_argument if id is not an agent of s).
node::IndoorNodeConfig indoor_node_config(const Scenario& s, core::AgentId id);

/// The leader's path: scenario way-points (n, e; d ignored, 5.2.1) or the map's path, corners
/// filleted (agent::indoor_leader_path, 5.3.4). Throws std::invalid_argument when both are empty.
std::vector<Eigen::Vector2d> indoor_leader_path(const Scenario& s, const sim::Map& map);

}  // namespace swarmnav::scenario
