#pragma once
// What an indoor run records and reports, whichever loop drives it: the in-process runner
// (sim::IndoorRunner, agents stepped directly) and the sim node (sim::IndoorSimNode, agents over a
// Bus) both feed one IndoorRecord, so their run folders and results are the same by construction.
//
// Per tick k the loop calls, in this order: event() for the faults applied at k; tick_rows(k, ...)
// for r(k) and the inputs u(k) (only on recorded ticks); edge() for each G_sigma edge of k;
// end_of_step() with the tick's reductions; waypoint(); then, after r(k+1) = r(k) + u(k) (5.1),
// observed() with the monitor's metrics of r(k+1). finish() writes the last row, the outcome event
// and summary.json, closes the folder and returns the result.
//
// ticks.csv rank column of row k: the estimate made by step k (what the agent broadcasts for k + 1,
// 5.26); the final row (no step) repeats the last estimate.
#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/run_writer.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::sim {

using core::AgentId;
using core::Vec3;

struct IndoorSimConfig;

/// The result of an indoor run (summary.json, docs/RUN-FOLDER.md).
struct IndoorResult {
  bool success = false;
  std::string failure_cause;       ///< "" on success, else to_string(IndoorFailure) (or "not_checked")
  std::int64_t failure_tick = -1;  ///< tick of the first failure, -1 if none
  std::string failure_detail;
  std::uint64_t ticks = 0;  ///< ticks simulated
  double time = 0.0;        ///< s sim time at the end (success: when the last agent passed the end)
  std::size_t agents = 0;
  double min_pair_distance = 0.0;         ///< m, over the run
  double min_wall_distance = 0.0;         ///< m, over the run
  std::int32_t max_rank = 0;              ///< max rank estimate once every estimate had converged (< N) first
  std::int64_t rank_converged_tick = -1;  ///< first tick k >= 1 where every estimate was < N (-1: never)
  double mean_neighbour_distance = 0.0;   ///< m, mean G_n edge length over the run (Fig. 5.14)
  double mean_neighbours = 0.0;           ///< mean G_n degree over the run (Fig. 5.17)
  double mean_sigma_neighbours = 0.0;     ///< mean G_sigma degree over the run
  std::size_t sigma_asymmetric = 0;       ///< agent-ticks where i kept (i,j) and j dropped it (walls only)
  std::size_t passed = 0;                 ///< agents that passed the end of the path
  double wall_seconds = 0.0;              ///< s of wall clock for the whole run
  // Leader failover (IndoorSimConfig::failover_metrics; in summary.json only then).
  bool failover = false;
  struct LeaderSpan {
    AgentId id = 0;
    double from = 0.0;         ///< s, its first step as leader
    std::optional<double> to;  ///< s, killed or stepped back (none: led to the end)
  };
  std::vector<LeaderSpan> leaders;                ///< every agent that led, in order
  std::vector<std::optional<double>> failover_s;  ///< per leader lost: kill to one leader and every live rank < N
  double two_leaders_s = 0.0;                     ///< s, time with more than one live leader
  std::size_t waypoint_furthest = 0;              ///< 0-based index of the furthest way-point any leader headed for
  std::size_t waypoints_total = 0;                ///< way-points of the path
};

/// summary.json contents of a result.
std::string indoor_summary_json(const IndoorResult& r, int indent = 2);

/// One agent's row of tick k, as the loop knows it.
struct IndoorRow {
  Vec2 u = Vec2::Zero();           ///< m, input u(k) (5.1)
  bool has_target = false;         ///< the agent steers to a target this tick
  Vec2 target_rel = Vec2::Zero();  ///< m, target minus own position
  std::int32_t rank = 0;           ///< the estimate made by step k (5.26)
  bool leading = false;            ///< the agent leads (state LEAD)
};

class IndoorRecord {
 public:
  /// out_dir empty: nothing is written (the result is still kept). Writes scenario.yaml, meta.json
  /// and the "start" event at once. Throws std::runtime_error naming the path when the folder cannot be written.
  IndoorRecord(const IndoorSimConfig& c, const std::string& out_dir);
  bool recording() const { return writer_ != nullptr; }

