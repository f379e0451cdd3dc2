#pragma once
// Indoor metrics from the true state (agents never see them) and the success criterion of
// docs/DESIGN.md ("What the thesis leaves open"): within the time limit every agent has passed the end
// of the path (is in the map's goal region), and at every tick G_n was connected (5.11-5.12, the
// thesis' "max rank < N"), no pair was closer than d_c (5.2) and no agent was closer than d_o to a
// wall (5.3) nor crossed one. A failure records its cause and tick.
#include "swarmnav/sim/indoor_world.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace swarmnav::sim {

/// One tick of metrics over the live agents.
struct IndoorTickMetrics {
  std::uint64_t tick = 0;
  double t = 0.0;                              ///< s
  std::size_t alive = 0;                       ///< live agents
  bool gn_connected = true;                    ///< G_n over live agents connected (true for <= 1 agent)
  std::size_t gn_components = 0;               ///< connected components of G_n
  std::size_t gn_edges = 0;                    ///< edges of G_n
  double min_pair_distance = 0.0;              ///< m, min |r_i - r_j| over live pairs (+inf if < 2 agents)
  core::AgentId closest_a = 0, closest_b = 0;  ///< ids of that pair (a < b)
  double min_wall_distance = 0.0;              ///< m, min distance of a live agent to a wall (+inf: no wall)
  core::AgentId closest_to_wall = 0;           ///< id of that agent
  double mean_neighbour_distance = 0.0;        ///< m, mean length of G_n edges (0 if none), Fig. 5.14
  double mean_neighbours = 0.0;                ///< mean degree in G_n, Fig. 5.17
  std::size_t in_goal = 0;                     ///< live agents in the goal region now
};

/// Metrics of the world's current state. G_n edges are written to `edges` if given (i < j, by index).
IndoorTickMetrics measure(const IndoorWorld& world, std::vector<std::pair<std::size_t, std::size_t>>* edges = nullptr);
/// The same metrics (equal, tested) from the perception pass the world just made of its current
/// state, `world.perceive_all(perception, &summary, ...)` with summary.edge_radius = d_n: G_n, the
/// closest pair and the wall distances come from the pass instead of new pair searches and LOS
/// tests, O(N + edges). Throws std::invalid_argument if the sizes or edge_radius do not match.
IndoorTickMetrics measure(const IndoorWorld& world, const std::vector<core::Perception>& perception,
                          const SensingSummary& summary,
                          std::vector<std::pair<std::size_t, std::size_t>>* edges = nullptr);
/// The same, with G_n's components counted on par's chunks (count_components, same number).
IndoorTickMetrics measure(const IndoorWorld& world, const std::vector<core::Perception>& perception,
                          const SensingSummary& summary, ParallelFor* par);

/// Number of connected components of the graph on the `alive` nodes of [0, n) with `edges`.
std::size_t count_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                             const std::vector<char>* alive = nullptr);
/// The same number with `edges` sorted by their first node (as SensingSummary::edges): each of
/// par's chunks of nodes joins its edges with both ends inside it, then the edges between chunks
/// are joined in one thread (par null or one chunk: count_components).
std::size_t count_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges,
                             const std::vector<char>* alive, ParallelFor* par);

enum class IndoorFailure { None, Disconnected, Collision, WallContact, TimeLimit };
const char* to_string(IndoorFailure f);  ///< "none", "disconnected", "collision", "wall_contact", "time_limit"

struct IndoorOutcome {
  bool done = false;  ///< success or failure decided
  bool success = false;
  IndoorFailure cause = IndoorFailure::None;  ///< first failure seen
  std::uint64_t failure_tick = 0;
  std::string detail;              ///< human-readable cause (agents, distances)
  std::uint64_t success_tick = 0;  ///< tick at which the last agent passed the end
  std::size_t passed = 0;          ///< live agents that have passed the end of the path so far
  std::uint64_t ticks_observed = 0;
  double min_pair_distance = 0.0;  ///< m, over every observed tick
  double min_wall_distance = 0.0;  ///< m, over every observed tick
  std::size_t disconnected_ticks = 0, collision_ticks = 0, wall_contact_ticks = 0;
};

/// Watches one indoor run: call observe() at k = 0 and after every step. The first violation
/// decides the outcome (done, success = false); observe() keeps accumulating the statistics, so a
/// runner may stop at done() or go on.
class IndoorMonitor {
 public:
  /// time_limit in s (> 0, finite; throws std::invalid_argument).
  explicit IndoorMonitor(double time_limit);

  const IndoorTickMetrics& observe(const IndoorWorld& world);
  /// The same from this tick's perception pass (see the second measure()): what a runner that
  /// perceives the new state right after each step calls, instead of observe(world).
  const IndoorTickMetrics& observe(const IndoorWorld& world, const std::vector<core::Perception>& perception,
                                   const SensingSummary& summary);
  /// The same, its G_n components counted on par's chunks.
  const IndoorTickMetrics& observe(const IndoorWorld& world, const std::vector<core::Perception>& perception,
                                   const SensingSummary& summary, ParallelFor* par);
  const IndoorOutcome& outcome() const { return out_; }
  bool done() const { return out_.done; }
  const IndoorTickMetrics& last() const { return last_; }
  /// Whether agent index i has passed the end of the path.
  bool passed(std::size_t i) const { return i < passed_.size() && passed_[i]; }

 private:
  void fail(IndoorFailure cause, std::uint64_t tick, std::string detail);
  const IndoorTickMetrics& judge(const IndoorWorld& world);  // outcome from last_

  double time_limit_;
  IndoorOutcome out_;
  IndoorTickMetrics last_;
  std::vector<char> passed_;
  std::size_t crossings_seen_ = 0;
};

}  // namespace swarmnav::sim
