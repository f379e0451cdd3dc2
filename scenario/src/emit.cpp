// Scenario -> YAML (the scenario as run), equality, and the key reference.
#include "fields.hpp"

#include <cstdio>
#include <sstream>

namespace swarmnav::scenario {
namespace detail {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\x%02x", static_cast<unsigned char>(ch));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string v3(const Eigen::Vector3d& v) { return format_vec(v.data(), 3); }

template <class T>
void emit_table(std::ostringstream& y, const char* indent, const T& obj, const std::vector<DoubleField<T>>& fields) {
  for (const auto& f : fields)
    y << indent << f.key << ": " << format_double(obj.*(f.member)) << "  # " << f.unit << ", " << f.doc << " ("
      << f.source << ")\n";
}

template <class T>
bool equal_table(const T& a, const T& b, const std::vector<DoubleField<T>>& fields) {
  for (const auto& f : fields)
    if (!(a.*(f.member) == b.*(f.member))) return false;
  return true;
}

}  // namespace
}  // namespace detail

std::string to_yaml(const Scenario& s) {
  using namespace detail;
  std::ostringstream y;
  y << "# swarmnav scenario, every key with its value (defaults filled in). Reference: docs/SCENARIO.md\n";
  y << "name: " << quoted(s.name) << "\n";
  y << "mode: " << to_string(s.mode) << "\n";
  y << "clock: " << to_string(s.clock) << "\n";
  y << "seed: " << s.seed << "\n";
  y << "duration: " << format_double(s.duration) << "  # s, sim-time limit\n";
  y << "swarm_id: " << s.swarm_id << "\n";
  y << "lockstep_timeout: " << format_double(s.lockstep_timeout) << "  # s wall clock\n";
  y << "on_failure: " << to_string(s.on_failure) << "\n";
  if (s.random_init.enabled) {
    y << "agents:  # homes drawn by the world (random_init)\n";
    y << "  count: " << s.agents.size() << "\n";
    y << "  first_id: " << (s.agents.empty() ? 1u : s.agents.front().id) << "\n";
  } else {
    y << "agents:\n  list:  # home: [n, e, d] m, world NED\n";
    for (const auto& a : s.agents) y << "    - {id: " << a.id << ", home: " << v3(a.home_o) << "}\n";
  }
  y << "leader: " << s.leader << "\n";
  if (s.waypoints.empty()) {
    y << "waypoints: []  # indoor: the built-in map's path\n";
  } else {
    y << "waypoints:  # [n, e, d] m, leader's initial local NED frame\n";
    for (const auto& w : s.waypoints) y << "  - " << v3(w) << "\n";
  }
  y << "outdoor:\n";
  emit_table(y, "  ", s.outdoor, outdoor_fields());
  // Written only when not the default (elect), so that the files of runs that existed before the key
  // stay as they were; absent means elect, so the file still gives the same run.
  if (s.outdoor.failover != agent::Failover::Elect)
    y << "  failover: " << agent::to_string(s.outdoor.failover)
      << "  # elect | none: the thesis, followers go home when the leader is lost (6.2) (swarmnav)\n";
  // Likewise only when not the default (obstacle).
  if (s.outdoor.lost_vehicles != agent::LostVehicles::Obstacle)
    y << "  lost_vehicles: " << agent::to_string(s.outdoor.lost_vehicles)
      << "  # obstacle | forget: the thesis, an expired entry leaves nothing of the vehicle (4.3.1) (swarmnav)\n";
  // Likewise only when on (the thesis senses nothing outdoors: 0).
  if (s.outdoor.proximity_range != 0.0)
    y << "  proximity_range: " << format_double(s.outdoor.proximity_range)
      << "  # m, vehicles sensed within this distance, not through the radio (swarmnav)\n";
  y << "  control:\n";
  emit_table(y, "    ", s.outdoor.control, control_fields());
  y << "indoor:\n";
  emit_table(y, "  ", s.indoor, indoor_fields());
  y << "  sigma_agreement: " << agent::to_string(s.indoor.sigma_agreement)
    << "  # either | own: an edge leaves G_sigma when both ends' rules drop it | each end's own rules (swarmnav)\n";
  y << "  leaf_compactness: " << agent::to_string(s.indoor.leaf_compactness)
    << "  # attract | thesis: a G_sigma leaf keeps only the attractive part of (5.40) | (5.40) as printed (swarmnav)\n";
  // Only when not the default (elect), as outdoor.failover: the files of earlier runs stay as they were.
  if (s.indoor.failover != agent::Failover::Elect)
    y << "  failover: " << agent::to_string(s.indoor.failover)
      << "  # elect | none: the thesis, a fixed leader N (6.2) (swarmnav)\n";
  y << "channel:\n";
  emit_table(y, "  ", s.channel, channel_fields());
  // The vehicle and the estimate noise are written only when they differ from the defaults, so that
  // the scenario as run of a default file keeps the bytes it had before these keys existed.
  if (s.vehicle != sim::Vehicle::Point || !equal_table(s.quadrotor, sim::QuadrotorParams{}, quadrotor_fields()) ||
      s.quadrotor.references != sim::QuadrotorParams{}.references) {
    y << "vehicle: " << to_string(s.vehicle) << "  # point | quadrotor\n";
    y << "quadrotor:\n";
    emit_table(y, "  ", s.quadrotor, quadrotor_fields());
    y << "  references: " << to_string(s.quadrotor.references) << "  # exact: (3.19) inverted | small_angle: (3.20)\n";
  }
  if (s.noise.active()) {
    y << "noise:  # own-state estimate, per axis [n, e, d]: (1 + scale) x + bias + sigma N(0, 1)\n";
    const auto axes = [&y](const char* name, const sim::AxisNoise& a, const char* unit) {
      y << "  " << name << ":\n";
      y << "    sigma: " << v3(a.sigma) << "  # " << unit << "\n";
      y << "    bias: " << v3(a.bias) << "  # " << unit << "\n";
      y << "    scale: " << v3(a.scale) << "  # -\n";
    };
    axes("position", s.noise.position, "m");
    axes("velocity", s.noise.velocity, "m/s");
  }
  if (s.perception_noise.active()) {
    const auto& pn = s.perception_noise;
    y << "noise:  # indoor perception, per axis [n, e]: (1 + scale) x + bias + sigma N(0, 1)\n";
    const auto axes = [&y](const char* name, const sim::AxisNoise& a) {
      const auto v2 = [](const Eigen::Vector3d& v) { return format_vec(v.data(), 2); };
      y << "  " << name << ":\n";
      y << "    sigma: " << v2(a.sigma) << "  # m\n";
      y << "    bias: " << v2(a.bias) << "  # m\n";
      y << "    scale: " << v2(a.scale) << "  # -\n";
    };
    axes("relative", pn.relative);
    axes("obstacle", pn.obstacle);
    y << "  miss: " << format_double(pn.miss) << "  # probability that a sensed agent is left out of a perception\n";
  }
  // Only when not the default: the scenario.yaml of a run without the key stays as it was.
  if (s.transport.topology != Topology::P2p) {
    y << "transport:\n";
    y << "  topology: " << to_string(s.transport.topology)
      << "  # p2p | relay: agents exchange entries directly | through the sim (docs/TRANSPORT.md)\n";
  }
  if (!s.security.pki.empty()) {  // only when set: a run without it keeps its scenario.yaml
    y << "security:\n";
    y << "  pki: " << quoted(s.security.pki) << "  # DDS-Security key material (docs/SECURITY.md)\n";
    if (!s.security.peers.empty()) {
      y << "  peers: [";
      for (std::size_t i = 0; i < s.security.peers.size(); ++i) y << (i ? ", " : "") << quoted(s.security.peers[i]);
      y << "]  # hosts announced to (SIMPLE unicast discovery)\n";
    }
  }
  y << "map:\n";
  y << "  builtin: " << quoted(s.map.builtin) << "\n";
  y << "  width: " << format_double(s.map.width) << "  # m\n";
  y << "  length: " << format_double(s.map.length) << "  # m\n";
  if (s.map.segments.empty()) {
    y << "  segments: []\n";
  } else {
    y << "  segments:  # [n1, e1, n2, e2] m\n";
    for (const auto& g : s.map.segments) y << "    - " << format_vec(g.data(), 4) << "\n";
  }
  if (s.map.polygons.empty()) {
    y << "  polygons: []\n";
  } else {
    y << "  polygons:  # lists of [n, e] m\n";
    for (const auto& poly : s.map.polygons) {
      y << "    - [";
      for (std::size_t i = 0; i < poly.size(); ++i) y << (i ? ", " : "") << format_vec(poly[i].data(), 2);
      y << "]\n";
    }
  }
  y << "random_init:\n";
  y << "  enabled: " << (s.random_init.enabled ? "true" : "false") << "\n";
  y << "  count: " << s.random_init.count << "\n";
  y << "  seed: " << s.random_init.seed << "\n";
  if (s.random_init.area)
    y << "  area: " << format_vec(s.random_init.area->data(), 4) << "  # [n_min, e_min, n_max, e_max] m\n";
  else y << "  area: ~  # the built-in map's start area\n";
  y << "  trials: " << s.random_init.trials << "\n";
  if (s.faults.empty()) {
    y << "faults: []\n";
  } else {
    y << "faults:\n";
    for (const auto& f : s.faults) {
      if (f.kind == "partition") {
        y << "  - {t: " << format_double(f.t) << ", kind: " << quoted(f.kind)
          << ", duration: " << format_double(f.duration) << ", agents: [";
        for (std::size_t q = 0; q < f.group.size(); ++q) y << (q ? ", " : "") << f.group[q];
        y << "]}\n";
        continue;
      }
      y << "  - {t: " << format_double(f.t) << ", agent: " << f.agent << ", kind: " << quoted(f.kind)
        << (f.kind == "pause" ? ", duration: " + format_double(f.duration) : std::string()) << "}\n";
    }
  }
  return y.str();
}

