#pragma once
// Indoor runs as separate processes (configurations from scenario/configs.hpp, the values
// sim::IndoorRunner runs too): the bodies of the
// swarmnav-agent / swarmnav-sim processes for indoor scenarios (agent_main.cpp and sim_main.cpp
// dispatch here on scenario.mode == Indoor), and an in-process run of the same nodes over MemoryBus.
//
// Fan-out (docs/TRANSPORT.md "Indoor fan-out") follows the scenario's transport.topology: p2p
// (default), every agent reads every peer's entry on swarmnav/entry and its SensedChannel keeps
// those of the agents it senses; relay, the sim attaches to each agent's perception the previous
// tick's entries of the agents it senses (communication follows sensing, 5.2.1: N samples per
// tick). Results are the same (the SensedChannel and (5.26) use only the sensed agents'
// previous-tick entries); traffic differs.
#include "swarmnav/node/indoor_node.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"

#include <csignal>
#include <string>

namespace spdlog {
class logger;
}

namespace swarmnav::process {

/// Runs the scenario in one process with IndoorSimNode + N IndoorNodes over MemoryBus (two-phase
/// lockstep); the run folder equals IndoorRunner's. Returns the result.
sim::IndoorResult run_indoor_nodes_inproc(const scenario::Scenario& s, const std::string& out_dir);

struct IndoorProcessOptions {
  core::AgentId id = 0;           ///< agent process only
  std::string discovery;          ///< discovery servers, ipv4:port[,ipv4:port...] ("" = $SWARMNAV_DISCOVERY / profile)
  std::string profiles;           ///< XML profiles ("" = default)
  double ready_timeout = 60.0;    ///< s to wait for discovery / every agent's ready
  std::string out_dir;            ///< sim only: run folder
  std::string status_file;        ///< sim only: status file for the launcher
  int participant_id = -1;        ///< RTPS participant id (transport::DdsConfig::participant_id); -1: Fast DDS picks
  std::string interface_address;  ///< transport::DdsConfig::interface_address ("" = the profile's)
  bool shared_memory = true;      ///< transport::DdsConfig::shared_memory
  std::string log_dir;            ///< where <process>.rejected.json goes (process/rejections.hpp); "": nowhere
  std::string secure;             ///< DDS-Security PKI folder (--secure; process/security.hpp); "": the scenario's
};

/// Body of `swarmnav-agent` for an indoor scenario; returns the exit code. stop is set by signals.
int indoor_agent_process(const scenario::Scenario& s, const IndoorProcessOptions& o, spdlog::logger& log,
                         volatile std::sig_atomic_t* stop);
/// Body of `swarmnav-sim` for an indoor scenario; returns the exit code.
int indoor_sim_process(const scenario::Scenario& s, const IndoorProcessOptions& o, spdlog::logger& log,
                       volatile std::sig_atomic_t* stop);

}  // namespace swarmnav::process
