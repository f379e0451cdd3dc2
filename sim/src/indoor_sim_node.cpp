#include "swarmnav/sim/indoor_sim_node.hpp"

#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/agent/indoor_node.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

const IndoorSimConfig& checked(const IndoorSimConfig& c) {
  if (c.ids.size() < 2) throw std::invalid_argument("IndoorSimConfig.ids: at least 2 agents (got " + std::to_string(c.ids.size()) + ")");
  if (c.ids.size() != c.r0.size()) throw std::invalid_argument("IndoorSimConfig.r0: size differs from ids");
  if (std::find(c.ids.begin(), c.ids.end(), c.leader) == c.ids.end())
    throw std::invalid_argument("IndoorSimConfig.leader = " + std::to_string(c.leader) + ": not among the agents");
  if (!(c.duration > 0.0) || !std::isfinite(c.duration))
    throw std::invalid_argument("IndoorSimConfig.duration = " + std::to_string(c.duration) + ": must be > 0 s");
  if (c.path_o.empty()) throw std::invalid_argument("IndoorSimConfig.path_o: empty");
  agent::validate_indoor_params(c.params);
  return c;
}

std::FILE* open_csv(const std::filesystem::path& p, const char* header) {
  std::FILE* f = std::fopen(p.string().c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + p.string());
  std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
  std::fputs(header, f);
  return f;
}

nlohmann::json vec3(const Vec2& v) { return nlohmann::json::array({v.x(), v.y(), 0.0}); }

}  // namespace

IndoorSimNode::IndoorSimNode(const IndoorSimConfig& c, transport::Bus& bus, const std::string& out_dir,
                             std::function<std::string(const IndoorSimResult&)> summary_json)
    : c_(checked(c)), bus_(bus), summary_json_(std::move(summary_json)), dir_(out_dir) {
  std::stable_sort(c_.faults.begin(), c_.faults.end(), [](const FaultConfig& a, const FaultConfig& b) { return a.t < b.t; });
  const auto& P = c_.params;
  world_ = std::make_unique<IndoorWorld>(c_.map, P, c_.ids, c_.r0);
  N_ = c_.ids.size();
  for (std::size_t i = 0; i < N_; ++i) index_[c_.ids[i]] = i;
  leader_ = index_.at(c_.leader);
  for (const auto& f : c_.faults)
    if (!index_.count(f.agent)) throw std::invalid_argument("IndoorSimConfig.faults: unknown agent " + std::to_string(f.agent));
  rank_now_.assign(N_, static_cast<std::int32_t>(N_) - 1);  // (5.26) followers start at N - 1
  rank_now_[leader_] = 0;                                    // (5.23)
  rank_next_ = rank_now_;
  u_.assign(N_, Vec2::Zero());
  has_target_.assign(N_, 0);
  target_rel_.assign(N_, Vec2::Zero());
  sigma_.resize(N_);
  have_cmd_.assign(N_, 0);
  have_rep_.assign(N_, 0);
  passed_seen_.assign(N_, 0);
  max_rank_ = static_cast<std::int32_t>(N_);

  if (!dir_.empty()) {
    const std::filesystem::path dir(dir_);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "scenario.yaml") << c_.scenario_yaml;
    // meta.json: the same keys and values as tools::IndoorRunner writes.
    nlohmann::json meta;
    meta["mode"] = "indoor";
    meta["clock"] = c_.clock;
    meta["Ts"] = P.Ts;
    meta["agents"] = c_.ids;
    meta["leader"] = c_.leader;
    nlohmann::json homes = nlohmann::json::array(), wps = nlohmann::json::array(), walls = nlohmann::json::array();
    for (const auto& r : c_.r0) homes.push_back(vec3(r));
    for (const auto& p : c_.path_o) wps.push_back(vec3(p));
    for (const auto& w : c_.map.walls()) walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
    meta["homes"] = homes;
    meta["waypoints"] = wps;
    meta["walls"] = walls;
    meta["map"] = c_.map.name();
    if (c_.map.goal()) meta["goal"] = {c_.map.goal()->min.x(), c_.map.goal()->min.y(), c_.map.goal()->max.x(), c_.map.goal()->max.y()};
    if (c_.map.start_area())
      meta["start_area"] = {c_.map.start_area()->min.x(), c_.map.start_area()->min.y(), c_.map.start_area()->max.x(),
                            c_.map.start_area()->max.y()};
    meta["d_c"] = P.d_c;
    meta["d_o"] = P.d_o;
    meta["d_n"] = P.d_n;
    meta["d_s"] = P.d_s;
    meta["d_l"] = P.d_l;
    meta["u_max"] = P.u_max;
    meta["u_sat"] = P.u_sat;
    meta["duration"] = c_.duration;
    std::ofstream(dir / "meta.json") << meta.dump(2) << "\n";
    ticks_ = open_csv(dir / "ticks.csv", "tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank\n");
    edges_ = open_csv(dir / "edges.csv", "tick,i,j\n");
    events_ = open_csv(dir / "events.csv", "t,id,kind,detail\n");
  }
  monitor_ = std::make_unique<IndoorMonitor>(c_.duration);
  max_ticks_ = static_cast<std::uint64_t>(std::ceil(c_.duration / P.Ts)) + 1;
  res_.agents = N_;
  event(0.0, 0, "start", "indoor run " + c_.name + " N=" + std::to_string(N_));
  monitor_->observe(*world_);
}

