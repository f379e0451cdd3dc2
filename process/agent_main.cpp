// swarmnav-agent --id ID --scenario FILE: one outdoor agent (one quadrotor's companion computer) in
// its own process over DdsBus. The node (node::AgentNode) is the same one the in-process runner
// uses; this file only adds the process around it: options, logs, the discovery handshake, the
// liveliness keep-alive while idle, and a clean end on SIGTERM/SIGINT.
//
// Handshake: once the participant matched the sim's endpoints (its tick/state writers and its
// command/event readers; topology relay: also the sim's entry reader and relay writer, the agent
// talks to nobody else) and, topology p2p, received a hello on swarmnav/entry from every peer (the
// data-level proof that every peer's entry writer reaches it; it sends its own hellos until the
// first tick), the agent publishes the event "ready" and waits until the sim's event reader
// acknowledged it (so the sim matched this participant too); a handshake with the sim stalled for
// max(5 s, ready timeout / 3) re-creates the participant (see below). The sim starts tick 0 when
// every agent is ready and it matched every agent from its side too.
//
// The world stops (lockstep, the sim killed): see process/world_watch.hpp; the agent logs it,
// holds (zero command) and exits with kExitWorldStopped.
//
// Clock realtime (asynchronous sampling, thesis 2.3.6; *_rt QoS): the agent's timer starts when its
// first own state (sim tick k0, normally 0) arrives, at T0; period k >= k0 is due at
// T0 + (k - k0) Ts_wall (Ts_wall = Ts /
// speed, --speed as for swarmnav-sim) and runs AgentNode::step_realtime(k). The agent's phase is
// thus its own (the arrival of the first state), not the sim's. A period that starts more than
// Ts_wall/2 after its due time is missed: it still runs (the counter keeps following the wall
// clock, which the channel's tick mapping needs) and is reported as an event "missed_period".
#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/process/indoor_dds.hpp"
#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/security.hpp"
#include "swarmnav/process/world_watch.hpp"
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
#include <cstdlib>
#include <exception>
#include <memory>
#include <set>
#include <thread>

