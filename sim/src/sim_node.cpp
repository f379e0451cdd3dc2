#include "swarmnav/sim/sim_node.hpp"

#include "swarmnav/core/version.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmnav::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

const MissionConfig& checked(const MissionConfig& m) {
  if (m.ids.size() < 2)
    throw std::invalid_argument("mission: at least 2 agents are needed (got " + std::to_string(m.ids.size()) + ")");
  if (m.ids.size() != m.homes_o.size()) throw std::invalid_argument("mission: ids and homes_o differ in size");
  if (std::find(m.ids.begin(), m.ids.end(), m.leader) == m.ids.end())
    throw std::invalid_argument("mission: leader " + std::to_string(m.leader) + " is not among the agents");
  if (!(m.duration > 0.0) || !std::isfinite(m.duration))
    throw std::invalid_argument("mission: duration must be > 0 (got " + std::to_string(m.duration) + ")");
  if (m.waypoints_o.empty()) throw std::invalid_argument("mission: waypoints_o is empty");
  if (!std::is_sorted(m.ids.begin(), m.ids.end()))
    throw std::invalid_argument("mission: ids must be in increasing order");
  return m;
}

OutdoorMetricsConfig metrics_config(const MissionConfig& m) {
  OutdoorMetricsConfig c;
  c.ids = m.ids;
  c.leader = m.leader;
  c.waypoints = m.waypoints_o.size();
  c.d_r = m.outdoor.d_r;
  c.alpha_rad = m.outdoor.alpha_deg * kPi / 180.0;
  c.d_q = m.outdoor.d_q;
  c.Ts = m.outdoor.Ts;
  c.failover = m.outdoor.failover == agent::Failover::Elect && !m.faults.empty();
  return c;
}

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

node::AgentNodeConfig agent_node_config(const MissionConfig& m, AgentId id) {
  if (std::find(m.ids.begin(), m.ids.end(), id) == m.ids.end())
    throw std::invalid_argument("mission: agent " + std::to_string(id) + " is not among the agents");
  node::AgentNodeConfig c;
  c.agent.id = id;
  c.agent.swarm_id = m.swarm_id;
  c.agent.is_leader = id == m.leader;
  // Every agent holds the mission path when it may take the lead (failover elect).
  if (c.agent.is_leader || m.outdoor.failover == agent::Failover::Elect) c.agent.waypoints_o = m.waypoints_o;
  c.agent.params = m.outdoor;
  c.channel = m.channel;
  c.seed = m.seed;
  // Partition faults: the receiver drops what crosses them (transport::Partition).
  for (const auto& f : m.faults)
    if (f.kind == "partition") c.partitions.push_back({fault_tick(m, f.t), fault_tick(m, f.t + f.duration), f.group});
  for (const auto& p : pause_windows(m))
    if (p.agent == id) c.pauses.push_back(p);
  return c;
}

std::uint64_t fault_tick(const MissionConfig& m, double t) {
  return static_cast<std::uint64_t>(std::max(0.0, std::ceil(t / m.outdoor.Ts - 1e-9)));
}

std::vector<transport::Pause> pause_windows(const MissionConfig& m) {
  std::vector<transport::Pause> out;
  for (const auto& f : m.faults)
    if (f.kind == "pause") out.push_back({f.agent, fault_tick(m, f.t), fault_tick(m, f.t + f.duration)});
  return out;
}

