#include "swarmnav/sim/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {

// Why the closest point of all walls is always a sensed obstacle point (so (5.32) needs no
// visibility test, only a nearest-point query):
//   Let o* be a closest point of the wall set O to r_i, at distance d* = |o* - r_i|. Every point q
//   on the ray (5.5) from r_i through o* with lambda in [0, 1) is at distance lambda*d* < d* from
//   r_i, so q is not in O (it would be closer than the closest point). Hence every
//   q in ray ∩ O has lambda >= 1, i.e. |q - r_i| >= d* = |o* - r_i|: condition (5.10) holds for
//   o*. If d* <= d_s, (5.9) holds too, so o* is in O_i; and since O_i is a subset of O, no sensed
//   point is closer: o* is the argmin of (5.32). If d* > d_s, every wall point is farther than
//   d_s, so O_i is empty and w_obs = 0 (5.33).
// Therefore o_i = closest point of the walls within d_s, computed exactly segment by segment
// (closest_point_on_segment), not by sampling.

namespace {

constexpr double kHitTolerance = 1e-9;  // relative; a ray hit this close to r_o is r_o itself

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// One wall versus the LOS segment: (5.8) asks for distance >= d_l. A wall that crosses the segment
// (distance 0) always blocks, which is (5.8) for d_l > 0 and keeps walls opaque for d_l = 0.
bool wall_blocks(const Segment& los, const Segment& wall, double d_l) {
  const double d = segment_segment_distance(los, wall);
  return d < d_l || d == 0.0;
}

Box expanded(const Box& b, double m) { return Box{b.min.array() - m, b.max.array() + m}; }

void sort_by_id(core::Perception& p) {
  std::sort(p.agents.begin(), p.agents.end(),
            [](const core::SensedAgent& a, const core::SensedAgent& b) { return a.id < b.id; });
}

core::Perception empty_perception(core::AgentId id, std::uint64_t tick) {
  core::Perception p;
  p.id = id;
  p.tick = tick;
  return p;
}

bool is_alive(const std::vector<char>* alive, std::size_t i) { return !alive || (*alive)[i]; }

}  // namespace

// ---- brute force ----

bool los_clear(const std::vector<Segment>& walls, const Vec2& a, const Vec2& b, double d_l) {
  const Segment los{a, b};
  for (const auto& w : walls)
    if (wall_blocks(los, w, d_l)) return false;
  return true;
}

bool agent_sensed(const std::vector<Segment>& walls, const Vec2& r_i, const Vec2& r_j, const SensingParams& p) {
  if (!finite(r_i) || !finite(r_j)) return false;
  if ((r_j - r_i).squaredNorm() > p.d_s * p.d_s) return false;  // (5.7)
  return los_clear(walls, r_i, r_j, p.d_l);                     // (5.8)
}

bool obstacle_point_visible(const std::vector<Segment>& walls, const Vec2& r_i, const Vec2& r_o, double d_s) {
  const Vec2 dir = r_o - r_i;                       // ray (5.5): r_i + lambda*dir, r_o at lambda = 1
  if (dir.squaredNorm() > d_s * d_s) return false;  // (5.9)
  if (dir.squaredNorm() == 0.0) return true;        // the agent is on the wall point itself
  for (const auto& w : walls) {
    const auto lambda = ray_segment_hit(r_i, dir, w);
    if (lambda && *lambda < 1.0 - kHitTolerance) return false;  // (5.10): a closer wall point hides it
  }
  return true;
}

std::optional<Vec2> closest_wall_point(const std::vector<Segment>& walls, const Vec2& p) {
  std::optional<Vec2> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const auto& w : walls) {
    const Vec2 q = closest_point_on_segment(p, w);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

void perceive_all_brute_force(const std::vector<Segment>& walls, const SensingParams& p,
                              const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                              const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out) {
  const std::size_t n = positions.size();
  out.assign(n, core::Perception{});
  for (std::size_t i = 0; i < n; ++i) out[i] = empty_perception(ids[i], tick);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_alive(alive, i) || !finite(positions[i])) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !is_alive(alive, j)) continue;
      if (agent_sensed(walls, positions[i], positions[j], p))
        out[i].agents.push_back({ids[j], positions[j] - positions[i]});
    }
    sort_by_id(out[i]);
    const auto o = closest_wall_point(walls, positions[i]);
    if (o && (*o - positions[i]).squaredNorm() <= p.d_s * p.d_s) {
      out[i].has_obstacle = true;
      out[i].obstacle_rel = *o - positions[i];
    }
  }
}

