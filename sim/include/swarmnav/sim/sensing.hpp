#pragma once
// Sensing model of the thesis (5.2.4), computed exactly from the true state:
// - agent j is sensed by agent i (relative position r_ji = r_j - r_i, 5.6) iff |r_j - r_i| <= d_s
//   (5.7) and the segment L_ij (5.4) keeps a clearance >= d_l from every wall (5.8), i.e. the
//   segment-segment distance from L_ij to each wall is >= d_l. Other agents never block the line
//   of sight ("an agent can be detected even if a third agent interrupts the LOS").
// - a wall point r_o is sensed iff |r_o - r_i| <= d_s (5.9) and no wall point on the ray from r_i
//   through r_o (5.5) is closer to r_i than r_o (5.10).
// - the closest sensed wall point o_i (5.32) is the closest point of all walls when that is
//   within d_s, and there is none otherwise (proof in sensing.cpp, checked against brute force
//   in tests/sim/sensing_test.cpp).
// Sensing is symmetric (5.7 and 5.8 do not depend on the order of i and j), so G_s is undirected.
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/geometry.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/parallel_for.hpp"
#include "swarmnav/sim/perception_noise.hpp"
#include "swarmnav/sim/spatial_grid.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace swarmnav::sim {

struct SensingParams {
  double d_s = 2.0;   ///< m, sensing range (5.7, 5.9), > 0, Table 5.1
  double d_l = 0.05;  ///< m, line-of-sight clearance (5.8), >= 0, Table 5.1
  /// m, > 0 (values above d_s mean d_s): the perceptions made by perceive_all / perceive_one list
  /// the sensed agents j with |r_j - r_i| <= report_range only. Sensing itself is unchanged (G_s,
  /// agent_sensed, los_clear, sensing_edges, the obstacle point within d_s); a pair beyond the
  /// range is simply not written (nor LOS-tested) by the pass. Default: every sensed agent. The
  /// indoor world sets d_n (IndoorWorld): the agents consume only N_i(G_n) (5.11-5.12).
  double report_range = std::numeric_limits<double>::infinity();
};

// ---- reference (brute-force) predicates over a list of walls; exact, O(number of walls) ----

/// (5.8): the segment a-b keeps distance >= d_l from every wall.
bool los_clear(const std::vector<Segment>& walls, const Vec2& a, const Vec2& b, double d_l);
/// (5.7) and (5.8): j at r_j is sensed by i at r_i.
bool agent_sensed(const std::vector<Segment>& walls, const Vec2& r_i, const Vec2& r_j, const SensingParams& p);
/// (5.9) and (5.10): the wall point r_o is sensed from r_i. A hit of the ray closer than r_o by
/// less than 1e-9 m (relative) counts as r_o itself (r_o lies on its own wall).
bool obstacle_point_visible(const std::vector<Segment>& walls, const Vec2& r_i, const Vec2& r_o, double d_s);
/// Closest point of all walls to p (nullopt if there are no walls).
std::optional<Vec2> closest_wall_point(const std::vector<Segment>& walls, const Vec2& p);

/// Closest pair of live agents (by index, i < j) among the pairs within d_s of each other, walls
/// or not; ties go to the smallest (i, j).
struct ClosestPair {
  bool found = false;  ///< false: no live pair within d_s
  std::size_t i = 0, j = 0;
  double d2 = std::numeric_limits<double>::infinity();  ///< m^2, squared distance
};

/// What one perception pass learnt besides the perceptions, by agent index, so that the per-tick
/// metrics (sim/indoor_metrics.hpp) need not repeat its pair search and LOS tests (5.7-5.8).
struct SensingSummary {
  /// m, set by the caller before the pass: radius of `edges`, in [0, d_s] (d_n gives G_n). The
  /// pass's rows reach at least this far (max(report_range, edge_radius)) so that edges are whole.
  double edge_radius = 0.0;
  /// Sensed pairs (i < j, ascending) with |r_i - r_j| <= edge_radius: exactly what
  /// Sensor::sensing_edges(positions, alive, edge_radius) gives.
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  ClosestPair closest;  ///< over every live pair within d_s (LOS or not), whatever report_range
};

