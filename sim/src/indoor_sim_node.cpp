#include "swarmnav/sim/indoor_sim_node.hpp"

#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/node/indoor_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmnav::sim {
IndoorSimConfig checked(IndoorSimConfig c) {
  if (c.ids.size() < 2)
    throw std::invalid_argument("IndoorSimConfig.ids: at least 2 agents (got " + std::to_string(c.ids.size()) + ")");
  if (c.ids.size() != c.r0.size()) throw std::invalid_argument("IndoorSimConfig.r0: size differs from ids");
  if (std::find(c.ids.begin(), c.ids.end(), c.leader) == c.ids.end())
    throw std::invalid_argument("IndoorSimConfig.leader = " + std::to_string(c.leader) + ": not among the agents");
  if (!(c.duration > 0.0) || !std::isfinite(c.duration))
    throw std::invalid_argument("IndoorSimConfig.duration = " + std::to_string(c.duration) + ": must be > 0 s");
  if (c.path_o.empty()) throw std::invalid_argument("IndoorSimConfig.path_o: empty");
  agent::validate_indoor_params(c.params);
  PerceptionNoise(c.noise, c.noise_seed);  // throws naming the field of a bad noise parameter
  std::stable_sort(c.faults.begin(), c.faults.end(),
                   [](const FaultConfig& a, const FaultConfig& b) { return a.t < b.t; });
  return c;
}

IndoorSimNode::IndoorSimNode(const IndoorSimConfig& c, transport::Bus& bus, const std::string& out_dir)
    : c_(checked(c)), bus_(bus) {
  const auto& P = c_.params;
  world_ = std::make_unique<IndoorWorld>(c_.map, P, c_.ids, c_.r0);
  if (c_.noise.active()) world_->set_perception_noise(PerceptionNoise(c_.noise, c_.noise_seed));
  N_ = c_.ids.size();
  for (std::size_t i = 0; i < N_; ++i) index_[c_.ids[i]] = i;
  leader_ = index_.at(c_.leader);
  for (const auto& f : c_.faults)
    if (!index_.count(f.agent))
      throw std::invalid_argument("IndoorSimConfig.faults: unknown agent " + std::to_string(f.agent));
  rank_now_.assign(N_, static_cast<std::int32_t>(N_) - 1);  // (5.26) followers start at N - 1
  rank_now_[leader_] = 0;                                   // (5.23)
  rank_next_ = rank_now_;
  u_.assign(N_, Vec2::Zero());
  has_target_.assign(N_, 0);
  target_rel_.assign(N_, Vec2::Zero());
  sigma_.resize(N_);
  have_cmd_.assign(N_, 0);
  have_rep_.assign(N_, 0);
  led_.assign(N_, 0);
  leads_.assign(N_, 0);
  led_[leader_] = leads_[leader_] = 1;
  took_.assign(N_, 0);
  yielded_.assign(N_, 0);
  waypoint_.assign(N_, 0);
  wp_agent_ = leader_;
  monitor_ = std::make_unique<IndoorMonitor>(c_.duration);
  max_ticks_ = static_cast<std::uint64_t>(std::ceil(c_.duration / P.Ts)) + 1;
  record_ = std::make_unique<IndoorRecord>(c_, out_dir);
  monitor_->observe(*world_);
}

IndoorSimNode::~IndoorSimNode() = default;

void IndoorSimNode::write_ticks(std::uint64_t tick, bool with_input) {
  record_->tick_rows(tick, *world_, with_input, [&](std::size_t i) {
    return IndoorRow{u_[i], has_target_[i] != 0, target_rel_[i], with_input ? rank_next_[i] : rank_now_[i],
                     (with_input ? led_[i] : leads_[i]) != 0};
  });
}

void IndoorSimNode::publish_tick() {
  const double t = this->t();
  // Faults due at t: the agent is dead from this tick on (neither senses nor is sensed).
  while (next_fault_ < c_.faults.size() && c_.faults[next_fault_].t <= t + 1e-12) {
    const FaultConfig& f = c_.faults[next_fault_++];
    const std::size_t i = index_.at(f.agent);
    if (world_->alive(i) && leads_[i]) record_->leader_lost(t);
    world_->set_alive(index_.at(f.agent), false);
    record_->event(t, f.agent, "killed", "fault " + f.kind);
  }
  // Phase 1: every perception from the snapshot r(k) (5.2.4).
  world_->perceive_all(perc_);
  core::Tick tick;
  tick.k = k_;
  tick.t = t;
  for (std::size_t i = 0; i < N_; ++i) {
    have_cmd_[i] = have_rep_[i] = 0;
    if (!world_->alive(i)) continue;
    tick.alive.push_back(c_.ids[i]);
    core::AgentState s;
    s.id = c_.ids[i];
    s.tick = k_;
    s.t = t;
    s.r_o = core::Vec3(world_->positions()[i].x(), world_->positions()[i].y(), 0.0);
    bus_.publish_state(s);
    perc_[i].id = c_.ids[i];
    perc_[i].tick = k_;
    bus_.publish_perception(perc_[i]);
  }
  std::sort(tick.alive.begin(), tick.alive.end());
  bus_.publish_tick(tick);
}

void IndoorSimNode::start() {
  if (started_) return;
  started_ = true;
  publish_tick();
}

void IndoorSimNode::fail_agent(AgentId id, const std::string& reason) {
  auto it = index_.find(id);
  if (it == index_.end() || !world_->alive(it->second)) return;
  const std::size_t i = it->second;
  world_->set_alive(i, false);
  have_cmd_[i] = have_rep_[i] = 0;
  record_->event(t(), id, "failed", reason);
}