SimNode::SimNode(const MissionConfig& m, transport::Bus& bus, const std::string& out_dir)
    : m_(checked(m)),
      bus_(bus),
      world_(m.ids, m.homes_o, World3DParams{m.outdoor.Ts, m.outdoor.u_sat, 0.5, 0.0}, m.on_failure, m.vehicle),
      noise_(m.noise, m.seed),
      metrics_(metrics_config(m)),
      state_(m.ids.size(), TaskState::Init),
      finished_(m.ids.size(), false),
      paused_until_(m.ids.size(), -1.0) {
  for (const auto& f : m_.faults) {
    if (world_.index_of(f.agent) == world_.size())
      throw std::invalid_argument("mission: fault names unknown agent " + std::to_string(f.agent));
    if (f.kind != "kill" && f.kind != "pause" && f.kind != "partition")
      throw std::invalid_argument("mission: unknown fault kind '" + f.kind + "'");
    if ((f.kind == "pause" || f.kind == "partition") && !(std::isfinite(f.duration) && f.duration > 0.0))
      throw std::invalid_argument("mission: " + f.kind + " of agent " + std::to_string(f.agent) +
                                  " needs a duration > 0 (got " + std::to_string(f.duration) + ")");
    for (AgentId g : f.group)
      if (world_.index_of(g) == world_.size())
        throw std::invalid_argument("mission: partition names unknown agent " + std::to_string(g));
  }
  std::stable_sort(m_.faults.begin(), m_.faults.end(),
                   [](const FaultConfig& a, const FaultConfig& b) { return a.t < b.t; });
  for (std::size_t i = 0; i < m_.ids.size(); ++i)
    if (m_.ids[i] == m_.leader) state_[i] = TaskState::Lead;
  if (!out_dir.empty()) {
    writer_ = std::make_unique<RunWriter>(out_dir);
    writer_->write_text("scenario.yaml", m_.scenario_yaml);
    nlohmann::json meta;
    meta["mode"] = "outdoor";
    meta["swarmnav_version"] = core::version();
    meta["git_commit"] = core::git_commit();
    meta["clock"] = m_.clock;
    meta["name"] = m_.name;
    meta["Ts"] = m_.outdoor.Ts;
    meta["agents"] = m_.ids;
    meta["leader"] = m_.leader;
    meta["homes"] = nlohmann::json::array();
    for (const auto& h : m_.homes_o) meta["homes"].push_back(vec(h));
    meta["waypoints"] = nlohmann::json::array();
    for (const auto& w : m_.waypoints_o) meta["waypoints"].push_back(vec(w));
    meta["walls"] = nlohmann::json::array();
    const auto& p = m_.outdoor;
    meta["params"] = {{"d_q", p.d_q},
                      {"d_i", p.d_i},
                      {"d_c", p.d_c},
                      {"d_r", p.d_r},
                      {"alpha_deg", p.alpha_deg},
                      {"u_sat", p.u_sat},
                      {"v_sat", p.v_sat},
                      {"eps_r", p.eps_r},
                      {"delta_w_th", p.delta_w_th},
                      {"T_msg", p.T_msg},
                      {"T_ini", p.T_ini},
                      {"T_fol", p.T_fol},
                      {"T_led", p.T_led},
                      {"T_del", p.T_del},
                      {"T_for", p.T_for},
                      {"T_end", p.T_end},
                      {"tau_com", m_.channel.tau_com},
                      {"d_com", m_.channel.d_com},
                      {"loss", m_.channel.loss}};
    // Only when not the defaults, so that a run with default keys writes the same bytes as before.
    if (m_.vehicle.kind == Vehicle::Quadrotor) meta["vehicle"] = "quadrotor";
    if (m_.noise.active()) {
      const auto axes = [](const AxisNoise& a) {
        return nlohmann::json{{"sigma", vec(a.sigma)}, {"bias", vec(a.bias)}, {"scale", vec(a.scale)}};
      };
      meta["noise"] = {{"position", axes(m_.noise.position)}, {"velocity", axes(m_.noise.velocity)}};
    }
    meta["duration"] = m_.duration;
    meta["seed"] = m_.seed;
    writer_->write_json("meta.json", meta);
  }
}

std::size_t SimNode::alive_count() const {
  std::size_t n = 0;
  for (const auto& b : world_.bodies()) n += b.alive ? 1 : 0;
  return n;
}

void SimNode::record_event(const core::RunEvent& e) { pending_events_.push_back(e); }

void SimNode::apply_faults() {
  const double tk = t();
  for (std::size_t i = 0; i < paused_until_.size(); ++i)  // pauses that end now: answers again from this tick
    if (paused_until_[i] >= 0.0 && tk + 1e-9 >= paused_until_[i]) {
      paused_until_[i] = -1.0;
      if (world_.bodies()[i].alive) record_event({tk, world_.bodies()[i].id, "resumed", "end of pause"});
    }
  while (next_fault_ < m_.faults.size() && m_.faults[next_fault_].t <= tk + 1e-9) {
    const FaultConfig& f = m_.faults[next_fault_++];
    const std::size_t i = world_.index_of(f.agent);
    if (f.kind == "partition") {  // applied by the agents' receiver channels (agent_node_config)
      std::string g;
      for (AgentId a : f.group) g += (g.empty() ? "" : " ") + std::to_string(a);
      record_event({tk, 0, "partition",
                    "agents {" + g + "} cut from the others for " + std::to_string(f.duration) +
                        " s, until t=" + std::to_string(f.t + f.duration)});
      continue;
    }
    if (f.kind == "pause") {
      if (i < world_.size() && world_.bodies()[i].alive) {
        paused_until_[i] = std::max(paused_until_[i], f.t + f.duration);
        answers_.erase(f.agent);
        record_event(
            {tk, f.agent, "paused", "fault pause of " + std::to_string(f.duration) + " s at t=" + std::to_string(f.t)});
      }
      continue;
    }
    if (i < world_.size() && world_.bodies()[i].alive) {
      world_.kill(i);
      record_event({tk, f.agent, "killed", "fault " + f.kind + " at t=" + std::to_string(f.t)});
    }
  }
}