bool operator==(const Scenario& a, const Scenario& b) {
  using namespace detail;
  if (a.name != b.name || a.mode != b.mode || a.clock != b.clock || a.seed != b.seed || a.duration != b.duration ||
      a.swarm_id != b.swarm_id || a.leader != b.leader || a.on_failure != b.on_failure ||
      a.lockstep_timeout != b.lockstep_timeout)
    return false;
  if (a.agents.size() != b.agents.size()) return false;
  for (std::size_t k = 0; k < a.agents.size(); ++k)
    if (a.agents[k].id != b.agents[k].id || a.agents[k].home_o != b.agents[k].home_o) return false;
  if (a.waypoints != b.waypoints) return false;
  if (!equal_table(a.outdoor, b.outdoor, outdoor_fields()) ||
      !equal_table(a.outdoor.control, b.outdoor.control, control_fields()) ||
      a.outdoor.failover != b.outdoor.failover || a.outdoor.lost_vehicles != b.outdoor.lost_vehicles ||
      a.outdoor.proximity_range != b.outdoor.proximity_range || !equal_table(a.indoor, b.indoor, indoor_fields()) ||
      a.indoor.sigma_agreement != b.indoor.sigma_agreement || a.indoor.leaf_compactness != b.indoor.leaf_compactness ||
      a.indoor.failover != b.indoor.failover || !equal_table(a.channel, b.channel, channel_fields()) ||
      a.transport.topology != b.transport.topology || a.security.pki != b.security.pki ||
      a.security.peers != b.security.peers)
    return false;
  if (a.vehicle != b.vehicle || !equal_table(a.quadrotor, b.quadrotor, quadrotor_fields()) ||
      a.quadrotor.references != b.quadrotor.references)
    return false;
  const auto same = [](const sim::AxisNoise& x, const sim::AxisNoise& y) {
    return x.sigma == y.sigma && x.bias == y.bias && x.scale == y.scale;
  };
  if (!same(a.noise.position, b.noise.position) || !same(a.noise.velocity, b.noise.velocity)) return false;
  if (!same(a.perception_noise.relative, b.perception_noise.relative) ||
      !same(a.perception_noise.obstacle, b.perception_noise.obstacle) ||
      a.perception_noise.miss != b.perception_noise.miss)
    return false;
  if (a.map.builtin != b.map.builtin || a.map.width != b.map.width || a.map.length != b.map.length ||
      a.map.segments != b.map.segments || a.map.polygons != b.map.polygons)
    return false;
  const auto& ra = a.random_init;
  const auto& rb = b.random_init;
  if (ra.enabled != rb.enabled || ra.count != rb.count || ra.seed != rb.seed || ra.area != rb.area ||
      ra.trials != rb.trials)
    return false;
  if (a.faults.size() != b.faults.size()) return false;
  for (std::size_t k = 0; k < a.faults.size(); ++k)
    if (a.faults[k].t != b.faults[k].t || a.faults[k].agent != b.faults[k].agent ||
        a.faults[k].kind != b.faults[k].kind || a.faults[k].duration != b.faults[k].duration ||
        a.faults[k].group != b.faults[k].group)
      return false;
  return true;
}

