#include "swarmnav/process/indoor_dds.hpp"

#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/run_text.hpp"
#include "swarmnav/process/security.hpp"
#include "swarmnav/process/world_watch.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/sample_limits.hpp"
#include "swarmnav/transport/dds_bus.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <thread>

namespace swarmnav::process {

using core::AgentId;
using Vec2 = Eigen::Vector2d;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU time (user + system) of this process, s.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The launcher's status-file format (sim_main.cpp): one line of key=value, replaced atomically.
void write_status(const std::string& path, const std::string& state, std::uint64_t k, double t, std::size_t alive,
                  std::size_t agents, std::size_t ready, const char* phase, double wall) {
  if (path.empty()) return;
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return;
  std::fprintf(f, "state=%s k=%llu t=%.3f alive=%zu agents=%zu ready=%zu phase=%s wall=%.3f\n", state.c_str(),
               static_cast<unsigned long long>(k), t, alive, agents, ready, phase, wall);
  std::fclose(f);
  std::rename(tmp.c_str(), path.c_str());
}

}  // namespace

sim::IndoorResult run_indoor_nodes_inproc(const scenario::Scenario& s, const std::string& out_dir) {
  const auto t0 = Clock::now();
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  sim::IndoorSimNode sim(scenario::indoor_sim_config(s), sim_bus, out_dir);
  std::vector<std::unique_ptr<transport::MemoryBus>> buses;
  std::vector<std::unique_ptr<node::IndoorNode>> nodes;
  for (AgentId id : s.ids()) {
    buses.push_back(std::make_unique<transport::MemoryBus>(hub, transport::BusRole::agent(id)));
    nodes.push_back(std::make_unique<node::IndoorNode>(scenario::indoor_node_config(s, id), *buses.back()));
  }
  sim.start();
  while (!sim.done()) {
    for (auto& n : nodes) n->poll();  // phase 2: every agent from the tick-k messages
    if (!sim.poll())
      throw std::runtime_error("run_indoor_nodes_inproc: tick " + std::to_string(sim.tick()) + " incomplete");
  }
  return sim.finish(since(t0));
}

namespace {

constexpr double kHoldTimeout = 5.0;  // s, longest hold of a tick waiting for its messages
// s an agent's writers must have been without liveliness (0.5 s lease, loopback.xml) before the sim
// declares it failed: ~2 s after a kill -9, and no false alarm for a process starved for a moment
// on a loaded 2-core machine (31 processes; a 0.5 s total once declared live agents failed).
constexpr double kLivelinessGrace = 1.5;

bool is_p2p(const scenario::Scenario& s) { return s.transport.topology == scenario::Topology::P2p; }

transport::DdsConfig bus_config(const scenario::Scenario& s, const IndoorProcessOptions& o, const std::string& name,
                                spdlog::logger& log) {
  transport::DdsConfig c;
  c.discovery_server = o.discovery;
  c.profiles_file = o.profiles;
  c.participant_id = o.participant_id;
  c.interface_address = o.interface_address;
  c.shared_memory = o.shared_memory;
  c.lockstep = true;
  c.expect_perception = true;
  c.hold_timeout = kHoldTimeout;
  c.name = name;
  // p2p: every agent reads every peer's entry and its SensedChannel keeps the sensed ones; relay:
  // the sim attaches the sensed agents' entries to each perception (docs/TRANSPORT.md).
  c.topology = is_p2p(s) ? transport::DdsConfig::Topology::P2p : transport::DdsConfig::Topology::Relay;
  c.relay = transport::DdsConfig::Relay::Sensed;
  c.agents = s.ids();  // sim: per-agent state and perception writers
  // Every sample checked and attributed to its writer's identity (docs/TRANSPORT.md section 10).
  c.validate = true;
  c.bind_identities = true;
  c.limits = scenario::sample_limits(s);
  c.log = std::shared_ptr<spdlog::logger>(&log, [](spdlog::logger*) {});  // not owned: the process's
  apply_security(c, s, o.secure, name == "swarmnav-sim" ? transport::Sender::sim() : transport::Sender::agent(o.id));
  return c;
}

}  // namespace

