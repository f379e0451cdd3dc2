#include "swarmnav/sim/indoor_record.hpp"

#include "swarmnav/core/version.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace swarmnav::sim {
namespace {

nlohmann::json vec3(const Vec2& v) { return nlohmann::json::array({v.x(), v.y(), 0.0}); }

nlohmann::json indoor_meta(const IndoorSimConfig& c) {
  const auto& P = c.params;
  nlohmann::json meta;
  meta["mode"] = "indoor";
  meta["clock"] = c.clock;
  meta["Ts"] = P.Ts;
  meta["agents"] = c.ids;
  meta["leader"] = c.leader;
  nlohmann::json homes = nlohmann::json::array(), wps = nlohmann::json::array(), walls = nlohmann::json::array();
  for (const auto& r : c.r0) homes.push_back(vec3(r));
  for (const auto& p : c.path_o) wps.push_back(vec3(p));
  for (const auto& w : c.map.walls()) walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
  meta["homes"] = homes;
  meta["waypoints"] = wps;
  meta["walls"] = walls;
  meta["map"] = c.map.name();
  if (c.map.goal())
    meta["goal"] = {c.map.goal()->min.x(), c.map.goal()->min.y(), c.map.goal()->max.x(), c.map.goal()->max.y()};
  if (c.map.start_area())
    meta["start_area"] = {c.map.start_area()->min.x(), c.map.start_area()->min.y(), c.map.start_area()->max.x(),
                          c.map.start_area()->max.y()};
  meta["d_c"] = P.d_c;
  meta["d_o"] = P.d_o;
  meta["d_n"] = P.d_n;
  meta["d_s"] = P.d_s;
  meta["d_l"] = P.d_l;
  meta["u_max"] = P.u_max;
  meta["u_sat"] = P.u_sat;
  meta["duration"] = c.duration;
  meta["swarmnav_version"] = core::version();
  meta["git_commit"] = core::git_commit();
  return meta;
}

}  // namespace

std::string indoor_summary_json(const IndoorResult& r, int indent) {
  auto num = [](double v) -> nlohmann::json {
    if (std::isfinite(v)) return v;
    return nullptr;
  };
  nlohmann::json j;
  j["mode"] = "indoor";
  j["success"] = r.success;
  j["failure_cause"] = r.failure_cause;
  j["failure_tick"] = r.failure_tick;
  j["failure_detail"] = r.failure_detail;
  j["ticks"] = r.ticks;
  j["time"] = r.time;
  j["agents"] = r.agents;
  j["passed"] = r.passed;
  j["min_pair_distance"] = num(r.min_pair_distance);
  j["min_wall_distance"] = num(r.min_wall_distance);
  j["max_rank"] = r.max_rank;
  j["rank_converged_tick"] = r.rank_converged_tick;
  j["mean_neighbour_distance"] = num(r.mean_neighbour_distance);
  j["mean_neighbours"] = num(r.mean_neighbours);
  j["mean_sigma_neighbours"] = num(r.mean_sigma_neighbours);
  j["sigma_asymmetric"] = r.sigma_asymmetric;
  if (r.failover) {
    auto opt = [](const std::optional<double>& v) -> nlohmann::json {
      if (v) return *v;
      return nullptr;
    };
    nlohmann::json l = nlohmann::json::array();
    for (const auto& s : r.leaders) l.push_back({{"id", s.id}, {"from", s.from}, {"to", opt(s.to)}});
    j["leaders"] = l;
    nlohmann::json f = nlohmann::json::array();
    for (const auto& v : r.failover_s) f.push_back(opt(v));
    j["failover_s"] = f;
    j["two_leaders_s"] = r.two_leaders_s;
    j["waypoint_furthest"] = r.waypoint_furthest;
    j["waypoints_total"] = r.waypoints_total;
  }
  j["wall_seconds"] = r.wall_seconds;
  return j.dump(indent);
}

IndoorRecord::IndoorRecord(const IndoorSimConfig& c, const std::string& out_dir)
    : ids_(c.ids), leader_id_(c.leader), Ts_(c.params.Ts) {
  const std::size_t n = ids_.size();
  res_.agents = n;
  max_rank_ = static_cast<std::int32_t>(n);
  passed_seen_.assign(n, 0);
  failover_ = c.failover_metrics;
  res_.failover = failover_;
  res_.waypoints_total = c.path_o.size();
  open_span_.assign(n, -1);
  if (failover_)
    for (std::size_t i = 0; i < n; ++i)
      if (ids_[i] == c.leader) {
        open_span_[i] = 0;
        res_.leaders.push_back({c.leader, 0.0, std::nullopt});
      }
  if (!out_dir.empty()) {
    writer_ = std::make_unique<RunWriter>(out_dir, /*edges=*/true);
    writer_->write_text("scenario.yaml", c.scenario_yaml);
    writer_->write_json("meta.json", indoor_meta(c));
  }
  event(0.0, 0, "start", "indoor run " + c.name + " N=" + std::to_string(n));
}

