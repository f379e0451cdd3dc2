// swarmnav-agent's body (agent_process.hpp).
//
// Handshake (outdoor and indoor): once the participant matched the sim's endpoints (its tick and
// state writers and its command and event readers; topology relay: also the sim's entry reader,
// and outdoors its relay writer, the agent talks to nobody else) and, topology p2p, received a
// hello on swarmnav/entry from every peer (the data-level proof that every peer's entry writer
// reaches it; it sends its own hellos until the first tick), the agent publishes the event "ready"
// and waits until the sim's event reader acknowledged it (so the sim matched this participant too).
// A handshake with the sim stalled for max(5 s, ready timeout / 3) re-creates the participant (see
// join()). The sim starts tick 0 when every agent is ready and it matched every agent from its side.
//
// The world stops (lockstep, the sim killed): see world_watch.hpp; the agent logs it, holds (zero
// command) and exits with kExitWorldStopped.
//
// Clock realtime (outdoors; asynchronous sampling, thesis 2.3.6; *_rt QoS): the agent's timer
// starts when its first own state (sim tick k0, normally 0) arrives, at T0; period k >= k0 is due
// at T0 + (k - k0) Ts_wall (Ts_wall = Ts / speed) and runs AgentNode::step_realtime(k). The agent's
// phase is thus its own (the arrival of the first state), not the sim's. A period that starts more
// than Ts_wall/2 after its due time is missed and reported as an event "missed_period"; it still
// runs if it is less than a whole period late. Woken later than that (the process was stalled: a
// frozen computer, a pause fault), the agent skips to the newest period due and reports each
// skipped one as missed (period_clock.hpp): the counter keeps following the wall clock, which the
// channel's tick mapping needs, and the agent's clock jumps over the stall, as in lockstep.
// Indoors the sim paces the ticks in real time and the agents answer them as in lockstep.
#include "swarmnav/process/agent_process.hpp"

#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/node/indoor_node.hpp"
#include "swarmnav/process/period_clock.hpp"
#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/world_watch.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <set>
#include <thread>

namespace swarmnav::process {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class AgentProcess {
 public:
  AgentProcess(const scenario::Scenario& s, const ProcessOptions& o, std::shared_ptr<spdlog::logger> log,
               const StopFlag& stop)
      : s_(s),
        o_(o),
        log_(*log),
        stop_(stop),
        name_(process_name(ProcessRole::Agent, o.id)),
        cfg_(dds_config(s, o, ProcessRole::Agent, log)),
        p2p_(s.transport.topology == scenario::Topology::P2p),
        indoor_(s.mode == scenario::Mode::Indoor),
        n_(s.ids().size()),
        rejections_(o.log_dir.empty() ? "" : o.log_dir + "/" + name_ + ".rejected.json") {}

  ~AgentProcess() {
    if (bus_) rejections_.update(bus_->rejections(), true);  // on every return
  }

  int run() {
    const std::vector<core::AgentId> ids = s_.ids();
    if (std::find(ids.begin(), ids.end(), o_.id) == ids.end())
      throw std::invalid_argument("--id " + std::to_string(o_.id) + ": not an agent of scenario '" + s_.name + "'");
    if (const int rc = join(); rc != 0) return rc;
    if (indoor_) {
      node::IndoorNode node(scenario::indoor_node_config(s_, o_.id), *bus_);
      const double cpu0 = process_cpu_seconds();
      return lockstep(
          node, [](int) {}, [&](std::uint64_t ticks) { indoor_stats(node, ticks, cpu0); });
    }
    const sim::MissionConfig mission = scenario::mission_config(s_);
    node::AgentNode node(sim::agent_node_config(mission, o_.id), *bus_);
    if (s_.clock == scenario::ClockMode::Realtime) return realtime(node, mission.outdoor.Ts);
    return outdoor_lockstep(node);
  }

