// YAML -> Scenario. Checks what only the text can tell (unknown keys, missing required keys,
// types, non-finite numbers, duplicates) and records the line of every key, then hands the filled
// scenario to validate_impl for ranges and cross-field conditions.
#include "fields.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include <arpa/inet.h>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace swarmnav::scenario {
namespace detail {
namespace {

std::string stem_of(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined node";
  }
}

class Parser {
 public:
  explicit Parser(Origin& o) : o_(o) {}

  int line(const YAML::Node& n) const {
    const auto m = n.Mark();
    return m.line >= 0 ? m.line + 1 : 0;
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what,
                         const std::string& value) const {
    throw ScenarioError(o_.file, line(n), key, what, value);
  }
  std::string text(const YAML::Node& n) const { return n.IsScalar() ? n.Scalar() : std::string(kind_of(n)); }

  /// `n` must be a mapping whose keys are all in `allowed` (each once); records their lines.
  void keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) {
    if (!n.IsMap()) fail(n, path, "expected a mapping of keys", text(n));
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, path, "keys must be plain names", kind_of(it->first));
      const std::string k = it->first.Scalar();
      const std::string full = path.empty() ? k : path + "." + k;
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string what = "unknown key";
        const std::string guess = closest(k, allowed);
        if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
        fail(it->first, full, what, k);
      }
      if (!seen.insert(k).second) fail(it->first, full, "duplicate key", k);
      o_.lines[full] = line(it->first);
    }
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, std::string("expected a number, got ") + kind_of(n), text(n));
    if (n.Tag() == "!") fail(n, key, "expected a number, got a quoted string", "\"" + n.Scalar() + "\"");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number", n.Scalar());
    }
    if (!std::isfinite(v)) fail(n, key, "must be a finite number", n.Scalar());
    return v;
  }

  template <class Int>
  Int integer(const YAML::Node& n, const std::string& key, const char* what = "expected an integer") const {
    if (!n.IsScalar() || n.Tag() == "!") fail(n, key, std::string(what) + ", got " + kind_of(n), text(n));
    const std::string& s = n.Scalar();
    Int v{};
    auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      if (res.ec == std::errc::result_out_of_range) fail(n, key, "integer out of range", s);
      fail(n, key, what, s);
    }
    return v;
  }
  std::uint64_t unsigned64(const YAML::Node& n, const std::string& key) const {
    return integer<std::uint64_t>(n, key, "expected a non-negative integer");
  }
  std::uint32_t unsigned32(const YAML::Node& n, const std::string& key) const {
    return integer<std::uint32_t>(n, key, "expected a non-negative integer");
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Tag() == "!")
      fail(n, key, std::string("expected true or false, got ") + kind_of(n), text(n));
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected true or false", n.Scalar());
    }
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, std::string("expected a string, got ") + kind_of(n), text(n));
    return n.Scalar();
  }

  /// One of `choices`, with a suggestion when the value looks like a typo.
  std::string choice(const YAML::Node& n, const std::string& key, const std::vector<std::string>& choices) const {
    const std::string v = string(n, key);
    if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
    std::string what = "unknown value; expected one of";
    for (std::size_t i = 0; i < choices.size(); ++i)
      what += (i ? ", " : " ") + (choices[i].empty() ? std::string("\"\"") : choices[i]);
    const std::string guess = closest(v, choices);
    if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
    fail(n, key, what, v);
  }

  /// A list of exactly `n_min`..`n_max` numbers.
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t n_min, std::size_t n_max,
                              const char* shape) const {
    if (!n.IsSequence() || n.size() < n_min || n.size() > n_max)
      fail(n, key, std::string("expected ") + shape, n.IsSequence() ? std::to_string(n.size()) + " numbers" : text(n));
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  YAML::Node sequence(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) fail(n, key, std::string("expected a list, got ") + kind_of(n), text(n));
    return n;
  }

  void record(const std::string& key, const YAML::Node& n) { o_.lines[key] = line(n); }

  template <class T>
  void table(const YAML::Node& n, const std::string& path, T& obj, const std::vector<DoubleField<T>>& fields,
             std::vector<std::string> extra_keys = {}) {
    std::vector<std::string> allowed = std::move(extra_keys);
    for (const auto& f : fields) allowed.push_back(f.key);
    keys(n, path, allowed);
    for (const auto& f : fields)
      if (n[f.key]) obj.*(f.member) = number(n[f.key], path + "." + f.key);
  }

 private:
  Origin& o_;
};