IndoorSimNode::~IndoorSimNode() {
  for (std::FILE* f : {ticks_, edges_, events_})
    if (f) std::fclose(f);
}

void IndoorSimNode::event(double t, AgentId id, const char* kind, const std::string& detail) {
  if (!events_) return;
  std::string d = detail;
  std::replace(d.begin(), d.end(), ',', ';');
  std::fprintf(events_, "%.17g,%u,%s,%s\n", t, id, kind, d.c_str());
}

void IndoorSimNode::write_ticks(std::uint64_t tick, bool with_input) {
  const double Ts = c_.params.Ts;
  const double t = static_cast<double>(tick) * Ts;
  const auto& r = world_->positions();
  for (std::size_t i = 0; i < N_; ++i) {
    const Vec2 ui = with_input ? u_[i] : Vec2::Zero();
    const Vec2 vi = ui / Ts;
    std::fprintf(ticks_, "%llu,%.17g,%u,%s,%d,%.17g,%.17g,0,%.17g,%.17g,0,%.17g,%.17g,0,",
                 static_cast<unsigned long long>(tick), t, c_.ids[i], i == leader_ ? "LEAD" : "FOLLOW",
                 world_->alive(i) ? 1 : 0, r[i].x(), r[i].y(), vi.x(), vi.y(), ui.x(), ui.y());
    if (with_input && has_target_[i] && world_->alive(i)) {
      const Vec2 tg = r[i] + target_rel_[i];
      std::fprintf(ticks_, "%.17g,%.17g,0,", tg.x(), tg.y());
    } else {
      std::fputs(",,,", ticks_);
    }
    // The estimate made by step k (5.26), broadcast for tick k + 1; the final row (no step) repeats
    // the last estimate (as IndoorRunner).
    std::fprintf(ticks_, "%d\n", with_input ? rank_next_[i] : rank_now_[i]);
  }
}

