#pragma once
// The outdoor mission in one process: one MemoryHub, one SimNode, N AgentNodes, lockstep. Each tick
// is two-phase: every agent steps on the states of tick k (their entries reach the others through
// the channel model, one tick later at the earliest), then the sim integrates. The loop holds no
// mission logic and no state of its own: a lockstep DDS run of the same nodes gives the same
// trajectories.
#include "swarmnav/sim/sim_node.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>

namespace swarmnav::sim {

struct Progress {
  std::uint64_t tick = 0;        ///< ticks done
  std::uint64_t tick_limit = 0;  ///< ticks of the time limit (duration / Ts)
  double t = 0.0;                ///< s, sim time
  MissionPhase phase = MissionPhase::Init;
  std::size_t alive = 0;
  std::size_t agents = 0;
};

struct RunResult {
  nlohmann::json summary;  ///< as written to summary.json
  double wall_time = 0.0;  ///< s
};

/// Runs the mission to its end (every live agent finished, or the time limit). out_dir empty: no
/// run folder. progress, if set, is called after every tick.
RunResult run_inproc(const MissionConfig& m, const std::string& out_dir = "",
                     const std::function<void(const Progress&)>& progress = {});

}  // namespace swarmnav::sim
