#pragma once
// The DDS launcher behind `swarmnav run` (without --inproc): one run = a Fast DDS discovery server
// on 127.0.0.1 (free port), the swarmnav-sim process and one swarmnav-agent process per agent, all
// in one process group led by the server.
//
//  1. writes <out>/logs/scenario.input.yaml (to_yaml of the scenario) for the children;
//  2. starts the server, the sim (which writes the run folder, docs/RUN-FOLDER.md) and the agents;
//  3. waits until every agent discovered every peer (the sim starts tick 0 then; timeout);
//  4. runs: a live progress line on stderr, the scenario faults applied as kill -9 of the agent's
//     process when the sim reaches their time (the sim has already removed the agent from the alive
//     list at that tick, so the run stays deterministic);
//  5. at the end (or on Ctrl-C, a hang, an agent dying before the start): SIGTERM then SIGKILL to
//     every child it started, all reaped; `fastdds shm clean` after kill -9s. A discovery server
//     that dies during the run is logged and the run goes on (the matched participants talk
//     directly; the sim records it in summary.json, docs/TRANSPORT.md section 11); before the start
//     it is an error unless another server is up. If the launcher itself dies (kill -9), its
//     children get SIGTERM (PR_SET_PDEATHSIG): the sim closes the run folder (summary.json with
//     `interrupted`) and every process deletes its participant. When the sim dies
//     during the run, the launcher says so (pid, signal or status, last tick), gives the agents
//     world_timeout + 5 s to notice and exit by themselves (world_watch.hpp), stops the rest and
//     throws; the run folder stays readable up to the sim's last tick.
// Logs: <out>/logs/sim.log, agent-<id>.log (spdlog), *.out (stdout/stderr), discovery_server.log.
#include "swarmnav/scenario/scenario.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace swarmnav::process {

struct LaunchOptions {
  std::string
      bin_dir;  ///< swarmnav-sim/-agent location; empty: $SWARMNAV_BIN_DIR, else next to this executable, else ../bin
  std::string profiles_file;       ///< Fast DDS XML profiles; empty: transport/profiles/loopback.xml
  std::string log_level = "info";  ///< of the children: trace, debug, info, warn, error
  bool progress = true;            ///< live progress line on stderr
  double ready_timeout = 0.0;      ///< s for discovery and the ready handshake; 0: 30 + 0.5 s per agent
  double hang_timeout = 0.0;  ///< s without a new tick before the run is declared hung; 0: max(10, 5 lockstep_timeout)
  /// Crashes the sim is NOT told about: kill -9 of the agent's process when the sim reaches t; the
  /// sim must notice by itself (liveliness lost, or lockstep_timeout) and declare it failed.
  std::vector<scenario::FaultSpec> crashes;
  /// s of sim time at which the launcher kill -9s the sim (a test of "the sim dies"); < 0: never.
  double sim_crash_t = -1.0;
  /// Discovery servers on 127.0.0.1, 1 or 2 (server ids 0 and 1, each on a free port); every
  /// process lists all of them (DdsConfig::discovery_server), so one server can die.
  int discovery_servers = 1;
  /// s of sim time at which the launcher kill -9s discovery server 0 (a test of "the discovery
  /// server dies"); < 0: never.
  double server_crash_t = -1.0;
  bool shared_memory = true;  ///< false: every DDS process with --no-shm (UDP only)
  /// clock realtime: every process's wall-clock period is Ts / speed (their --speed), > 0; 1 is
  /// true real time. No effect in lockstep.
  double speed = 1.0;
  /// stdout: summary.json (json) or the timeline at the end; stderr: a line per injected fault.
  /// false for runs that are one of many (`swarmnav sweep --dds` trials): launcher.log has it all.
  bool narrate = true;
};

/// The run was interrupted by the user (SIGINT / SIGTERM to the launcher): not a failure of the
/// run, and a caller running many (`swarmnav sweep --dds`) stops there.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs an outdoor scenario over DDS processes into out_dir. Prints summary.json (json) or the
/// timeline to stdout. Returns 0 when the mission succeeded, 2 when it ran but did not succeed.
/// Throws std::runtime_error (with the log tail of the process concerned) when the run itself
/// failed, Interrupted when SIGINT or SIGTERM stopped it; every child has been stopped and reaped
/// by then.
int run_dds(const scenario::Scenario& s, const std::string& out_dir, bool json);
int run_dds(const scenario::Scenario& s, const std::string& out_dir, bool json, const LaunchOptions& opt);

}  // namespace swarmnav::process