 private:
  // Join: match the sim's endpoints (and in p2p hear every peer), publish "ready", and wait until
  // the sim acknowledged it (its event reader matched this participant too). Under load with 150
  // processes starting at once the discovery server was seen to drop one participant's endpoints
  // for good ("has no associated participant" in its log), and another time the sim never learnt
  // of 2 agents that had matched it: such a participant never completes. After rejoin_after
  // seconds without a complete handshake the agent deletes its participant and creates a new one,
  // which the server and the sim discover afresh. The new one gets participant id + kRejoinIdStep
  // * rejoins: a new GUID (Fast DDS builds the prefix from the process and the participant id, so
  // the same id would give the same GUID, and one agent stalled twice with it) and new ports.
  // Returns 0 when joined, else the exit code.
  int join() {
    const double rejoin_after = std::max(5.0, o_.ready_timeout / 3.0);  // s: ~3 tries within the ready timeout
    constexpr int kRejoinIdStep = 1000;  // > any run's participant ids (sim 0, agents 1..N)
    bus_ = std::make_unique<transport::DdsBus>(transport::BusRole::agent(o_.id), cfg_);
    log_.info("{}participant up (scenario {}, {} agents, topology {}, discovery {})", indoor_ ? "indoor " : "", s_.name,
              n_, scenario::to_string(s_.transport.topology), o_.discovery.empty() ? "<profile>" : o_.discovery);
    const auto t0 = Clock::now();
    auto t_join = t0, t_ready = t0;
    bool ready_sent = false;
    int rejoins = 0;
    std::size_t peers = 0;  // p2p: peers heard (hello or entry)
    for (;;) {
      if (stop_.stop) {
        log_.info("signal before the run started: exiting");
        return 0;
      }
      const auto m = bus_->matched();
      // relay: the sim's entry reader, and outdoors its relay writer (indoors the entries come back
      // on the perceptions).
      const bool relay_ok = p2p_ || (m.entry_readers >= 1 && (indoor_ || m.relay_writers >= 1));
      const bool sim_matched =
          relay_ok && m.tick_writers >= 1 && m.state_writers >= 1 && m.command_readers >= 1 && m.event_readers >= 1;
      keep_alive(true);
      peers = p2p_ ? bus_->peers_heard().size() : 0;
      const bool matched = sim_matched && (!p2p_ || peers + 1 >= n_);
      if (since(t0) > o_.ready_timeout) {
        log_.error(
            "discovery incomplete after {} s ({} rejoins): sim's entry reader {}, relay writer {}, "
            "tick writer {}, state writer {}, command reader {}, event reader {} (each must be 1; p2p: no entry "
            "reader or relay writer; indoors no relay writer); p2p: peers heard {} of {}",
            o_.ready_timeout, rejoins, m.entry_readers, m.relay_writers, m.tick_writers, m.state_writers,
            m.command_readers, m.event_readers, peers, n_ - 1);
        return 3;
      }
      if (matched && !ready_sent) {
        bus_->publish_event({0.0, o_.id, "ready", "matched the sim in " + std::to_string(since(t0)) + " s"});
        ready_sent = true;
        t_ready = Clock::now();
      }
      if (ready_sent && bus_->events_acknowledged(0.05)) break;  // the sim matched us and has "ready"
      // Stalled: no full match within rejoin_after of joining, or "ready" not acknowledged within
      // rejoin_after of sending it. In p2p a peer not heard yet is the peer's handshake, not this
      // one's: only the sim's side counts for a rejoin.
      if (ready_sent ? since(t_ready) > rejoin_after : (!sim_matched && since(t_join) > rejoin_after)) {
        ++rejoins;
        log_.warn(
            "handshake with the sim incomplete after {:.1f} s ({}, {} participants discovered): re-creating the "
            "participant (rejoin {})",
            since(t_join), ready_sent ? "ready not acknowledged" : "sim not matched", bus_->discovered_participants(),
            rejoins);
        rejections_.update(bus_->rejections(), true);
        bus_.reset();
        if (o_.participant_id >= 0 &&
            o_.participant_id + kRejoinIdStep * rejoins <= transport::max_participant_id(cfg_.domain_id))
          cfg_.participant_id = o_.participant_id + kRejoinIdStep * rejoins;
        bus_ = std::make_unique<transport::DdsBus>(transport::BusRole::agent(o_.id), cfg_);
        keep_alive_ = KeepAlive{};
        log_.info("new participant, participant id {}", cfg_.participant_id);
        t_join = Clock::now();
        ready_sent = false;
        continue;
      }
      // Polled at 10 Hz: each poll reads the match statuses and takes the hellos, and 100 agents
      // polling at 50 Hz took most of the 2 cores while discovery needed them.
      if (!ready_sent) std::this_thread::sleep_for(kJoinPoll);
    }
    log_.info("sim matched{} and ready acknowledged in {:.2f} s ({} participants discovered, {} rejoins)",
              p2p_ ? ", " + std::to_string(peers) + " peers heard," : std::string(), since(t0),
              bus_->discovered_participants(), rejoins);
    return 0;
  }