// ---- Sensor ----

namespace {
const SensingParams& checked(const SensingParams& p) {
  if (!std::isfinite(p.d_s) || !(p.d_s > 0.0))
    throw std::invalid_argument("sensing d_s: must be > 0 m (got " + std::to_string(p.d_s) + ")");
  if (!std::isfinite(p.d_l) || !(p.d_l >= 0.0))
    throw std::invalid_argument("sensing d_l: must be >= 0 m (got " + std::to_string(p.d_l) + ")");
  if (!(p.report_range > 0.0))
    throw std::invalid_argument("sensing report_range: must be > 0 m (got " + std::to_string(p.report_range) + ")");
  return p;
}
}  // namespace

// Wall cells of d_s/2: a LOS query (a box of side <= d_s + 2 d_l) touches at most 4 x 4 cells.
Sensor::Sensor(const Map& map, const SensingParams& p)
    : p_(checked(p)),
      walls_(map.walls(), p.d_s / 2.0),
      grid_(p.d_s),
      // Cells a hair above d_s / 2: every agent within d_s lies within 2 cells (the margin covers
      // the rounding of the cell index), and a 5 x 5 block is 25/36 of the area of 3 x 3 cells of d_s.
      pass_grid_(0.5 * p.d_s * (1.0 + 1e-9)) {
  wall_box_.reserve(walls_.walls().size());
  for (const auto& w : walls_.walls()) wall_box_.push_back(bounding_box(w));
  // The lower-bound field: for a point p in a cell of centre c and half-diagonal h, the triangle
  // inequality gives d(p) >= d(c) - |p - c| >= d(c) - h. Cells of at least 1 m over the walls'
  // box grown by d_s, at most ~4e6 / walls of them (one exact distance per cell and wall, once).
  const auto& walls = walls_.walls();
  if (!walls.empty()) {
    Box b = wall_box_[0];
    for (const auto& wb : wall_box_) {
      b.min = b.min.cwiseMin(wb.min);
      b.max = b.max.cwiseMax(wb.max);
    }
    b = expanded(b, p_.d_s);
    const Vec2 ext = b.max - b.min;
    const double max_cells = std::max(1024.0, 4e6 / static_cast<double>(walls.size()));
    field_cell_ = std::max(1.0, std::sqrt(ext.x() * ext.y() / max_cells));
    field_nx_ = static_cast<long>(std::ceil(ext.x() / field_cell_)) + 1;
    field_ny_ = static_cast<long>(std::ceil(ext.y() / field_cell_)) + 1;
    field_origin_ = b.min;
    const double h = 0.5 * std::sqrt(2.0) * field_cell_;
    field_lb_.assign(static_cast<std::size_t>(field_nx_ * field_ny_), 0.0);
    for (long cy = 0; cy < field_ny_; ++cy)
      for (long cx = 0; cx < field_nx_; ++cx) {
        const Vec2 c = field_origin_ + field_cell_ * Vec2(cx + 0.5, cy + 0.5);
        double d = std::numeric_limits<double>::infinity();
        for (const auto& w : walls) d = std::min(d, point_segment_distance(c, w));
        // Margin far above the rounding of these distances at these coordinates.
        const double margin = 1e-9 + 1e-12 * (c.cwiseAbs().maxCoeff() + d);
        field_lb_[static_cast<std::size_t>(cy * field_nx_ + cx)] = std::max(0.0, d - h - margin);
      }
  }
}

bool Sensor::los_clear(const Vec2& a, const Vec2& b) const {
  const Segment los{a, b};
  bool clear = true;
  walls_.for_each_candidate(expanded(bounding_box(los), p_.d_l), [&](std::size_t w) {
    if (clear && wall_blocks(los, walls_.walls()[w], p_.d_l)) clear = false;
  });
  return clear;
}

bool Sensor::agent_sensed(const Vec2& r_i, const Vec2& r_j) const {
  if (!finite(r_i) || !finite(r_j)) return false;
  if ((r_j - r_i).squaredNorm() > p_.d_s * p_.d_s) return false;  // (5.7)
  return los_clear(r_i, r_j);                                     // (5.8)
}

