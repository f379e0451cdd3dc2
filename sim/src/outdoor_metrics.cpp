#include "swarmnav/sim/outdoor_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace swarmnav::sim {

const char* to_string(MissionPhase p) {
  switch (p) {
    case MissionPhase::Init:
      return "init";
    case MissionPhase::Form:
      return "form";
    case MissionPhase::Flow:
      return "flow";
    case MissionPhase::Stop:
      return "stop";
  }
  return "?";
}

OutdoorMetrics::OutdoorMetrics(const OutdoorMetricsConfig& c)
    : c_(c), formation_(agent::make_formation(std::max<int>(2, static_cast<int>(c.ids.size())), c.d_r, c.alpha_rad)) {
  auto it = std::find(c_.ids.begin(), c_.ids.end(), c_.leader);
  if (it == c_.ids.end())
    throw std::invalid_argument("OutdoorMetrics: leader " + std::to_string(c_.leader) + " not among the agents");
  leader_index_ = static_cast<std::size_t>(it - c_.ids.begin());
  slot_.assign(c_.ids.size(), std::nullopt);
  lead_now_.assign(c_.ids.size(), false);
  lead_prev_.assign(c_.ids.size(), false);
  min_dist_.fill(std::numeric_limits<double>::infinity());
}

double OutdoorMetrics::min_distance() const { return *std::min_element(min_dist_.begin(), min_dist_.end()); }

void OutdoorMetrics::on_tick(std::uint64_t k, double t, const std::vector<AgentSample>& s) {
  const std::size_t n = c_.ids.size();
  if (s.size() != n) return;
  ++ticks_;
  t_last_ = t;
  const AgentSample& L = s[leader_index_];

  // Phase transitions from the reported task states.
  bool any_left_init = false, all_flow = true, any_follower = false, any_follower_stop = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == leader_index_ || !s[i].alive) continue;
    if (c_.failover && s[i].state == TaskState::Lead) continue;  // a successor leads, it does not follow
    any_follower = true;
    if (s[i].state != TaskState::Init) any_left_init = true;
    if (s[i].state != TaskState::Flow) all_flow = false;
    if (s[i].state == TaskState::Stop) any_follower_stop = true;
  }
  const bool leader_stop = L.alive ? L.state == TaskState::Stop : any_follower_stop;
  if (phase_ == MissionPhase::Init && any_left_init) {
    phase_ = MissionPhase::Form;
    t_form_start_ = t;
  }
  if (phase_ == MissionPhase::Form && any_follower && all_flow) {
    phase_ = MissionPhase::Flow;
    t_formation_ = t;
  }
  if ((phase_ == MissionPhase::Flow || phase_ == MissionPhase::Form) && leader_stop) {
    phase_ = MissionPhase::Stop;
    t_flow_end_ = t;
  }
  if (leader_stop && phase_ != MissionPhase::Stop) phase_ = MissionPhase::Stop;

  // Slots of the followers entering FLOW: nearest formation node to the true offset.
  for (std::size_t i = 0; i < n; ++i) {
    if (i == leader_index_ || slot_[i] || s[i].state != TaskState::Flow) continue;
    const Eigen::Vector2d off = (s[i].r_o - L.r_o).head<2>();
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < formation_.offsets.size(); ++j) {
      const double d = (formation_.offsets[j].r_o - off).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0) slot_[i] = best;
  }

  // Minimum distance over airborne pairs.
  const int ph = static_cast<int>(phase_);
  for (std::size_t i = 0; i < n; ++i) {
    if (!s[i].airborne) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!s[j].airborne) continue;
      const double d = (s[i].r_o - s[j].r_o).norm();
      if (d < min_dist_[ph]) {
        min_dist_[ph] = d;
        min_pair_[ph] = {c_.ids[i], c_.ids[j]};
        min_t_[ph] = t;
      }
    }
  }

  // Neighbour distance and tracking error during the flow phase.
  if (phase_ == MissionPhase::Flow && L.alive) {
    struct Node {
      std::size_t i;
      int a, b;
    };
    std::vector<Node> nodes{{leader_index_, 0, 0}};
    for (std::size_t i = 0; i < n; ++i) {
      if (i == leader_index_ || !slot_[i] || !s[i].alive || s[i].state != TaskState::Flow) continue;
      const auto& h = formation_.offsets[static_cast<std::size_t>(*slot_[i])];
      nodes.push_back({i, h.a, h.b});
      const Vec3 target(L.r_o.x() + h.r_o.x(), L.r_o.y() + h.r_o.y(), L.r_o.z());
      tracking_.add((s[i].r_o - target).norm());
    }
    for (const Node& a : nodes) {
      double sum = 0.0;
      int cnt = 0;
      for (const Node& b : nodes) {
        if (&a == &b || agent::hex_distance(b.a - a.a, b.b - a.b) != 1) continue;
        sum += (s[a.i].r_o - s[b.i].r_o).norm();
        ++cnt;
      }
      if (cnt > 0) neighbour_.add(sum / cnt);
    }
  }

  // Milestones.
  bool followers_home = true, all_home = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (!s[i].alive) continue;
    if (!s[i].finished) {
      all_home = false;
      if (i != leader_index_) followers_home = false;
    }
  }
  if (followers_home && !t_followers_home_ && phase_ == MissionPhase::Stop) t_followers_home_ = t;
  if (L.alive && L.finished && !t_leader_finished_) t_leader_finished_ = t;
  if (all_home && !t_all_home_) t_all_home_ = t;
  all_finished_ = all_home;
  if (c_.failover) failover_tick(t, s);
  (void)k;
}