Eigen::Vector3d point(const Parser& p, const YAML::Node& n, const std::string& key, bool allow_2d) {
  const auto v = p.numbers(n, key, allow_2d ? 2 : 3, 3, allow_2d ? "[n, e] or [n, e, d] in m" : "[n, e, d] in m");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

Scenario parse(const YAML::Node& root, Origin& origin, const std::string& default_name) {
  Parser p(origin);
  if (!root || root.IsNull()) throw ScenarioError(origin.file, 1, "mode", "missing required key (empty scenario)", "");
  p.keys(root, "",
         {"name",        "mode",   "clock",     "seed",      "duration", "swarm_id", "lockstep_timeout", "on_failure",
          "agents",      "leader", "waypoints", "outdoor",   "indoor",   "channel",  "transport",        "map",
          "random_init", "faults", "vehicle",   "quadrotor", "noise",    "security"});
  if (!root["mode"])
    throw ScenarioError(origin.file, p.line(root), "mode", "missing required key (outdoor or indoor)", "");
  const bool outdoor = p.choice(root["mode"], "mode", {"outdoor", "indoor"}) == "outdoor";

  // Start from the built-in default of the mode, then override what the file gives.
  Scenario s = outdoor ? default_outdoor_scenario(8) : default_indoor_corridor("straight", 0.9, 30, 1);
  s.source = origin.file;
  s.name = root["name"] ? p.string(root["name"], "name") : default_name;
  if (root["clock"])
    s.clock = p.choice(root["clock"], "clock", {"lockstep", "realtime"}) == "lockstep" ? ClockMode::Lockstep
                                                                                       : ClockMode::Realtime;
  if (root["seed"]) s.seed = p.unsigned64(root["seed"], "seed");
  if (root["duration"]) s.duration = p.number(root["duration"], "duration");
  if (root["swarm_id"]) s.swarm_id = p.unsigned32(root["swarm_id"], "swarm_id");
  if (root["lockstep_timeout"]) s.lockstep_timeout = p.number(root["lockstep_timeout"], "lockstep_timeout");
  if (root["on_failure"])
    s.on_failure = p.choice(root["on_failure"], "on_failure", {"hover", "land"}) == "hover" ? FailurePolicy::Hover
                                                                                            : FailurePolicy::Land;

  // Parameters.
  if (const auto n = root["outdoor"]) {
    p.table(n, "outdoor", s.outdoor, outdoor_fields(), {"control", "failover", "lost_vehicles", "proximity_range"});
    if (n["control"]) p.table(n["control"], "outdoor.control", s.outdoor.control, control_fields());
    if (n["failover"])
      s.outdoor.failover = p.choice(n["failover"], "outdoor.failover", {"elect", "none"}) == "none"
                               ? agent::Failover::None
                               : agent::Failover::Elect;
    if (n["lost_vehicles"])
      s.outdoor.lost_vehicles =
          p.choice(n["lost_vehicles"], "outdoor.lost_vehicles", {"obstacle", "forget"}) == "forget"
              ? agent::LostVehicles::Forget
              : agent::LostVehicles::Obstacle;
    if (n["proximity_range"]) s.outdoor.proximity_range = p.number(n["proximity_range"], "outdoor.proximity_range");
  }
  if (const auto n = root["indoor"]) {
    p.table(n, "indoor", s.indoor, indoor_fields(), {"sigma_agreement", "leaf_compactness", "failover"});
    if (n["failover"])
      s.indoor.failover = p.choice(n["failover"], "indoor.failover", {"elect", "none"}) == "none"
                              ? agent::Failover::None
                              : agent::Failover::Elect;
    if (n["sigma_agreement"])
      s.indoor.sigma_agreement = p.choice(n["sigma_agreement"], "indoor.sigma_agreement", {"either", "own"}) == "own"
                                     ? agent::SigmaAgreement::Own
                                     : agent::SigmaAgreement::Either;
    if (n["leaf_compactness"])
      s.indoor.leaf_compactness =
          p.choice(n["leaf_compactness"], "indoor.leaf_compactness", {"attract", "thesis"}) == "thesis"
              ? agent::LeafCompactness::Thesis
              : agent::LeafCompactness::Attract;
  }
  if (const auto n = root["channel"]) p.table(n, "channel", s.channel, channel_fields());
  if (root["vehicle"])
    s.vehicle = p.choice(root["vehicle"], "vehicle", {"point", "quadrotor"}) == "point" ? sim::Vehicle::Point
                                                                                        : sim::Vehicle::Quadrotor;
  if (const auto n = root["quadrotor"]) {
    p.table(n, "quadrotor", s.quadrotor, quadrotor_fields(), {"references"});
    if (n["references"])
      s.quadrotor.references = p.choice(n["references"], "quadrotor.references", {"exact", "small_angle"}) == "exact"
                                   ? sim::QuadrotorParams::References::Exact
                                   : sim::QuadrotorParams::References::SmallAngle;
  }
  if (const auto n = root["noise"]) {
    p.keys(n, "noise", {"position", "velocity", "relative", "obstacle", "miss"});
    // Each of sigma, bias, scale: one number (every axis) or [n, e, d] (outdoor own state) or
    // [n, e] (indoor perception, which is 2-D).
    const auto axes = [&p](const YAML::Node& q, const std::string& path, sim::AxisNoise& out, int dims = 3) {
      p.keys(q, path, {"sigma", "bias", "scale"});
      const auto read = [&](const char* key, Eigen::Vector3d& v) {
        const YAML::Node x = q[key];
        if (!x) return;
        const std::string full = path + "." + key;
        if (x.IsScalar()) {
          v.setConstant(p.number(x, full));
          if (dims == 2) v[2] = 0.0;
        } else if (dims == 2) {
          const auto a = p.numbers(x, full, 2, 2, "a number or [n, e]");
          v = Eigen::Vector3d(a[0], a[1], 0.0);
        } else {
          const auto a = p.numbers(x, full, 3, 3, "a number or [n, e, d]");
          v = Eigen::Vector3d(a[0], a[1], a[2]);
        }
      };
      read("sigma", out.sigma);
      read("bias", out.bias);
      read("scale", out.scale);
    };
    if (n["position"]) axes(n["position"], "noise.position", s.noise.position);
    if (n["velocity"]) axes(n["velocity"], "noise.velocity", s.noise.velocity);
    if (n["relative"]) axes(n["relative"], "noise.relative", s.perception_noise.relative, 2);
    if (n["obstacle"]) axes(n["obstacle"], "noise.obstacle", s.perception_noise.obstacle, 2);
    if (n["miss"]) s.perception_noise.miss = p.number(n["miss"], "noise.miss");
  }
  if (const auto n = root["transport"]) {
    p.keys(n, "transport", {"topology"});
    if (n["topology"])
      s.transport.topology =
          p.choice(n["topology"], "transport.topology", {"p2p", "relay"}) == "p2p" ? Topology::P2p : Topology::Relay;
  }
  if (const auto n = root["security"]) {
    p.keys(n, "security", {"pki", "peers"});
    if (const auto q = n["peers"]) {
      if (!q.IsSequence()) p.fail(q, "security.peers", "expected a list of IPv4 addresses", p.text(q));
      for (std::size_t i = 0; i < q.size(); ++i) {
        const std::string a = p.string(q[i], "security.peers");
        in_addr addr{};
        if (inet_pton(AF_INET, a.c_str(), &addr) != 1 || addr.s_addr == 0)
          p.fail(q[i], "security.peers", "must be IPv4 addresses of hosts", a);
        s.security.peers.push_back(a);
      }
    }
    if (n["pki"]) {
      const std::string dir = p.string(n["pki"], "security.pki");
      if (dir.empty()) p.fail(n["pki"], "security.pki", "must name a folder (swarmnav pki init)", dir);
      namespace fs = std::filesystem;
      const fs::path path(dir);
      s.security.pki =
          (path.is_absolute() ? path : fs::absolute(fs::path(origin.base_dir) / path)).lexically_normal().string();
    }
  }
  // Indoors communication follows sensing (5.2.1): the range is d_s unless the file sets it.
  if (!outdoor && !(root["channel"] && root["channel"]["d_com"])) s.channel.d_com = s.indoor.d_s;

  // Map: given at all => no built-in unless named.
  if (const auto n = root["map"]) {
    s.map = MapSpec{};
    p.keys(n, "map", {"builtin", "width", "length", "segments", "polygons"});
    if (n["builtin"])
      s.map.builtin = p.choice(n["builtin"], "map.builtin",
                               {"", "corridor_straight", "corridor_L", "building", "building_doors", "building_open"});
    if (n["width"]) s.map.width = p.number(n["width"], "map.width");
    if (n["length"]) s.map.length = p.number(n["length"], "map.length");
    if (n["segments"]) {
      const YAML::Node seq = p.sequence(n["segments"], "map.segments");
      for (std::size_t k = 0; k < seq.size(); ++k) {
        const std::string key = "map.segments[" + std::to_string(k) + "]";
        p.record(key, seq[k]);
        const auto v = p.numbers(seq[k], key, 4, 4, "[n1, e1, n2, e2] in m");
        s.map.segments.push_back({v[0], v[1], v[2], v[3]});
      }
    }
    if (n["polygons"]) {
      const YAML::Node seq = p.sequence(n["polygons"], "map.polygons");
      for (std::size_t k = 0; k < seq.size(); ++k) {
        const std::string key = "map.polygons[" + std::to_string(k) + "]";
        p.record(key, seq[k]);
        const YAML::Node verts = p.sequence(seq[k], key);
        std::vector<Eigen::Vector2d> poly;
        for (std::size_t i = 0; i < verts.size(); ++i) {
          const auto v = p.numbers(verts[i], key + "[" + std::to_string(i) + "]", 2, 2, "[n, e] in m");
          poly.emplace_back(v[0], v[1]);
        }
        s.map.polygons.push_back(std::move(poly));
      }
    }
  }

  // Random initial states.
  const YAML::Node agents_node = root["agents"];
  const bool has_list = agents_node && agents_node.IsMap() && agents_node["list"];
  bool ri_count_given = false;
  s.random_init.enabled = !outdoor && !has_list;  // indoors, random unless explicit homes are given
  if (const auto n = root["random_init"]) {
    p.keys(n, "random_init", {"enabled", "count", "seed", "area", "trials"});
    if (n["enabled"]) s.random_init.enabled = p.boolean(n["enabled"], "random_init.enabled");
    if (n["count"]) {
      s.random_init.count = p.integer<int>(n["count"], "random_init.count");
      ri_count_given = true;
    }
    if (n["seed"]) s.random_init.seed = p.unsigned64(n["seed"], "random_init.seed");
    if (n["trials"]) s.random_init.trials = p.integer<int>(n["trials"], "random_init.trials");
    if (n["area"] && !n["area"].IsNull()) {  // null = the built-in map's start area
      const auto v = p.numbers(n["area"], "random_init.area", 4, 4, "[n_min, e_min, n_max, e_max] in m");
      s.random_init.area = std::array<double, 4>{v[0], v[1], v[2], v[3]};
    }
  }

  // Agents: an explicit list, or a count (+ first id, spacing along East, origin).
  if (agents_node) {
    p.keys(agents_node, "agents", {"list", "count", "first_id", "spacing", "origin"});
    if (has_list) {
      for (const char* k : {"count", "first_id", "spacing", "origin"})
        if (agents_node[k])
          p.fail(agents_node[k], std::string("agents.") + k,
                 "give either agents.list or agents.count/first_id/spacing/origin", k);
      if (s.random_init.enabled)
        p.fail(agents_node["list"], "agents.list", "explicit homes conflict with random_init.enabled: true", "list");
    }
  }
  if (has_list) {
    s.agents.clear();
    const YAML::Node seq = p.sequence(agents_node["list"], "agents.list");
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const std::string base = "agents.list[" + std::to_string(k) + "]";
      p.record(base, seq[k]);
      p.keys(seq[k], base, {"id", "home"});
      if (!seq[k]["id"]) p.fail(seq[k], base + ".id", "missing required key", "");
      if (!seq[k]["home"]) p.fail(seq[k], base + ".home", "missing required key", "");
      AgentSpec a;
      a.id = p.unsigned32(seq[k]["id"], base + ".id");
      a.home_o = point(p, seq[k]["home"], base + ".home", !outdoor);
      s.agents.push_back(a);
    }
    std::stable_sort(s.agents.begin(), s.agents.end(),
                     [](const AgentSpec& a, const AgentSpec& b) { return a.id < b.id; });
    // Report a duplicate id at the second entry that carries it, in file order.
    std::set<core::AgentId> ids;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const auto id = p.unsigned32(seq[k]["id"], "agents.list[" + std::to_string(k) + "].id");
      if (!ids.insert(id).second)
        p.fail(seq[k]["id"], "agents.list[" + std::to_string(k) + "].id", "duplicate agent id", std::to_string(id));
    }
  } else {
    origin.agents_generated = true;
    int count = s.random_init.enabled ? s.random_init.count : (outdoor ? 8 : s.random_init.count);
    core::AgentId first_id = 1;
    double spacing = outdoor ? s.outdoor.d_i : 0.5;
    Eigen::Vector3d origin_o = outdoor ? Eigen::Vector3d(0.0, 0.0, -4.0) : Eigen::Vector3d::Zero();
    if (agents_node) {
      if (agents_node["count"]) {
        count = p.integer<int>(agents_node["count"], "agents.count");
        if (count < static_cast<int>(kMinAgents) || count > static_cast<int>(kMaxAgents))
          p.fail(agents_node["count"], "agents.count",
                 "must be in [" + std::to_string(kMinAgents) + ", " + std::to_string(kMaxAgents) +
                     "] (a leader and at least one follower; docs/SCENARIO.md \"Limits\")",
                 std::to_string(count));
        if (s.random_init.enabled && ri_count_given && count != s.random_init.count)
          p.fail(agents_node["count"], "agents.count",
                 "differs from random_init.count = " + std::to_string(s.random_init.count), std::to_string(count));
      }
      if (agents_node["first_id"]) first_id = p.unsigned32(agents_node["first_id"], "agents.first_id");
      for (const char* k : {"spacing", "origin"})
        if (agents_node[k] && s.random_init.enabled)
          p.fail(agents_node[k], std::string("agents.") + k,
                 "has no effect with random initial states (random_init.enabled is true)", k);
      if (agents_node["spacing"]) {
        spacing = p.number(agents_node["spacing"], "agents.spacing");
        if (!(spacing > 0.0)) p.fail(agents_node["spacing"], "agents.spacing", "must be > 0", format_double(spacing));
      }
      if (agents_node["origin"]) origin_o = point(p, agents_node["origin"], "agents.origin", !outdoor);
    }
    if (count < static_cast<int>(kMinAgents) || count > static_cast<int>(kMaxAgents))
      throw ScenarioError(origin.file, origin.line_of("random_init.count"), "random_init.count",
                          "must be in [" + std::to_string(kMinAgents) + ", " + std::to_string(kMaxAgents) +
                              "] (a leader and at least one follower; docs/SCENARIO.md \"Limits\")",
                          std::to_string(count));
    if (static_cast<std::uint64_t>(first_id) + static_cast<std::uint64_t>(count) - 1 > 0xFFFFFFFFull)
      throw ScenarioError(origin.file, origin.line_of("agents.first_id"), "agents.first_id",
                          "ids first_id..first_id+count-1 overflow 32 bits", std::to_string(first_id));
    if (s.random_init.enabled) s.random_init.count = count;
    s.agents.clear();
    for (int k = 0; k < count; ++k) {
      AgentSpec a;
      a.id = first_id + static_cast<core::AgentId>(k);
      // Homes along East, d_i apart (4.5.2); placeholders (zero) when the world draws them.
      a.home_o = s.random_init.enabled ? Eigen::Vector3d::Zero()
                                       : Eigen::Vector3d(origin_o + Eigen::Vector3d(0.0, spacing * k, 0.0));
      s.agents.push_back(a);
    }
  }

  // Leader: outdoors the first agent in line (4.5.2), indoors agent N (5.2).
  s.leader = s.agents.empty() ? 0 : (outdoor ? s.agents.front().id : s.agents.back().id);
  if (root["leader"]) s.leader = p.unsigned32(root["leader"], "leader");

  if (const auto n = root["waypoints"]) {
    s.waypoints.clear();
    const YAML::Node seq = p.sequence(n, "waypoints");
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const std::string key = "waypoints[" + std::to_string(k) + "]";
      p.record(key, seq[k]);
      s.waypoints.push_back(point(p, seq[k], key, !outdoor));
    }
  }

  if (const auto n = root["faults"]) {
    const YAML::Node seq = p.sequence(n, "faults");
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const std::string base = "faults[" + std::to_string(k) + "]";
      p.record(base, seq[k]);
      p.keys(seq[k], base, {"t", "agent", "kind", "duration", "agents"});
      if (!seq[k]["t"]) p.fail(seq[k], base + ".t", "missing required key", "");
      FaultSpec f;
      f.t = p.number(seq[k]["t"], base + ".t");
      if (seq[k]["kind"]) f.kind = p.choice(seq[k]["kind"], base + ".kind", {"kill", "pause", "partition"});
      if (f.kind == "partition") {
        // One side of the partition as `agents: [ids]`; `agent` is not used.
        if (seq[k]["agent"]) p.fail(seq[k], base + ".agent", "a partition names its group with agents: [ids]", "");
        if (!seq[k]["agents"]) p.fail(seq[k], base + ".agents", "missing required key for a partition", "");
        const YAML::Node g = p.sequence(seq[k]["agents"], base + ".agents");
        for (std::size_t q = 0; q < g.size(); ++q)
          f.group.push_back(p.unsigned32(g[q], base + ".agents[" + std::to_string(q) + "]"));
        if (f.group.empty()) p.fail(seq[k]["agents"], base + ".agents", "a partition needs at least one agent", "[]");
        f.agent = f.group.front();
      } else {
        if (seq[k]["agents"]) p.fail(seq[k], base + ".agents", "only a partition has a group", "");
        if (!seq[k]["agent"]) p.fail(seq[k], base + ".agent", "missing required key", "");
        f.agent = p.unsigned32(seq[k]["agent"], base + ".agent");
      }
      if ((f.kind == "pause" || f.kind == "partition") && !seq[k]["duration"])
        p.fail(seq[k], base + ".duration", "missing required key for a " + f.kind, "");
      if (seq[k]["duration"]) f.duration = p.number(seq[k]["duration"], base + ".duration");
      s.faults.push_back(f);
    }
  }

  validate_impl(s, origin);
  // Applied in time order (validated first so that errors name the entries as written).
  std::stable_sort(s.faults.begin(), s.faults.end(), [](const FaultSpec& a, const FaultSpec& b) { return a.t < b.t; });
  return s;
}

