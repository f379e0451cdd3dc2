#pragma once
// The body of swarmnav-agent: one agent (one vehicle's companion computer) in its own process over
// DdsBus, outdoors or indoors as the scenario says. The node (node::AgentNode, node::IndoorNode)
// is the same one the in-process runners use; this adds the process around it: the discovery
// handshake (with participant re-creation when it stalls), the liveliness keep-alive while idle,
// the world watch, the rejection counts and a clean end on SIGTERM/SIGINT. Behaviour is in
// agent_process.cpp's comments; docs/TRANSPORT.md is the reference.
#include "swarmnav/process/process_options.hpp"

namespace swarmnav::process {

/// Runs the agent of `o` (o.id, o.scenario_file, ...) until its run ends, a signal stops it or its
/// world stops. Returns the exit code: 0 done or stopped by a signal, 1 an error (logged), 3 the
/// handshake did not complete within o.ready_timeout, kExitWorldStopped (world_watch.hpp).
int run_agent_process(const ProcessOptions& o);

}  // namespace swarmnav::process
