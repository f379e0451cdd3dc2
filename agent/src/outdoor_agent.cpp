#include "swarmnav/agent/outdoor_agent.hpp"

#include "swarmnav/agent/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* field, double value, const char* what) {
  if (!ok) {
    std::ostringstream os;
    os << "OutdoorAgent: " << field << " " << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}

void validate_params(const OutdoorParams& p) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(pos(p.Ts), "Ts", p.Ts, "must be finite and > 0");
  require(pos(p.d_q), "d_q", p.d_q, "must be finite and > 0");
  require(pos(p.d_c) && p.d_c > p.d_q, "d_c", p.d_c, "must be finite and > d_q");
  require(pos(p.d_r) && p.d_r > p.d_c, "d_r", p.d_r, "must be finite and > d_c");
  require(std::isfinite(p.alpha_deg) && std::abs(p.alpha_deg) <= 180.0, "alpha_deg", p.alpha_deg,
          "must be in [-180, 180]");
  require(pos(p.u_sat), "u_sat", p.u_sat, "must be finite and > 0");
  require(pos(p.v_sat), "v_sat", p.v_sat, "must be finite and > 0");
  require(pos(p.eps_r), "eps_r", p.eps_r, "must be finite and > 0");
  require(pos(p.delta_w_th), "delta_w_th", p.delta_w_th, "must be finite and > 0");
  require(pos(p.T_msg), "T_msg", p.T_msg, "must be finite and > 0");
  require(pos(p.T_ini), "T_ini", p.T_ini, "must be finite and > 0");
  require(pos(p.T_fol), "T_fol", p.T_fol, "must be finite and > 0");
  require(pos(p.T_led), "T_led", p.T_led, "must be finite and > 0");
  require(pos(p.T_del), "T_del", p.T_del, "must be finite and > 0");
  require(pos(p.T_for), "T_for", p.T_for, "must be finite and > 0");
  require(pos(p.T_end), "T_end", p.T_end, "must be finite and > 0");
  require(p.failover == Failover::None || p.failover == Failover::Elect, "failover", static_cast<double>(p.failover),
          "must be None or Elect");
  require(p.lost_vehicles == LostVehicles::Forget || p.lost_vehicles == LostVehicles::Obstacle, "lost_vehicles",
          static_cast<double>(p.lost_vehicles), "must be Forget or Obstacle");
  require(std::isfinite(p.proximity_range) && p.proximity_range >= 0.0, "proximity_range", p.proximity_range,
          "must be finite and >= 0");
  if (p.failover == Failover::Elect)
    require(pos(p.T_elect) && p.T_elect > p.T_msg && p.T_elect < p.T_fol, "T_elect", p.T_elect,
            "must be in (T_msg, T_fol) with failover elect");
}

const OutdoorAgentConfig& validated(const OutdoorAgentConfig& c) {
  validate_params(c.params);
  if (c.is_leader) {
    if (c.waypoints_o.empty())
      throw std::invalid_argument("OutdoorAgent: waypoints_o must not be empty for the leader");
  }
  for (std::size_t i = 0; i < c.waypoints_o.size(); ++i)
    if (!c.waypoints_o[i].allFinite())
      throw std::invalid_argument("OutdoorAgent: waypoints_o[" + std::to_string(i) + "] is not finite");
  return c;
}

// "Stop (i.e. velocity limiter set to zero)" (4.3.1) is the u~ = -K_lim v case of (3.45), taken when
// v_lim <= eps_lim. control.hpp sends v_lim == eps_lim to the switching cases, so with the noise-free
// eps_lim = 0 a zero limit would not hold the agent (u = max(u_inf, -K_lim v) lets it accelerate
// from rest). A floor of 1e-9 m/s on eps_lim makes v_lim = 0 the hold case, nothing else changes
// (the agent only ever asks for 0 or no limit).
constexpr double kStopLimit = 1e-9;  // m/s

ControlGains with_stop_limit(ControlGains g) {
  if (!(g.limiter.eps_lim > kStopLimit)) g.limiter.eps_lim = kStopLimit;
  return g;
}

}  // namespace

const char* to_string(Failover f) { return f == Failover::Elect ? "elect" : "none"; }
const char* to_string(LostVehicles l) { return l == LostVehicles::Obstacle ? "obstacle" : "forget"; }

OutdoorAgent::OutdoorAgent(const OutdoorAgentConfig& config)
    : cfg_(validated(config)),
      apf_{config.params.d_c, config.params.v_sat, config.params.eps_r},
      gains_(with_stop_limit(synthesize_gains(config.params.control, config.params.Ts))),
      pos_{PositionController(gains_.position, gains_.limiter), PositionController(gains_.position, gains_.limiter),
           PositionController(gains_.position, gains_.limiter)},
      vel_{VelocityController(gains_.velocity), VelocityController(gains_.velocity)},
      trk_{TrackerController(gains_.tracker, gains_.limiter), TrackerController(gains_.tracker, gains_.limiter),
           TrackerController(gains_.tracker, gains_.limiter)},
      map_(config.params.T_msg) {
  leading_ = cfg_.is_leader;
  state_ = cfg_.is_leader ? TaskState::Lead : TaskState::Init;
}

void OutdoorAgent::set_state(TaskState s, AgentOutput& out) {
  if (s == state_) return;
  state_ = s;
  out.events.push_back({"state", core::to_string(s)});
}

