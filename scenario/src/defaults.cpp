// Built-in scenarios: the thesis outdoor test (4.5.2, Tables 4.2-4.3) and the indoor tests (5.4).
#include "fields.hpp"

namespace swarmnav::scenario {

namespace {
constexpr const char* kBuiltin = "<built-in default>";

void require_agents(int n) {
  if (n < 1) throw ScenarioError(kBuiltin, 0, "agents.count", "must be >= 1", std::to_string(n));
}

Scenario indoor_base(int n_agents, std::uint64_t seed) {
  require_agents(n_agents);
  Scenario s;
  s.source = kBuiltin;
  s.mode = Mode::Indoor;
  s.clock = ClockMode::Lockstep;
  s.seed = seed;
  // Indoors communication follows sensing: one hop between agents that sense each other (5.2.1),
  // with "sufficiently low" delays (5.2 assumptions) => no added delay, range d_s.
  s.channel.tau_com = 0.0;
  s.channel.d_com = s.indoor.d_s;
  // Random eligible initial states (5.4); the world draws them in the map's start area.
  s.random_init.enabled = true;
  s.random_init.count = n_agents;
  s.random_init.seed = seed;
  for (int k = 0; k < n_agents; ++k) s.agents.push_back({static_cast<core::AgentId>(k + 1), Eigen::Vector3d::Zero()});
  s.leader = static_cast<core::AgentId>(n_agents);  // the leader is agent N (5.2)
  return s;
}
}  // namespace

Scenario default_outdoor_scenario(int n_agents) {
  require_agents(n_agents);
  Scenario s;
  s.name = "default_outdoor";
  s.source = kBuiltin;
  s.mode = Mode::Outdoor;
  s.clock = ClockMode::Lockstep;
  s.seed = 1;
  // The thesis run took about 120 s (4.5.3: last follower home at t = 110 s); 300 s leaves margin.
  s.duration = 300.0;
  // 4.5.2: homes along East, d_i apart, leader first in line at the origin of its local frame;
  // every home at the mission altitude 4 m (NED down = -4).
  constexpr double kAltitude = 4.0;
  for (int k = 0; k < n_agents; ++k)
    s.agents.push_back({static_cast<core::AgentId>(k + 1), Eigen::Vector3d(0.0, s.outdoor.d_i * k, -kAltitude)});
  s.leader = 1;
  // Table 4.2, local coordinates (m) of the 5 waypoints, altitude 4.0 m.
  s.waypoints = {{0.0, 0.0, -kAltitude},
                 {11.0, 0.0, -kAltitude},
                 {11.0, -15.5, -kAltitude},
                 {0.0, -15.5, -kAltitude},
                 {0.0, 0.0, -kAltitude}};
  // Channel: tau_com = 0.2 s (4.5.3) and d_com = 100 m (ChannelParams default): the whole 8-agent
  // swarm (at most ~15 m across in formation, 10.5 m along East at home) is one hop.
  validate(s);
  return s;
}

Scenario default_indoor_corridor(const std::string& shape, double width, int n_agents, std::uint64_t seed) {
  if (shape != "straight" && shape != "L")
    throw ScenarioError(kBuiltin, 0, "map.builtin", "unknown corridor shape; expected straight or L", shape);
  Scenario s = indoor_base(n_agents, seed);
  s.map.builtin = shape == "straight" ? "corridor_straight" : "corridor_L";
  s.map.width = width;
  s.map.length = 10.0;  // 5.4: l = 10 m
  s.name = s.map.builtin + "_w" + detail::format_double(width) + "_n" + std::to_string(n_agents);
  // Leader speed at most alpha_lsat*u_sat/Ts = 1.4 m/s; 120 s covers the 10 m corridor and both rooms
  // many times over, so a swarm still inside by then is stuck.
  s.duration = 120.0;
  s.random_init.trials = 30;  // 5.4: 30 random initial states per width
  validate(s);
  return s;
}

Scenario default_indoor_building(int n_agents, std::uint64_t seed) {
  Scenario s = indoor_base(n_agents, seed);
  s.map.builtin = "building";
  s.name = "building_n" + std::to_string(n_agents);
  s.random_init.trials = 10;  // 5.4: 10 random initial states
  s.duration = 600.0;
  validate(s);
  return s;
}

}  // namespace swarmnav::scenario