std::optional<Vec2> Sensor::closest_obstacle(const Vec2& p) const {
  if (!finite(p)) return std::nullopt;
  std::optional<Vec2> best;
  double best_d2 = p_.d_s * p_.d_s;  // (5.9): only points within d_s
  walls_.for_each_candidate(expanded(Box{p, p}, p_.d_s), [&](std::size_t w) {
    const Vec2 q = closest_point_on_segment(p, walls_.walls()[w]);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && !best)) {
      best_d2 = d2;
      best = q;
    }
  });
  return best;  // (5.32), visible by the argument at the top of this file
}

double Sensor::wall_distance(const Vec2& p) const {
  const auto& walls = walls_.walls();
  if (walls.empty() || !finite(p)) return std::numeric_limits<double>::infinity();
  // Every wall within r of p is a candidate of the box p +- r, so a best distance <= r is exact.
  for (double r = p_.d_s; r <= 64.0 * p_.d_s; r *= 2.0) {
    double best = std::numeric_limits<double>::infinity();
    walls_.for_each_candidate(expanded(Box{p, p}, r),
                              [&](std::size_t w) { best = std::min(best, point_segment_distance(p, walls[w])); });
    if (best <= r) return best;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& w : walls) best = std::min(best, point_segment_distance(p, w));
  return best;
}

void Sensor::perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                          const std::vector<char>* alive, std::uint64_t tick,
                          std::vector<core::Perception>& out) const {
  perceive_all(ids, positions, alive, tick, out, nullptr, nullptr);
}

namespace {

constexpr std::size_t kMinParallelAgents = 64;  // below this one chunk: the fork-join costs more
constexpr std::size_t kRankSortMax = 20;        // rows up to this length are sorted by rank

// Pruning margin (m) for the box tests below: far above the rounding of the distances computed
// at these coordinates, far below any clearance that matters. A wall the margin keeps is tested
// exactly; only walls that cannot block are skipped.
double prune_margin(const Vec2& p) { return 1e-9 + 1e-12 * p.cwiseAbs().maxCoeff(); }

bool boxes_meet(const Box& a, const Box& b) {
  return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() && b.min.y() <= a.max.y();
}

}  // namespace

// Exactly los_clear(a, b) (5.8) over the walls of `cand`, which hold every wall meeting the box of
// the segment a-b grown by d_l: a wall outside that box is farther than d_l from every point of
// the segment (farther in one coordinate already), so it cannot block.
bool Sensor::los_clear_candidates(const Vec2& a, const Vec2& b, const std::vector<std::uint32_t>& cand) const {
  if (cand.empty()) return true;
  const Segment los{a, b};
  const Box q = expanded(bounding_box(los), p_.d_l + prune_margin(a));
  const auto& walls = walls_.walls();
  for (const std::uint32_t w : cand)
    if (boxes_meet(wall_box_[w], q) && wall_blocks(los, walls[w], p_.d_l)) return false;
  return true;
}

