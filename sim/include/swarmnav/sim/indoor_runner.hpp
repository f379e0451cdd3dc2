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
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/indoor_record.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace swarmnav::sim {

struct IndoorRunOptions {
  std::string out_dir;             ///< run folder (docs/RUN-FOLDER.md); empty = write nothing
  int record_every = 1;            ///< write ticks.csv / edges.csv rows every this many ticks; 0 = none
  int threads = 1;                 ///< threads stepping the agents, >= 1
  bool metrics_every_tick = true;  ///< success criterion checked at every tick (false: benchmarks only)
  /// Called after every tick with (ticks done, the time limit in ticks); empty: nothing.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
};

/// Runs one indoor configuration (scenario::indoor_sim_config) to its end: success, the first
/// failure (with c.stop_on_failure) or the time limit. Throws std::invalid_argument on a bad
/// configuration (sim::checked) or options.
IndoorResult run_indoor(const IndoorSimConfig& c, const IndoorRunOptions& opts);

/// The same run one tick at a time (benchmarks, tools that watch a run). step() does one whole
/// tick (perceive, step every agent, integrate, check) and returns false once the run is over
/// (success, first failure with stop_on_failure, or time limit); finish() closes the run folder
/// and returns the result.
class IndoorRunner {
 public:
  IndoorRunner(const IndoorSimConfig& c, const IndoorRunOptions& opts);
  ~IndoorRunner();
  IndoorRunner(const IndoorRunner&) = delete;
  IndoorRunner& operator=(const IndoorRunner&) = delete;
  bool step();
  IndoorResult finish();
  std::uint64_t tick() const;  ///< ticks done
  std::size_t size() const;    ///< agents

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The world's perception of every agent, identical to sim::Sensor::perceive_all (same predicates,
/// same order after the sort by id), computed on `threads` threads: what run_indoor uses when
/// threads > 1 (the world's own perceive_all is single-threaded).
void perceive_all_parallel(const sim::Sensor& sensor, const std::vector<core::AgentId>& ids,
                           const std::vector<Eigen::Vector2d>& positions, const std::vector<char>* alive,
                           std::uint64_t tick, int threads, std::vector<core::Perception>& out);

}  // namespace swarmnav::sim