Scenario load(const std::string& file, const std::string& default_name, const std::function<YAML::Node()>& read,
              const std::string& base_dir = "") {
  Origin origin;
  origin.file = file;
  origin.base_dir = base_dir;
  YAML::Node root;
  try {
    root = read();
  } catch (const YAML::BadFile&) {
    throw ScenarioError(file, 0, "", "cannot read the scenario file", "");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax error: " + e.msg, "");
  }
  try {
    return parse(root, origin, default_name);
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp still rejects (e.g. an odd node) is reported, never swallowed.
    throw ScenarioError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", std::string("YAML error: ") + e.msg, "");
  }
}

}  // namespace
}  // namespace detail

namespace detail {
namespace {

// Records where each document starts; the nodes themselves come from YAML::Load.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// One file describes one run: a second YAML document ("---") is an error, not silently ignored.
// Not YAML::LoadAll: yaml-cpp 0.7 (Debian 12) loops for ever, allocating, in LoadAll when a
// document begins with ',' (upstream issue jbeder/yaml-cpp#1040; found by tests/fuzz/scenario_fuzz).
// The parser is asked for at most two documents; a second one that starts where the first did
// means the parser is stuck on invalid YAML.
YAML::Node single_document(const std::string& text, const std::string& file) {
  YAML::Node node = YAML::Load(text);
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts docs;
  for (int k = 0; k < 2 && parser.HandleNextDocument(docs); ++k) {
  }
  if (docs.starts.size() > 1) {
    const YAML::Mark& second = docs.starts[1];
    const int line = second.line >= 0 ? second.line + 1 : 0;
    if (second.pos == docs.starts[0].pos)
      throw ScenarioError(file, line, "", "not valid YAML: the parser cannot go on from here", "");
    throw ScenarioError(file, line, "", "a second YAML document: one scenario file describes one run", "---");
  }
  return node;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw YAML::BadFile(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace
}  // namespace detail

Scenario load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(path, 0, "", "is a directory; give a scenario file (YAML), e.g. scenarios/default_outdoor.yaml",
                        "");
  return detail::load(
      path, detail::stem_of(path), [&] { return detail::single_document(detail::read_file(path), path); },
      std::filesystem::path(path).parent_path().string());
}

Scenario load_scenario_text(const std::string& yaml, const std::string& name) {
  return detail::load(name, detail::stem_of(name), [&] { return detail::single_document(yaml, name); });
}

}  // namespace swarmnav::scenario
