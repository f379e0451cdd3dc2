#include "swarmnav/sim/indoor_metrics.hpp"

#include "swarmnav/sim/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];  // path halving
    x = parent[x];
  }
  return x;
}

}  // namespace

std::size_t count_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                             const std::vector<char>* alive) {
  thread_local std::vector<std::size_t> parent;  // kept: no allocation per tick once grown
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::size_t components = 0;
  for (std::size_t i = 0; i < n; ++i) components += (!alive || (*alive)[i]) ? 1 : 0;
  // Edges sharing their first node come one after another (as SensingSummary::edges): that node's
  // root is found once and followed through the joins (after parent[a] = b its root is b). Which
  // node becomes the root does not change which edges join two trees, so the count is the same.
  std::size_t last = std::numeric_limits<std::size_t>::max(), a = 0;
  for (const auto& [i, j] : edges) {
    if (i != last) {
      a = find_root(parent, i);
      last = i;
    }
    const std::size_t b = find_root(parent, j);
    if (a != b) {
      parent[a] = b;
      a = b;
      --components;
    }
  }
  return components;
}

std::size_t count_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                             const std::vector<char>* alive, ParallelFor* par) {
  const std::size_t T = par ? static_cast<std::size_t>(std::max(1, par->chunks())) : 1;
  if (T == 1 || n < 64) return count_components(n, edges, alive);
  // Components = live nodes - successful joins (every edge joins two live nodes). A chunk's trees
  // hold only its own nodes, so chunks never touch each other's entries of `parent`.
  static thread_local std::vector<std::size_t> parent;
  static thread_local std::vector<std::size_t> joins;
  static thread_local std::vector<std::vector<std::pair<std::size_t, std::size_t>>> cross;
  parent.resize(n);
  joins.assign(T, 0);
  if (cross.size() < T) cross.resize(T);
  std::vector<std::size_t>& par_parent = parent;
  std::vector<std::size_t>& par_joins = joins;
  auto& par_cross = cross;
  const ParallelFor::Chunk f = [&](int t, std::size_t b, std::size_t e) {
    auto& cr = par_cross[static_cast<std::size_t>(t)];
    cr.clear();
    for (std::size_t i = b; i < e; ++i) par_parent[i] = i;
    const auto lo = std::lower_bound(edges.begin(), edges.end(), std::make_pair(b, std::size_t{0}));
    std::size_t c = 0;
    std::size_t last = std::numeric_limits<std::size_t>::max(), x = 0;  // first node's root, as above
    for (auto it = lo; it != edges.end() && it->first < e; ++it) {
      if (it->second >= e) {
        cr.push_back(*it);
        continue;
      }
      if (it->first != last) {
        x = find_root(par_parent, it->first);
        last = it->first;
      }
      const std::size_t y = find_root(par_parent, it->second);
      if (x != y) {
        par_parent[x] = y;
        x = y;
        ++c;
      }
    }
    par_joins[static_cast<std::size_t>(t)] = c;
  };
  par->run(n, f, 0);
  std::size_t live = 0;
  for (std::size_t i = 0; i < n; ++i) live += (!alive || (*alive)[i]) ? 1 : 0;
  std::size_t total = 0;
  for (std::size_t t = 0; t < T; ++t) total += joins[t];
  for (std::size_t t = 0; t < T; ++t)
    for (const auto& [i, j] : cross[t]) {
      const std::size_t x = find_root(parent, i), y = find_root(parent, j);
      if (x != y) {
        parent[x] = y;
        ++total;
      }
    }
  return live - total;
}