namespace {
// Bumpless start of a law: the integrator is set to its equilibrium for the current state, i.e. the
// value for which u_inf = 0 with the reference equal to the current state. The thesis' laws feed back
// r (3.29) and v (3.23), not the error, so with x_I = 0 an agent at rest at r != 0 would get
// u_inf = (K_F - K_P) r. Equivalently: the law runs in coordinates whose origin is where the agent
// was when the law started, as in the step responses of 3.2.3-3.2.4 (which start at rest from 0).
double position_equilibrium(const PositionGains& g, double r) {
  return g.K_I != 0.0 ? (g.K_F - g.K_P) * r / g.K_I : 0.0;
}
double velocity_equilibrium(const VelocityGains& g, double v) {
  return g.K_I != 0.0 ? (g.K_F - g.K_P) * v / g.K_I : 0.0;
}
}  // namespace

void OutdoorAgent::switch_law(Law law, const core::AgentState& own) {
  if (law == law_) return;
  // A new law starts from its equilibrium integrator (bumpless), except the vertical position law,
  // which is the same law in APF velocity mode and in 3D position mode (only its reference changes
  // at 4.27) and keeps its integrator.
  const bool keep_z =
      (law_ == Law::ApfVelocity && law == Law::Position) || (law_ == Law::Position && law == Law::ApfVelocity);
  const bool finite = own.r_o.allFinite() && own.v_o.allFinite();
  auto reset_pos = [&](int a) { pos_[a].reset(finite ? position_equilibrium(gains_.position, own.r_o[a]) : 0.0); };
  switch (law) {
    case Law::Position:
      reset_pos(0);
      reset_pos(1);
      if (!keep_z) reset_pos(2);
      break;
    case Law::ApfVelocity:
      for (int a = 0; a < 2; ++a) vel_[a].reset(finite ? velocity_equilibrium(gains_.velocity, own.v_o[a]) : 0.0);
      if (!keep_z) reset_pos(2);
      break;
    case Law::Tracker:
      for (auto& c : trk_) c.reset();  // equilibrium of (3.41) at zero error is x_I = 0
      break;
    case Law::None:
      break;
  }
  law_ = law;
}

Vec3 OutdoorAgent::law_position(const core::AgentState& own, const Vec3& r_ref, double v_lim) {
  return law_position(own, r_ref, v_lim, v_lim);
}

Vec3 OutdoorAgent::law_position(const core::AgentState& own, const Vec3& r_ref, double v_lim_h, double v_lim_z) {
  switch_law(Law::Position, own);
  Vec3 u;
  for (int a = 0; a < 3; ++a)
    u[a] = pos_[a].step(own.r_o[a], own.v_o[a], r_ref[a], cfg_.params.u_sat, a < 2 ? v_lim_h : v_lim_z);
  return u;
}

Vec3 OutdoorAgent::law_apf(const core::AgentState& own, const Vec3& target, AgentOutput& out, bool& arrived) {
  obstacles_buf_.clear();
  for (const auto& [id, e] : lost_) obstacles_buf_.push_back(e.r_o);  // lost vehicles (v_obs)
  const ApfReference ref = apf_step(cfg_.id, own.r_o, target, neighbours(), apf_, obstacles_buf_);
  arrived = ref.arrived;
  out.has_target = true;
  out.target_o = target;
  if (ref.mode == ApfReference::Mode::Position) return law_position(own, ref.r_bar_o, kUnbounded);  // (4.27)
  switch_law(Law::ApfVelocity, own);
  // Horizontal: velocity law (3.23) on the APF reference; vertical: position law on the flight level.
  Vec3 u;
  u.x() = vel_[0].step(own.v_o.x(), ref.v_bar_o.x(), cfg_.params.u_sat);
  u.y() = vel_[1].step(own.v_o.y(), ref.v_bar_o.y(), cfg_.params.u_sat);
  u.z() = pos_[2].step(own.r_o.z(), own.v_o.z(), ref.r_bar_o.z(), cfg_.params.u_sat, kUnbounded);
  return u;
}

Vec3 OutdoorAgent::law_tracker(const core::AgentState& own, const Vec3& r_ref, const Vec3& v_ref, const Vec3& u_ref) {
  switch_law(Law::Tracker, own);
  Vec3 u;
  for (int a = 0; a < 3; ++a)
    u[a] = trk_[a].step(own.r_o[a], own.v_o[a], r_ref[a], v_ref[a], u_ref[a], cfg_.params.u_sat, kUnbounded);
  return u;
}

std::vector<Neighbour> OutdoorAgent::neighbours() const {
  std::vector<Neighbour> n;
  n.reserve(map_.size());
  for (const auto& [id, e] : map_.entries())
    if (id != cfg_.id) n.push_back({id, e.r_o});
  return n;
}

void OutdoorAgent::update_lost(const std::vector<core::SwarmEntry>& expired) {
  if (cfg_.params.lost_vehicles != LostVehicles::Obstacle) return;
  for (const auto& e : expired) {
    auto it = lost_.find(e.agent_id);
    if (it == lost_.end() || e.seq >= it->second.seq) lost_[e.agent_id] = e;  // the newest known position
  }
  // Heard again (an entry of it in the map): not lost.
  for (auto it = lost_.begin(); it != lost_.end();) it = map_.find(it->first) ? lost_.erase(it) : std::next(it);
}

