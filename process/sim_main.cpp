// swarmnav-sim --scenario FILE: the world of an outdoor mission in its own process over DdsBus.
// The node (sim::SimNode) is the same one the in-process runner uses; this file adds the process
// around it: options, logs, waiting for every agent's "ready", the clock, failure detection and a
// status file the launcher reads for its progress line.
//
// Clock modes (scenario key clock):
// - lockstep: tick k+1 is published as soon as every live agent answered tick k;
// - realtime: asynchronous sampling (thesis 2.3.6), the *_rt QoS (DdsConfig::lockstep = false):
//   tick k+1 is integrated at t0 + (k+1) Ts_wall with the newest command of every agent (zero-order
//   hold, SimNode::step_realtime), nobody is waited for; the agents step on their own timers.
//   Ts_wall = Ts / speed (--speed, default 1: a faster-than-real-time
//   wall clock for tests, same protocol). A tick that starts more than Ts_wall/2 after its due time
//   is a missed period; the due times stay on the grid t0 + k Ts_wall, so a late sim catches up and
//   sim time keeps following the wall clock. summary.json gets "missed_periods" {sim, agents,
//   per_agent} (the agents' from their "missed_period" events).
// Failure detection: an agent that has not answered the current tick and whose command writer has
// been without liveliness for 0.5 s (kill -9: ~1 s in all), or that has not answered within
// lockstep_timeout, is declared failed (SimNode::fail_agent).
//
// Readiness (lockstep and real time): every agent sent its "ready" (it matched the sim's endpoints
// and, topology p2p, heard a hello from every peer) and the sim matched, from its side, every
// agent's command writer and state and tick readers, and in topology relay also its entry writer
// and relay (batch) reader: then the sim's DdsBus relays the swarm map (dds_bus.hpp). In p2p the
// sim has no entry endpoint. meta.json and summary.json record the topology ("topology").
//
// Status file (--status): one line "state=<waiting|running|done|failed> k=.. t=.. alive=..
// agents=.. ready=.. phase=.. wall=..", while waiting also "not_ready=<ids,...>" (agents without
// "ready", at most 20 listed) and "matched=<entry writers>/<relay readers>/<command writers>/<state
// readers>/<tick readers>", rewritten atomically about 5 times a second.
#include "swarmnav/process/indoor_dds.hpp"
#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/run_text.hpp"
#include "swarmnav/process/security.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/sample_limits.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/sim_node.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <thread>

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_signal = 0;
constexpr unsigned kStopGrace = 10;  // s after a signal before SIGALRM ends a process stuck in its teardown
void on_signal(int sig) {
  g_stop = 1;
  g_signal = sig;
  alarm(kStopGrace);
}

using Clock = std::chrono::steady_clock;
constexpr double kLivelinessGrace = 0.5;  // s an agent's liveliness must stay lost before it is declared failed
constexpr double kRealtimeSilence = 1.0;  // s of wall time without a new command (real time) before liveliness counts
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::shared_ptr<spdlog::logger> make_logger(const std::string& file, const std::string& level) {
  std::vector<spdlog::sink_ptr> sinks;
  auto err = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  err->set_level(spdlog::level::warn);
  sinks.push_back(err);
  if (!file.empty()) sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file, true));
  auto log = std::make_shared<spdlog::logger>("sim", sinks.begin(), sinks.end());
  log->set_level(spdlog::level::from_str(level));
  log->flush_on(spdlog::level::info);
  log->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%l] %v");
  return log;
}

