#pragma once
// The indoor in-process runner (thesis 5.4): one IndoorWorld (sim/) and N indoor agents (agent/)
// in one process, stepped in two phases per tick:
//   1. the world computes every agent's perception from one snapshot r(k);
//   2. every agent steps from its own perception and the ranks its sensed neighbours broadcast at
//      tick k-1 (so a rank travels one hop per tick, 5.26), optionally on several threads;
//   3. the world integrates r(k+1) = r(k) + u(k) (5.1), computes the perception of r(k+1) at once
//      (the one step k+1 uses; redone if an agent is killed before it) and the monitor checks the
//      success criterion from the true state with that perception pass (sim/indoor_metrics.hpp:
//      G_n, the closest pair and the wall distances come from the pass, no second LOS search).
// For speed, phases 1 and 2 share one fork-join: agent i steps as soon as its perception row is
// made (an agent's step reads only its own row and the ranks of tick k-1), unless a fault is due
// at tick k; and the integration, the wall checks and the G_sigma symmetry count share another.
// Results do not depend on the thread count: each agent writes only its own slots, each sensing
// row is made whole by one chunk, reductions are integer sums and maxima over the chunks
// (tests/tools/indoor_perf_test.cpp). No allocation in the hot loop once buffers have grown.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/sensing.hpp"
#include "swarmnav/transport/messages.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace swarmnav::tools {

struct IndoorRunOptions {
  std::string out_dir;       ///< run folder (docs/RUN-FOLDER.md); empty = write nothing
  int record_every = 1;      ///< write ticks.csv / edges.csv rows every this many ticks; 0 = none
  int threads = 1;           ///< threads stepping the agents, >= 1
  bool stop_on_failure = true;  ///< stop at the first failure (else run to success or time limit)
  bool progress = false;     ///< progress bar on stderr (sim time / time limit)
  bool metrics_every_tick = true;  ///< success criterion checked at every tick (false: benchmarks only)
};

struct IndoorRunResult {
  bool success = false;
  std::string failure_cause;      ///< "" on success, else sim::to_string(IndoorFailure)
  std::int64_t failure_tick = -1; ///< tick of the first failure, -1 if none
  std::string failure_detail;
  std::uint64_t ticks = 0;        ///< ticks simulated
  double time = 0.0;              ///< s sim time at the end (success: when the last agent passed the end)
  std::size_t agents = 0;
  double min_pair_distance = 0.0;       ///< m, over the run
  double min_wall_distance = 0.0;       ///< m, over the run
  std::int32_t max_rank = 0;            ///< max rank estimate once every estimate had converged (< N) first
  std::int64_t rank_converged_tick = -1;  ///< first tick k >= 1 where every estimate was < N (-1: never)
  double mean_neighbour_distance = 0.0; ///< m, mean G_n edge length over the run (Fig. 5.14)
  double mean_neighbours = 0.0;         ///< mean G_n degree over the run (Fig. 5.17)
  double mean_sigma_neighbours = 0.0;   ///< mean G_sigma degree over the run
  std::size_t sigma_asymmetric = 0;     ///< agent-ticks where i kept (i,j) and j dropped it (walls only)
  std::size_t passed = 0;               ///< agents that passed the end of the path
  double wall_seconds = 0.0;            ///< s of wall clock for the whole run
};

/// Runs one indoor scenario (mode must be Indoor; throws std::invalid_argument otherwise, and
/// whatever the world / random initial state throw). Random initial states come from
/// scenario.random_init (seed random_init.seed) when enabled, else from the agents' homes. The
/// leader follows agent::indoor_leader_path(scenario waypoints, or the map's path when empty).
IndoorRunResult run_indoor(const scenario::Scenario& s, const IndoorRunOptions& opts);

/// The same run one tick at a time (benchmarks, tools that watch a run). step() does one whole
/// tick (perceive, step every agent, integrate, check) and returns false once the run is over
/// (success, first failure with stop_on_failure, or time limit); finish() closes the run folder
/// and returns the result.
class IndoorRunner {
 public:
  IndoorRunner(const scenario::Scenario& s, const IndoorRunOptions& opts);
  ~IndoorRunner();
  IndoorRunner(const IndoorRunner&) = delete;
  IndoorRunner& operator=(const IndoorRunner&) = delete;
  bool step();
  IndoorRunResult finish();
  std::uint64_t tick() const;  ///< ticks done
  std::size_t size() const;    ///< agents

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `swarmnav run --inproc SCENARIO` for indoor scenarios: records every tick into out_dir (if not
/// empty), prints the summary (text, or JSON with json = true) on stdout. Returns the exit code:
/// 0 success, 2 mission failed.
int run_indoor_inproc(const scenario::Scenario& s, const std::string& out_dir, bool json);

/// The world's perception of every agent, identical to sim::Sensor::perceive_all (same predicates,
/// same order after the sort by id), computed on `threads` threads: what run_indoor uses when
/// threads > 1 (the world's own perceive_all is single-threaded).
void perceive_all_parallel(const sim::Sensor& sensor, const std::vector<transport::AgentId>& ids,
                           const std::vector<Eigen::Vector2d>& positions, const std::vector<char>* alive,
                           std::uint64_t tick, int threads, std::vector<transport::Perception>& out);

/// summary.json contents of a result.
std::string indoor_summary_json(const IndoorRunResult& r, int indent = 2);

}  // namespace swarmnav::tools