void OutdoorAgent::sense(const core::AgentState& own, const std::vector<core::SensedAgent>& sensed, double t) {
  const double range = cfg_.params.proximity_range;
  if (!(range > 0.0) || cfg_.params.lost_vehicles != LostVehicles::Obstacle) return;
  auto is_sensed = [&](AgentId id) {
    return std::any_of(sensed.begin(), sensed.end(), [id](const core::SensedAgent& s) { return s.id == id; });
  };
  // Not where it was: a lost vehicle whose last known position is within the range but that is not
  // sensed has moved away (or landed out of range); what is not sensed within the range is not there.
  for (auto it = lost_.begin(); it != lost_.end();)
    it = (it->second.r_o - own.r_o).norm() < range && !is_sensed(it->first) ? lost_.erase(it) : std::next(it);
  // A sensed vehicle that the map does not hold (cut off by a partition, failed, never heard): an
  // obstacle at its sensed position, r_j = r_i + r_ji (own estimate plus the relative position).
  for (const auto& s : sensed) {
    if (s.id == cfg_.id || map_.find(s.id)) continue;
    core::SwarmEntry& e = lost_[s.id];
    e.agent_id = s.id;
    e.stamp = t;
    e.r_o = own.r_o + Vec3(s.r_rel.x(), s.r_rel.y(), s.down_rel);
    e.v_o = Vec3::Zero();  // not sensed; the obstacle rules use positions only
  }
}

namespace {
// Pass-over look-ahead: an agent starts to climb over a lost vehicle in its way when it is within
// 2 d_c + its speed times this time (s): at the 1.65 m/s the default mission flies at, 6.6 m, about
// the 2 s the tracker (3.41, omega_t = 1.5 rad/s) takes to climb most of d_c. swarmnav.
constexpr double kPassLook = 2.0;  // s
}  // namespace

std::optional<double> OutdoorAgent::pass_over(const Vec3& r, const Vec2& dir, double speed, double level_z) {
  const double d_c = cfg_.params.d_c;
  std::optional<double> z;
  std::set<AgentId> now;
  // live: a vehicle being passed over that is heard again (a paused agent thawed, a partition
  // healed). While it is below (within d_c horizontally) it may climb (back in FORM it flies to the
  // flight level, d_c above its level): the agent stays d_c above its live position, whatever its
  // level, until it is no longer below. Dropping the pass the moment it is heard again made the
  // agent descend onto it as it climbed (both collisions of the 5 s pause campaign in one process,
  // docs/RELIABILITY.md). Only while below: ahead on the way it is an agent like the others again
  // (a follower back in its slot ahead of the leader would otherwise hold the leader up for ever,
  // tracking the altitude the leader climbs to over it).
  auto consider = [&](AgentId id, const Vec3& g, bool live) {
    if (!live && !(std::abs(g.z() - level_z) < 2.0 / 3.0 * d_c)) return;  // not on the agent's level (F_i, 4.3.3)
    const Vec2 d = g.head<2>() - r.head<2>();
    const double dh = d.norm();
    const double lateral = std::abs(dir.x() * d.y() - dir.y() * d.x());
    const bool ahead = dir.dot(d) > 0.0 && lateral < d_c;  // its way passes within d_c of the vehicle
    const bool enter = dh < d_c || (!live && ahead && dh < 2.0 * d_c + speed * kPassLook);
    // Once passing, until the vehicle is behind or off the way (within 4 d_r: the path ahead).
    const bool keep = !live && passing_.count(id) && ahead && dh < 4.0 * cfg_.params.d_r;
    if (!(enter || keep)) return;
    now.insert(id);
    const double zi = g.z() - d_c;  // NED: d_c above it
    z = z ? std::min(*z, zi) : zi;
  };
  for (const auto& [id, g] : lost_) consider(id, g.r_o, false);
  for (AgentId id : passing_)
    if (!lost_.count(id))
      if (const core::SwarmEntry* e = map_.find(id)) consider(id, e->r_o, true);
  passing_.swap(now);
  return z;
}

bool OutdoorAgent::in_formation_column(const Vec3& g, double level_z) const {
  const double d_c = cfg_.params.d_c;
  const double band = 2.0 / 3.0 * d_c;                            // F_i of 4.3.3
  return g.z() < level_z + band && g.z() > level_z - d_c - band;  // NED: from the level up to the flight level
}

AgentOutput OutdoorAgent::step(const core::AgentState& own, const std::vector<core::SwarmEntry>& received, double t) {
  static const std::vector<core::SensedAgent> kNothingSensed;
  return step(own, received, kNothingSensed, t);
}

