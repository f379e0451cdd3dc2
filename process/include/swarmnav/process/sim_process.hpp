#pragma once
// The body of swarmnav-sim: the world of a mission (outdoor or indoor, as the scenario says) in its
// own process over DdsBus. The node (sim::SimNode, sim::IndoorSimNode) is the same one the
// in-process runners use; this adds the process around it: waiting for every agent's "ready", the
// clock, failure detection, the status file the launcher reads, the run folder's notes on why a
// run ended (summary.json "interrupted", "discovery_lost") and the rejection counts.
//
// Status file (--status): one line "state=<waiting|running|done|failed> k=.. t=.. alive=..
// agents=.. ready=.. phase=.. wall=..", while waiting also "not_ready=<ids,...>" (agents without
// "ready", at most 20 listed) and "matched=<entry writers>/<relay readers>/<command writers>/<state
// readers>/<tick readers>", and on a readiness failure "undiscovered=<ids>"; rewritten atomically
// about 5 times a second. Indoors the phase is "INDOOR".
#include "swarmnav/process/process_options.hpp"

namespace swarmnav::process {

/// Runs the world of o.scenario_file until the mission ends or a signal stops it. Returns the exit
/// code: 0 the mission ran to its end, 1 an error or a signal (summary.json then says why), 3 not
/// every agent was ready within o.ready_timeout.
int run_sim_process(const ProcessOptions& o);

}  // namespace swarmnav::process