  // While idle (no write for a while) the agent keeps its writers alive (MANUAL_BY_TOPIC, 0.5 s
  // lease, loopback.xml) and, in p2p before tick 0, says hello on swarmnav/entry so that every peer
  // can check at the data level that this agent's entry writer reaches it. Both cost a message per
  // matched reader: an assertion of a reliable writer is a liveliness heartbeat to each, a hello a
  // sample to each, N^2 in all. Asserting every 20 ms and saying hello every 0.1 s was what kept
  // N = 100 p2p agents from ever finishing discovery (99 readers each: ~0.5 M heartbeats and
  // 0.1 M samples per second on 2 cores). So: an assertion every kAssertPeriod (2.5 per lease),
  // and a hello when the entry writer matched new readers (at most every kHelloMin; reliable, so
  // each matched reader gets it, repaired if its side matched later) or kHelloMax after the last.
  static constexpr double kAssertPeriod = 0.2;  // s, < the 0.5 s lease
  static constexpr double kHelloMin = 0.2;      // s between hellos at least
  static constexpr double kHelloMax = 1.0;      // s between hellos at most
  static constexpr std::chrono::milliseconds kJoinPoll{100};  // handshake polling period
  struct KeepAlive {
    Clock::time_point last_assert = Clock::now() - std::chrono::seconds(1);
    Clock::time_point last_hello = Clock::now() - std::chrono::seconds(1);
    int readers_at_hello = -1;  // entry readers matched when the last hello was written
  };
  void keep_alive(bool hellos) {
    const auto now = Clock::now();
    if (p2p_ && hellos) {
      const int readers = bus_->matched().entry_readers;
      const double dt = std::chrono::duration<double>(now - keep_alive_.last_hello).count();
      if ((readers > keep_alive_.readers_at_hello && dt >= kHelloMin) || dt >= kHelloMax) {
        bus_->publish_hello();  // a write: asserts the entry writer too
        keep_alive_.last_hello = now;
        keep_alive_.readers_at_hello = readers;
      }
    }
    if (std::chrono::duration<double>(now - keep_alive_.last_assert).count() >= kAssertPeriod) {
      bus_->assert_liveliness();
      keep_alive_.last_assert = now;
    }
  }

  /// The world stopped: zero command for tick `tick` (what a flight controller would get; indoors
  /// zero displacement, 5.1), then the caller ends cleanly; in p2p the peers still hear this agent.
  void hold(std::uint64_t tick, const WorldWatch& world, Clock::time_point now) {
    const bool sim_writer = bus_->matched().state_writers >= 1;
    log_.error(
        "world stopped: no state for {:.1f} s (sim's state writer {}; timeout {} s): holding (zero command) and "
        "exiting",
        world.silent_for(now), sim_writer ? "matched" : "gone", world.timeout());
    core::Command c;
    c.id = o_.id;
    c.tick = tick;
    bus_->publish_command(c);
  }

  /// Lockstep (outdoor clock lockstep, and indoors): the node steps every tick whose inputs are
  /// complete. after_poll(stepped) runs after each poll of a live world; report(ticks) at the end.
  template <class Node>
  int lockstep(Node& node, const std::function<void(int)>& after_poll,
               const std::function<void(std::uint64_t)>& report) {
    transport::DdsBus& bus = *bus_;
    bool reported_out = false, world_stopped = false;
    std::uint64_t ticks = 0;
    WorldWatch world(world_timeout(s_.lockstep_timeout));
    while (!stop_.stop) {
      bus.wait(0.05);
      const int stepped = node.poll();
      ticks += static_cast<std::uint64_t>(stepped);
      const auto now = Clock::now();
      if (stepped > 0) {
        world.alive(now);
        keep_alive_.last_assert = now;  // every write asserted liveliness
      }
      if (node.alive() && world.quiet(now) && world.stopped(now, bus.matched().state_writers >= 1)) {
        hold(ticks, world, now);
        world_stopped = true;
        break;
      }
      after_poll(stepped);
      if (stepped == 0) keep_alive(ticks == 0);  // before tick 0 a peer still in its handshake needs hellos
      rejections_.update(bus.rejections());
      if (!node.alive() && !reported_out) {
        log_.warn("removed from the alive list by the sim: no longer answering");
        reported_out = true;
      }
    }
    report(ticks);
    return world_stopped ? kExitWorldStopped : 0;
  }

