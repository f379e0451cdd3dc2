#pragma once
// `swarmnav run`: options and the in-process entry point of outdoor scenarios (the DDS launcher is
// process::run_dds, swarmnav/process/launcher.hpp).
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
  bool force = false;         ///< empty a non-empty out_dir first (else it is refused)
  bool progress = false;      ///< progress bar on stderr (tools/progress.hpp; cmd_run sets it unless --json)
  std::string topology;       ///< "p2p" | "relay": overrides the scenario's transport.topology; empty: keep it
  double speed = 1.0;         ///< DDS runs with clock realtime: wall-clock period Ts / speed, > 0
  std::string secure;         ///< DDS runs: PKI folder (docs/SECURITY.md); overrides the scenario's security.pki
  double ready_timeout = 0.0;  ///< DDS runs: s for discovery and the ready handshake, > 0; 0: 30 + 0.5 s per agent
};

/// Runs an outdoor scenario in-process into opts.out_dir (empty: no run folder) and returns the
/// result (summary.json content, wall time).
sim::RunResult run_outdoor_inproc(const scenario::Scenario& s, const RunOptions& opts);

}  // namespace swarmnav::tools
