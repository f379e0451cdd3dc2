#pragma once
// What the swarmnav-agent and swarmnav-sim processes share (agent_process.hpp, sim_process.hpp):
// their command-line options, their logger, their stop signals and the DdsConfig a process builds
// from the scenario and its options. One definition for both processes, outdoors and indoors.
#include "swarmnav/core/messages.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <csignal>
#include <memory>
#include <string>

namespace CLI {
class App;
}
namespace spdlog {
class logger;
}

namespace swarmnav::process {

enum class ProcessRole { Agent, Sim };

/// The options of a swarmnav-agent or swarmnav-sim process (add_process_options() declares them).
struct ProcessOptions {
  core::AgentId id = 0;            ///< agent: its id, one of the scenario's agents
  std::string scenario_file;       ///< scenario (YAML, docs/SCENARIO.md)
  std::string discovery;           ///< discovery servers ipv4:port[,...] (transport::DdsConfig::discovery_server)
  std::string interface_address;   ///< transport::DdsConfig::interface_address ("" = the profile's)
  bool shared_memory = true;       ///< transport::DdsConfig::shared_memory (--no-shm: false)
  std::string profiles;            ///< Fast DDS XML profiles ("" = transport/profiles/loopback.xml)
  std::string log_dir;             ///< DIR/<process>.log and DIR/<process>.rejected.json; "": stderr only
  std::string log_level = "info";  ///< trace, debug, info, warn, error
  double ready_timeout = 60.0;     ///< s to wait for the handshake (agent) or every agent's ready (sim), > 0
  int participant_id = -1;         ///< transport::DdsConfig::participant_id; -1: Fast DDS picks
  double speed = 1.0;              ///< clock realtime: wall-clock period Ts / speed, [0.01, 100]
  std::string out_dir;             ///< sim: run folder (docs/RUN-FOLDER.md); "": none
  std::string status_file;         ///< sim: status file for the launcher ("": none)
};

/// Declares the options of `role` on `app`, bound to `o`.
void add_process_options(CLI::App& app, ProcessOptions& o, ProcessRole role);

/// "agent-<id>" or "sim": the name of the process's log, rejection file and participant.
std::string process_name(ProcessRole role, core::AgentId id);

/// The process's logger: warnings and errors to stderr, everything at `level` to `file` (if not
/// empty), flushed at every info line.
std::shared_ptr<spdlog::logger> make_process_logger(const std::string& name, const std::string& file,
                                                    const std::string& level);

/// The bus configuration of the process from the scenario (clock, topology, mode, sample limits)
/// and its options: every sample validated and bound to its writer's identity (docs/TRANSPORT.md
/// section 10).
transport::DdsConfig dds_config(const scenario::Scenario& s, const ProcessOptions& o, ProcessRole role,
                                std::shared_ptr<spdlog::logger> log);

/// CPU time (user + system) of this process so far, s: the processes' stats lines.
double process_cpu_seconds();

/// Set by SIGTERM and SIGINT (install_stop_signals()); `signal` is the last one received.
struct StopFlag {
  volatile std::sig_atomic_t stop = 0;
  volatile std::sig_atomic_t signal = 0;
};
/// Installs the SIGTERM/SIGINT handlers once and returns the flag they set. A process still
/// running kStopGrace s after the signal (stuck in its DDS teardown) is ended by SIGALRM.
const StopFlag& install_stop_signals();
constexpr unsigned kStopGrace = 10;  ///< s

}  // namespace swarmnav::process