// One chunk of agents [begin, end), each agent in one go: every j != i within d_s (5.7) from the
// cells within d_s of i's cell, in ascending index; the LOS (5.8) of each, tested with the lower
// index first (a = r_min(i,j), b = r_max(i,j), as Sensor::los_clear and the brute force) against
// the walls near i, gathered once per agent; i's row of the perception; its closest obstacle point
// (5.32); then row_done(i). A pair is tested from both of its agents, with the same arguments, so
// both rows agree, and no pass has to merge another chunk's pairs: any chunking gives the same bits.
void Sensor::chunk_pass(int chunk, std::size_t begin, std::size_t end) const {
  const auto& r = *in_.r;
  const auto& ids = *in_.ids;
  auto& out = *in_.out;
  auto& cs = chunks_[static_cast<std::size_t>(chunk)];
  const double r2 = p_.d_s * p_.d_s;
  // Rows hold the sensed agents within row_r (<= d_s): every one lies within 1 cell of i's cell
  // when row_r <= cell (d_n = 1 m against cells a hair above d_s / 2 = 1 m: a 3 x 3 block), else
  // within 2 (the grid may also have grown its cells).
  const double row_r = in_.row_r, row_r2 = in_.row_r2;
  const long reach = pass_grid_.cell_size() >= row_r ? 1 : 2;
  const auto& walls = walls_.walls();
  if (cs.stamp.size() != walls.size()) cs.stamp.assign(walls.size(), 0);
  cs.blocked.clear();
  cs.blocked_at.resize(end - begin + 1);
  for (std::size_t i = begin; i < end; ++i) {
    cs.blocked_at[i - begin] = static_cast<std::uint32_t>(cs.blocked.size());
    auto& pi = out[i];
    pi.id = ids[i];
    pi.tick = in_.tick;
    pi.agents.clear();
    pi.has_obstacle = false;
    pi.obstacle_rel = Vec2::Zero();
    cs.sensed.clear();
    const Vec2 p = r[i];
    if (!is_alive(in_.alive, i) || !finite(p)) {
      if (in_.row_done) (*in_.row_done)(chunk, i, cs.sensed.data());
      continue;
    }
    auto& nj = cs.near_j;
    auto& nd = cs.near_d2;
    // Every point of the block is written and the count advanced only for the agents within d_s:
    // no branch to mispredict on (5.7).
    const std::size_t block = pass_grid_.block_count(p, reach);
    if (nj.size() < block) {
      nj.resize(block);
      nd.resize(block);
    }
    std::size_t cnt = 0;
    const double px = p.x(), py = p.y();
    pass_grid_.for_each_block_xy(p, reach, [&](std::size_t j, double xj, double yj) {
      // |r_i - r_j|^2 as (r_i - r_j).squaredNorm() computes it (dx dx + dy dy); fl(a - b) =
      // -fl(b - a), so the same bits as from j's side.
      const double dx = px - xj, dy = py - yj;
      const double d2 = dx * dx + dy * dy;
      nj[cnt] = static_cast<std::uint32_t>(j);
      nd[cnt] = d2;
      cnt += static_cast<std::size_t>((d2 <= row_r2) & (j != i));  // (5.7), within the row radius
    });
    // Sort by index. Short rows by rank: each element's place is the number of smaller indices
    // (indices are distinct), counted without branches; longer rows (dense swarms, where the
    // indices often follow the cells) by insertion.
    if (cnt <= kRankSortMax) {
      std::uint32_t sj[kRankSortMax];
      double sd[kRankSortMax];
      for (std::size_t a = 0; a < cnt; ++a) {
        const std::uint32_t x = nj[a];
        std::size_t rank = 0;
        for (std::size_t b = 0; b < cnt; ++b) rank += static_cast<std::size_t>(nj[b] < x);
        sj[rank] = x;
        sd[rank] = nd[a];
      }
      std::copy(sj, sj + cnt, nj.begin());
      std::copy(sd, sd + cnt, nd.begin());
    } else {
      for (std::size_t a = 1; a < cnt; ++a) {
        const std::uint32_t xj = nj[a];
        const double xd = nd[a];
        std::size_t b = a;
        for (; b > 0 && nj[b - 1] > xj; --b) {
          nj[b] = nj[b - 1];
          nd[b] = nd[b - 1];
        }
        nj[b] = xj;
        nd[b] = xd;
      }
    }
    // Lower bound of p's wall distance (the field made at construction): an agent farther than
    // the gather radius from every wall needs no wall query below, one farther than d_s none for
    // (5.32) either (most agents of a large swarm).
    const double wall_lb = wall_distance_lower_bound(p);
    const double gather_r = row_r + p_.d_l + 2.0 * prune_margin(p) + 1e-12 * row_r;
    cs.cand.clear();
    if (cnt > 0 && !(wall_lb > gather_r)) {
      // Every wall that can come within d_l of a segment from p to a point within row_r: the box
      // p +- (row_r + d_l + margin) holds the box of every such segment grown by d_l and by the
      // margin of either end (prune_margin of a point within row_r of p is at most
      // prune_margin(p) + 1e-12 row_r); only walls whose own box meets it are kept. Skipped when
      // no wall lies within gather_r of p: then none comes within d_l of such a segment (its
      // points are within row_r of p), so the LOS tests would all pass (an empty list).
      if (++cs.mark == 0) {  // wrapped: forget every old mark
        std::fill(cs.stamp.begin(), cs.stamp.end(), 0u);
        cs.mark = 1;
      }
      const std::uint32_t mark = cs.mark;
      const Box gather = expanded(Box{p, p}, gather_r);
      walls_.for_each_candidate(gather, [&](std::size_t w) {
        if (cs.stamp[w] != mark) {
          cs.stamp[w] = mark;
          if (boxes_meet(wall_box_[w], gather)) cs.cand.push_back(static_cast<std::uint32_t>(w));
        }
      });
    }
    for (std::size_t q = 0; q < cnt; ++q) {
      const std::size_t j = nj[q];
      const double d2 = nd[q];
      if (j > i) {
        // Closest pair: ties to the smallest (i, j); i only grows in this loop, j ascends. Only
        // pairs within row_r are seen: if the closest pair within d_s is farther, no row holds a
        // pair at all and perceive_all searches it apart (closest_within_ds).
        if (d2 < cs.best.d2) cs.best = {true, i, j, d2};
      }
      // (5.8). No wall near i: no wall near the segment either (its grown box lies in i's gather
      // box). A pair (j < i) of this chunk was tested from j, with the same arguments (and a wall
      // near it only if j had one near: j's gather box holds the segment's box too).
      bool clear = true;
      if (!cs.cand.empty()) {
        if (j > i) {
          clear = los_clear_candidates(p, r[j], cs.cand);
          if (!clear) cs.blocked.push_back(static_cast<std::uint32_t>(j));
        } else if (j >= begin) {
          const auto b0 = cs.blocked.begin() + cs.blocked_at[j - begin];
          const auto b1 = cs.blocked.begin() + cs.blocked_at[j - begin + 1];
          clear = std::find(b0, b1, static_cast<std::uint32_t>(i)) == b1;
        } else {
          clear = los_clear_candidates(r[j], p, cs.cand);
        }
      }
      if (!clear) continue;
      pi.agents.push_back({ids[j], r[j] - p});  // (5.6)
      cs.sensed.push_back(static_cast<std::uint32_t>(j));
      if (j > i && d2 <= in_.edge_r2) cs.edges.emplace_back(i, j);
    }
    if (!in_.ids_sorted) {
      // Sorted by index is sorted by id only when the ids ascend with the index; ids are unique,
      // so this gives the one order by id (insertion sort keeps `sensed` aligned).
      auto& ag = pi.agents;
      for (std::size_t a = 1; a < ag.size(); ++a)
        for (std::size_t b = a; b > 0 && ag[b].id < ag[b - 1].id; --b) {
          std::swap(ag[b], ag[b - 1]);
          std::swap(cs.sensed[b], cs.sensed[b - 1]);
        }
    }
    if (!(wall_lb > p_.d_s)) {
      // (5.32) as closest_obstacle(p), each wall once: a wall the grid reports again gives the same
      // d2 and point, which changes nothing under its rule (strictly closer, or first). Skipped
      // when every wall is farther than d_s (5.9: no point to find).
      if (++cs.mark == 0) {
        std::fill(cs.stamp.begin(), cs.stamp.end(), 0u);
        cs.mark = 1;
      }
      const std::uint32_t mark = cs.mark;
      bool found = false;
      Vec2 best = Vec2::Zero();
      double best_d2 = r2;  // (5.9): only points within d_s
      walls_.for_each_candidate(expanded(Box{p, p}, p_.d_s), [&](std::size_t w) {
        if (cs.stamp[w] == mark) return;
        cs.stamp[w] = mark;
        const Vec2 q = closest_point_on_segment(p, walls[w]);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best_d2 || (d2 == best_d2 && !found)) {
          best_d2 = d2;
          best = q;
          found = true;
        }
      });
      if (found) {
        pi.has_obstacle = true;
        pi.obstacle_rel = best - p;
      }
    }
    if (noise_) noise_->apply(pi, &cs.sensed);
    if (in_.row_done) (*in_.row_done)(chunk, i, cs.sensed.data());
  }
}