void SimNode::publish_tick() {
  core::Tick tick;
  tick.k = k_;
  tick.t = t();
  for (const auto& b : world_.bodies()) {
    if (!b.alive) continue;
    tick.alive.push_back(b.id);
    core::AgentState s;
    s.id = b.id;
    s.tick = k_;
    s.t = tick.t;
    if (m_.noise.active()) {
      s.r_o = noise_.position(b.id, k_, b.r_o);
      s.v_o = noise_.velocity(b.id, k_, b.v_o);
    } else {
      s.r_o = b.r_o;
      s.v_o = b.v_o;
    }
    bus_.publish_state(s);
  }
  if (m_.outdoor.proximity_range > 0.0) publish_proximity();
  std::sort(tick.alive.begin(), tick.alive.end());
  bus_.publish_tick(tick);
}

void SimNode::publish_proximity() {
  // Proximity sensing (OutdoorParams::proximity_range, docs/FIDELITY.md "Proximity sensing"): every
  // vehicle of the world, live or failed, within the range of a live agent, from the true states
  // (a range sensor measures the relative position; the estimate noise is the agent's own state's).
  // All pairs: O(N^2) per tick, small beside the agents' steps at the sizes it is used at.
  const double range2 = m_.outdoor.proximity_range * m_.outdoor.proximity_range;
  const auto& bodies = world_.bodies();
  for (const auto& b : bodies) {
    if (!b.alive) continue;
    core::Perception p;
    p.id = b.id;
    p.tick = k_;
    for (const auto& o : bodies) {
      if (o.id == b.id) continue;
      const Vec3 d = o.r_o - b.r_o;
      if (d.squaredNorm() <= range2) p.agents.push_back({o.id, d.head<2>(), d.z()});
    }
    std::sort(p.agents.begin(), p.agents.end(),
              [](const core::SensedAgent& x, const core::SensedAgent& y) { return x.id < y.id; });
    bus_.publish_perception(p);
  }
}

void SimNode::start() {
  if (started_) return;
  started_ = true;
  apply_faults();
  publish_tick();
}

void SimNode::fail_agent(AgentId id, const std::string& reason) {
  const std::size_t i = world_.index_of(id);
  if (i == world_.size() || !world_.bodies()[i].alive) return;
  world_.kill(i);
  answers_.erase(id);
  record_event({t(), id, "failed", reason});
}

bool SimNode::paused(AgentId id) const {
  const std::size_t i = world_.index_of(id);
  return i < world_.size() && t() + 1e-9 < paused_until_[i];
}

std::vector<AgentId> SimNode::waiting_for() const {
  std::vector<AgentId> w;
  for (const auto& b : world_.bodies())
    if (b.alive && !answers_.count(b.id) && !paused(b.id)) w.push_back(b.id);
  return w;
}

bool SimNode::poll() {
  if (!started_ || done_) return false;
  cmd_buf_.clear();
  ev_buf_.clear();
  bus_.take_commands(cmd_buf_);
  bus_.take_events(ev_buf_);
  for (auto& e : ev_buf_) record_event(e);
  for (const auto& c : cmd_buf_) {
    if (c.tick != k_) continue;  // stale (or from a future tick: impossible in lockstep)
    const std::size_t i = world_.index_of(c.id);
    if (i == world_.size() || !world_.bodies()[i].alive || paused(c.id)) continue;
    answers_[c.id] = c;
  }
  if (!waiting_for().empty()) return false;
  complete_tick();
  return true;
}

void SimNode::step_realtime() {
  if (!started_ || done_) return;
  cmd_buf_.clear();
  ev_buf_.clear();
  bus_.take_commands(cmd_buf_);
  bus_.take_events(ev_buf_);
  for (auto& e : ev_buf_) {
    if (e.kind == "missed_period") ++agent_missed_[e.id];
    record_event(e);
  }
  for (const auto& c : cmd_buf_) {
    auto it = latest_.find(c.id);
    if (it == latest_.end() || c.tick >= it->second.tick) latest_[c.id] = c;
  }
  answers_.clear();
  for (const auto& b : world_.bodies()) {
    if (!b.alive) continue;
    if (paused(b.id)) {
      // Frozen: no command is held (the vehicle brakes to a hover in complete_tick, as in lockstep);
      // after the pause the next command it sends is the first one used.
      latest_.erase(b.id);
      continue;
    }
    auto it = latest_.find(b.id);
    if (it != latest_.end()) answers_[b.id] = it->second;  // zero-order hold
  }
  complete_tick();
}

