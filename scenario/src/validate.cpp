// Validation of a whole scenario: ranges of every parameter, then the cross-field conditions the
// thesis states. One code path for loaded files (errors carry lines) and built scenarios.
#include "fields.hpp"

#include "swarmnav/sim/map.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <utility>

namespace swarmnav::scenario {
namespace detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

class Checker {
 public:
  explicit Checker(const Origin& o) : o_(o) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& value) const {
    throw ScenarioError(o_.file, o_.line_of(key), key, what, value);
  }
  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(key, "must be a finite number", format_double(v));
  }
  void in(const std::string& key, double v, const Range& r) const {
    finite(key, v);
    if (!r.contains(v)) fail(key, "must be " + r.text(), format_double(v));
  }
  template <class T>
  void table(const std::string& prefix, const T& obj, const std::vector<DoubleField<T>>& fields) const {
    for (const auto& f : fields) in(prefix + f.key, obj.*(f.member), f.range);
  }
  /// a < b, both named; reported on key `key` (the one the condition is about).
  void less(const std::string& key, double v, const std::string& other_key, double other, const char* why) const {
    if (!(v < other))
      fail(key, std::string("must be < ") + other_key + " = " + format_double(other) + "; " + why, format_double(v));
  }
  void greater(const std::string& key, double v, const std::string& other_key, double other, const char* why) const {
    if (!(v > other))
      fail(key, std::string("must be > ") + other_key + " = " + format_double(other) + "; " + why, format_double(v));
  }

 private:
  const Origin& o_;
};

std::string vec_text(const Eigen::Vector3d& v) { return format_vec(v.data(), 3); }

}  // namespace