std::vector<AgentId> IndoorSimNode::waiting_for() const {
  std::vector<AgentId> w;
  for (std::size_t i = 0; i < N_; ++i)
    if (world_->alive(i) && !(have_cmd_[i] && have_rep_[i])) w.push_back(c_.ids[i]);
  return w;
}

bool IndoorSimNode::has_command(AgentId id) const {
  auto it = index_.find(id);
  return it != index_.end() && have_cmd_[it->second];
}
bool IndoorSimNode::has_report(AgentId id) const {
  auto it = index_.find(id);
  return it != index_.end() && have_rep_[it->second];
}

bool IndoorSimNode::poll() {
  if (!started_ || over_) return false;
  cmd_buf_.clear();
  ev_buf_.clear();
  bus_.take_commands(cmd_buf_);
  bus_.take_events(ev_buf_);
  for (const auto& c : cmd_buf_) {
    if (c.tick != k_) continue;  // stale
    auto it = index_.find(c.id);
    if (it == index_.end() || !world_->alive(it->second)) continue;
    u_[it->second] = Vec2(c.u_o.x(), c.u_o.y());
    have_cmd_[it->second] = 1;
  }
  node::IndoorReport rep;
  for (const auto& e : ev_buf_) {
    if (e.kind != node::kIndoorReportKind) continue;  // other agent events are not part of the record
    if (!node::decode_indoor_report(e.detail, rep) || rep.tick != k_) continue;
    auto it = index_.find(rep.id);
    if (it == index_.end() || !world_->alive(it->second)) continue;
    const std::size_t i = it->second;
    rank_next_[i] = rep.rank;
    has_target_[i] = rep.has_target ? 1 : 0;
    target_rel_[i] = rep.target_rel;
    sigma_[i] = rep.sigma;
    led_[i] = rep.led ? 1 : 0;
    leads_[i] = rep.leads ? 1 : 0;
    took_[i] = rep.took_lead ? 1 : 0;
    yielded_[i] = rep.stepped_back ? 1 : 0;
    waypoint_[i] = rep.waypoint;
    have_rep_[i] = 1;
  }
  if (!waiting_for().empty()) return false;
  complete_tick();
  return true;
}

void IndoorSimNode::complete_tick() {
  const double t = this->t();
  // Dead agents: no input, rank frozen, no target, the state they died in (as IndoorRunner).
  for (std::size_t i = 0; i < N_; ++i) {
    if (world_->alive(i)) continue;
    u_[i] = Vec2::Zero();
    rank_next_[i] = rank_now_[i];
    has_target_[i] = 0;
    sigma_[i].clear();
    led_[i] = leads_[i];
    took_[i] = yielded_[i] = 0;
  }
  // Reductions in agent order.
  std::int32_t tick_max = 0;
  std::size_t sigma_deg = 0, alive = 0, asymmetric = 0;
  for (std::size_t i = 0; i < N_; ++i) {
    if (!world_->alive(i)) continue;
    ++alive;
    tick_max = std::max(tick_max, rank_now_[i]);
    const auto& si = sigma_[i];
    sigma_deg += si.size();
    for (AgentId jd : si) {
      auto jt = index_.find(jd);
      if (jt == index_.end()) continue;
      const auto& sj = sigma_[jt->second];
      const bool back = std::binary_search(sj.begin(), sj.end(), c_.ids[i]);
      if (!back) ++asymmetric;
      if (c_.ids[i] < jd || !back) record_->edge(k_, c_.ids[i], jd);
    }
  }
  record_->end_of_step(k_, tick_max, sigma_deg, alive, asymmetric);
  if (c_.params.failover == agent::Failover::Elect) leader_changes(t);
  if (world_->alive(wp_agent_) && leads_[wp_agent_]) {
    const std::size_t m = std::min<std::size_t>(waypoint_[wp_agent_], c_.path_o.size() - 1);
    record_->waypoint(t, c_.ids[wp_agent_], m, c_.path_o[m]);
  }
  write_ticks(k_, true);

  // (5.1) integrate, then check the true state.
  world_->step(u_);
  std::swap(rank_now_, rank_next_);
  ++k_;
  record_->observed(monitor_->observe(*world_), *monitor_, *world_);
  if (monitor_->done()) {
    const auto& o = monitor_->outcome();
    if (o.success || c_.stop_on_failure) over_ = true;
  }
  if (k_ >= max_ticks_) over_ = true;
  if (k_ % 100 == 0) record_->flush();
  if (!over_) publish_tick();
}

// Failover: who took the lead or stepped back in the steps of tick k (events), the agent whose
// way-point is recorded (the lowest live index that leads), and the recorder's failover metrics
// (leaders after the steps of tick k, every live rank below N), as IndoorRunner records them.
void IndoorSimNode::leader_changes(double t) {
  bool all_ranked = true;
  std::size_t first = N_;
  for (std::size_t i = 0; i < N_; ++i) {
    if (!world_->alive(i)) continue;
    if (took_[i])
      record_->event(t, c_.ids[i], "lead", "took the lead, target p" + std::to_string(waypoint_[i] + 1));
    if (yielded_[i]) record_->event(t, c_.ids[i], "yield", "heard the claim of a leader of lower id");
    if (leads_[i] && first == N_) first = i;
    if (rank_next_[i] >= static_cast<std::int32_t>(N_)) all_ranked = false;
  }
  if (first < N_) wp_agent_ = first;
  record_->leaders(t, leads_, *world_, all_ranked);
}

IndoorResult IndoorSimNode::finish(double wall_seconds) {
  if (finished_) return res_;
  finished_ = true;
  over_ = true;
  write_ticks(world_->tick(), false);
  res_ = record_->finish(*monitor_, *world_, wall_seconds);
  return res_;
}

}  // namespace swarmnav::sim