void Sensor::perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                          const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out,
                          SensingSummary* summary, ParallelFor* par) const {
  perceive_all(ids, positions, alive, tick, out, summary, par, nullptr);
}

void Sensor::perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                          const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out,
                          SensingSummary* summary, ParallelFor* par, const RowDone* row_done) const {
  const std::size_t n = positions.size();
  out.resize(n);
  in_ = PassInputs{&ids, &positions, alive, &out, tick};
  in_.row_done = row_done;
  in_.edge_r2 = -1.0;
  if (summary) {
    const double er = std::min(summary->edge_radius, p_.d_s);
    if (er >= 0.0) in_.edge_r2 = er * er;
  }
  // Rows reach the report range (5.11-5.12: what the agents consume), and the edge radius so that
  // the summary's edges are whole; never beyond d_s (5.7). With report_range >= d_s exactly the
  // d_s of (5.7) (row_r2 = d_s^2, the same bits as before the report range existed).
  {
    double rr = std::min(p_.report_range, p_.d_s);
    if (summary) rr = std::max(rr, std::min(summary->edge_radius, p_.d_s));
    in_.row_r = rr;
    in_.row_r2 = rr * rr;
  }
  in_.ids_sorted = std::is_sorted(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(n));
  pass_grid_.build(positions, alive);
  const std::size_t T = par ? static_cast<std::size_t>(std::max(1, par->chunks())) : 1;
  if (chunks_.size() < T) chunks_.resize(T);
  for (auto& c : chunks_) {
    c.edges.clear();
    c.best = ClosestPair{};
  }
  const ParallelFor::Chunk pass = [this](int t, std::size_t b, std::size_t e) { chunk_pass(t, b, e); };
  if (par) par->run(n, pass, kMinParallelAgents);
  else pass(0, 0, n);
  if (summary) {
    // Chunks hold ascending agent ranges: concatenated in chunk order the edges ascend, and the
    // first chunk with the smallest distance holds the smallest (i, j) of the ties.
    summary->edges.clear();
    summary->closest = ClosestPair{};
    for (std::size_t t = 0; t < T; ++t) {
      summary->edges.insert(summary->edges.end(), chunks_[t].edges.begin(), chunks_[t].edges.end());
      if (chunks_[t].best.d2 < summary->closest.d2) summary->closest = chunks_[t].best;
    }
    // No pair within the rows' radius, but one may lie within d_s: the exact search (rare: a
    // swarm with no two agents within d_n).
    if (!summary->closest.found && in_.row_r2 < p_.d_s * p_.d_s) summary->closest = closest_within_ds(positions, alive);
  }
}