int indoor_agent_process(const scenario::Scenario& s, const IndoorProcessOptions& o, spdlog::logger& log,
                         volatile std::sig_atomic_t* stop) {
  const int n = static_cast<int>(s.ids().size());
  const bool p2p = is_p2p(s);
  const char* topology = scenario::to_string(s.transport.topology);
  transport::DdsBus bus(transport::BusRole::agent(o.id),
                        bus_config(s, o, "swarmnav-agent-" + std::to_string(o.id), log));
  RejectionsFile rejections(o.log_dir.empty() ? "" : o.log_dir + "/agent-" + std::to_string(o.id) + ".rejected.json");
  struct WriteRejections {
    RejectionsFile& file;
    transport::DdsBus& bus;
    ~WriteRejections() { file.update(bus.rejections(), true); }
  } write_rejections{rejections, bus};
  node::IndoorNode node(scenario::indoor_node_config(s, o.id), bus);
  log.info("indoor participant up (scenario {}, {} agents, topology {}, discovery {})", s.name, n, topology,
           o.discovery.empty() ? "<profile>" : o.discovery);
  const auto t0 = Clock::now();
  auto last_hello = t0 - std::chrono::seconds(1);
  std::size_t peers = 0;
  for (;;) {
    if (*stop) {
      log.info("signal before the run started: exiting");
      return 0;
    }
    // p2p: the sim's clock endpoints, and a hello from every peer (its entry writer reaches this
    // agent: checked with data); relay: the sim's endpoints only, its entry reader included (the
    // entries come back on the perceptions).
    const auto m = bus.matched();
    if (p2p && since(last_hello) > 0.1) {
      bus.publish_hello();
      last_hello = Clock::now();
    }
    peers = p2p ? bus.peers_heard().size() : 0;
    const bool entries_ok = p2p ? static_cast<int>(peers) + 1 >= n : m.entry_readers >= 1;
    if (entries_ok && m.tick_writers >= 1 && m.state_writers >= 1 && m.command_readers >= 1 && m.event_readers >= 1)
      break;
    if (since(t0) > o.ready_timeout) {
      log.error(
          "discovery incomplete after {} s (topology {}): entry readers matched {} (relay: the sim's, must be 1), "
          "tick writer {}, "
          "state writer {}, command reader {}, event reader {} (each must be 1); peers heard {} of {} (p2p only)",
          o.ready_timeout, topology, m.entry_readers, m.tick_writers, m.state_writers, m.command_readers,
          m.event_readers, peers, n - 1);
      return 3;
    }
    bus.assert_liveliness();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  bus.publish_event({0.0, o.id, "ready", "matched the sim in " + std::to_string(since(t0)) + " s"});
  log.info("sim matched in {:.2f} s ({} participants discovered, {} peers heard): ready", since(t0),
           bus.discovered_participants(), peers);

  const double cpu0 = cpu_seconds();
  auto last_assert = Clock::now();
  bool reported_out = false, world_stopped = false;
  WorldWatch world(world_timeout(s.lockstep_timeout));
  while (!*stop) {
    bus.wait(0.05);
    const int stepped = node.poll();
    const auto now = Clock::now();
    if (stepped > 0) {
      last_assert = now;
      world.alive(now);
    } else if (since(last_assert) > 0.1) {
      bus.assert_liveliness();
      if (p2p && node.ticks_stepped() == 0) bus.publish_hello();  // a peer still in its handshake needs it
      last_assert = Clock::now();
    }
    if (node.alive() && world.quiet(now) && world.stopped(now, bus.matched().state_writers >= 1)) {
      // The sim is gone: hold (zero displacement, 5.1) and end cleanly (world_watch.hpp).
      log.error(
          "world stopped: no state for {:.1f} s (sim's state writer {}; timeout {} s): holding (zero command) "
          "and exiting",
          world.silent_for(now), bus.matched().state_writers >= 1 ? "matched" : "gone", world.timeout());
      core::Command hold;
      hold.id = o.id;
      hold.tick = node.ticks_stepped();
      bus.publish_command(hold);
      world_stopped = true;
      break;
    }
    if (!node.alive() && !reported_out) {
      log.warn("removed from the alive list by the sim: no longer answering");
      reported_out = true;
    }
    rejections.update(bus.rejections());
  }
  const auto& cs = node.channel_stats();
  const double ticks = static_cast<double>(std::max<std::uint64_t>(1, node.ticks_stepped()));
  // One machine-readable line for tests and docs/PERFORMANCE.md.
  log.info(
      "indoor stats: topology={} ticks={} entries_taken={} entries_per_tick={:.3f} senders_seen={} peers={} "
      "hold_timeouts={} cpu_run={:.3f} cpu_total={:.3f} delivered={} unreachable={} duplicate={} too_late={}",
      topology, node.ticks_stepped(), node.entries_received(), static_cast<double>(node.entries_received()) / ticks,
      node.senders_seen(), n - 1, bus.hold_timeouts(), cpu_seconds() - cpu0, cpu_seconds(), cs.delivered,
      cs.unreachable, cs.duplicate, cs.too_late);
  return world_stopped ? kExitWorldStopped : 0;
}

int indoor_sim_process(const scenario::Scenario& s, const IndoorProcessOptions& o, spdlog::logger& log,
                       volatile std::sig_atomic_t* stop) {
  const std::size_t n = s.ids().size();
  transport::DdsBus bus(transport::BusRole::sim(), bus_config(s, o, "swarmnav-sim", log));
  RejectionsFile rejections(o.log_dir.empty() ? "" : o.log_dir + "/sim.rejected.json");
  struct WriteRejections {
    RejectionsFile& file;
    transport::DdsBus& bus;
    ~WriteRejections() { file.update(bus.rejections(), true); }
  } write_rejections{rejections, bus};
  const bool p2p = is_p2p(s);
  const char* topology = scenario::to_string(s.transport.topology);
  sim::IndoorSimNode sim(scenario::indoor_sim_config(s), bus, o.out_dir);
  const std::string meta_file = o.out_dir.empty() ? "" : o.out_dir + "/meta.json";
  if (!meta_file.empty()) add_json_key(meta_file, "topology", topology);  // DDS runs only (docs/RUN-FOLDER.md)
  // An agent may hold a tick up to the bus hold timeout; only then is it late.
  const double answer_timeout = std::max(s.lockstep_timeout, kHoldTimeout + 2.0);
  log.info("indoor participant up: scenario {} ({} agents, answer timeout {} s)", s.name, n, answer_timeout);
  const auto t_ready = Clock::now();
  std::set<AgentId> ready;
  std::vector<core::RunEvent> events;
  for (;;) {
    if (*stop) {
      write_status(o.status_file, "failed", 0, 0.0, 0, n, ready.size(), "INDOOR", since(t_ready));
      log.warn("signal before the run started");
      return 1;
    }
    events.clear();
    bus.take_events(events);
    for (const auto& e : events)
      if (e.kind == "ready") ready.insert(e.id);
    const auto m = bus.matched();
    const int ni = static_cast<int>(n);
    const bool entries_ok = p2p || m.entry_writers >= ni;  // p2p: the sim has no entry endpoint
    if (ready.size() == n && entries_ok && m.command_writers >= ni && m.state_readers >= ni && m.tick_readers >= ni)
      break;
    if (since(t_ready) > o.ready_timeout) {
      write_status(o.status_file, "failed", 0, 0.0, 0, n, ready.size(), "INDOOR", since(t_ready));
      const std::string not_ready = missing_ids(s.ids(), ready);  // the first 20 ids without "ready"
      log.error(
          "only {}/{} agents ready after {} s (not ready: {}; matched of {}: entry writers {} (relay only), "
          "command writers {}, state readers {}, tick readers {}; topology {})",
          ready.size(), n, o.ready_timeout, not_ready.empty() ? "none" : not_ready, n, m.entry_writers,
          m.command_writers, m.state_readers, m.tick_readers, topology);
      return 3;
    }
    write_status(o.status_file, "waiting", 0, 0.0, 0, n, ready.size(), "INDOOR", since(t_ready));
    bus.wait(0.02);
  }
  log.info("all {} agents ready in {:.2f} s: starting (topology {}, {} participants discovered)", n, since(t_ready),
           topology, bus.discovered_participants());
  const double cpu0 = cpu_seconds();
  const auto t0 = Clock::now();
  const bool realtime = s.clock == scenario::ClockMode::Realtime;
  sim.start();
  std::uint64_t tick = sim.tick();
  std::set<AgentId> lost;
  auto tick_since = Clock::now();
  auto last_status = Clock::now() - std::chrono::seconds(1);
  while (!sim.done()) {
    if (*stop) {
      log.warn("signal at t = {:.2f} s: stopping", sim.t());
      sim.finish(since(t0));
      write_status(o.status_file, "failed", sim.tick(), sim.t(), sim.alive_count(), n, n, "INDOOR", since(t0));
      return 1;
    }
    bus.wait(0.01);
    if (!sim.done()) {
      // Not alive for kLivelinessGrace and late for the current tick: the process is gone.
      const auto late = sim.waiting_for();
      for (auto id : bus.not_alive_agents(kLivelinessGrace)) {
        if (lost.count(id) || std::find(late.begin(), late.end(), id) == late.end()) continue;
        lost.insert(id);
        log.warn("agent {}: liveliness lost at t = {:.2f} s", id, sim.t());
        sim.fail_agent(id, "liveliness lost (process gone)");
      }
    }
    const bool paced_out = realtime && since(t0) < static_cast<double>(sim.tick() + 1) * s.indoor.Ts;
    if (!paced_out) sim.poll();
    if (sim.tick() != tick) {
      tick = sim.tick();
      tick_since = Clock::now();
    } else if (!sim.done() && since(tick_since) > answer_timeout) {
      for (auto id : sim.waiting_for()) {
        log.warn("agent {}: no answer to tick {} within {} s (command {}, report {})", id, tick, answer_timeout,
                 sim.has_command(id) ? "arrived" : "missing", sim.has_report(id) ? "arrived" : "missing");
        sim.fail_agent(id, "no answer within the answer timeout");
      }
      sim.poll();
      tick_since = Clock::now();
    }
    if (since(last_status) > 0.2) {
      write_status(o.status_file, "running", sim.tick(), sim.t(), sim.alive_count(), n, n, "INDOOR", since(t0));
      last_status = Clock::now();
    }
  }
  const double wall = since(t0);
  const auto r = sim.finish(wall);
  if (!o.out_dir.empty()) add_json_key(o.out_dir + "/summary.json", "topology", topology);
  write_status(o.status_file, "done", sim.tick(), sim.t(), sim.alive_count(), n, n, "INDOOR", wall);
  const auto rs = bus.relay_stats();
  log.info(
      "indoor stats: topology={} ticks={} wall={:.3f} ms_per_tick={:.3f} cpu_run={:.3f} success={} cause={} "
      "relay_entries={} relay_batches={} heard_timeouts={}",
      topology, r.ticks, wall, 1e3 * wall / static_cast<double>(std::max<std::uint64_t>(1, r.ticks)),
      cpu_seconds() - cpu0, r.success, r.failure_cause, rs.entries, rs.batches, bus.hold_timeouts());
  return 0;
}

}  // namespace swarmnav::process