AgentOutput OutdoorAgent::step(const core::AgentState& own, const std::vector<core::SwarmEntry>& received,
                               const std::vector<core::SensedAgent>& sensed, double t) {
  AgentOutput out;
  if (!started_) {
    started_ = true;
    t_start_ = t;
    t_phase_ = t;
    t_composition_ = t;
    t_followers_seen_ = t;
    home_o_ = own.r_o;  // 4.3.1: records and maintains its initial position
    hold_o_ = own.r_o;
    wait_o_ = own.r_o;
  } else if (t - t_last_step_ > cfg_.params.T_msg) {
    // Back after a freeze longer than T_msg (a paused computer): its map is stale and it has heard
    // nothing meanwhile, so the loss timers restart now: the agent listens again before it elects,
    // stops for a lost leader (T_fol) or aborts for lost followers (T_led).
    t_resumed_ = t;
    t_leader_seen_ = t;
    t_followers_seen_ = t;
    // Its slot has moved on with the formation: a FLOW follower rejoins through FORM (APF on the
    // flight level, slots assigned again, 4.3.2-4.3.3), not with the tracker straight to the slot.
    if (!leading_ && phase_ == Phase::Flow) {
      set_state(TaskState::Form, out);
      phase_ = Phase::Form;
      t_phase_ = t;
      flow_offset_.reset();
      last_target_.reset();
    }
  }
  t_last_step_ = t;
  // Own positions of the last periods (the own row of the assignment, see formation_target).
  own_history_.emplace_back(own.tick, own.r_o.head<2>());
  while (own_history_.size() > kOwnHistory) own_history_.pop_front();
  // Swarm map (4.3.1): newest entry per id, then expiry after T_msg.
  bool composition_changed = false;
  for (const auto& e : received)
    if (e.agent_id != cfg_.id && map_.update(e)) composition_changed = true;
  expired_buf_.clear();
  if (map_.expire(t, &expired_buf_) > 0) composition_changed = true;
  if (composition_changed) t_composition_ = t;
  if (!expired_buf_.empty() || !lost_.empty()) update_lost(expired_buf_);
  if (!sensed.empty() || !lost_.empty()) sense(own, sensed, t);

  // Two leaders (failover): a leader that hears a LEAD entry of a lower id steps back into FORM.
  // Only while it leads (state LEAD): a leader whose path is done (STOP) keeps its stop sequence.
  if (leading_ && state_ == TaskState::Lead && cfg_.params.failover == Failover::Elect) {
    const core::SwarmEntry* lower = lowest_lead();
    if (lower && lower->agent_id < cfg_.id) step_back(*lower, t, out);
    // Two leaders, one of them done: another leader (its entry carries a waypoint) that has
    // finished the path holds at its last waypoint; flying on to it would fly into it. This
    // leader's path is done too: it stops where it is and its followers go home (a partition that
    // heals after the first leader finished; docs/FIDELITY.md "Leader failover").
    else if (const core::SwarmEntry* done = path_done_by_other()) end_path(own, *done, t, out);
  }
  if (leading_) step_leader(own, t, out);
  else step_follower(own, t, out);

  if (!out.u_o.allFinite()) out.u_o = Vec3::Zero();
  out.state = state_;
  out.finished = finished_;
  auto& e = out.entry;
  e.agent_id = cfg_.id;
  e.swarm_id = cfg_.swarm_id;
  e.stamp = t;
  e.seq = own.tick;
  e.state = state_;
  e.r_o = own.r_o;
  e.v_o = own.v_o;
  e.u_o = out.u_o;
  e.rank = -1;
  e.waypoint = leading_ ? static_cast<std::int32_t>(waypoint_) : -1;
  return out;
}

const core::SwarmEntry* OutdoorAgent::lowest_lead() const {
  for (const auto& [id, e] : map_.entries())  // the map is ordered by id
    if (id != cfg_.id && e.swarm_id == cfg_.swarm_id && e.state == TaskState::Lead) return &e;
  return nullptr;
}

void OutdoorAgent::follow(const core::SwarmEntry& leader, double t, AgentOutput& out) {
  leader_id_ = leader.agent_id;
  t_leader_seen_ = t;
  last_leader_entry_ = leader;
  have_leader_entry_ = true;
  out.events.push_back({"leader", std::to_string(leader.agent_id)});
  if (phase_ == Phase::Form || phase_ == Phase::Flow) {
    // New leader: the slots are assigned again around it (4.12), from FORM.
    set_state(TaskState::Form, out);
    phase_ = Phase::Form;
    t_phase_ = t;
    flow_offset_.reset();
    last_target_.reset();
  }
}

void OutdoorAgent::step_back(const core::SwarmEntry& leader, double t, AgentOutput& out) {
  leading_ = false;
  out.events.push_back({"yield", "LEAD entry of " + std::to_string(leader.agent_id)});
  phase_ = Phase::Form;  // follow() keeps FORM and records the leader
  set_state(TaskState::Form, out);
  t_phase_ = t;
  follow(leader, t, out);
}

const core::SwarmEntry* OutdoorAgent::path_done_by_other() const {
  if (cfg_.waypoints_o.empty()) return nullptr;
  const auto last = static_cast<std::int32_t>(cfg_.waypoints_o.size() - 1);
  for (const auto& [id, e] : map_.entries())
    if (id != cfg_.id && e.swarm_id == cfg_.swarm_id && e.state == TaskState::Stop && e.waypoint == last) return &e;
  return nullptr;
}

void OutdoorAgent::end_path(const core::AgentState& own, const core::SwarmEntry& other, double t, AgentOutput& out) {
  out.events.push_back({"path_done", "path done by leader " + std::to_string(other.agent_id)});
  waypoint_ = cfg_.waypoints_o.size() - 1;
  set_state(TaskState::Stop, out);  // stop sequence (Fig 4.3), as at its own last waypoint
  phase_ = Phase::Stop;
  t_phase_ = t;
  hold_o_ = own.r_o;
}

void OutdoorAgent::take_lead(const core::AgentState& own, double t, AgentOutput& out) {
  leading_ = true;
  // Resume the path at the waypoint the lost leader was heading for (its last entry heard).
  const std::int32_t heard = have_leader_entry_ ? last_leader_entry_.waypoint : 0;
  const std::size_t n_wp = cfg_.waypoints_o.size();
  waypoint_ = heard < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(heard), n_wp - 1);
  out.events.push_back({"lead", "after " + (leader_id_ ? std::to_string(*leader_id_) : std::string("?")) +
                                    ", waypoint " + std::to_string(waypoint_ + 1) + "/" + std::to_string(n_wp)});
  set_state(TaskState::Lead, out);
  // The leader's own rules from its `wait` phase (4.3.1): stand still where it is until every
  // follower is FLOW and caught up; T_del, T_for and T_led count from now.
  phase_ = Phase::Wait;
  t_phase_ = t;
  t_in_place_ = t;
  t_followers_seen_ = t;
  wait_o_ = own.r_o;
  reform_until_ = t + cfg_.params.T_msg;
  reformed_.clear();
  formation_reached_ = false;
  ignored_.clear();
  not_flow_since_.clear();
  per_follower_.clear();
  have_eps_ = false;
  delta_w_ = Vec3::Zero();
  eps_w_ = Vec3::Zero();
  flow_offset_.reset();
  last_target_.reset();
  leader_id_.reset();
}