  int outdoor_lockstep(node::AgentNode& node) {
    transport::DdsBus& bus = *bus_;
    // A peer leaving the swarm map (no entry for more than T_msg, 4.3.1: it died, or its link did)
    // or entering it is logged with the sim time: the swarm's own failure detection.
    std::set<core::AgentId> in_map;
    auto log_map_changes = [&](const agent::SwarmMap& map, double t) {
      std::set<core::AgentId> now;
      for (const auto& [j, e] : map.entries())
        if (j != o_.id) now.insert(j);
      for (auto j : in_map)
        if (!now.count(j))
          log_.info("peer {} left the swarm map at t = {:.2f} s (no entry for more than T_msg = {} s)", j, t,
                    map.T_msg());
      for (auto j : now)
        if (!in_map.count(j)) log_.info("peer {} in the swarm map at t = {:.2f} s", j, t);
      in_map = std::move(now);
    };
    std::uint64_t holds_reported = 0, ticks = 0;
    bool reported_finished = false;
    auto after_poll = [&](int stepped) {
      ticks += static_cast<std::uint64_t>(stepped);
      if (bus.hold_timeouts() > holds_reported) {
        // A tick released without all its inputs: this run is no longer equal to the in-process
        // one. Say so in events.csv rather than only here.
        holds_reported = bus.hold_timeouts();
        log_.warn("tick released by hold timeout ({} so far): inputs missing", holds_reported);
        bus.publish_event(
            {node.last_output().entry.stamp, o_.id, "hold_timeout",
             "a lockstep tick was released without all its inputs (" + std::to_string(holds_reported) + " so far)"});
      }
      if (stepped > 0) {
        log_map_changes(node.agent().map(), node.last_output().entry.stamp);
        log_.debug("tick {} state {}", ticks, core::to_string(node.last_output().state));
      }
      if (node.finished() && !reported_finished) {
        log_.info("task finished after {} ticks", ticks);
        reported_finished = true;
      }
    };
    auto report = [&](std::uint64_t n) {
      const auto& cs = node.channel_stats();
      log_.info(
          "stopping after {} ticks; channel: pushed {} delivered {} lost {} unreachable {} late {}; tick holds "
          "timed out {}; participants discovered {}",
          n, cs.pushed, cs.delivered, cs.lost, cs.unreachable, cs.late, bus.hold_timeouts(),
          bus.discovered_participants());
    };
    return lockstep(node, after_poll, report);
  }