void IndoorRecord::event(double t, AgentId id, const std::string& kind, const std::string& detail) {
  if (writer_) writer_->event(t, id, kind, detail);
}

void IndoorRecord::end_of_step(std::uint64_t k, std::int32_t tick_max, std::size_t sigma_deg, std::size_t alive,
                               std::size_t asymmetric) {
  res_.sigma_asymmetric += asymmetric;
  // k = 0 holds the initial values N - 1 (5.26), not estimates: convergence is looked for from k = 1.
  if (!converged_ && k >= 1 && tick_max < static_cast<std::int32_t>(ids_.size())) {
    converged_ = true;
    res_.rank_converged_tick = static_cast<std::int64_t>(k);
    max_rank_ = tick_max;
  } else if (converged_) {
    max_rank_ = std::max(max_rank_, tick_max);
  }
  if (alive > 0) sum_sn_ += static_cast<double>(sigma_deg) / static_cast<double>(alive);
}

void IndoorRecord::waypoint(double t, AgentId id, std::size_t m, const Vec2& p) {
  res_.waypoint_furthest = std::max(res_.waypoint_furthest, m);
  if (m == last_m_) return;
  last_m_ = m;
  event(t, id, "waypoint",
        "target p" + std::to_string(m + 1) + " (" + std::to_string(p.x()) + " " + std::to_string(p.y()) + ")");
}

void IndoorRecord::leader_lost(double t) {
  if (!failover_) return;
  lost_t_.push_back(t);
  res_.failover_s.push_back(std::nullopt);
}

void IndoorRecord::leaders(double t, const std::vector<char>& leading, const IndoorWorld& world, bool all_ranked) {
  if (!failover_) return;
  std::size_t n_lead = 0;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const bool now = leading[i] && world.alive(i);
    n_lead += now ? 1 : 0;
    if (now && open_span_[i] < 0) {
      open_span_[i] = static_cast<std::ptrdiff_t>(res_.leaders.size());
      res_.leaders.push_back({ids_[i], t, std::nullopt});
    } else if (!now && open_span_[i] >= 0) {
      res_.leaders[static_cast<std::size_t>(open_span_[i])].to = t;
      open_span_[i] = -1;
    }
  }
  if (n_lead > 1) ++two_ticks_;
  res_.two_leaders_s = static_cast<double>(two_ticks_) * Ts_;
  if (n_lead == 1 && all_ranked)
    for (std::size_t f = 0; f < lost_t_.size(); ++f)
      if (!res_.failover_s[f] && t >= lost_t_[f]) res_.failover_s[f] = t - lost_t_[f];
}

void IndoorRecord::observed(const IndoorTickMetrics& m, const IndoorMonitor& monitor, const IndoorWorld& world) {
  ++metric_ticks_;
  sum_nn_ += m.mean_neighbours;
  if (m.gn_edges > 0) {
    sum_nd_ += m.mean_neighbour_distance;
    ++nd_ticks_;
  }
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (!passed_seen_[i] && monitor.passed(i)) {
      passed_seen_[i] = 1;
      event(world.time(), ids_[i], "passed_end", "in the goal region");
    }
  }
}

IndoorResult IndoorRecord::finish(const IndoorMonitor& monitor, const IndoorWorld& world, double wall_seconds,
                                  bool checked) {
  const std::uint64_t final_tick = world.tick();
  const auto& o = monitor.outcome();
  res_.ticks = final_tick;
  res_.passed = o.passed;
  res_.min_pair_distance = o.min_pair_distance;
  res_.min_wall_distance = o.min_wall_distance;
  res_.max_rank = converged_ ? max_rank_ : static_cast<std::int32_t>(ids_.size());
  res_.mean_neighbours = metric_ticks_ ? sum_nn_ / static_cast<double>(metric_ticks_) : 0.0;
  res_.mean_neighbour_distance = nd_ticks_ ? sum_nd_ / static_cast<double>(nd_ticks_) : 0.0;
  res_.mean_sigma_neighbours = final_tick ? sum_sn_ / static_cast<double>(final_tick) : 0.0;
  if (!checked) {
    res_.success = false;
    res_.failure_cause = "not_checked";
    res_.time = world.time();
  } else if (o.done && o.success) {
    res_.success = true;
    res_.time = static_cast<double>(o.success_tick) * Ts_;
  } else {
    res_.success = false;
    res_.failure_cause = o.done ? to_string(o.cause) : to_string(IndoorFailure::TimeLimit);
    res_.failure_tick = o.done ? static_cast<std::int64_t>(o.failure_tick) : static_cast<std::int64_t>(final_tick);
    res_.failure_detail = o.detail;
    res_.time = world.time();
  }
  res_.wall_seconds = wall_seconds;
  if (writer_) {
    if (res_.success) event(res_.time, 0, "success", "every agent passed the end of the path");
    else event(world.time(), 0, "failure", res_.failure_cause + ": " + res_.failure_detail);
    writer_->write_text("summary.json", indoor_summary_json(res_) + "\n");
    writer_.reset();
  }
  return res_;
}

}  // namespace swarmnav::sim