void validate_impl(const Scenario& s, const Origin& origin) {
  const Checker c(origin);
  const bool outdoor = s.mode == Mode::Outdoor;

  c.in("duration", s.duration, positive());
  if (!s.security.pki.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(s.security.pki, ec))
      c.fail("security.pki", "is not a folder (create it with `swarmnav pki init DIR`, docs/SECURITY.md)",
             s.security.pki);
  }
  c.in("lockstep_timeout", s.lockstep_timeout, positive());

  // Parameter ranges (Tables 4.3, 5.1; chapter 3), for both modes: the file carries both.
  c.table("outdoor.", s.outdoor, outdoor_fields());
  c.table("outdoor.control.", s.outdoor.control, control_fields());
  c.table("indoor.", s.indoor, indoor_fields());
  c.table("channel.", s.channel, channel_fields());

  // Outdoor cross-field conditions.
  const auto& o = s.outdoor;
  c.greater("outdoor.d_c", o.d_c, "outdoor.d_q", o.d_q, "4.2: d_q < d_c < d_r");
  c.greater("outdoor.d_r", o.d_r, "outdoor.d_c", o.d_c, "4.2: d_q < d_c < d_r");
  // Leader failover: the election delay T_elect (agent::OutdoorParams, 4 s) lies in (T_msg, T_fol).
  if (outdoor && o.failover == agent::Failover::Elect) {
    c.less("outdoor.T_msg", o.T_msg, "the election delay T_elect", o.T_elect,
           "outdoor.failover elect: the lost leader's entry must expire before the election");
    c.greater("outdoor.T_fol", o.T_fol, "the election delay T_elect", o.T_elect,
              "outdoor.failover elect: the election must come before the STOP of T_fol");
  }
  // Proximity sensing feeds the lost-vehicle obstacles (agent::OutdoorParams::proximity_range).
  c.in("outdoor.proximity_range", o.proximity_range, non_negative());
  if (outdoor && o.proximity_range > 0.0 && o.lost_vehicles != agent::LostVehicles::Obstacle)
    c.fail("outdoor.proximity_range",
           "needs outdoor.lost_vehicles obstacle (the sensed vehicles are the lost-vehicle obstacles), not forget",
           format_double(o.proximity_range));
  const auto& t = o.control;
  if (t.p_v2 < t.p_v1)
    c.fail("outdoor.control.p_v2",
           "must be >= outdoor.control.p_v1 = " + format_double(t.p_v1) + " (3.2.3: the slow pole is compensated)",
           format_double(t.p_v2));
  // Poles of (3.36)-(3.44) are placed with z = exp(-xi*omega*Ts +- j*omega*sqrt(1-xi^2)*Ts): one
  // turn of the unit circle bounds omega*Ts.
  c.less("outdoor.control.omega_r", t.omega_r, "2*pi/outdoor.Ts", 2.0 * kPi / o.Ts, "3.2.4: discrete poles");
  c.less("outdoor.control.omega_t", t.omega_t, "2*pi/outdoor.Ts", 2.0 * kPi / o.Ts, "3.2.5: discrete poles");
  // (3.45): the limiter is a first-order discrete loop with pole 1 - K_lim*Ts, stable for K_lim*Ts < 2.
  c.less("outdoor.control.K_lim", t.K_lim, "2/outdoor.Ts", 2.0 / o.Ts, "3.2.6: limiter stability");

  // Indoor cross-field conditions ((5.12), (5.30), 5.3.3).
  const auto& in = s.indoor;
  c.greater("indoor.d_n", in.d_n, "indoor.d_c", in.d_c, "(5.12): d_c < d_n < d_s");
  c.less("indoor.d_n", in.d_n, "indoor.d_s", in.d_s, "(5.12): d_c < d_n < d_s");
  c.less("indoor.u_sat", in.u_sat, "indoor.u_max", in.u_max, "(5.30): u_sat < u_max");
  c.greater("indoor.l_o", in.l_o, "indoor.d_o", in.d_o, "5.3.3: d_o < l_o");
  c.greater("indoor.l_c", in.l_c, "indoor.d_c", in.d_c, "5.3.3: d_c < l_c");
  c.less("indoor.l_n", in.l_n, "indoor.d_n", in.d_n, "5.3.3: l_n < d_n");

  // Vehicle (3.1) and estimate noise: outdoor only (the indoor world is (5.1); its perception noise
  // is not modelled).
  c.table("quadrotor.", s.quadrotor, quadrotor_fields());
  const auto& q = s.quadrotor;
  c.greater("quadrotor.rotor_max", q.rotor_max, "quadrotor.rotor_min", q.rotor_min, "rotor limits");
  if (!outdoor && s.vehicle != sim::Vehicle::Point)
    c.fail("vehicle", "the quadrotor vehicle is outdoor only (the indoor world is (5.1))", to_string(s.vehicle));
  if (s.vehicle == sim::Vehicle::Quadrotor) {
    const double hover = std::sqrt(q.mass * sim::kGravity / (4.0 * q.k_T));
    c.greater("quadrotor.rotor_max", q.rotor_max, "the hover speed sqrt(m g / (4 k_T))", hover,
              "(3.13): it must hover");
    const double n = std::round(o.Ts / q.h);
    if (n < 1.0 || std::abs(n * q.h - o.Ts) > 1e-9 * o.Ts)
      c.fail("quadrotor.h", "must divide outdoor.Ts = " + format_double(o.Ts) + " into an integer number of sub-steps",
             format_double(q.h));
    // (3.26): 0 < u_sat < u_max, u_max being what the tilt and thrust limits allow.
    const double T_max = 4.0 * q.k_T * q.rotor_max * q.rotor_max;
    const double u_h = T_max / q.mass * std::sin(q.tilt_max_deg * kPi / 180.0);
    const double u_up = T_max / q.mass - sim::kGravity;
    c.less("outdoor.u_sat", o.u_sat, "the horizontal u_max of the quadrotor (T_max/m sin(tilt_max))", u_h,
           "(3.26): u_sat < u_max");
    c.less("outdoor.u_sat", o.u_sat, "the upward u_max of the quadrotor (T_max/m - g)", u_up, "(3.26): u_sat < u_max");
  }
  for (const auto& [name, n] : {std::pair<const char*, const sim::AxisNoise*>{"noise.position", &s.noise.position},
                                {"noise.velocity", &s.noise.velocity}}) {
    for (int a = 0; a < 3; ++a) {
      if (!(n->sigma[a] >= 0.0)) c.fail(std::string(name) + ".sigma", "must be >= 0", vec_text(n->sigma));
      if (!(n->scale[a] > -1.0)) c.fail(std::string(name) + ".scale", "must be > -1", vec_text(n->scale));
      if (!std::isfinite(n->bias[a])) c.fail(std::string(name) + ".bias", "must be finite", vec_text(n->bias));
    }
    if (!outdoor && n->active())
      c.fail(name, "own-state estimate noise is outdoor only (indoors: noise.relative, noise.obstacle, noise.miss)",
             vec_text(n->sigma));
  }
  const auto& pn = s.perception_noise;
  for (const auto& [name, n] : {std::pair<const char*, const sim::AxisNoise*>{"noise.relative", &pn.relative},
                                {"noise.obstacle", &pn.obstacle}}) {
    for (int a = 0; a < 2; ++a) {
      if (!(n->sigma[a] >= 0.0) || !std::isfinite(n->sigma[a]))
        c.fail(std::string(name) + ".sigma", "must be >= 0", vec_text(n->sigma));
      if (!(n->scale[a] > -1.0) || !std::isfinite(n->scale[a]))
        c.fail(std::string(name) + ".scale", "must be > -1", vec_text(n->scale));
      if (!std::isfinite(n->bias[a])) c.fail(std::string(name) + ".bias", "must be finite", vec_text(n->bias));
    }
    if (outdoor && n->active())
      c.fail(name, "perception noise is indoor only (outdoors: noise.position, noise.velocity)", vec_text(n->sigma));
  }
  if (!(pn.miss >= 0.0 && pn.miss < 1.0)) c.fail("noise.miss", "must be in [0, 1)", format_double(pn.miss));
  if (outdoor && pn.miss > 0.0)
    c.fail("noise.miss", "perception noise is indoor only (outdoors: noise.position, noise.velocity)",
           format_double(pn.miss));

  if (outdoor && s.random_init.enabled)
    c.fail("random_init.enabled", "random initial states are indoor only (outdoor homes lie along East, 4.5.2)",
           "true");

  // Ticks of one run (docs/SCENARIO.md "Limits").
  const double Ts = outdoor ? o.Ts : s.indoor.Ts;
  const double ticks = std::ceil(s.duration / Ts);
  if (ticks > kMaxTicks)
    c.fail("duration",
           "duration / " + std::string(outdoor ? "outdoor.Ts" : "indoor.Ts") + " = " + format_double(ticks) +
               " ticks; at most " + format_double(kMaxTicks) + " ticks per run (docs/SCENARIO.md \"Limits\")",
           format_double(s.duration));
  std::set<core::AgentId> ids;
  for (std::size_t k = 0; k < s.agents.size(); ++k) {
    const auto& a = s.agents[k];
    const std::string base = "agents.list[" + std::to_string(k) + "]";
    if (a.id == 0)
      c.fail(origin.agents_generated ? "agents.first_id" : base + ".id", "agent ids start at 1 (0 is the sim)", "0");
    if (!ids.insert(a.id).second) c.fail(base + ".id", "duplicate agent id", std::to_string(a.id));
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(a.home_o[i])) c.fail(base + ".home", "must be finite numbers", vec_text(a.home_o));
    if (!outdoor && a.home_o.z() != 0.0)
      c.fail(base + ".home", "indoor homes are 2D: the down component must be 0 (5.2)", vec_text(a.home_o));
  }
  // Agents: a leader and followers (4.3.1, 5.2), at most kMaxAgents.
  const std::string count_key = origin.agents_generated ? "agents.count" : "agents.list";
  if (s.agents.size() < kMinAgents)
    c.fail(count_key, "a swarm needs a leader and at least one follower (>= 2 agents)",
           std::to_string(s.agents.size()));
  if (s.agents.size() > kMaxAgents)
    c.fail(count_key, "at most " + std::to_string(kMaxAgents) + " agents (docs/SCENARIO.md \"Limits\")",
           std::to_string(s.agents.size()));
  // Homes closer than a quadrotor diameter are physically impossible (the thesis' start at
  // d_i = 1.5 m < d_c is allowed on purpose, 4.5.2).
  if (outdoor) {
    for (std::size_t i = 0; i < s.agents.size(); ++i)
      for (std::size_t j = i + 1; j < s.agents.size(); ++j) {
        const double d = (s.agents[i].home_o - s.agents[j].home_o).norm();
        if (d < o.d_q)
          c.fail(
              origin.agents_generated ? std::string("agents.spacing") : "agents.list[" + std::to_string(j) + "].home",
              "homes of agents " + std::to_string(s.agents[i].id) + " and " + std::to_string(s.agents[j].id) + " are " +
                  format_double(d) + " m apart, less than outdoor.d_q = " + format_double(o.d_q),
              vec_text(s.agents[j].home_o));
      }
  }
  if (ids.count(s.leader) == 0) c.fail("leader", "the leader must be one of the agents", std::to_string(s.leader));

  // Mission.
  for (std::size_t k = 0; k < s.waypoints.size(); ++k) {
    const auto& w = s.waypoints[k];
    const std::string key = "waypoints[" + std::to_string(k) + "]";
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(w[i])) c.fail(key, "must be finite numbers", vec_text(w));
    if (!outdoor && w.z() != 0.0) c.fail(key, "indoor waypoints are 2D: the down component must be 0", vec_text(w));
  }
  if (outdoor && s.waypoints.empty()) c.fail("waypoints", "an outdoor mission needs at least one waypoint", "[]");
  if (!outdoor && s.waypoints.empty() && s.map.builtin.empty())
    c.fail("waypoints", "an indoor scenario without a built-in map needs the leader path", "[]");

  // Map.
  const auto& m = s.map;
  if (!(m.builtin.empty() || m.builtin == "corridor_straight" || m.builtin == "corridor_L" || m.builtin == "building" ||
        m.builtin == "building_doors" || m.builtin == "building_open"))
    c.fail("map.builtin",
           "unknown built-in map; expected one of \"\", corridor_straight, corridor_L, building, building_doors, "
           "building_open",
           m.builtin);
  c.in("map.width", m.width, positive());
  c.in("map.length", m.length, positive());
  if (outdoor && (!m.builtin.empty() || !m.segments.empty() || !m.polygons.empty()))
    c.fail(m.builtin.empty() ? (m.segments.empty() ? "map.polygons" : "map.segments") : "map.builtin",
           "outdoor missions have no obstacles (thesis 4.1); maps are indoor only", m.builtin);
  for (std::size_t k = 0; k < m.segments.size(); ++k) {
    const auto& g = m.segments[k];
    const std::string key = "map.segments[" + std::to_string(k) + "]";
    for (double v : g)
      if (!std::isfinite(v)) c.fail(key, "must be finite numbers", format_vec(g.data(), 4));
    if (g[0] == g[2] && g[1] == g[3]) c.fail(key, "a wall segment needs two distinct ends", format_vec(g.data(), 4));
  }
  for (std::size_t k = 0; k < m.polygons.size(); ++k) {
    const std::string key = "map.polygons[" + std::to_string(k) + "]";
    if (m.polygons[k].size() < 3)
      c.fail(key, "a polygon needs at least 3 vertices", std::to_string(m.polygons[k].size()) + " vertices");
    for (const auto& p : m.polygons[k])
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
        c.fail(key, "must be finite numbers", format_vec(p.data(), 2));
  }

  // The world builds the map exactly as it will at run time: geometry it cannot build (e.g. a
  // corridor_L shorter than its width + 1 m) is a scenario error now, not a crash later.
  if (!outdoor) {
    try {
      (void)sim::build_map(m.builtin, m.width, m.length, m.segments, m.polygons);
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();  // "map <field>: <what>"
      std::string key = "map";
      for (const auto& [word, k] : {std::pair<const char*, const char*>{"map width", "map.width"},
                                    {"map length", "map.length"},
                                    {"map builtin", "map.builtin"},
                                    {"map segment", "map.segments"},
                                    {"map polygon", "map.polygons"}})
        if (msg.rfind(word, 0) == 0) key = k;
      const auto colon = msg.find(": ");
      c.fail(key, "the map cannot be built: " + (colon == std::string::npos ? msg : msg.substr(colon + 2)), "");
    }
  }

  // Random initial states (indoor, 5.4).
  const auto& r = s.random_init;
  if (r.trials < 1) c.fail("random_init.trials", "must be >= 1", std::to_string(r.trials));
  if (r.count < 1) c.fail("random_init.count", "must be >= 1", std::to_string(r.count));
  if (r.area) {
    const auto& a = *r.area;
    for (double v : a)
      if (!std::isfinite(v)) c.fail("random_init.area", "must be finite numbers", format_vec(a.data(), 4));
    if (!(a[0] < a[2] && a[1] < a[3]))
      c.fail("random_init.area", "must be [n_min, e_min, n_max, e_max] with n_min < n_max and e_min < e_max",
             format_vec(a.data(), 4));
  }
  if (r.enabled) {
    if (!r.area && m.builtin.empty())
      c.fail("random_init.area", "needed when there is no built-in map to take the start area from", "none");
    if (r.count != s.agents_count())
      c.fail("random_init.count", "must equal the number of agents (" + std::to_string(s.agents_count()) + ")",
             std::to_string(r.count));
    for (std::size_t k = 0; k < s.agents.size(); ++k)
      if (s.agents[k].id != s.agents[0].id + k)
        c.fail("agents", "with random_init the agent ids are first_id, first_id+1, ... in order",
               std::to_string(s.agents[k].id));
  }

  // Faults.
  for (std::size_t k = 0; k < s.faults.size(); ++k) {
    const auto& f = s.faults[k];
    const std::string base = "faults[" + std::to_string(k) + "]";
    c.finite(base + ".t", f.t);
    if (f.t < 0.0 || f.t > s.duration)
      c.fail(base + ".t", "must be in [0, duration = " + format_double(s.duration) + "]", format_double(f.t));
    if (ids.count(f.agent) == 0) c.fail(base + ".agent", "no agent has this id", std::to_string(f.agent));
    if (f.kind != "kill" && f.kind != "pause" && f.kind != "partition")
      c.fail(base + ".kind", "unknown fault kind; expected kill, pause or partition", f.kind);
    if (f.kind == "partition") {
      if (!outdoor)
        c.fail(base + ".kind", "partition faults are outdoor only (the indoor runner has no channel model)", f.kind);
      std::set<core::AgentId> g;
      for (std::size_t gi = 0; gi < f.group.size(); ++gi) {
        const std::string key = base + ".agents[" + std::to_string(gi) + "]";
        if (ids.count(f.group[gi]) == 0) c.fail(key, "no agent has this id", std::to_string(f.group[gi]));
        if (!g.insert(f.group[gi]).second) c.fail(key, "listed twice", std::to_string(f.group[gi]));
      }
      if (f.group.empty()) c.fail(base + ".agents", "a partition needs at least one agent", "[]");
      if (g.size() >= ids.size())
        c.fail(base + ".agents", "a partition must leave at least one agent on the other side",
               std::to_string(g.size()) + " of " + std::to_string(ids.size()));
      if (!(std::isfinite(f.duration) && f.duration > 0.0))
        c.fail(base + ".duration", "must be finite and > 0 s", format_double(f.duration));
    } else if (!f.group.empty()) {
      c.fail(base + ".agents", "only a partition has a group", std::to_string(f.group.size()) + " agents");
    }
    if (f.kind == "pause") {
      if (!outdoor) c.fail(base + ".kind", "pause faults are outdoor only", f.kind);
      if (!(std::isfinite(f.duration) && f.duration > 0.0))
        c.fail(base + ".duration", "must be finite and > 0 s", format_double(f.duration));
    } else if (f.kind != "partition" && f.duration != 0.0) {
      c.fail(base + ".duration", "only a pause or a partition has a duration", format_double(f.duration));
    }
  }
}

}  // namespace detail

void validate(const Scenario& s) {
  detail::Origin origin;
  origin.file = s.source.empty() ? std::string("<scenario>") : s.source;
  detail::validate_impl(s, origin);
}

void check_run_folder_size(const Scenario& s) {
  constexpr double kBytesPerRow = 150.0;  // a ticks.csv row of %.17g numbers, about
  const double rows = (std::ceil(s.duration / s.Ts()) + 1.0) * static_cast<double>(s.agents.size());
  if (rows <= kMaxRunFolderRows) return;
  throw ScenarioError(s.source.empty() ? std::string("<scenario>") : s.source, 0, "duration",
                      "a run folder of (duration / Ts + 1) x " + std::to_string(s.agents.size()) +
                          " agents = " + detail::format_double(rows) + " rows of ticks.csv (about " +
                          detail::format_double(std::round(rows * kBytesPerRow / 1e9)) + " GB); at most " +
                          detail::format_double(kMaxRunFolderRows) +
                          " rows per run folder (docs/SCENARIO.md \"Limits\"): shorten the run or fly fewer agents",
                      detail::format_double(s.duration));
}

}  // namespace swarmnav::scenario
