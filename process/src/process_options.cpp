#include "swarmnav/process/process_options.hpp"

#include "swarmnav/process/security.hpp"

#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/sample_limits.hpp"
#include "swarmnav/sim/sim_node.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <vector>

namespace swarmnav::process {

namespace {
// s, longest hold of a lockstep tick waiting for its messages (outdoor and indoor). A reliable
// sample lost in a full shared-memory queue is repaired on the next 0.5 s heartbeat; on a loaded
// 2-core machine that repair has been seen to take more than 1 s, which released ticks without an
// entry that was on its way and broke the equality with the in-process run. 5 s leaves room; a
// killed agent costs its peers one hold (they wait for the entry it will never send).
constexpr double kLockstepHoldTimeout = 5.0;
StopFlag g_flag;
void on_signal(int sig) {
  g_flag.stop = 1;
  g_flag.signal = sig;
  alarm(kStopGrace);
}
}  // namespace

void add_process_options(CLI::App& app, ProcessOptions& o, ProcessRole role) {
  const bool agent = role == ProcessRole::Agent;
  if (agent) app.add_option("--id", o.id, "Agent id (one of the scenario's agents)")->required();
  app.add_option("--scenario", o.scenario_file, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  if (!agent) {
    app.add_option("--out", o.out_dir, "Run folder (docs/RUN-FOLDER.md); empty: none");
    app.add_option("--status", o.status_file, "Status file for the launcher");
  }
  app.add_option("--discovery", o.discovery,
                 "Discovery servers ipv4:port[,ipv4:port...], the i-th is server id i (default $SWARMNAV_DISCOVERY or "
                 "the profile's)");
  app.add_option("--interface", o.interface_address,
                 "IPv4 address of this host's interface: UDP allow-list and locators (default: the profile's)");
  app.add_flag(
      "--no-shm", [&o](std::int64_t) { o.shared_memory = false; },
      "No shared-memory transport, UDP only (hosts emulated with network namespaces)");
  app.add_option("--profiles", o.profiles, "Fast DDS XML profiles (default transport/profiles/loopback.xml)");
  app.add_option("--log-dir", o.log_dir,
                 std::string("Write the log to DIR/") + (agent ? "agent-ID" : "sim") + ".log (default: stderr only)");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--ready-timeout", o.ready_timeout,
                 agent ? "s to wait for the sim and every peer to be discovered" : "s to wait for every agent's ready")
      ->check(CLI::PositiveNumber);
  app.add_option("--participant-id", o.participant_id,
                 "RTPS participant id (fixes the ports; the launcher gives each process its own); -1: Fast DDS picks")
      ->check(CLI::Range(-1, transport::max_participant_id(0)));
  app.add_option(
         "--speed", o.speed,
         "clock realtime: wall-clock period Ts/speed (default 1: true real time; swarmnav run --speed passes it)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_option("--secure", o.secure, "DDS-Security PKI folder (swarmnav pki init; overrides security.pki)");
}

std::string process_name(ProcessRole role, core::AgentId id) {
  return role == ProcessRole::Agent ? "agent-" + std::to_string(id) : "sim";
}

std::shared_ptr<spdlog::logger> make_process_logger(const std::string& name, const std::string& file,
                                                    const std::string& level) {
  std::vector<spdlog::sink_ptr> sinks;
  auto err = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  err->set_level(spdlog::level::warn);
  sinks.push_back(err);
  if (!file.empty()) sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file, true));
  auto log = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  log->set_level(spdlog::level::from_str(level));
  log->flush_on(spdlog::level::info);
  log->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%l] %v");
  return log;
}

transport::DdsConfig dds_config(const scenario::Scenario& s, const ProcessOptions& o, ProcessRole role,
                                std::shared_ptr<spdlog::logger> log) {
  transport::DdsConfig c;
  c.discovery_server = o.discovery;
  c.profiles_file = o.profiles;
  c.participant_id = o.participant_id;
  c.interface_address = o.interface_address;
  c.shared_memory = o.shared_memory;
  c.name = "swarmnav-" + process_name(role, o.id);
  c.topology = s.transport.topology == scenario::Topology::P2p ? transport::DdsConfig::Topology::P2p
                                                               : transport::DdsConfig::Topology::Relay;
  c.agents = s.ids();  // sim: per-agent state and perception writers
  if (s.mode == scenario::Mode::Indoor) {
    // Indoor ticks are always released in lockstep (the sim paces them in real time), each with its
    // perception. p2p: every agent reads every peer's entry and its SensedChannel keeps the sensed
    // ones; relay: the sim attaches the sensed agents' entries to each perception (docs/TRANSPORT.md).
    c.lockstep = true;
    c.expect_perception = true;
    c.relay = transport::DdsConfig::Relay::Sensed;
  } else {
    c.lockstep = s.clock != scenario::ClockMode::Realtime;  // real time: the *_rt profiles, asynchronous timers
    c.expect_perception =
        c.lockstep && s.outdoor.proximity_range > 0.0;           // proximity sensing: tick k with its perception
    c.pauses = sim::pause_windows(scenario::mission_config(s));  // nobody waits for a paused agent's entries
  }
  c.hold_timeout = kLockstepHoldTimeout;
  // Every sample checked and attributed to its writer's identity (docs/TRANSPORT.md section 10).
  c.validate = true;
  c.bind_identities = true;
  c.limits = scenario::sample_limits(s);
  c.log = std::move(log);
  // DDS-Security (docs/SECURITY.md): this process's identity from --secure or security.pki.
  apply_security(c, s, o.secure, role == ProcessRole::Sim ? transport::Sender::sim() : transport::Sender::agent(o.id));
  return c;
}

double process_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

const StopFlag& install_stop_signals() {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  return g_flag;
}

}  // namespace swarmnav::process