namespace {

volatile std::sig_atomic_t g_stop = 0;
constexpr unsigned kStopGrace = 10;  // s after a signal before SIGALRM ends a process stuck in its teardown
void on_signal(int) {
  g_stop = 1;
  alarm(kStopGrace);
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& file,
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmnav-agent - one outdoor agent over Fast DDS"};
  unsigned id = 0;
  std::string scenario_file, discovery, profiles, log_dir, level = "info";
  double ready_timeout = 60.0;
  double speed = 1.0;
  int participant_id = -1;
  std::string interface_address;
  std::string secure;  // DDS-Security PKI folder (process/security.hpp)
  bool no_shm = false;
  app.add_option("--id", id, "Agent id (one of the scenario's agents)")->required();
  app.add_option("--scenario", scenario_file, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--discovery", discovery,
                 "Discovery servers ipv4:port[,ipv4:port...], the i-th is server id i (default $SWARMNAV_DISCOVERY or "
                 "the profile's)");
  app.add_option("--interface", interface_address,
                 "IPv4 address of this host's interface: UDP allow-list and locators (default: the profile's)");
  app.add_option("--secure", secure, "DDS-Security PKI folder (swarmnav pki init; overrides security.pki)");
  app.add_flag("--no-shm", no_shm, "No shared-memory transport, UDP only (hosts emulated with network namespaces)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (default transport/profiles/loopback.xml)");
  app.add_option("--log-dir", log_dir, "Write the log to DIR/agent-ID.log (default: stderr only)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--ready-timeout", ready_timeout, "s to wait for every peer to be discovered")
      ->check(CLI::PositiveNumber);
  app.add_option("--participant-id", participant_id,
                 "RTPS participant id (fixes the ports; the launcher gives each process its own); -1: Fast DDS picks")
      ->check(CLI::Range(-1, swarmnav::transport::max_participant_id(0)));
  app.add_option(
         "--speed", speed,
         "clock realtime: wall-clock period Ts/speed (default 1: true real time; swarmnav run --speed passes it)")
      ->check(CLI::Range(0.01, 100.0));
  CLI11_PARSE(app, argc, argv);

  const std::string name = "agent-" + std::to_string(id);
  auto log = make_logger(name, log_dir.empty() ? "" : log_dir + "/" + name + ".log", level);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    const swarmnav::scenario::Scenario s = swarmnav::scenario::load_scenario_file(scenario_file);
    if (s.mode == swarmnav::scenario::Mode::Indoor)  // indoor agent: tools/indoor_dds.hpp
      return swarmnav::process::indoor_agent_process(
          s,
          {id, discovery, profiles, ready_timeout, "", "", participant_id, interface_address, !no_shm, log_dir, secure},
          *log, &g_stop);
    const swarmnav::sim::MissionConfig mission = swarmnav::scenario::mission_config(s);
    const int n = static_cast<int>(mission.ids.size());
    swarmnav::transport::DdsConfig cfg;
    cfg.discovery_server = discovery;
    cfg.profiles_file = profiles;
    const bool realtime = s.clock == swarmnav::scenario::ClockMode::Realtime;
    cfg.lockstep = !realtime;  // real time: the *_rt profiles, asynchronous timers
    cfg.name = "swarmnav-" + name;
    cfg.participant_id = participant_id;
    cfg.interface_address = interface_address;
    cfg.shared_memory = !no_shm;
    const bool p2p = s.transport.topology == swarmnav::scenario::Topology::P2p;
    cfg.topology =
        p2p ? swarmnav::transport::DdsConfig::Topology::P2p : swarmnav::transport::DdsConfig::Topology::Relay;
    // Every sample checked and attributed to its writer's identity (docs/TRANSPORT.md section 10).
    cfg.validate = true;
    cfg.bind_identities = true;
    cfg.limits = swarmnav::scenario::sample_limits(s);
    cfg.log = log;
    swarmnav::process::apply_security(cfg, s, secure, swarmnav::transport::Sender::agent(id));
    // Join (see the header): the bus is re-created if the handshake stalls (rejoin below).
    auto bus_ptr = std::make_unique<swarmnav::transport::DdsBus>(swarmnav::transport::BusRole::agent(id), cfg);
    // Rejected samples for the run folder (process/rejections.hpp), also on every return below.
    swarmnav::process::RejectionsFile rejections(log_dir.empty() ? "" : log_dir + "/" + name + ".rejected.json");
    struct WriteRejections {
      swarmnav::process::RejectionsFile& file;
      std::unique_ptr<swarmnav::transport::DdsBus>& bus;
      ~WriteRejections() {
        if (bus) file.update(bus->rejections(), true);
      }
    } write_rejections{rejections, bus_ptr};
    log->info("participant up (scenario {}, {} agents, topology {}, discovery {})", s.name, n,
              swarmnav::scenario::to_string(s.transport.topology), discovery.empty() ? "<profile>" : discovery);

    // Handshake: match the sim's endpoints, publish "ready", and wait until the sim acknowledged
    // it (its event reader matched this participant too). Under load with 150 processes starting
    // at once the discovery server was seen to drop one participant's endpoints for good ("has no
    // associated participant" in its log), and another time the sim never learnt of 2 agents that
    // had matched it: such a participant never completes. After rejoin_after seconds without a
    // complete handshake the agent deletes its participant and creates a new one, which the server
    // and the sim discover afresh. The new one gets participant id + kRejoinIdStep * rejoins: a new
    // GUID (Fast DDS builds the prefix from the process and the participant id, so the same id
    // would give the same GUID, and one agent stalled twice with it) and new ports.
    const double rejoin_after = std::max(5.0, ready_timeout / 3.0);  // s: ~3 tries within the ready timeout
    constexpr int kRejoinIdStep = 1000;                              // > any run's participant ids (sim 0, agents 1..N)
    const auto t0 = Clock::now();
    auto t_join = t0, t_ready = t0;
    bool ready_sent = false;
    int rejoins = 0;
    auto last_hello = t0 - std::chrono::seconds(1);
    std::size_t peers = 0;  // p2p: peers heard (hello or entry)
    for (;;) {
      if (g_stop) {
        log->info("signal before the run started: exiting");
        return 0;
      }
      const auto m = bus_ptr->matched();
      const bool sim_matched = (p2p || (m.entry_readers >= 1 && m.relay_writers >= 1)) && m.tick_writers >= 1 &&
                               m.state_writers >= 1 && m.command_readers >= 1 && m.event_readers >= 1;
      if (p2p && since(last_hello) > 0.1) {  // also asserts the entry writer's liveliness
        bus_ptr->publish_hello();
        last_hello = Clock::now();
      }
      peers = p2p ? bus_ptr->peers_heard().size() : 0;
      const bool matched = sim_matched && (!p2p || peers + 1 >= mission.ids.size());
      if (since(t0) > ready_timeout) {
        log->error(
            "discovery incomplete after {} s ({} rejoins): sim's entry reader {}, relay writer {}, "
            "tick writer {}, state writer {}, command reader {}, event reader {} (each must be 1; p2p: no entry "
            "reader or relay writer); p2p: peers heard {} of {}",
            ready_timeout, rejoins, m.entry_readers, m.relay_writers, m.tick_writers, m.state_writers,
            m.command_readers, m.event_readers, peers, n - 1);
        return 3;
      }
      if (matched && !ready_sent) {
        bus_ptr->publish_event({0.0, id, "ready", "matched the sim in " + std::to_string(since(t0)) + " s"});
        ready_sent = true;
        t_ready = Clock::now();
      }
      if (ready_sent && bus_ptr->events_acknowledged(0.05)) break;  // the sim matched us and has "ready"
      // Stalled: no full match within rejoin_after of joining, or "ready" not acknowledged within
      // rejoin_after of sending it.
      // In p2p a peer not heard yet is the peer's handshake, not this one's: only the sim's side
      // counts for a rejoin.
      if (ready_sent ? since(t_ready) > rejoin_after : (!sim_matched && since(t_join) > rejoin_after)) {
        ++rejoins;
        log->warn(
            "handshake with the sim incomplete after {:.1f} s ({}, {} participants discovered): re-creating the "
            "participant (rejoin {})",
            since(t_join), ready_sent ? "ready not acknowledged" : "sim not matched",
            bus_ptr->discovered_participants(), rejoins);
        bus_ptr.reset();
        if (participant_id >= 0 &&
            participant_id + kRejoinIdStep * rejoins <= swarmnav::transport::max_participant_id(cfg.domain_id))
          cfg.participant_id = participant_id + kRejoinIdStep * rejoins;
        bus_ptr = std::make_unique<swarmnav::transport::DdsBus>(swarmnav::transport::BusRole::agent(id), cfg);
        log->info("new participant, participant id {}", cfg.participant_id);
        t_join = Clock::now();
        ready_sent = false;
        continue;
      }
      bus_ptr->assert_liveliness();
      if (!ready_sent) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    swarmnav::transport::DdsBus& bus = *bus_ptr;
    swarmnav::node::AgentNode node(swarmnav::sim::agent_node_config(mission, id), bus);
    log->info("sim matched{} and ready acknowledged in {:.2f} s ({} participants discovered, {} rejoins)",
              p2p ? ", " + std::to_string(peers) + " peers heard," : std::string(), since(t0),
              bus.discovered_participants(), rejoins);

    if (realtime) {
      if (!(speed >= 0.01 && speed <= 100.0))
        throw std::invalid_argument("speed = " + std::to_string(speed) + ": must be in [0.01, 100]");
      const auto Tw =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(mission.outdoor.Ts / speed));
      // Idle until the first own state: the timer's origin (own phase).
      auto last_assert = Clock::now();
      while (!g_stop && !node.has_own_state() && node.alive()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        if (since(last_assert) > 0.1) {
          bus.assert_liveliness();
          if (p2p) bus.publish_hello();  // a peer still in its handshake needs it
          last_assert = Clock::now();
        }
      }
      // The counter starts at the tick of that state, not at 0: an agent whose handshake ended
      // after the sim's tick 0 (it waits for the acknowledgement of its "ready") would otherwise
      // count behind the others, and its entries would look old to every receiver (channel "late").
      const auto T0 = Clock::now();
      const std::uint64_t k0 = node.own_state_tick();
      std::uint64_t k = k0, stepped = 0, missed = 0, newest_state = k0;
      bool reported_finished = false, world_stopped = false;
      swarmnav::process::WorldWatch world(swarmnav::process::world_timeout(s.lockstep_timeout));
      world.alive(T0);
      while (!g_stop && node.alive()) {
        const auto due = T0 + Tw * static_cast<long>(k - k0);
        while (!g_stop && Clock::now() < due)
          std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(20)));
        if (g_stop) break;
        const auto late = Clock::now() - due;
        if (node.step_realtime(k)) ++stepped;
        const auto now = Clock::now();
        if (node.own_state_tick() != newest_state) {  // the world moved on
          newest_state = node.own_state_tick();
          world.alive(now);
        }
        if (world.quiet(now) && world.stopped(now, bus.matched().state_writers >= 1)) {
          // As in lockstep (below): the sim is gone, hold and end cleanly.
          log->error(
              "world stopped: no state for {:.1f} s (sim's state writer {}; timeout {} s): holding (zero command) "
              "and exiting",
              world.silent_for(now), bus.matched().state_writers >= 1 ? "matched" : "gone", world.timeout());
          swarmnav::core::Command hold;
          hold.id = id;
          hold.tick = k;
          bus.publish_command(hold);
          world_stopped = true;
          break;
        }
        rejections.update(bus.rejections());
        if (late > Tw / 2) {
          ++missed;
          bus.publish_event({static_cast<double>(k) * mission.outdoor.Ts, id, "missed_period",
                             "period " + std::to_string(k) + " started " +
                                 std::to_string(std::chrono::duration<double>(late).count() * 1e3) + " ms late"});
        }
        if (node.finished() && !reported_finished) {
          log->info("task finished at period {}", k);
          reported_finished = true;
        }
        ++k;
      }
      if (!node.alive()) {
        log->warn("removed from the alive list by the sim: no longer answering");
        while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      const auto& cs = node.channel_stats();
      log->info(
          "stopping after {} periods from tick {} ({} stepped, {} missed); channel: pushed {} delivered {} lost {} "
          "unreachable {} late {} too late {}; participants discovered {}",
          k - k0, k0, stepped, missed, cs.pushed, cs.delivered, cs.lost, cs.unreachable, cs.late, cs.too_late,
          bus.discovered_participants());
      return world_stopped ? swarmnav::process::kExitWorldStopped : 0;
    }