void SimNode::complete_tick() {
  const std::size_t n = world_.size();
  std::vector<Vec3> u(n, Vec3::Zero());
  std::vector<AgentSample> samples(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Body& b = world_.bodies()[i];
    auto it = answers_.find(b.id);
    if (it != answers_.end()) {
      u[i] = it->second.u_o;
      for (int a = 0; a < 3; ++a)
        u[i][a] = std::isfinite(u[i][a]) ? std::clamp(u[i][a], -world_.params().u_max, world_.params().u_max) : 0.0;
      state_[i] = it->second.state;
      finished_[i] = it->second.finished;
    } else if (b.alive && paused(b.id)) {
      // Frozen: without commands the vehicle brakes to a hover and holds there (u = -v/Ts within
      // u_max: stopped after v/u_max, at most v^2/(2 u_max) further on).
      for (int a = 0; a < 3; ++a)
        u[i][a] = std::clamp(-b.v_o[a] / m_.outdoor.Ts, -world_.params().u_max, world_.params().u_max);
    }
    samples[i] = {b.r_o, state_[i], b.alive, b.alive || !b.landed, finished_[i]};
  }
  metrics_.on_tick(k_, t(), samples);
  // Events of this tick in a bus-independent order: by time, then agent id, publication order kept.
  std::stable_sort(
      pending_events_.begin(), pending_events_.end(),
      [](const core::RunEvent& a, const core::RunEvent& b) { return a.t < b.t || (a.t == b.t && a.id < b.id); });
  for (const auto& e : pending_events_) metrics_.on_event(e);
  if (writer_) {
    for (std::size_t i = 0; i < n; ++i) {
      const Body& b = world_.bodies()[i];
      TickRow r;
      r.tick = k_;
      r.t = t();
      r.id = b.id;
      r.state = core::to_string(state_[i]);
      r.alive = b.alive;
      r.r_o = b.r_o;
      r.v_o = b.v_o;
      r.u_o = b.alive ? u[i] : Vec3::Zero();
      writer_->tick_row(r);
      if (const Quadrotor* q = world_.quadrotor(i)) {
        const QuadrotorState& x = q->state();
        const Vec3 ypr = Quadrotor::euler_zyx(x.q_ob.toRotationMatrix());
        VehicleRow v;
        v.tick = k_;
        v.t = r.t;
        v.id = b.id;
        v.yaw = ypr[0], v.pitch = ypr[1], v.roll = ypr[2];
        v.thrust = q->params().k_T * x.rotor.squaredNorm();
        for (int m = 0; m < 4; ++m) v.rotor[m] = x.rotor[m];
        writer_->vehicle_row(v);
      }
    }
    for (const auto& e : pending_events_) writer_->event(e);
    if (k_ % 10 == 0) writer_->flush();
  }
  pending_events_.clear();

  std::size_t live = 0;
  bool all_finished = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (!world_.bodies()[i].alive) continue;
    ++live;
    if (!finished_[i]) all_finished = false;
  }
  if (live == 0 || all_finished) {
    done_ = true;
  } else if (t() + 1e-9 >= m_.duration) {
    done_ = true;
    timed_out_ = true;
    if (writer_) writer_->event({t(), 0, "timeout", "time limit reached"});
  }
  answers_.clear();
  if (done_) {
    if (writer_) writer_->flush();
    return;
  }
  world_.step(u);
  ++k_;
  apply_faults();
  publish_tick();
}

nlohmann::json SimNode::finish(double wall_time) {
  nlohmann::json s = metrics_.summary(timed_out_);
  s["agents"] = m_.ids.size();
  s["leader"] = m_.leader;
  s["alive_at_end"] = alive_count();
  s["wall_time"] = wall_time;
  s["real_time_factor"] =
      wall_time > 0.0 ? nlohmann::json(s["sim_time"].get<double>() / wall_time) : nlohmann::json(nullptr);
  for (const auto& [key, value] : extra_summary_.items()) s[key] = value;
  if (writer_) {
    writer_->flush();
    writer_->write_json("summary.json", s);
  }
  return s;
}

}  // namespace swarmnav::sim