void OutdoorAgent::step_leader(const core::AgentState& own, double t, AgentOutput& out) {
  const OutdoorParams& p = cfg_.params;
  // Followers the leader still waits for: same swarm, not ignored (4.3.1).
  std::vector<const core::SwarmEntry*> followers;
  for (const auto& [id, e] : map_.entries())
    if (id != cfg_.id && e.swarm_id == cfg_.swarm_id && !ignored_.count(id)) followers.push_back(&e);
  if (!followers.empty()) t_followers_seen_ = t;

  auto abort = [&](const std::string& why) {
    out.events.push_back({"aborted", why});
    set_state(TaskState::Stop, out);
    phase_ = Phase::Stop;
    t_phase_ = t;
    hold_o_ = own.r_o;
  };

  if (phase_ == Phase::Init) {
    if (!followers.empty()) {
      phase_ = Phase::Wait;  // initialized: stands still until the followers are in place
      t_phase_ = t;
      t_in_place_ = t;
    } else if (t - t_start_ > p.T_led) {
      abort("no other agent of the swarm after T_led");
    }
  } else if ((phase_ == Phase::Wait || phase_ == Phase::Move) && t - t_followers_seen_ > p.T_led) {
    abort("no follower in the swarm map for T_led");
  }

  if (phase_ == Phase::Wait || phase_ == Phase::Move) {
    // W: followers with state FLOW (4.2); eps_W = barycentre of W - r_N; Delta_W by (4.1).
    Vec3 sum = Vec3::Zero();
    int n_flow = 0;
    bool all_flow = !followers.empty();
    std::map<AgentId, FollowerFilter> filters;
    for (const auto* e : followers) {
      // After a takeover, a follower's FLOW may still be around the lost leader: it counts once it has
      // been seen out of FLOW since (re-forming around this leader), or after T_msg.
      if (t < reform_until_ && !reformed_.count(e->agent_id)) {
        if (e->state != TaskState::Flow) reformed_.insert(e->agent_id);
        else all_flow = false;
      }
      if (e->state != TaskState::Flow) {
        all_flow = false;
        continue;
      }
      sum += e->r_o;
      ++n_flow;
      const Vec3 eps_i = e->r_o - own.r_o;
      auto it = per_follower_.find(e->agent_id);
      FollowerFilter f;
      f.eps = eps_i;
      f.delta = it == per_follower_.end() ? Vec3::Zero() : Vec3(0.5 * (it->second.delta + eps_i - it->second.eps));
      filters.emplace(e->agent_id, f);
    }
    per_follower_.swap(filters);
    if (n_flow > 0) {
      const Vec3 eps = sum / n_flow - own.r_o;                    // (4.2)
      if (have_eps_) delta_w_ = 0.5 * (delta_w_ + eps - eps_w_);  // (4.1)
      eps_w_ = eps;
      have_eps_ = true;
    } else {
      have_eps_ = false;  // no barycentre: nothing to integrate
      delta_w_ = Vec3::Zero();
    }
    const bool in_place = delta_w_.norm() < p.delta_w_th;
    // Per-follower formation timer: starts when the follower is seen out of FLOW after INIT.
    for (const auto* e : followers) {
      if (e->state == TaskState::Flow || e->state == TaskState::Init) not_flow_since_.erase(e->agent_id);
      else not_flow_since_.emplace(e->agent_id, t);
    }
    if (in_place) t_in_place_ = t;

    if (all_flow && in_place) {
      if (!formation_reached_) {
        formation_reached_ = true;
        out.events.push_back({"formation_reached", std::to_string(followers.size()) + " followers in FLOW"});
      }
      phase_ = Phase::Move;
    } else {
      if (phase_ == Phase::Move)  // stops and waits for the followers (Fig 4.4)
        out.events.push_back({"wait", !all_flow ? "a follower is not FLOW" : "catch-up: ||Delta_W|| >= Delta_W,th"});
      phase_ = Phase::Wait;
      // T_for: a follower that has been out of FLOW (FORM, or STOP after having left INIT) for more
      // than T_for is ignored for the rest of the mission.
      for (const auto* e : followers)
        if (e->state != TaskState::Flow && e->state != TaskState::Init && not_flow_since_.count(e->agent_id) &&
            t - not_flow_since_[e->agent_id] > p.T_for) {
          ignored_.insert(e->agent_id);
          out.events.push_back({"ignored", std::to_string(e->agent_id) + " not FLOW after T_for"});
        }
      // T_del: followers of W that keep moving with respect to the leader are ignored.
      if (!in_place && t - t_in_place_ > p.T_del) {
        for (const auto& [id, f] : per_follower_)
          if (f.delta.norm() >= p.delta_w_th) {
            ignored_.insert(id);
            out.events.push_back({"ignored", std::to_string(id) + " not caught up after T_del"});
          }
        t_in_place_ = t;
      }
    }
  }

  switch (phase_) {
    case Phase::Init:
      out.u_o = law_position(own, home_o_, kUnbounded);
      out.has_target = true;
      out.target_o = home_o_;
      break;
    case Phase::Wait: {
      // Stop and wait: velocity limiter set to zero (3.45), reference kept on the current waypoint.
      const Vec3 ref = formation_reached_ ? cfg_.waypoints_o[waypoint_] : wait_o_;
      out.u_o = law_position(own, ref, 0.0);
      out.has_target = true;
      out.target_o = ref;
      break;
    }
    case Phase::Move: {
      // A lost vehicle in the way: the waypoint is passed d_c above it (see pass_over()).
      std::optional<double> over;
      auto way = [&](std::size_t w) {
        Vec3 ref = cfg_.waypoints_o[w];
        if (lost_.empty() && passing_.empty()) return ref;
        Vec2 dir = (ref - own.r_o).head<2>();
        dir = dir.norm() > 1e-9 ? Vec2(dir / dir.norm()) : Vec2::Zero();
        over = pass_over(own.r_o, dir, own.v_o.head<2>().norm(), ref.z());
        if (over) ref.z() = std::min(ref.z(), *over);
        return ref;
      };
      const Vec3 wp = way(waypoint_);
      if (arrived(wp, own.r_o, p.eps_r)) {  // (4.28) for the leader's waypoints
        out.events.push_back(
            {"waypoint", std::to_string(waypoint_ + 1) + "/" + std::to_string(cfg_.waypoints_o.size())});
        ++waypoint_;
        if (waypoint_ == cfg_.waypoints_o.size()) {
          waypoint_ = cfg_.waypoints_o.size() - 1;
          out.events.push_back({"path_done", "every waypoint visited"});
          set_state(TaskState::Stop, out);  // stop sequence (Fig 4.3)
          phase_ = Phase::Stop;
          t_phase_ = t;
          hold_o_ = wp;
          // Over a lost vehicle: holds 2 d_c above it, off the followers' flight level home (4.3.3).
          if (over) hold_o_.z() = std::min(hold_o_.z(), *over - p.d_c);
          out.u_o = law_position(own, hold_o_, kUnbounded);
          out.has_target = true;
          out.target_o = hold_o_;
          break;
        }
      }
      const Vec3 ref = way(waypoint_);
      // Passing over: stops (limiter at 0 on north and east, 3.45) until within d_c/3 of the altitude.
      const bool climb = over && own.r_o.z() > *over + p.d_c / 3.0;
      out.u_o = law_position(own, ref, climb ? 0.0 : kUnbounded, kUnbounded);
      out.has_target = true;
      out.target_o = ref;
      break;
    }
    case Phase::Stop:
    case Phase::Done:
      if (phase_ == Phase::Stop && t - t_phase_ >= p.T_end) {  // waits T_end, then hands over
        phase_ = Phase::Done;
        finished_ = true;
        out.events.push_back({"finished", "leader task completed"});
      }
      out.u_o = law_position(own, hold_o_, kUnbounded);
      out.has_target = true;
      out.target_o = hold_o_;
      break;
    default:
      break;
  }
}