struct Status {
  std::string path;
  void write(const std::string& state, std::uint64_t k, double t, std::size_t alive, std::size_t agents,
             std::size_t ready, const char* phase, double wall, const std::string& extra = "") const {
    if (path.empty()) return;
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) return;
    std::fprintf(f, "state=%s k=%llu t=%.3f alive=%zu agents=%zu ready=%zu phase=%s wall=%.3f%s%s\n", state.c_str(),
                 static_cast<unsigned long long>(k), t, alive, agents, ready, phase, wall, extra.empty() ? "" : " ",
                 extra.c_str());
    std::fclose(f);
    std::rename(tmp.c_str(), path.c_str());
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmnav-sim - the world of an outdoor mission over Fast DDS"};
  std::string scenario_file, out_dir, discovery, profiles, log_dir, status_file, level = "info";
  double ready_timeout = 60.0;
  double speed = 1.0;
  int participant_id = -1;
  std::string interface_address;
  std::string secure;  // DDS-Security PKI folder (process/security.hpp)
  bool no_shm = false;
  app.add_option("--scenario", scenario_file, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "Run folder (docs/RUN-FOLDER.md); empty: none");
  app.add_option("--discovery", discovery,
                 "Discovery servers ipv4:port[,ipv4:port...], the i-th is server id i (default $SWARMNAV_DISCOVERY or "
                 "the profile's)");
  app.add_option("--interface", interface_address,
                 "IPv4 address of this host's interface: UDP allow-list and locators (default: the profile's)");
  app.add_option("--secure", secure, "DDS-Security PKI folder (swarmnav pki init; overrides security.pki)");
  app.add_flag("--no-shm", no_shm, "No shared-memory transport, UDP only (hosts emulated with network namespaces)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (default transport/profiles/loopback.xml)");
  app.add_option("--log-dir", log_dir, "Write the log to DIR/sim.log (default: stderr only)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--status", status_file, "Status file for the launcher");
  app.add_option("--ready-timeout", ready_timeout, "s to wait for every agent's ready")->check(CLI::PositiveNumber);
  app.add_option("--participant-id", participant_id,
                 "RTPS participant id (fixes the ports; the launcher gives each process its own); -1: Fast DDS picks")
      ->check(CLI::Range(-1, swarmnav::transport::max_participant_id(0)));
  app.add_option(
         "--speed", speed,
         "clock realtime: wall-clock period Ts/speed (default 1: true real time; swarmnav run --speed passes it)")
      ->check(CLI::Range(0.01, 100.0));
  CLI11_PARSE(app, argc, argv);