namespace {

// Everything but G_n, the closest pair and the wall distances.
IndoorTickMetrics base_metrics(const IndoorWorld& w) {
  IndoorTickMetrics m;
  m.tick = w.tick();
  m.t = w.time();
  m.alive = w.alive_count();
  return m;
}

// G_n numbers (5.11-5.12) from its edges (i < j, ascending).
void gn_metrics(const IndoorWorld& w, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                IndoorTickMetrics& m, ParallelFor* par = nullptr) {
  const auto& r = w.positions();
  m.gn_edges = edges.size();
  m.gn_components = par ? count_components(r.size(), edges, &w.alive_flags(), par)
                        : count_components(r.size(), edges, &w.alive_flags());
  m.gn_connected = m.gn_components <= 1;
  double sum = 0.0;
  for (const auto& [i, j] : edges) sum += (r[i] - r[j]).norm();
  m.mean_neighbour_distance = edges.empty() ? 0.0 : sum / static_cast<double>(edges.size());
  m.mean_neighbours = m.alive == 0 ? 0.0 : 2.0 * static_cast<double>(edges.size()) / static_cast<double>(m.alive);
}

// Closest pair: `near` is the closest live pair within d_s when there is one; else every live pair
// is looked at. Ties go to the smallest (i, j).
void closest_pair_metrics(const IndoorWorld& w, ClosestPair near, IndoorTickMetrics& m) {
  const auto& r = w.positions();
  const auto& alive = w.alive_flags();
  if (!near.found) {
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = i + 1; j < r.size(); ++j)
        if (alive[i] && alive[j] && (r[i] - r[j]).squaredNorm() < near.d2)
          near = {true, i, j, (r[i] - r[j]).squaredNorm()};
  }
  m.min_pair_distance = kInf;
  if (near.found && std::isfinite(near.d2)) {
    m.min_pair_distance = std::sqrt(near.d2);
    m.closest_a = std::min(w.ids()[near.i], w.ids()[near.j]);
    m.closest_b = std::max(w.ids()[near.i], w.ids()[near.j]);
  }
}

// The smallest exact distance of a live agent to the walls, the first smallest (in index order)
// kept. Only agents whose lower bound (Sensor::wall_distance_lower_bound) does not exceed the best
// distance known are measured: a skipped agent is strictly farther than the minimum, so it is
// neither the minimum nor a tie. The bound starts from the agent with the smallest lower bound.
void wall_metrics(const IndoorWorld& w, IndoorTickMetrics& m) {
  const auto& r = w.positions();
  const Sensor& sensor = w.sensor();
  m.min_wall_distance = kInf;
  std::size_t seed = r.size();
  double seed_lb = kInf;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!w.alive(i)) continue;
    const double lb = sensor.wall_distance_lower_bound(r[i]);
    if (seed == r.size() || lb < seed_lb) {
      seed = i;
      seed_lb = lb;
    }
  }
  if (seed == r.size()) return;
  double bound = sensor.wall_distance(r[seed]);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!w.alive(i)) continue;
    if (sensor.wall_distance_lower_bound(r[i]) > bound) continue;
    const double d = sensor.wall_distance(r[i]);
    bound = std::min(bound, d);
    if (d < m.min_wall_distance) {
      m.min_wall_distance = d;
      m.closest_to_wall = w.ids()[i];
    }
  }
}

void goal_metrics(const IndoorWorld& w, IndoorTickMetrics& m) {
  const auto& r = w.positions();
  for (std::size_t i = 0; i < r.size(); ++i)
    if (w.alive(i) && w.map().passed_end(r[i])) ++m.in_goal;
}

}  // namespace

IndoorTickMetrics measure(const IndoorWorld& w, std::vector<std::pair<std::size_t, std::size_t>>* edges_out) {
  IndoorTickMetrics m = base_metrics(w);
  const auto& r = w.positions();
  const auto& alive = w.alive_flags();
  const auto& p = w.params();

  // G_n (5.11-5.12): sensed pairs (5.7-5.8) within d_n.
  std::vector<std::pair<std::size_t, std::size_t>> local;
  auto& edges = edges_out ? *edges_out : local;
  w.sensor().sensing_edges(r, &alive, p.d_n, edges);
  gn_metrics(w, edges, m);

  // Closest pair: exact from the pairs within d_s when there is one, else by brute force.
  ClosestPair near;
  SpatialGrid grid(p.d_s);
  grid.build(r, &alive);
  grid.for_each_pair(p.d_s, [&](std::size_t i, std::size_t j, double d2) {
    if (d2 < near.d2 || (d2 == near.d2 && (i < near.i || (i == near.i && j < near.j)))) near = {true, i, j, d2};
  });
  closest_pair_metrics(w, near, m);
  wall_metrics(w, m);
  goal_metrics(w, m);
  return m;
}