    // A peer leaving the swarm map (no entry for more than T_msg, 4.3.1: it died, or its link did)
    // or entering it is logged with the sim time: the swarm's own failure detection.
    std::set<swarmnav::core::AgentId> in_map;
    auto log_map_changes = [&](const swarmnav::agent::SwarmMap& map, double t) {
      std::set<swarmnav::core::AgentId> now;
      for (const auto& [j, e] : map.entries())
        if (j != id) now.insert(j);
      for (auto j : in_map)
        if (!now.count(j))
          log->info("peer {} left the swarm map at t = {:.2f} s (no entry for more than T_msg = {} s)", j, t,
                    map.T_msg());
      for (auto j : now)
        if (!in_map.count(j)) log->info("peer {} in the swarm map at t = {:.2f} s", j, t);
      in_map = std::move(now);
    };
    auto last_assert = Clock::now();
    bool reported_out = false, reported_finished = false, world_stopped = false;
    std::uint64_t ticks = 0, holds_reported = 0;
    swarmnav::process::WorldWatch world(swarmnav::process::world_timeout(s.lockstep_timeout));
    while (!g_stop) {
      bus.wait(0.05);
      const int stepped = node.poll();
      ticks += static_cast<std::uint64_t>(stepped);
      const auto now = Clock::now();
      if (stepped > 0) world.alive(now);
      if (node.alive() && world.quiet(now) && world.stopped(now, bus.matched().state_writers >= 1)) {
        // The sim is gone (killed, crashed, hung): no tick will come. Hold: zero command (what a
        // flight controller would get), then end cleanly; the peers still hear this agent (p2p).
        log->error(
            "world stopped: no state for {:.1f} s (sim's state writer {}; timeout {} s): holding (zero command) and "
            "exiting",
            world.silent_for(now), bus.matched().state_writers >= 1 ? "matched" : "gone", world.timeout());
        swarmnav::core::Command hold;
        hold.id = id;
        hold.tick = ticks;
        bus.publish_command(hold);
        world_stopped = true;
        break;
      }
      if (bus.hold_timeouts() > holds_reported) {
        // A tick released without all its inputs: this run is no longer equal to the in-process
        // one. Say so in events.csv rather than only here.
        holds_reported = bus.hold_timeouts();
        log->warn("tick released by hold timeout ({} so far): inputs missing", holds_reported);
        bus.publish_event(
            {node.last_output().entry.stamp, id, "hold_timeout",
             "a lockstep tick was released without all its inputs (" + std::to_string(holds_reported) + " so far)"});
      }
      if (stepped > 0) log_map_changes(node.agent().map(), node.last_output().entry.stamp);
      if (stepped > 0) {
        last_assert = Clock::now();  // every write asserted liveliness
        log->debug("tick {} state {}", ticks, swarmnav::core::to_string(node.last_output().state));
      } else if (since(last_assert) > 0.1) {
        bus.assert_liveliness();
        if (p2p && ticks == 0) bus.publish_hello();  // a peer still in its handshake needs it
        last_assert = Clock::now();
      }
      rejections.update(bus.rejections());
      if (node.finished() && !reported_finished) {
        log->info("task finished after {} ticks", ticks);
        reported_finished = true;
      }
      if (!node.alive() && !reported_out) {
        log->warn("removed from the alive list by the sim: no longer answering");
        reported_out = true;
      }
    }
    const auto& cs = node.channel_stats();
    log->info(
        "stopping after {} ticks; channel: pushed {} delivered {} lost {} unreachable {} late {}; tick holds "
        "timed out {}; participants discovered {}",
        ticks, cs.pushed, cs.delivered, cs.lost, cs.unreachable, cs.late, bus.hold_timeouts(),
        bus.discovered_participants());
    return world_stopped ? swarmnav::process::kExitWorldStopped : 0;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