void OutdoorMetrics::failover_tick(double t, const std::vector<AgentSample>& s) {
  const std::size_t n = c_.ids.size();
  lead_prev_ = lead_now_;
  int n_lead = 0;
  std::size_t the_lead = n;
  for (std::size_t i = 0; i < n; ++i) {
    const bool lead = s[i].alive && s[i].state == TaskState::Lead;
    if (lead) {
      ++n_lead;
      the_lead = i;
    }
    if (lead && !lead_now_[i]) leaders_.push_back({c_.ids[i], t, std::nullopt});
    if (!lead && lead_now_[i])
      for (auto it = leaders_.rbegin(); it != leaders_.rend(); ++it)
        if (it->id == c_.ids[i] && !it->to) {
          it->to = t;
          break;
        }
    lead_now_[i] = lead;
  }
  if (n_lead > 1) ++two_leader_ticks_;
  // Open failovers close when one leader X is known to every other live agent not in STOP.
  if (n_lead != 1) return;
  const AgentId x = c_.ids[the_lead];
  double t_known = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!s[i].alive || s[i].state == TaskState::Stop) continue;
    auto it = adopted_.find(c_.ids[i]);
    if (i == the_lead && it == adopted_.end()) continue;  // the scenario's leader reports none
    if (it == adopted_.end() || it->second.leader != x) return;
    t_known = std::max(t_known, it->second.t);
  }
  for (std::size_t f = 0; f < failover_s_.size(); ++f)
    if (!failover_s_[f] && t_known >= failover_kill_t_[f]) failover_s_[f] = t_known - failover_kill_t_[f];
}

void OutdoorMetrics::on_event(const core::RunEvent& e) {
  if (c_.failover) {
    if (e.kind == "waypoint") {
      // detail "k/n", k 1-based (agent::OutdoorAgent): the first time any leader reached waypoint k.
      const int k = std::atoi(e.detail.c_str());
      if (k >= 1 && waypoint_first_t_.emplace(k - 1, e.t).second) t_waypoints_.push_back(e.t);
    }
    if (e.kind == "leader") adopted_[e.id] = {static_cast<AgentId>(std::strtoul(e.detail.c_str(), nullptr, 10)), e.t};
    if (e.kind == "lead") adopted_[e.id] = {e.id, e.t};
    if (e.kind == "killed" || e.kind == "failed") {
      const auto it = std::find(c_.ids.begin(), c_.ids.end(), e.id);
      const std::size_t i = static_cast<std::size_t>(it - c_.ids.begin());
      // LEAD at the tick before the kill (this tick's samples already show it dead).
      if (it != c_.ids.end() && lead_prev_[i]) {
        failover_kill_t_.push_back(e.t);
        failover_s_.push_back(std::nullopt);
      }
    }
  } else if (e.id == c_.leader && e.kind == "waypoint") {
    t_waypoints_.push_back(e.t);
  }
  if (e.kind == "killed" || e.kind == "failed" || e.kind == "aborted" || e.kind == "ignored")
    failures_.push_back(std::to_string(e.id) + " " + e.kind + ": " + e.detail);
}