  int realtime(node::AgentNode& node, double Ts) {
    transport::DdsBus& bus = *bus_;
    const auto Tw = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(Ts / o_.speed));
    // Idle until the first own state: the timer's origin (own phase).
    while (!stop_.stop && !node.has_own_state() && node.alive()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      keep_alive(true);  // a peer still in its handshake needs hellos
    }
    // The counter starts at the tick of that state, not at 0: an agent whose handshake ended after
    // the sim's tick 0 (it waits for the acknowledgement of its "ready") would otherwise count
    // behind the others, and its entries would look old to every receiver (channel "late").
    const auto T0 = Clock::now();
    const std::uint64_t k0 = node.own_state_tick();
    std::uint64_t k = k0, stepped = 0, missed = 0, newest_state = k0;
    bool reported_finished = false, world_stopped = false;
    auto report_missed = [&](std::uint64_t period, const std::string& how) {
      bus.publish_event({static_cast<double>(period) * Ts, o_.id, "missed_period",
                         "period " + std::to_string(period) + " " + how});
    };
    WorldWatch world(world_timeout(s_.lockstep_timeout));
    world.alive(T0);
    while (!stop_.stop && node.alive()) {
      const auto due = T0 + Tw * static_cast<long>(k - k0);
      while (!stop_.stop && Clock::now() < due)
        std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(20)));
      if (stop_.stop) break;
      // More than a whole period late (the process was stalled): the periods slept through are
      // skipped, each reported as missed, and the newest one due runs (period_clock.hpp).
      const PeriodPick pick = pick_period(k0, k, std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - T0),
                                          std::chrono::duration_cast<std::chrono::nanoseconds>(Tw));
      for (std::uint64_t j = k; j < pick.k; ++j) report_missed(j, "skipped: the process was stalled");
      missed += pick.skipped;
      k = pick.k;
      const auto late = Clock::now() - (T0 + Tw * static_cast<long>(k - k0));
      if (node.step_realtime(k)) ++stepped;
      const auto now = Clock::now();
      if (node.own_state_tick() != newest_state) {  // the world moved on
        newest_state = node.own_state_tick();
        world.alive(now);
      }
      if (world.quiet(now) && world.stopped(now, bus.matched().state_writers >= 1)) {
        hold(k, world, now);  // as in lockstep: the sim is gone
        world_stopped = true;
        break;
      }
      rejections_.update(bus.rejections());
      if (late > Tw / 2) {
        ++missed;
        report_missed(k, "started " + std::to_string(std::chrono::duration<double>(late).count() * 1e3) + " ms late");
      }
      if (node.finished() && !reported_finished) {
        log_.info("task finished at period {}", k);
        reported_finished = true;
      }
      ++k;
    }
    if (!node.alive()) {
      log_.warn("removed from the alive list by the sim: no longer answering");
      while (!stop_.stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto& cs = node.channel_stats();
    log_.info(
        "stopping after {} periods from tick {} ({} stepped, {} missed); channel: pushed {} delivered {} lost {} "
        "unreachable {} late {} too late {}; participants discovered {}",
        k - k0, k0, stepped, missed, cs.pushed, cs.delivered, cs.lost, cs.unreachable, cs.late, cs.too_late,
        bus.discovered_participants());
    return world_stopped ? kExitWorldStopped : 0;
  }

  // One machine-readable line for tests and docs/PERFORMANCE.md.
  void indoor_stats(const node::IndoorNode& node, std::uint64_t, double cpu0) {
    const auto& cs = node.channel_stats();
    const double ticks = static_cast<double>(std::max<std::uint64_t>(1, node.ticks_stepped()));
    log_.info(
        "indoor stats: topology={} ticks={} entries_taken={} entries_per_tick={:.3f} senders_seen={} peers={} "
        "hold_timeouts={} cpu_run={:.3f} cpu_total={:.3f} delivered={} unreachable={} duplicate={} too_late={}",
        scenario::to_string(s_.transport.topology), node.ticks_stepped(), node.entries_received(),
        static_cast<double>(node.entries_received()) / ticks, node.senders_seen(), n_ - 1, bus_->hold_timeouts(),
        process_cpu_seconds() - cpu0, process_cpu_seconds(), cs.delivered, cs.unreachable, cs.duplicate, cs.too_late);
  }

  const scenario::Scenario& s_;
  const ProcessOptions& o_;
  spdlog::logger& log_;
  const StopFlag& stop_;
  const std::string name_;
  transport::DdsConfig cfg_;
  const bool p2p_, indoor_;
  const std::size_t n_;
  RejectionsFile rejections_;
  std::unique_ptr<transport::DdsBus> bus_;  // re-created by join() when the handshake stalls
  KeepAlive keep_alive_;
};

}  // namespace

int run_agent_process(const ProcessOptions& o) {
  const std::string name = process_name(ProcessRole::Agent, o.id);
  auto log = make_process_logger(name, o.log_dir.empty() ? "" : o.log_dir + "/" + name + ".log", o.log_level);
  const StopFlag& stop = install_stop_signals();
  try {
    const scenario::Scenario s = scenario::load_scenario_file(o.scenario_file);
    AgentProcess p(s, o, log, stop);
    return p.run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}

}  // namespace swarmnav::process