namespace {
IndoorTickMetrics measure_from_pass(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                                    const SensingSummary& summary,
                                    std::vector<std::pair<std::size_t, std::size_t>>* edges_out, ParallelFor* par);
}  // namespace

IndoorTickMetrics measure(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                          const SensingSummary& summary, std::vector<std::pair<std::size_t, std::size_t>>* edges_out) {
  return measure_from_pass(w, perception, summary, edges_out, nullptr);
}

IndoorTickMetrics measure(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                          const SensingSummary& summary, ParallelFor* par) {
  return measure_from_pass(w, perception, summary, nullptr, par);
}

namespace {
IndoorTickMetrics measure_from_pass(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                                    const SensingSummary& summary,
                                    std::vector<std::pair<std::size_t, std::size_t>>* edges_out, ParallelFor* par) {
  const auto& p = w.params();
  if (perception.size() != w.size())
    throw std::invalid_argument("measure: " + std::to_string(perception.size()) + " perceptions for " +
                                std::to_string(w.size()) + " agents");
  if (summary.edge_radius != p.d_n)
    throw std::invalid_argument("measure: summary edge_radius " + std::to_string(summary.edge_radius) +
                                " m is not d_n = " + std::to_string(p.d_n) + " m");
  IndoorTickMetrics m = base_metrics(w);
  gn_metrics(w, summary.edges, m, par);  // G_n as sensed this tick (5.11-5.12)
  if (edges_out) *edges_out = summary.edges;
  closest_pair_metrics(w, summary.closest, m);

  // Wall distance: an agent that senses a wall point senses the closest one (5.32, sensing.cpp),
  // so |obstacle_rel| is its exact wall distance; one that senses none is farther than d_s. When
  // the smallest sensed distance is clearly below d_s it is the minimum; otherwise (no agent near
  // a wall, or a tie at d_s) every agent is measured.
  double best = kInf;
  core::AgentId best_id = 0;
  const std::size_t T = par ? static_cast<std::size_t>(std::max(1, par->chunks())) : 1;
  bool goal_done = false;
  if (T > 1 && perception.size() >= 64) {
    // The same scan on par's chunks: each chunk's first smallest distance, then the chunks' in
    // order (strictly smaller wins, so the first smallest overall), and the goal count (5.4 end).
    struct Part {
      double best = kInf;
      core::AgentId id = 0;
      std::size_t in_goal = 0;
    };
    static thread_local std::vector<Part> parts;
    parts.assign(T, Part{});
    auto& out = parts;
    const ParallelFor::Chunk f = [&](int t, std::size_t b, std::size_t e) {
      Part q;
      for (std::size_t i = b; i < e; ++i) {
        if (!w.alive(i)) continue;
        if (w.map().passed_end(w.positions()[i])) ++q.in_goal;
        if (!perception[i].has_obstacle) continue;
        const double d = perception[i].obstacle_rel.norm();
        if (d < q.best) {
          q.best = d;
          q.id = w.ids()[i];
        }
      }
      out[static_cast<std::size_t>(t)] = q;
    };
    par->run(perception.size(), f, 0);
    for (const Part& q : parts) {
      if (q.best < best) {
        best = q.best;
        best_id = q.id;
      }
      m.in_goal += q.in_goal;
    }
    goal_done = true;
  } else {
    for (std::size_t i = 0; i < perception.size(); ++i) {
      if (!w.alive(i) || !perception[i].has_obstacle) continue;
      const double d = perception[i].obstacle_rel.norm();
      if (d < best) {
        best = d;
        best_id = w.ids()[i];
      }
    }
  }
  if (best < p.d_s * (1.0 - 1e-9)) {
    m.min_wall_distance = best;
    m.closest_to_wall = best_id;
  } else {
    wall_metrics(w, m);
  }
  if (!goal_done) goal_metrics(w, m);
  return m;
}
}  // namespace