  const pid_t parent = getppid();  // the launcher, when it started the sim
  auto log = make_logger(log_dir.empty() ? "" : log_dir + "/sim.log", level);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const Status status{status_file};
  try {
    const swarmnav::scenario::Scenario s = swarmnav::scenario::load_scenario_file(scenario_file);
    if (s.mode == swarmnav::scenario::Mode::Indoor)  // indoor world: tools/indoor_dds.hpp
      return swarmnav::process::indoor_sim_process(s,
                                                   {0, discovery, profiles, ready_timeout, out_dir, status_file,
                                                    participant_id, interface_address, !no_shm, log_dir, secure},
                                                   *log, &g_stop);
    const swarmnav::sim::MissionConfig mission = swarmnav::scenario::mission_config(s);
    const bool realtime = s.clock == swarmnav::scenario::ClockMode::Realtime;
    const std::size_t n = mission.ids.size();
    swarmnav::transport::DdsConfig cfg;
    cfg.discovery_server = discovery;
    cfg.profiles_file = profiles;
    cfg.lockstep = !realtime;  // real time: the *_rt profiles
    cfg.name = "swarmnav-sim";
    cfg.participant_id = participant_id;
    cfg.interface_address = interface_address;
    cfg.shared_memory = !no_shm;
    cfg.agents = mission.ids;
    const bool p2p = s.transport.topology == swarmnav::scenario::Topology::P2p;
    cfg.topology =
        p2p ? swarmnav::transport::DdsConfig::Topology::P2p : swarmnav::transport::DdsConfig::Topology::Relay;
    // Every sample checked and attributed to its writer's identity (docs/TRANSPORT.md section 10).
    cfg.validate = true;
    cfg.bind_identities = true;
    cfg.limits = swarmnav::scenario::sample_limits(s);
    cfg.log = log;
    swarmnav::process::apply_security(cfg, s, secure, swarmnav::transport::Sender::sim());
    swarmnav::transport::DdsBus bus(swarmnav::transport::BusRole::sim(), cfg);
    // Rejected samples for the run folder (process/rejections.hpp), also on every return below.
    swarmnav::process::RejectionsFile rejections(log_dir.empty() ? "" : log_dir + "/sim.rejected.json");
    struct WriteRejections {
      swarmnav::process::RejectionsFile& file;
      swarmnav::transport::DdsBus& bus;
      ~WriteRejections() { file.update(bus.rejections(), true); }
    } write_rejections{rejections, bus};
    swarmnav::sim::SimNode sim(mission, bus, out_dir);
    const std::string topology = swarmnav::scenario::to_string(s.transport.topology);
    if (!out_dir.empty())
      swarmnav::process::add_json_key((std::filesystem::path(out_dir) / "meta.json").string(), "topology", topology);
    sim.note_summary("topology", topology);
    log->info("profiles {}", bus.profiles_file());
    log->info("participant up: scenario {} ({} agents, clock {}, topology {}, lockstep timeout {} s)", s.name, n,
              swarmnav::scenario::to_string(s.clock), topology, s.lockstep_timeout);

    // Every agent ready (and matched from this side too) before tick 0.
    const auto t_ready = Clock::now();
    std::set<swarmnav::core::AgentId> ready;
    std::vector<swarmnav::core::RunEvent> events;
    for (;;) {
      if (g_stop) {
        status.write("failed", 0, 0.0, 0, n, ready.size(), "INIT", since(t_ready));
        log->warn("signal before the run started");
        return 1;
      }
      events.clear();
      bus.take_events(events);
      for (const auto& e : events)
        if (e.kind == "ready") {
          ready.insert(e.id);
          log->debug("agent {} ready: {}", e.id, e.detail);
        }
      const auto m = bus.matched();
      const int ni = static_cast<int>(n);
      const bool entries_ok = p2p || (m.entry_writers >= ni && m.relay_readers >= ni);  // p2p: no entry endpoint
      if (ready.size() == n && entries_ok && m.command_writers >= ni && m.state_readers >= ni && m.tick_readers >= ni)
        break;
      const std::string not_ready = swarmnav::process::missing_ids(mission.ids, ready);  // the first 20
      const std::string matched = std::to_string(m.entry_writers) + "/" + std::to_string(m.relay_readers) + "/" +
                                  std::to_string(m.command_writers) + "/" + std::to_string(m.state_readers) + "/" +
                                  std::to_string(m.tick_readers);
      const std::string extra = (not_ready.empty() ? "" : "not_ready=" + not_ready + " ") + "matched=" + matched;
      if (since(t_ready) > ready_timeout) {
        std::string unknown;  // agents whose participant the sim never discovered (by name)
        const auto names = bus.discovered_names();
        for (auto id : mission.ids)
          if (!std::binary_search(names.begin(), names.end(), "swarmnav-agent-" + std::to_string(id)))
            unknown += (unknown.empty() ? "" : ",") + std::to_string(id);
        if (!unknown.empty()) log->error("participants of agents {} never discovered by the sim", unknown);
        status.write("failed", 0, 0.0, 0, n, ready.size(), "INIT", since(t_ready),
                     extra + (unknown.empty() ? "" : " undiscovered=" + unknown));
        log->error(
            "only {}/{} agents ready after {} s (not ready: {}; matched of {}: entry writers {}, relay readers {}, "
            "command writers {}, state readers {}, tick readers {})",
            ready.size(), n, ready_timeout, not_ready.empty() ? "none" : not_ready, n, m.entry_writers, m.relay_readers,
            m.command_writers, m.state_readers, m.tick_readers);
        return 3;
      }
      status.write("waiting", 0, 0.0, 0, n, ready.size(), "INIT", since(t_ready), extra);
      bus.wait(0.02);
    }
    log->info("all {} agents ready in {:.2f} s: starting ({} participants discovered)", n, since(t_ready),
              bus.discovered_participants());
    auto log_relay = [&] {
      const auto r = bus.relay_stats();
      log->info("relay: {} entries in {} batches ({:.2f} per batch, largest {}), {} batches refused", r.entries,
                r.batches, r.batches ? static_cast<double>(r.entries) / static_cast<double>(r.batches) : 0.0,
                r.max_batch, r.failed);
    };

    // Why the run ended when a signal stopped it (summary.json "interrupted"): the launcher stops
    // the sim with SIGTERM, and so does the kernel when the launcher dies (PR_SET_PDEATHSIG): then
    // the parent is no longer the one that started the sim.
    auto note_interrupted = [&] {
      const bool parent_gone = getppid() != parent;
      const int sig = g_signal;
      sim.note_summary("interrupted", {{"signal", sig},
                                       {"tick", sim.tick()},
                                       {"t", sim.t()},
                                       {"parent_gone", parent_gone},
                                       {"detail", std::string(sig == SIGTERM  ? "SIGTERM"
                                                              : sig == SIGINT ? "SIGINT"
                                                                              : "signal") +
                                                      (parent_gone ? ": the process that started the sim (pid " +
                                                                         std::to_string(parent) + ", the launcher) died"
                                                                   : ": stopped by the launcher or a user")}});
    };
    // Discovery servers (DdsConfig::discovery_server): one the sim knew at the start and no longer
    // knows (its lease expired) is recorded in summary.json "discovery_lost" ({id, tick, t});
    // the matched participants go on talking directly (docs/TRANSPORT.md section 11).
    const std::vector<int> servers_at_start = bus.discovery_servers_known();
    std::set<int> servers_lost;
    nlohmann::json discovery_lost = nlohmann::json::array();
    auto watch_discovery = [&] {
      const std::vector<int> now = bus.discovery_servers_known();
      for (int id : servers_at_start) {
        if (servers_lost.count(id) || std::binary_search(now.begin(), now.end(), id)) continue;
        servers_lost.insert(id);
        discovery_lost.push_back({{"id", id}, {"tick", sim.tick()}, {"t", sim.t()}});
        sim.note_summary("discovery_lost", discovery_lost);
        log->warn(
            "discovery server {} lost at tick {}, t = {:.1f} s ({} of {} still known): the matched "
            "participants go on; none can join through it",
            id, sim.tick(), sim.t(), now.size(), servers_at_start.size());
      }
    };
    log->info("discovery servers known at the start: {}", servers_at_start.size());

    if (realtime) {
      if (!(speed >= 0.01 && speed <= 100.0))
        throw std::invalid_argument("speed = " + std::to_string(speed) + ": must be in [0.01, 100]");
      const auto Tw =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(mission.outdoor.Ts / speed));
      const auto t0 = Clock::now();
      sim.start();
      std::uint64_t ticks = 0, missed = 0;
      std::map<swarmnav::core::AgentId, std::pair<std::uint64_t, Clock::time_point>> last_cmd;  // tick, arrival
      auto last_status = Clock::now() - std::chrono::seconds(1);
      while (!sim.done()) {
        const auto due = t0 + Tw * static_cast<long>(ticks + 1);
        while (!g_stop && Clock::now() < due)
          std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(20)));
        if (g_stop) {
          log->warn("signal {} at t = {:.1f} s: stopping{}", static_cast<int>(g_signal), sim.t(),
                    getppid() != parent ? " (the launcher is gone)" : "");
          note_interrupted();
          sim.finish(since(t0));
          status.write("failed", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()),
                       since(t0));
          return 1;
        }
        if (Clock::now() - due > Tw / 2) ++missed;
        sim.step_realtime();  // drains the commands first: the silence check below sees the newest
        ++ticks;
        // No waiting in real time: an agent is dead when its liveliness is lost AND no new command
        // of it arrived for kRealtimeSilence of wall time (kill -9: ~1.5 s). Liveliness alone is
        // not enough: a CPU stall of the machine expires the leases of live agents too.
        const auto now = Clock::now();
        for (const auto& [id, c] : sim.latest_commands()) {
          auto it = last_cmd.find(id);
          if (it == last_cmd.end() || it->second.first != c.tick) last_cmd[id] = {c.tick, now};
        }
        for (auto id : bus.not_alive_agents(kLivelinessGrace)) {
          const std::size_t i = sim.world().index_of(id);
          if (i == sim.world().size() || !sim.world().bodies()[i].alive) continue;
          auto it = last_cmd.find(id);
          if (it != last_cmd.end() && std::chrono::duration<double>(now - it->second.second).count() < kRealtimeSilence)
            continue;
          log->warn("agent {}: liveliness lost at t = {:.1f} s", id, sim.t());
          sim.fail_agent(id, "liveliness lost (process gone)");
        }
        if (since(last_status) > 0.2) {
          watch_discovery();
          status.write("running", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()),
                       since(t0));
          last_status = Clock::now();
        }
      }
      nlohmann::json per_agent = nlohmann::json::object();
      std::uint64_t agents_missed = 0;
      for (const auto& [id, count] : sim.agent_missed_periods()) {
        per_agent[std::to_string(id)] = count;
        agents_missed += count;
      }
      sim.note_summary("missed_periods", {{"sim", missed},
                                          {"sim_ticks", ticks},
                                          {"agents", agents_missed},
                                          {"per_agent", per_agent},
                                          {"speed", speed}});
      const double wall = since(t0);
      const auto summary = sim.finish(wall);
      log_relay();
      status.write("done", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()), wall);
      log->info(
          "done at t = {:.1f} s after {:.2f} s wall ({} ticks, speed {}): success {}; missed periods: sim {}, "
          "agents {}",
          sim.t(), wall, sim.tick(), speed, summary.value("success", false), missed, agents_missed);
      return 0;
    }

    const auto t0 = Clock::now();
    sim.start();
    std::uint64_t tick = sim.tick();
    auto tick_since = Clock::now();
    auto last_status = Clock::now() - std::chrono::seconds(1);
    while (!sim.done()) {
      if (g_stop) {
        log->warn("signal {} at t = {:.1f} s: stopping{}", static_cast<int>(g_signal), sim.t(),
                  getppid() != parent ? " (the launcher is gone)" : "");
        note_interrupted();
        sim.finish(since(t0));
        status.write("failed", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()),
                     since(t0));
        return 1;
      }
      bus.wait(0.01);
      // Liveliness lost for kLivelinessGrace and late for the current tick: gone (kill -9). A live
      // agent starved of CPU can miss its 0.5 s lease; it asserts again and is not late for long.
      const auto waiting = sim.waiting_for();
      for (auto id : bus.not_alive_agents(kLivelinessGrace)) {
        if (!std::binary_search(waiting.begin(), waiting.end(), id)) continue;
        log->warn("agent {}: liveliness lost at t = {:.1f} s", id, sim.t());
        sim.fail_agent(id, "liveliness lost (process gone)");
      }
      sim.poll();  // lockstep: the realtime clock returned above
      if (sim.tick() != tick) {
        tick = sim.tick();
        tick_since = Clock::now();
      } else if (!sim.done() && since(tick_since) > s.lockstep_timeout) {
        for (auto id : sim.waiting_for()) {
          log->warn("agent {}: no answer to tick {} within {} s", id, tick, s.lockstep_timeout);
          sim.fail_agent(id, "no answer within lockstep_timeout");
        }
        tick_since = Clock::now();
      }
      if (since(last_status) > 0.2) {
        watch_discovery();
        status.write("running", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()),
                     since(t0));
        last_status = Clock::now();
        rejections.update(bus.rejections());
      }
    }
    const double wall = since(t0);
    const auto summary = sim.finish(wall);
    rejections.update(bus.rejections(), true);
    log_relay();
    status.write("done", sim.tick(), sim.t(), sim.alive_count(), n, n, to_string(sim.metrics().phase()), wall);
    log->info("done at t = {:.1f} s after {:.2f} s wall ({} ticks): success {}", sim.t(), wall, sim.tick(),
              summary.value("success", false));
    return 0;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    status.write("failed", 0, 0.0, 0, 0, 0, "INIT", 0.0);
    return 1;
  }
}
