#pragma once
// An indoor run of the process nodes in one process: sim::IndoorSimNode and N node::IndoorNode over
// MemoryBus (two-phase lockstep), the same nodes swarmnav-sim and swarmnav-agent run over DDS
// (sim_process.hpp, agent_process.hpp). Its run folder equals sim::IndoorRunner's: the tests
// compare both, and the DDS runs, with it.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_record.hpp"

#include <string>

namespace swarmnav::process {

/// Runs the indoor scenario `s` to its end; writes the run folder to out_dir ("" = none). Returns the result.
sim::IndoorResult run_indoor_nodes_inproc(const scenario::Scenario& s, const std::string& out_dir);

}  // namespace swarmnav::process