/// Sensing over a map with the wall grid and a spatial grid: what the sim computes every tick.
/// Not thread-safe (keeps scratch buffers); one call may run its own work on several threads.
class Sensor {
 public:
  /// Throws std::invalid_argument unless d_s > 0, d_l >= 0 (finite) and report_range > 0 (not NaN).
  Sensor(const Map& map, const SensingParams& p);

  const SensingParams& params() const { return p_; }
  const WallGrid& wall_grid() const { return walls_; }
  /// Measurement errors of the perceptions this sensor makes (perceive_all, perceive_one): applied
  /// to each row once it is complete, before row_done; the sensing graph, the summary and every
  /// other query stay exact. Default: none (the thesis' exact sensing).
  void set_noise(const PerceptionNoise& noise) { noise_ = noise; }

  /// (5.8) through the wall grid.
  bool los_clear(const Vec2& a, const Vec2& b) const;
  /// (5.7) and (5.8) through the wall grid.
  bool agent_sensed(const Vec2& r_i, const Vec2& r_j) const;
  /// (5.32): closest sensed wall point of an agent at p, nullopt if none within d_s.
  std::optional<Vec2> closest_obstacle(const Vec2& p) const;
  /// Exact distance from p to the nearest wall (+infinity if the map has no wall).
  double wall_distance(const Vec2& p) const;
  /// A lower bound of wall_distance(p) (never above it), O(1): from a coarse field of the walls'
  /// distance to cell centres made at construction (minus the cell's half-diagonal and a rounding
  /// margin); 0 outside the field. Lets a caller that wants the minimum over many points measure
  /// only the points that can beat the best found so far (sim/indoor_metrics.cpp).
  double wall_distance_lower_bound(const Vec2& p) const {
    if (field_lb_.empty()) return std::numeric_limits<double>::infinity();  // no wall: distance +inf
    const double fx = (p.x() - field_origin_.x()) / field_cell_, fy = (p.y() - field_origin_.y()) / field_cell_;
    // Outside the field, or not finite (the comparisons fail for NaN): 0.
    if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(field_nx_) && fy < static_cast<double>(field_ny_)))
      return 0.0;
    return field_lb_[static_cast<std::size_t>(static_cast<long>(fy) * field_nx_ + static_cast<long>(fx))];
  }

  /// Perception of every agent from one snapshot (positions by index, ids by index, alive by index
  /// or nullptr = all alive). out[i] is agent i's perception; a dead agent gets an empty one and
  /// is sensed by nobody. Sensed agents (those within report_range) are sorted by id. Cost ~O(N)
  /// at bounded density.
  void perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                    const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out) const;
  /// The same perception (bit for bit, for any executor), plus, if summary is not null, the
  /// summary of the pass (summary->edge_radius is read, the rest written). With par, the agents
  /// are split into par->chunks() chunks run on its threads; each agent's row is made whole by the
  /// chunk that owns the agent (a pair is found from both of its agents).
  /// No allocation once the buffers have grown.
  void perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                    const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out,
                    SensingSummary* summary, ParallelFor* par) const;
  /// The same pass, calling row_done(chunk, i, sensed) for every agent i (dead ones too) as soon as
  /// out[i] is complete, on the thread that computed it; sensed[k] is the index of
  /// out[i].agents[k] (nothing for an agent that senses nobody). A runner can step agent i right
  /// there, while its perception is in cache, instead of in a fork-join of its own. row_done may
  /// read out[i] and write only what belongs to agent i; it must not throw. row_done may be null.
  using RowDone = std::function<void(int chunk, std::size_t i, const std::uint32_t* sensed)>;
  void perceive_all(const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                    const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out,
                    SensingSummary* summary, ParallelFor* par, const RowDone* row_done) const;
  /// Perception of agent i alone (O(N) over agents), the same row as perceive_all's.
  core::Perception perceive_one(std::size_t i, const std::vector<core::AgentId>& ids,
                                const std::vector<Vec2>& positions, const std::vector<char>* alive,
                                std::uint64_t tick) const;
  /// Edges (i < j, by index, ascending) of the sensing graph G_s restricted to |r_j - r_i| <= radius
  /// (radius <= d_s): radius = d_n gives G_n (5.11-5.12), radius = d_s gives G_s.
  void sensing_edges(const std::vector<Vec2>& positions, const std::vector<char>* alive, double radius,
                     std::vector<std::pair<std::size_t, std::size_t>>& out) const;

 private:
  // Per-chunk scratch of a perception pass. Its own cache lines: the pass writes the vectors' ends
  // (push_back) for every pair, and two chunks run at once on different cores.
  struct alignas(64) ChunkScratch {
    // One agent's agents within d_s before the LOS test: index and |r_j - r_i|^2 (m^2, the same
    // bits whichever of i, j comes first). Two arrays: a {j, d2} struct written as two stores and
    // read back as one stalls the store-to-load forwarding.
    std::vector<std::uint32_t> near_j;
    std::vector<double> near_d2;
    std::vector<std::uint32_t> sensed;  // their indices after the LOS test, aligned with the row
    // LOS results of the chunk's agents already done: agent i's pairs (i, j > i) found blocked are
    // blocked[blocked_at[i - begin] .. blocked_at[i - begin + 1]), so the pair is not tested again
    // from j when j is in the same chunk.
    std::vector<std::uint32_t> blocked;
    std::vector<std::uint32_t> blocked_at;
    std::vector<std::uint32_t> cand;                         // candidate walls near one agent
    std::vector<std::uint32_t> stamp;                        // by wall: the mark of the last gather that listed it
    std::uint32_t mark = 0;                                  // one new mark per gather (0 = never listed)
    std::vector<std::pair<std::size_t, std::size_t>> edges;  // the chunk's pairs within the edge radius
    ClosestPair best;
  };
  // The pass's inputs, for the chunk function (which captures only `this`).
  struct PassInputs {
    const std::vector<core::AgentId>* ids = nullptr;
    const std::vector<Vec2>* r = nullptr;
    const std::vector<char>* alive = nullptr;
    std::vector<core::Perception>* out = nullptr;
    std::uint64_t tick = 0;
    double edge_r2 = -1.0;  // m^2, squared edge radius of the summary (< 0: none)
    double row_r = 0.0;     // m, radius of the rows: min(d_s, max(report_range, edge radius))
    double row_r2 = 0.0;    // m^2, row_r^2
    bool ids_sorted = true;
    const RowDone* row_done = nullptr;
  };
  void chunk_pass(int chunk, std::size_t begin, std::size_t end) const;
  // Closest live pair within d_s by a search of its own (ties to the smallest (i, j)): the summary's
  // pair when no row held one (no pair within the rows' radius, which is then below d_s).
  ClosestPair closest_within_ds(const std::vector<Vec2>& r, const std::vector<char>* alive) const;
  bool los_clear_candidates(const Vec2& a, const Vec2& b, const std::vector<std::uint32_t>& cand) const;

  SensingParams p_;
  std::optional<PerceptionNoise> noise_;
  WallGrid walls_;
  std::vector<Box> wall_box_;  // bounding box of each wall, by index
  // Coarse field for wall_distance_lower_bound: lower bound of the wall distance over each square
  // cell (m), cells of field_cell_ m from field_origin_, row-major; empty = no wall.
  Vec2 field_origin_ = Vec2::Zero();
  double field_cell_ = 1.0;
  long field_nx_ = 0, field_ny_ = 0;
  std::vector<double> field_lb_;
  mutable SpatialGrid grid_;       // cells >= d_s, for sensing_edges
  mutable SpatialGrid pass_grid_;  // cells just above d_s / 2, for the perception pass
  mutable std::vector<ChunkScratch> chunks_;
  mutable PassInputs in_;
};

/// Brute-force perception of every agent (all pairs, all walls): the reference for tests and
/// benchmarks. Same output contract as Sensor::perceive_all.
void perceive_all_brute_force(const std::vector<Segment>& walls, const SensingParams& p,
                              const std::vector<core::AgentId>& ids, const std::vector<Vec2>& positions,
                              const std::vector<char>* alive, std::uint64_t tick, std::vector<core::Perception>& out);

}  // namespace swarmnav::sim