const char* to_string(IndoorFailure f) {
  switch (f) {
    case IndoorFailure::None:
      return "none";
    case IndoorFailure::Disconnected:
      return "disconnected";
    case IndoorFailure::Collision:
      return "collision";
    case IndoorFailure::WallContact:
      return "wall_contact";
    case IndoorFailure::TimeLimit:
      return "time_limit";
  }
  return "unknown";
}

IndoorMonitor::IndoorMonitor(double time_limit) : time_limit_(time_limit) {
  if (!std::isfinite(time_limit) || !(time_limit > 0.0))
    throw std::invalid_argument("indoor monitor time_limit: must be > 0 s (got " + std::to_string(time_limit) + ")");
  out_.min_pair_distance = kInf;
  out_.min_wall_distance = kInf;
}

void IndoorMonitor::fail(IndoorFailure cause, std::uint64_t tick, std::string detail) {
  if (out_.done) return;
  out_.done = true;
  out_.success = false;
  out_.cause = cause;
  out_.failure_tick = tick;
  out_.detail = std::move(detail);
}

const IndoorTickMetrics& IndoorMonitor::observe(const IndoorWorld& w) {
  last_ = measure(w);
  return judge(w);
}

const IndoorTickMetrics& IndoorMonitor::observe(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                                                const SensingSummary& summary) {
  last_ = measure(w, perception, summary);
  return judge(w);
}

const IndoorTickMetrics& IndoorMonitor::observe(const IndoorWorld& w, const std::vector<core::Perception>& perception,
                                                const SensingSummary& summary, ParallelFor* par) {
  last_ = measure(w, perception, summary, par);
  return judge(w);
}

const IndoorTickMetrics& IndoorMonitor::judge(const IndoorWorld& w) {
  const auto& m = last_;
  const auto& p = w.params();
  ++out_.ticks_observed;
  out_.min_pair_distance = std::min(out_.min_pair_distance, m.min_pair_distance);
  out_.min_wall_distance = std::min(out_.min_wall_distance, m.min_wall_distance);

  passed_.resize(w.size(), 0);
  out_.passed = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!w.alive(i)) continue;
    if (w.map().passed_end(w.positions()[i])) passed_[i] = 1;
    out_.passed += passed_[i] ? 1 : 0;
  }

  // Violations first: a tick that both breaks a rule and completes the mission is a failure.
  if (!m.gn_connected) {
    ++out_.disconnected_ticks;
    std::ostringstream os;
    os << "G_n disconnected: " << m.gn_components << " components at t = " << m.t << " s";
    fail(IndoorFailure::Disconnected, m.tick, os.str());
  }
  if (m.min_pair_distance < p.d_c) {
    ++out_.collision_ticks;
    std::ostringstream os;
    os << "agents " << m.closest_a << " and " << m.closest_b << " at " << m.min_pair_distance << " m < d_c = " << p.d_c
       << " m at t = " << m.t << " s";
    fail(IndoorFailure::Collision, m.tick, os.str());
  }
  const bool crossed = w.wall_crossing_count() > crossings_seen_;
  crossings_seen_ = w.wall_crossing_count();
  if (m.min_wall_distance < p.d_o || crossed) {
    ++out_.wall_contact_ticks;
    std::ostringstream os;
    if (m.min_wall_distance < p.d_o)
      os << "agent " << m.closest_to_wall << " at " << m.min_wall_distance << " m from a wall < d_o = " << p.d_o
         << " m at t = " << m.t << " s";
    else os << "an agent crossed a wall at t = " << m.t << " s";
    fail(IndoorFailure::WallContact, m.tick, os.str());
  }
  if (!out_.done && m.alive > 0 && out_.passed == m.alive) {
    out_.done = true;
    out_.success = true;
    out_.success_tick = m.tick;
  }
  if (!out_.done && m.t >= time_limit_) {
    std::ostringstream os;
    os << out_.passed << " of " << m.alive << " agents passed the end of the path within the time limit " << time_limit_
       << " s";
    fail(IndoorFailure::TimeLimit, m.tick, os.str());
  }
  return last_;
}

}  // namespace swarmnav::sim
