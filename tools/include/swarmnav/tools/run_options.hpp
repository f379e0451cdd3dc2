#pragma once
// `swarmnav run`: options and the in-process entry points (the DDS launcher is separate, see
// tools/launcher.hpp when present; the integrator wires it into cmd_run.cpp).
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"
#include "swarmnav/sim/sim_node.hpp"

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace swarmnav::tools {

struct RunOptions {
  std::string scenario_path;  ///< empty: the built-in default (default_outdoor_scenario(8))
  std::string out_dir;        ///< run folder; empty: runs/<scenario name>-<UTC time>
  bool inproc = false;        ///< in one process (MemoryBus) instead of DDS processes
  bool json = false;          ///< print summary.json instead of the timeline
  bool progress = false;      ///< live progress line on stderr (cmd_run sets it when stderr is a TTY)
};

/// The scenario-independent mission description the sim and agent nodes are built from. The DDS
/// processes use it too: sim::SimNode(mission_config(s), bus, out) and
/// agent::AgentNode(sim::agent_node_config(mission_config(s), id), bus).
/// Throws std::invalid_argument if the scenario is not an outdoor one.
sim::MissionConfig mission_config(const scenario::Scenario& s);

/// Runs an outdoor scenario in-process into opts.out_dir (empty: no run folder) and returns the
/// result (summary.json content, wall time).
sim::RunResult run_outdoor_inproc(const scenario::Scenario& s, const RunOptions& opts);

/// Human-readable mission timeline and metrics of a summary (what `swarmnav run` prints).
std::string format_timeline(const nlohmann::json& summary);

/// The first `limit` of `ids` (in their order) that are not in `ready`, comma-separated; "" when
/// none is missing. What the sim's readiness error names.
std::string missing_ids(const std::vector<transport::AgentId>& ids, const std::set<transport::AgentId>& ready,
                        std::size_t limit = 20);

}  // namespace swarmnav::tools