std::vector<KeyInfo> key_reference() {
  using namespace detail;
  const Scenario d = default_outdoor_scenario(8);
  std::vector<KeyInfo> k = {
      {"name", "string", "-", "file stem", "any", "swarmnav"},
      {"mode", "string", "-", "required", "outdoor or indoor", "docs/DESIGN.md"},
      {"clock", "string", "-", "lockstep", "lockstep or realtime", "docs/DESIGN.md \"Clocks\""},
      {"seed", "integer", "-", "1", ">= 0", "swarmnav"},
      {"duration", "number", "s", "300 outdoor, 120 corridor, 600 building", "> 0", "swarmnav"},
      {"swarm_id", "integer", "-", "1", ">= 0", "4.3.1"},
      {"lockstep_timeout", "number", "s (wall)", "2", "> 0", "swarmnav"},
      {"on_failure", "string", "-", "hover", "hover or land", "swarmnav"},
      {"agents.count", "integer", "-", "8 outdoor, random_init.count indoor", "[2, 10000]", "4.5.2 / Table 4.3 (7)"},
      {"agents.first_id", "integer", "-", "1", ">= 1", "swarmnav"},
      {"agents.spacing", "number", "m", "outdoor.d_i outdoor, 0.5 indoor", "> 0", "4.5.2"},
      {"agents.origin", "[n, e, d]", "m", "[0, 0, -4] outdoor, [0, 0] indoor", "finite", "4.5.2"},
      {"agents.list", "list", "-", "generated from count", "unique ids", "swarmnav"},
      {"agents.list[].id", "integer", "-", "required", ">= 1", "swarmnav"},
      {"agents.list[].home", "[n, e, d]", "m", "required", "finite; indoor d = 0", "4.5.2"},
      {"leader", "integer", "-", "first id outdoor, last id indoor", "one of the agents", "4.5.2, 5.2"},
      {"waypoints", "list of [n, e, d]", "m", "Table 4.2 outdoor, [] indoor", "finite", "Table 4.2, 5.3.3"},
      {"map.builtin", "string", "-", "corridor_straight indoor (no map key), else \"\"",
       "\"\", corridor_straight, corridor_L, building, building_doors or building_open", "5.4"},
      {"map.width", "number", "m", "0.9", "> 0", "5.4, Fig. 5.13"},
      {"map.length", "number", "m", "10", "> 0", "5.4"},
      {"map.segments", "list of [n1, e1, n2, e2]", "m", "[]", "finite, distinct ends", "5.2"},
      {"map.polygons", "list of lists of [n, e]", "m", "[]", ">= 3 vertices", "5.2"},
      {"random_init.enabled", "bool", "-", "true indoor without agents.list, false outdoor", "indoor only", "5.4"},
      {"random_init.count", "integer", "-", "30", "[2, 10000]; = number of agents", "Table 5.1"},
      {"random_init.seed", "integer", "-", "1", ">= 0", "swarmnav"},
      {"random_init.area", "[n_min, e_min, n_max, e_max]", "m", "~ (built-in start area)", "min < max", "5.4"},
      {"random_init.trials", "integer", "-", "1 (30 corridor, 10 building)", ">= 1", "5.4"},
      {"faults", "list", "-", "[]", "", "swarmnav"},
      {"faults[].t", "number", "s", "required", "[0, duration]", "swarmnav"},
      {"faults[].agent", "integer", "-", "required (not for a partition)", "one of the agents", "swarmnav"},
      {"faults[].kind", "string", "-", "kill", "kill, pause (outdoor) or partition (outdoor)", "swarmnav"},
      {"faults[].duration", "number", "s", "required for a pause or a partition", "> 0, pause and partition only",
       "swarmnav"},
      {"faults[].agents", "list of integers", "-", "required for a partition",
       "distinct agents, not all of them; partition only", "swarmnav"},
  };
  auto add = [&k](const std::string& prefix, const auto& obj, const auto& fields) {
    for (const auto& f : fields)
      k.push_back({prefix + f.key, "number", f.unit, format_double(obj.*(f.member)), f.range.text(), f.source});
  };
  add("outdoor.", d.outdoor, outdoor_fields());
  add("outdoor.control.", d.outdoor.control, control_fields());
  k.push_back(
      {"outdoor.failover", "string", "-", agent::to_string(d.outdoor.failover), "elect or none", "swarmnav, 6.2"});
  k.push_back({"outdoor.lost_vehicles", "string", "-", agent::to_string(d.outdoor.lost_vehicles), "obstacle or forget",
               "swarmnav, 4.3.1"});
  k.push_back({"outdoor.proximity_range", "number", "m", format_double(d.outdoor.proximity_range),
               ">= 0 (0: off); > 0 needs lost_vehicles obstacle", "swarmnav"});
  add("indoor.", d.indoor, indoor_fields());
  k.push_back({"indoor.sigma_agreement", "string", "-", agent::to_string(d.indoor.sigma_agreement), "either or own",
               "swarmnav, (5.13)"});
  k.push_back({"indoor.leaf_compactness", "string", "-", agent::to_string(d.indoor.leaf_compactness),
               "attract or thesis", "swarmnav, (5.40)"});
  k.push_back(
      {"indoor.failover", "string", "-", agent::to_string(d.indoor.failover), "elect or none", "swarmnav, 6.2"});
  add("channel.", d.channel, channel_fields());
  k.push_back({"vehicle", "string", "-", "point", "point or quadrotor (outdoor only)", "3.1, 3.2.2"});
  add("quadrotor.", d.quadrotor, quadrotor_fields());
  k.push_back({"quadrotor.references", "string", "-", to_string(d.quadrotor.references), "exact or small_angle",
               "3.19, 3.20, swarmnav"});
  for (const char* q : {"position", "velocity"}) {
    const std::string unit = std::string(q) == "position" ? "m" : "m/s";
    const std::string pre = std::string("noise.") + q + ".";
    k.push_back({pre + "sigma", "number or [n, e, d]", unit, "0", ">= 0 (outdoor only)", "Fig. 3.16, swarmnav"});
    k.push_back({pre + "bias", "number or [n, e, d]", unit, "0", "finite (outdoor only)", "swarmnav"});
    k.push_back({pre + "scale", "number or [n, e, d]", "-", "0", "> -1 (outdoor only)", "swarmnav"});
  }
  for (const char* q : {"relative", "obstacle"}) {
    const std::string pre = std::string("noise.") + q + ".";
    const std::string what =
        std::string(q) == "relative" ? "sensed agents' r_ji (5.6)" : "closest obstacle point (5.32)";
    k.push_back({pre + "sigma", "number or [n, e]", "m", "0", ">= 0 (indoor only): " + what, "thesis 6.2, swarmnav"});
    k.push_back({pre + "bias", "number or [n, e]", "m", "0", "finite (indoor only)", "swarmnav"});
    k.push_back({pre + "scale", "number or [n, e]", "-", "0", "> -1 (indoor only)", "swarmnav"});
  }
  k.push_back(
      {"noise.miss", "number", "-", "0", "[0, 1) (indoor only): probability a sensed agent is left out", "swarmnav"});
  k.push_back({"transport.topology", "string", "-", to_string(d.transport.topology), "p2p or relay",
               "swarmnav, docs/TRANSPORT.md"});
  k.push_back({"security.pki", "string", "-", "\"\" (none)", "an existing folder (swarmnav pki init)",
               "swarmnav, docs/SECURITY.md"});
  k.push_back({"security.peers", "[string]", "-", "[] (this host)", "IPv4 addresses", "swarmnav, docs/DEPLOY.md"});
  return k;
}

}  // namespace swarmnav::scenario