  void event(double t, AgentId id, const std::string& kind, const std::string& detail);
  /// Rows of tick `tick` for every agent: row(i) gives agent i's IndoorRow (with_input) or only its
  /// rank (the final row: zero input, no target).
  template <class RowOf>
  void tick_rows(std::uint64_t tick, const IndoorWorld& world, bool with_input, RowOf row);
  void edge(std::uint64_t tick, AgentId a, AgentId b) {
    if (writer_) writer_->edge_row(tick, std::min(a, b), std::max(a, b));
  }
  /// After every agent stepped at tick k: the max rank over the live agents (rank convergence,
  /// 5.26), the G_sigma degree sum, the live count and the asymmetric G_sigma edges of the tick.
  void end_of_step(std::uint64_t k, std::int32_t tick_max, std::size_t sigma_deg, std::size_t alive,
                   std::size_t asymmetric);
  /// Leader `id`'s way-point index m at time t (an event when it changes; p is p_{m+1}).
  void waypoint(double t, AgentId id, std::size_t m, const Vec2& p);
  /// Failover metrics (IndoorSimConfig::failover_metrics; otherwise these do nothing): a leading
  /// agent was killed at t (opens a failover); after the steps of the tick at t, which agents lead
  /// (the live ones count) and whether every live agent's new rank is below N. A failover closes at
  /// the first tick with exactly one live leader and every live rank below N.
  void leader_lost(double t);
  void leaders(double t, const std::vector<char>& leading, const IndoorWorld& world, bool all_ranked);
  /// After the monitor observed r(k+1): its metrics, and a "passed_end" event per new agent.
  void observed(const IndoorTickMetrics& m, const IndoorMonitor& monitor, const IndoorWorld& world);
  void flush() {
    if (writer_) writer_->flush();
  }
  /// Final row (tick_rows(final, ..., with_input = false) is the caller's, before this), the
  /// outcome event, summary.json; closes the folder. checked = false: the success criterion was not
  /// checked at every tick (benchmarks): failure_cause "not_checked".
  IndoorResult finish(const IndoorMonitor& monitor, const IndoorWorld& world, double wall_seconds, bool checked = true);

 private:
  std::vector<AgentId> ids_;
  AgentId leader_id_ = 0;
  double Ts_ = 0.1;
  std::unique_ptr<RunWriter> writer_;
  IndoorResult res_;
  double sum_nd_ = 0.0, sum_nn_ = 0.0, sum_sn_ = 0.0;
  std::size_t metric_ticks_ = 0, nd_ticks_ = 0;
  std::int32_t max_rank_ = 0;
  bool converged_ = false;
  std::size_t last_m_ = 0;
  bool failover_ = false;
  std::vector<std::ptrdiff_t> open_span_;  // per agent: index in res_.leaders of its open span, -1 none
  std::vector<double> lost_t_;             // kill time of each failover (res_.failover_s alike)
  std::uint64_t two_ticks_ = 0;
  std::vector<char> passed_seen_;
  TickRow row_;
};

template <class RowOf>
void IndoorRecord::tick_rows(std::uint64_t tick, const IndoorWorld& world, bool with_input, RowOf row) {
  if (!writer_) return;
  const auto& r = world.positions();
  row_.tick = tick;
  row_.t = static_cast<double>(tick) * Ts_;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const IndoorRow x = row(i);
    const Vec2 u = with_input ? x.u : Vec2::Zero();
    row_.id = ids_[i];
    row_.state = x.leading ? "LEAD" : "FOLLOW";
    row_.alive = world.alive(i);
    row_.r_o = Vec3(r[i].x(), r[i].y(), 0.0);
    row_.v_o = Vec3(u.x() / Ts_, u.y() / Ts_, 0.0);
    row_.u_o = Vec3(u.x(), u.y(), 0.0);
    if (with_input && x.has_target && row_.alive) {
      const Vec2 tg = r[i] + x.target_rel;
      row_.target_o = Vec3(tg.x(), tg.y(), 0.0);
    } else {
      row_.target_o.reset();
    }
    row_.rank = x.rank;
    writer_->tick_row(row_);
  }
}

}  // namespace swarmnav::sim