void IndoorSimNode::publish_tick() {
  const double t = this->t();
  // Faults due at t: the agent is dead from this tick on (neither senses nor is sensed).
  while (next_fault_ < c_.faults.size() && c_.faults[next_fault_].t <= t + 1e-12) {
    const FaultConfig& f = c_.faults[next_fault_++];
    world_->set_alive(index_.at(f.agent), false);
    event(t, f.agent, "killed", "fault " + f.kind);
  }
  // Phase 1: every perception from the snapshot r(k) (5.2.4).
  world_->perceive_all(perc_);
  transport::Tick tick;
  tick.k = k_;
  tick.t = t;
  for (std::size_t i = 0; i < N_; ++i) {
    have_cmd_[i] = have_rep_[i] = 0;
    if (!world_->alive(i)) continue;
    tick.alive.push_back(c_.ids[i]);
    transport::AgentState s;
    s.id = c_.ids[i];
    s.tick = k_;
    s.t = t;
    s.r_o = transport::Vec3(world_->positions()[i].x(), world_->positions()[i].y(), 0.0);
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
  event(t(), id, "failed", reason);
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
  agent::IndoorReport rep;
  for (const auto& e : ev_buf_) {
    if (e.kind != agent::kIndoorReportKind) continue;  // other agent events are not part of the record
    if (!agent::decode_indoor_report(e.detail, rep) || rep.tick != k_) continue;
    auto it = index_.find(rep.id);
    if (it == index_.end() || !world_->alive(it->second)) continue;
    const std::size_t i = it->second;
    rank_next_[i] = rep.rank;
    has_target_[i] = rep.has_target ? 1 : 0;
    target_rel_[i] = rep.target_rel;
    sigma_[i] = rep.sigma;
    if (i == leader_) leader_waypoint_ = rep.waypoint;
    have_rep_[i] = 1;
  }
  if (!waiting_for().empty()) return false;
  complete_tick();
  return true;
}

void IndoorSimNode::complete_tick() {
  const double t = this->t();
  // Dead agents: no input, rank frozen, no target (as IndoorRunner).
  for (std::size_t i = 0; i < N_; ++i) {
    if (world_->alive(i)) continue;
    u_[i] = Vec2::Zero();
    rank_next_[i] = rank_now_[i];
    has_target_[i] = 0;
    sigma_[i].clear();
  }
  // Reductions in agent order.
  std::int32_t tick_max = 0;
  std::size_t sigma_deg = 0, alive = 0;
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
      if (!back) ++res_.sigma_asymmetric;
      if (edges_ && (c_.ids[i] < jd || !back))
        std::fprintf(edges_, "%llu,%u,%u\n", static_cast<unsigned long long>(k_), std::min(c_.ids[i], jd),
                     std::max(c_.ids[i], jd));
    }
  }
  // k = 0 holds the initial values N - 1 (5.26), not estimates: convergence is looked for from k = 1.
  if (!converged_ && k_ >= 1 && tick_max < static_cast<std::int32_t>(N_)) {
    converged_ = true;
    res_.rank_converged_tick = static_cast<std::int64_t>(k_);
    max_rank_ = tick_max;
  } else if (converged_) {
    max_rank_ = std::max(max_rank_, tick_max);
  }
  if (alive > 0) sum_sn_ += static_cast<double>(sigma_deg) / static_cast<double>(alive);
  if (leader_waypoint_ != last_waypoint_) {
    last_waypoint_ = leader_waypoint_;
    const Vec2& p = c_.path_o[std::min<std::size_t>(last_waypoint_, c_.path_o.size() - 1)];
    event(t, c_.leader, "waypoint",
          "target p" + std::to_string(last_waypoint_ + 1) + " (" + std::to_string(p.x()) + " " + std::to_string(p.y()) + ")");
  }
  if (ticks_) write_ticks(k_, true);

  // (5.1) integrate, then check the true state.
  world_->step(u_);
  std::swap(rank_now_, rank_next_);
  ++k_;
  const auto& m = monitor_->observe(*world_);
  ++metric_ticks_;
  sum_nn_ += m.mean_neighbours;
  if (m.gn_edges > 0) {
    sum_nd_ += m.mean_neighbour_distance;
    ++nd_ticks_;
  }
  for (std::size_t i = 0; i < N_; ++i) {
    if (!passed_seen_[i] && monitor_->passed(i)) {
      passed_seen_[i] = 1;
      event(world_->time(), c_.ids[i], "passed_end", "in the goal region");
    }
  }
  if (monitor_->done()) {
    const auto& o = monitor_->outcome();
    if (o.success || c_.stop_on_failure) over_ = true;
  }
  if (k_ >= max_ticks_) over_ = true;
  if (k_ % 100 == 0) {
    for (std::FILE* f : {ticks_, edges_, events_})
      if (f) std::fflush(f);
  }
  if (!over_) publish_tick();
}

IndoorSimResult IndoorSimNode::finish(double wall_seconds) {
  if (finished_) return res_;
  finished_ = true;
  over_ = true;
  const std::uint64_t final_tick = world_->tick();
  if (ticks_) write_ticks(final_tick, false);
  const auto& o = monitor_->outcome();
  const double Ts = c_.params.Ts;
  res_.ticks = final_tick;
  res_.passed = o.passed;
  res_.min_pair_distance = o.min_pair_distance;
  res_.min_wall_distance = o.min_wall_distance;
  res_.max_rank = converged_ ? max_rank_ : static_cast<std::int32_t>(N_);
  res_.mean_neighbours = metric_ticks_ ? sum_nn_ / static_cast<double>(metric_ticks_) : 0.0;
  res_.mean_neighbour_distance = nd_ticks_ ? sum_nd_ / static_cast<double>(nd_ticks_) : 0.0;
  res_.mean_sigma_neighbours = final_tick ? sum_sn_ / static_cast<double>(final_tick) : 0.0;
  if (o.done && o.success) {
    res_.success = true;
    res_.time = static_cast<double>(o.success_tick) * Ts;
  } else {
    res_.success = false;
    res_.failure_cause = o.done ? to_string(o.cause) : to_string(IndoorFailure::TimeLimit);
    res_.failure_tick = o.done ? static_cast<std::int64_t>(o.failure_tick) : static_cast<std::int64_t>(final_tick);
    res_.failure_detail = o.detail;
    res_.time = world_->time();
  }
  res_.wall_seconds = wall_seconds;
  if (!dir_.empty()) {
    if (res_.success)
      event(res_.time, 0, "success", "every agent passed the end of the path");
    else
      event(world_->time(), 0, "failure", res_.failure_cause + ": " + res_.failure_detail);
    for (std::FILE** f : {&ticks_, &edges_, &events_}) {
      if (*f) std::fclose(*f);
      *f = nullptr;
    }
    if (summary_json_) std::ofstream(std::filesystem::path(dir_) / "summary.json") << summary_json_(res_) << "\n";
  }
  return res_;
}

}  // namespace swarmnav::sim