std::optional<Vec3> OutdoorAgent::formation_target(const core::AgentState& own) {
  const core::SwarmEntry* leader = leader_id_ ? map_.find(*leader_id_) : nullptr;
  if (!leader) return std::nullopt;
  // The followers of the map ordered by id (4.3.2). The agent's own row is its own position at the
  // send tick of the newest entry it uses (its own broadcast of that tick), not its current one, so
  // that every follower solves the assignment on the same snapshot of the swarm: the thesis orders
  // the followers by id and rounds the costs precisely so that all local instances agree (4.3.2).
  std::uint64_t s_newest = leader->seq;
  for (const auto& [id, e] : map_.entries())
    if (id != *leader_id_ && e.swarm_id == cfg_.swarm_id && e.state != TaskState::Stop && e.state != TaskState::Lead)
      s_newest = std::max(s_newest, e.seq);
  Eigen::Vector2d r_self = own.r_o.head<2>();
  for (auto it = own_history_.rbegin(); it != own_history_.rend(); ++it) {
    r_self = it->second;
    if (it->first <= s_newest) break;  // the own position of tick s_newest (or the oldest kept)
  }
  // Formation for N = every follower of the map (FLOW or not) + itself + the leader.
  int n_followers = 1;
  for (const auto& [id, e] : map_.entries())
    if (id != *leader_id_ && id != cfg_.id && e.swarm_id == cfg_.swarm_id && e.state != TaskState::Stop &&
        e.state != TaskState::Lead)
      ++n_followers;
  const int n = n_followers + 1;
  if (!hex_frame_) hex_frame_.emplace(cfg_.params.d_r, cfg_.params.alpha_deg * kPi / 180.0);
  const Eigen::Vector2d r_leader = leader->r_o.head<2>();
  // Nearest lattice node of an offset from the leader: the hexagonal cell (Voronoi cell, apothem
  // d_r/2) containing it, by rounding its axial coordinates (4.4) in cube coordinates (a, -a-b, b).
  auto node_of = [&](const Eigen::Vector2d& offset) {
    const Eigen::Vector2d h = hex_frame_->to_hex(offset);
    double ra = std::round(h.x()), rb = std::round(h.y()), rc = std::round(-h.x() - h.y());
    const double da = std::abs(ra - h.x()), db = std::abs(rb - h.y()), dc = std::abs(rc + h.x() + h.y());
    if (da > db && da > dc) ra = -rb - rc;
    else if (db > dc) rb = -ra - rc;
    return std::pair<int, int>(static_cast<int>(ra), static_cast<int>(rb));
  };
  // Lost vehicles standing in the formation's column block the node of their cell: the formation
  // grows (4.8-4.11 for more agents) until it has n - 1 nodes besides the blocked ones.
  std::set<std::pair<int, int>> blocked;
  for (const auto& [id, g] : lost_)
    if (in_formation_column(g.r_o, leader->r_o.z())) blocked.insert(node_of(g.r_o.head<2>() - r_leader));
  blocked.erase({0, 0});  // the leader's own node is not a slot
  int n_pattern = n;
  for (; !blocked.empty(); ++n_pattern) {
    const Formation f = make_formation(n_pattern, cfg_.params.d_r, cfg_.params.alpha_deg * kPi / 180.0);
    int free_nodes = 0;
    for (const auto& o : f.offsets) free_nodes += blocked.count({o.a, o.b}) ? 0 : 1;
    if (free_nodes >= n - 1) break;
  }
  if (n_pattern != formation_n_) {
    try {
      formation_ = make_formation(n_pattern, cfg_.params.d_r, cfg_.params.alpha_deg * kPi / 180.0);
      formation_n_ = n_pattern;
      slot_of_node_.clear();
      for (std::size_t j = 0; j < formation_.offsets.size(); ++j)
        slot_of_node_[{formation_.offsets[j].a, formation_.offsets[j].b}] = static_cast<int>(j);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  // Followers already FLOW keep the offset they fixed on arrival (4.3.1): their slot (the node
  // nearest to their offset from the leader) is taken out, the others are assigned the free slots.
  // Without this, collinear ties of (4.12) (a follower behind an arrived one on the same line) could
  // "move" an arrived follower in the solution and send the next one onto it.
  std::vector<bool> taken(formation_.offsets.size(), false);
  for (const auto& [id, e] : map_.entries()) {
    if (id == *leader_id_ || id == cfg_.id || e.swarm_id != cfg_.swarm_id || e.state != TaskState::Flow) continue;
    const auto it = slot_of_node_.find(node_of(e.r_o.head<2>() - r_leader));
    if (it == slot_of_node_.end()) continue;
    const double dist =
        (formation_.offsets[static_cast<std::size_t>(it->second)].r_o - (e.r_o.head<2>() - r_leader)).norm();
    if (dist < cfg_.params.d_r / 2.0) taken[static_cast<std::size_t>(it->second)] = true;
  }
  for (const auto& b : blocked) {
    const auto it = slot_of_node_.find(b);
    if (it != slot_of_node_.end()) taken[static_cast<std::size_t>(it->second)] = true;
  }
  free_formation_ = formation_;
  free_formation_.offsets.clear();
  free_slot_index_.clear();
  for (std::size_t j = 0; j < formation_.offsets.size(); ++j)
    if (!taken[j]) {
      free_formation_.offsets.push_back(formation_.offsets[j]);
      free_slot_index_.push_back(static_cast<int>(j));
    }
  free_formation_.m = static_cast<int>(free_formation_.offsets.size());
  // Rows: the followers not yet FLOW, ordered by id (4.3.2), the agent itself included.
  std::vector<Eigen::Vector2d> r_followers;
  r_followers.reserve(map_.size() + 1);
  int self_row = -1;
  bool self_done = false;
  auto add_self = [&] {
    self_row = static_cast<int>(r_followers.size());
    r_followers.push_back(r_self);
    self_done = true;
  };
  for (const auto& [id, e] : map_.entries()) {
    if (id == *leader_id_ || id == cfg_.id || e.swarm_id != cfg_.swarm_id) continue;
    if (e.state == TaskState::Stop || e.state == TaskState::Lead || e.state == TaskState::Flow) continue;
    if (!self_done && id > cfg_.id) add_self();
    r_followers.push_back(e.r_o.head<2>());
  }
  if (!self_done) add_self();
  const std::vector<int>& slots =
      cfg_.slot_cache ? cfg_.slot_cache->get(r_followers, r_leader, free_formation_, free_slot_index_, cfg_.params.d_r)
                      : (slots_ = assign_slots(r_followers, r_leader, free_formation_, cfg_.params.d_r));
  const int free_slot = slots.at(static_cast<std::size_t>(self_row));
  if (free_slot < 0) return std::nullopt;
  const int slot = free_slot_index_[static_cast<std::size_t>(free_slot)];
  const Eigen::Vector2d& off = formation_.offsets[static_cast<std::size_t>(slot)].r_o;
  // Formation in the horizontal plane at the leader's altitude (4.3.2, 4.3.3: same t_z for all).
  return Vec3(leader->r_o.x() + off.x(), leader->r_o.y() + off.y(), leader->r_o.z());
}

void OutdoorAgent::step_follower(const core::AgentState& own, double t, AgentOutput& out) {
  const OutdoorParams& p = cfg_.params;
  bool any_lead = false, any_stop = false;
  const core::SwarmEntry* first_lead = nullptr;
  for (const auto& [id, e] : map_.entries()) {
    if (e.swarm_id != cfg_.swarm_id) continue;
    if (e.state == TaskState::Lead) {
      any_lead = true;
      if (!first_lead) first_lead = &e;
    }
    if (e.state == TaskState::Stop) any_stop = true;
  }
  if (!leader_id_ && first_lead) {
    leader_id_ = first_lead->agent_id;  // records the agent id of the leader (4.3.1)
    t_leader_seen_ = t;
    out.events.push_back({"leader", std::to_string(*leader_id_)});
  }
  const core::SwarmEntry* leader = leader_id_ ? map_.find(*leader_id_) : nullptr;
  if (leader && leader->state == TaskState::Lead) {
    t_leader_seen_ = t;
    last_leader_entry_ = *leader;
    have_leader_entry_ = true;
  }

  auto start_stop = [&](const std::string& why) {
    out.events.push_back({"stop", why});
    set_state(TaskState::Stop, out);
    phase_ = Phase::Stop;
    t_phase_ = t;
  };
  if (p.failover == Failover::Elect && leader_id_ &&
      (phase_ == Phase::Init || phase_ == Phase::Form || phase_ == Phase::Flow)) {
    // A new leader: the lowest LEAD id of the map, when the recorded leader is not LEAD or is a
    // higher id (the rule that ends two leaders, docs/FIDELITY.md "Leader failover").
    const core::SwarmEntry* lowest = first_lead;
    if (lowest && lowest->agent_id != *leader_id_ &&
        (!leader || leader->state != TaskState::Lead || lowest->agent_id < *leader_id_)) {
      follow(*lowest, t, out);
      leader = lowest;
    } else if ((phase_ == Phase::Form || phase_ == Phase::Flow) && !(leader && leader->state == TaskState::Lead) &&
               have_leader_entry_ && t - last_leader_entry_.stamp > p.T_elect && t - t_resumed_ > p.T_elect &&
               !cfg_.waypoints_o.empty()) {
      // Election: no LEAD entry of the leader made in the last T_elect (its stamp; the entry itself
      // has expired from the map after T_msg < T_elect). Each agent decides from its own map: the
      // lowest id among the FLOW followers (itself included when FLOW), the lost leader excluded.
      // The others keep FLOW (holding the last reference) until they hear the new LEAD entry.
      std::optional<AgentId> winner;
      if (state_ == TaskState::Flow) winner = cfg_.id;
      for (const auto& [id, e] : map_.entries())
        if (id != *leader_id_ && e.swarm_id == cfg_.swarm_id && e.state == TaskState::Flow) {
          if (!winner || id < *winner) winner = id;
          break;  // ordered by id: the first FLOW entry is the lowest
        }
      if (winner && *winner == cfg_.id) {
        take_lead(own, t, out);
        step_leader(own, t, out);
        return;
      }
    }
  }
  if (phase_ == Phase::Init || phase_ == Phase::Form || phase_ == Phase::Flow) {
    if (!any_lead && any_stop) start_stop("no LEAD and a STOP in the swarm map");
    else if (!leader_id_ && t - t_start_ > p.T_fol) start_stop("no leader after T_fol");
    else if (leader_id_ && t - t_leader_seen_ > p.T_fol) start_stop("leader lost for T_fol");
  }
  if (phase_ == Phase::Init && leader_id_ && t - t_composition_ >= p.T_ini) {
    set_state(TaskState::Form, out);  // swarm stable for T_ini and a leader known
    phase_ = Phase::Form;
    t_phase_ = t;
  }

  switch (phase_) {
    case Phase::Init:
      out.u_o = law_position(own, home_o_, kUnbounded);
      out.has_target = true;
      out.target_o = home_o_;
      break;
    case Phase::Form: {
      const std::optional<Vec3> target = formation_target(own);
      if (target) last_target_ = target;
      if (!last_target_) {  // no leader entry yet: hold position
        out.u_o = law_position(own, home_o_, kUnbounded);
        break;
      }
      bool arrived_on_target = false;
      out.u_o = law_apf(own, *last_target_, out, arrived_on_target);
      if (arrived_on_target && have_leader_entry_) {
        // (4.28): in place. The offset is fixed for the rest of the flight (4.3.1).
        flow_offset_ =
            Vec2(last_target_->x() - last_leader_entry_.r_o.x(), last_target_->y() - last_leader_entry_.r_o.y());
        std::ostringstream os;
        os << "offset " << flow_offset_->x() << " " << flow_offset_->y();
        out.events.push_back({"slot", os.str()});
        set_state(TaskState::Flow, out);
        phase_ = Phase::Flow;
        t_phase_ = t;
      }
      break;
    }
    case Phase::Flow: {
      // Tracker (3.41) on the leader's entry: r_bar = r_N + offset, v_bar = v_N, u_bar = u_N.
      const core::SwarmEntry& L = last_leader_entry_;
      const Vec3 r_ref(L.r_o.x() + flow_offset_->x(), L.r_o.y() + flow_offset_->y(), L.r_o.z());
      const bool fresh = leader && leader->state == TaskState::Lead;
      Vec3 r_bar = r_ref, v_bar = fresh ? L.v_o : Vec3::Zero(), u_bar = fresh ? L.u_o : Vec3::Zero();
      if (!lost_.empty() || !passing_.empty()) {  // a lost vehicle in the way: d_c above it until it is behind (pass_over())
        const Vec2 v_h = v_bar.head<2>();
        const double speed = v_h.norm();
        const std::optional<double> over =
            pass_over(own.r_o, speed > 1e-9 ? Vec2(v_h / speed) : Vec2::Zero(), speed, r_ref.z());
        if (over && *over < r_bar.z()) {
          r_bar.z() = *over;
          v_bar.z() = 0.0;
          u_bar.z() = 0.0;
        }
      }
      out.u_o = law_tracker(own, r_bar, v_bar, u_bar);
      out.has_target = true;
      out.target_o = r_bar;
      break;
    }
    case Phase::Stop: {
      bool home = false;
      out.u_o = law_apf(own, home_target(), out, home);  // APF navigation back home (Fig 4.1)
      if (home) {
        phase_ = Phase::Done;
        finished_ = true;
        out.events.push_back({"home", "follower task completed"});
      }
      break;
    }
    case Phase::Done: {
      const Vec3 home = home_target();
      out.u_o = law_position(own, home, kUnbounded);
      out.has_target = true;
      out.target_o = home;
      break;
    }
    default:
      break;
  }
}

Vec3 OutdoorAgent::home_target() const {
  Vec3 home = home_o_;
  const double d_c = cfg_.params.d_c;
  for (const auto& [id, g] : lost_) {  // in id order: the same target every period
    if (!in_formation_column(g.r_o, home_o_.z())) continue;
    const Vec2 d = home.head<2>() - g.r_o.head<2>();
    const double dh = d.norm();
    if (dh >= d_c) continue;
    // A lost vehicle within d_c of the home: the agent holds 2 d_c above it, off the flight level
    // on which the others fly home (4.3.3), as the leader holds over one at its last waypoint.
    home.z() = std::min(home.z(), g.r_o.z() - 2.0 * d_c);
  }
  return home;
}

}  // namespace swarmnav::agent