ClosestPair Sensor::closest_within_ds(const std::vector<Vec2>& r, const std::vector<char>* alive) const {
  // pass_grid_ holds the live agents with finite positions (built by this pass). |r_i - r_j|^2 is
  // computed as in chunk_pass from i's side (i < j), so the same bits as a row's d2.
  ClosestPair best;
  const double r2 = p_.d_s * p_.d_s;
  const long reach = pass_grid_.cell_size() >= p_.d_s ? 1 : 2;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!is_alive(alive, i) || !finite(r[i])) continue;
    const double px = r[i].x(), py = r[i].y();
    pass_grid_.for_each_block_xy(r[i], reach, [&](std::size_t j, double xj, double yj) {
      if (j <= i) return;
      const double dx = px - xj, dy = py - yj;
      const double d2 = dx * dx + dy * dy;
      if (!(d2 <= r2)) return;  // (5.7)
      if (d2 < best.d2 || (d2 == best.d2 && (i < best.i || (i == best.i && j < best.j)))) best = {true, i, j, d2};
    });
  }
  return best;
}

core::Perception Sensor::perceive_one(std::size_t i, const std::vector<core::AgentId>& ids,
                                      const std::vector<Vec2>& positions, const std::vector<char>* alive,
                                      std::uint64_t tick) const {
  core::Perception out = empty_perception(ids.at(i), tick);
  if (!is_alive(alive, i) || !finite(positions[i])) return out;
  const double rr = std::min(p_.report_range, p_.d_s);
  for (std::size_t j = 0; j < positions.size(); ++j) {
    if (j == i || !is_alive(alive, j)) continue;
    const Vec2 r_ji = positions[j] - positions[i];   // (5.6)
    if (!(r_ji.squaredNorm() <= rr * rr)) continue;  // reported range (the pass's rows)
    if (agent_sensed(positions[i], positions[j])) out.agents.push_back({ids[j], r_ji});
  }
  sort_by_id(out);
  if (const auto o = closest_obstacle(positions[i])) {
    out.has_obstacle = true;
    out.obstacle_rel = *o - positions[i];
  }
  if (noise_) noise_->apply(out, nullptr);
  return out;
}

void Sensor::sensing_edges(const std::vector<Vec2>& positions, const std::vector<char>* alive, double radius,
                           std::vector<std::pair<std::size_t, std::size_t>>& out) const {
  out.clear();
  const double r = std::min(radius, p_.d_s);
  if (!(r >= 0.0)) return;
  grid_.build(positions, alive);
  const double r2 = r * r;
  grid_.for_each_pair(r, [&](std::size_t i, std::size_t j, double d2) {
    if (d2 <= r2 && los_clear(positions[i], positions[j])) out.emplace_back(i, j);
  });
  std::sort(out.begin(), out.end());
}

}  // namespace swarmnav::sim
