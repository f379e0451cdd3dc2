#include "swarmnav/scenario/configs.hpp"

#include "swarmnav/agent/indoor_path.hpp"
#include "swarmnav/sim/random_init.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace swarmnav::scenario {

using core::AgentId;
using Vec2 = Eigen::Vector2d;

sim::MissionConfig mission_config(const Scenario& s) {
  if (s.mode != Mode::Outdoor) throw std::invalid_argument("mission_config: scenario '" + s.name + "' is not outdoor");
  sim::MissionConfig m;
  m.name = s.name;
  m.scenario_yaml = to_yaml(s);
  m.clock = to_string(s.clock);
  m.seed = s.seed;
  m.duration = s.duration;
  m.swarm_id = s.swarm_id;
  for (const auto& a : s.agents) {
    m.ids.push_back(a.id);
    m.homes_o.push_back(a.home_o);
  }
  m.leader = s.leader;
  m.waypoints_o = s.waypoints;
  m.outdoor = s.outdoor;
  m.channel = s.channel;
  for (const auto& f : s.faults) m.faults.push_back({f.t, f.agent, f.kind, f.duration, f.group});
  m.on_failure = s.on_failure == FailurePolicy::Land ? sim::DeadBehaviour::Land : sim::DeadBehaviour::Hover;
  m.vehicle.kind = s.vehicle;
  m.vehicle.quadrotor = s.quadrotor;
  m.noise = s.noise;
  return m;
}

sim::Map scenario_map(const Scenario& s) {
  return sim::build_map(s.map.builtin, s.map.width, s.map.length, s.map.segments, s.map.polygons);
}

std::vector<Vec2> indoor_leader_path(const Scenario& s, const sim::Map& map) {
  // As IndoorRunner: way-points in the world frame (north, east), d ignored (2D, 5.2.1), else the
  // map's path; then agent::indoor_leader_path (corners filleted, 5.3.4).
  std::vector<Vec2> path;
  for (const auto& w : s.waypoints) path.emplace_back(w.x(), w.y());
  if (path.empty()) path = map.path();
  if (path.empty())
    throw std::invalid_argument("indoor run: no leader path (scenario waypoints and map path are empty)");
  return agent::indoor_leader_path(path);
}

sim::IndoorSimConfig indoor_sim_config(const Scenario& s) {
  if (s.mode != Mode::Indoor) throw std::invalid_argument("indoor_sim_config: scenario '" + s.name + "' is not indoor");
  sim::IndoorSimConfig c;
  c.name = s.name;
  c.scenario_yaml = to_yaml(s);
  c.clock = "lockstep";
  c.map = scenario_map(s);
  c.params = s.indoor;
  c.ids = s.ids();
  const std::size_t n = c.ids.size();
  if (s.random_init.enabled) {
    if (s.random_init.area) {
      const auto& a = *s.random_init.area;
      c.r0 = sim::random_initial_positions(c.map, sim::Box{Vec2(a[0], a[1]), Vec2(a[2], a[3])}, n, s.indoor,
                                           s.random_init.seed);
    } else {
      c.r0 = sim::random_initial_positions(c.map, n, s.indoor, s.random_init.seed);
    }
  } else {
    for (const auto& a : s.agents) c.r0.emplace_back(a.home_o.x(), a.home_o.y());
  }
  c.leader = s.leader;
  c.path_o = indoor_leader_path(s, c.map);
  c.duration = s.duration;
  for (const auto& f : s.faults) c.faults.push_back({f.t, f.agent, f.kind});
  c.stop_on_failure = true;
  c.failover_metrics = s.indoor.failover == agent::Failover::Elect && !s.faults.empty();
  c.noise = s.perception_noise;
  c.noise_seed = s.seed;
  return c;
}

node::IndoorNodeConfig indoor_node_config(const Scenario& s, AgentId id) {
  if (s.mode != Mode::Indoor)
    throw std::invalid_argument("indoor_node_config: scenario '" + s.name + "' is not indoor");
  const auto ids = s.ids();
  if (std::find(ids.begin(), ids.end(), id) == ids.end())
    throw std::invalid_argument("indoor_node_config: agent " + std::to_string(id) + " is not in scenario '" + s.name +
                                "'");
  node::IndoorNodeConfig c;
  c.id = id;
  c.leader = s.leader;
  c.swarm_id = s.swarm_id;
  c.swarm_size = ids.size();
  c.params = s.indoor;
  // Every agent holds the path with failover elect (a successor flies the rest of it), else the leader.
  if (id == s.leader || s.indoor.failover == agent::Failover::Elect) c.path_o = indoor_leader_path(s, scenario_map(s));
  c.channel = s.channel;
  c.seed = s.seed;
  return c;
}

}  // namespace swarmnav::scenario