namespace {
nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json stat(const Stat& s, bool with_minmax) {
  nlohmann::json j{{"mean", num(s.mean())}, {"samples", s.n}};
  if (with_minmax) {
    j["min"] = num(s.n ? s.min : NAN);
    j["max"] = num(s.n ? s.max : NAN);
  } else {
    j["max"] = num(s.n ? s.max : NAN);
  }
  return j;
}
}  // namespace

nlohmann::json OutdoorMetrics::summary(bool timed_out) const {
  const bool formation = t_formation_.has_value();
  const bool waypoints = c_.waypoints > 0 && t_waypoints_.size() >= c_.waypoints;
  const bool home = t_all_home_.has_value();
  const double dmin = min_distance();
  const bool no_collision = !(dmin < c_.d_q);
  nlohmann::json j;
  j["mode"] = "outdoor";
  // With failover the mission is its path: every waypoint visited (by any leader) and every live
  // agent home; the formation of the first leader is not required (a follower ignored by a successor
  // after T_for may never be FLOW again). Without it, the thesis' criterion.
  j["success"] = (formation || c_.failover) && waypoints && home && no_collision && !timed_out;
  j["formation_reached"] = formation;
  j["all_waypoints"] = waypoints;
  j["all_home"] = home;
  j["no_collision"] = no_collision;
  j["timed_out"] = timed_out;
  nlohmann::json md;
  for (int p = 0; p < 4; ++p) {
    md[to_string(static_cast<MissionPhase>(p))] = num(min_dist_[p]);
  }
  md["overall"] = num(dmin);
  j["min_distance"] = md;
  // Who was closest and when (the first phase holding the overall minimum): the pair to look at in
  // ticks.csv when no_collision is false.
  const auto p = static_cast<std::size_t>(std::min_element(min_dist_.begin(), min_dist_.end()) - min_dist_.begin());
  if (std::isfinite(min_dist_[p]))
    j["closest_pair"] = {{"ids", {min_pair_[p].first, min_pair_[p].second}},
                         {"t", min_t_[p]},
                         {"phase", to_string(static_cast<MissionPhase>(p))},
                         {"distance", min_dist_[p]}};
  j["d_q"] = c_.d_q;
  j["flow"] = {{"neighbour_distance", stat(neighbour_, true)}, {"tracking_error", stat(tracking_, false)}};
  nlohmann::json times;
  times["form_start"] = opt(t_form_start_);
  times["formation_reached"] = opt(t_formation_);
  times["waypoints"] = t_waypoints_;
  times["flow_end"] = opt(t_flow_end_);
  times["followers_home"] = opt(t_followers_home_);
  times["leader_finished"] = opt(t_leader_finished_);
  times["all_home"] = opt(t_all_home_);
  times["end"] = t_last_;
  j["times"] = times;
  j["waypoints_visited"] = t_waypoints_.size();
  j["waypoints_total"] = c_.waypoints;
  j["ticks"] = ticks_;
  j["sim_time"] = t_last_;
  j["incidents"] = failures_;
  if (c_.failover) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& span : leaders_) l.push_back({{"id", span.id}, {"from", span.from}, {"to", opt(span.to)}});
    j["leaders"] = l;
    nlohmann::json f = nlohmann::json::array();
    for (const auto& v : failover_s_) f.push_back(opt(v));
    j["failover_s"] = f;
    j["two_leaders_s"] = double(two_leader_ticks_) * c_.Ts;
  }
  return j;
}

}  // namespace swarmnav::sim
