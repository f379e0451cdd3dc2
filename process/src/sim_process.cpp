// swarmnav-sim's body (sim_process.hpp).
//
// Clock modes (scenario key clock), outdoors:
// - lockstep: tick k+1 is published as soon as every live agent answered tick k;
// - realtime: asynchronous sampling (thesis 2.3.6), the *_rt QoS (DdsConfig::lockstep = false):
//   tick k+1 is integrated at t0 + (k+1) Ts_wall with the newest command of every agent (zero-order
//   hold, SimNode::step_realtime), nobody is waited for; the agents step on their own timers.
//   Ts_wall = Ts / speed (--speed, default 1: a faster-than-real-time wall clock for tests, same
//   protocol). A tick that starts more than Ts_wall/2 after its due time is a missed period; the
//   due times stay on the grid t0 + k Ts_wall, so a late sim catches up and sim time keeps
//   following the wall clock. summary.json gets "missed_periods" {sim, agents, per_agent} (the
//   agents' from their "missed_period" events).
// Indoors every tick is released in lockstep; clock realtime only paces tick k to start no earlier
// than k Ts of wall time.
// Failure detection: an agent that has not answered the current tick and whose command writer has
// been without liveliness for a grace time (kill -9: ~1 s in all outdoors), or that has not
// answered within the answer timeout, is declared failed (fail_agent).
//
// Readiness: every agent sent its "ready" (it matched the sim's endpoints and, topology p2p, heard
// a hello from every peer) and the sim matched, from its side, every agent's command writer and
// state and tick readers, and in topology relay also its entry writer (and outdoors its relay
// batch reader): then the sim's DdsBus relays the swarm map (dds_bus.hpp). In p2p the sim has no
// entry endpoint. meta.json and summary.json record the topology ("topology").
//
// Why a run ended early (outdoor and indoor): summary.json "interrupted" {signal, tick, t,
// parent_gone, detail} when a signal stopped the sim, "discovery_lost" [{id, tick, t}] for each
// discovery server it knew at the start and lost (docs/TRANSPORT.md section 11).
#include "swarmnav/process/sim_process.hpp"

#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/run_text.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/indoor_sim_node.hpp"
#include "swarmnav/sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <set>
#include <thread>

namespace swarmnav::process {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// s an agent's writers must stay without liveliness before it is declared failed. Outdoors 0.5 s;
// indoors 1.5 s: ~2 s after a kill -9, and no false alarm for a process starved for a moment on a
// loaded 2-core machine (31 processes; a 0.5 s total once declared live agents failed).
constexpr double kLivelinessGrace = 0.5;
constexpr double kIndoorLivelinessGrace = 1.5;
// The reason recorded for an agent whose command writer lost its liveliness: from here a dead, a
// frozen (SIGSTOP) and a cut-off process look the same; the launcher tells a stopped one apart.
constexpr const char* kLivelinessLost = "liveliness lost (the process died, froze or lost its link)";
// s of wall time after the end of a scheduled pause (fault pause) during which a lost liveliness
// does not fail the agent: the launcher SIGCONTs it once it sees the sim past the end (status file,
// 0.2 s), and the thawed agent asserts again within 0.2 s (in real time it skips the periods it
// slept through, period_clock.hpp, but a freeze longer than the 2 s participant lease first needs
// its participant discovered again). The answer timeout still applies in lockstep.
constexpr double kResumeGrace = 2.0;
constexpr double kRealtimeSilence = 1.0;  // s of wall time without a new command (real time) before liveliness counts

/// The launcher's status file (sim_process.hpp), rewritten atomically.
struct Status {
  std::string path;
  void write(const char* state, std::uint64_t k, double t, std::size_t alive, std::size_t agents, std::size_t ready,
             const char* phase, double wall, const std::string& extra = "") const {
    if (path.empty()) return;
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) return;
    std::fprintf(f, "state=%s k=%llu t=%.3f alive=%zu agents=%zu ready=%zu phase=%s wall=%.3f%s%s\n", state,
                 static_cast<unsigned long long>(k), t, alive, agents, ready, phase, wall, extra.empty() ? "" : " ",
                 extra.c_str());
    std::fclose(f);
    std::rename(tmp.c_str(), path.c_str());
  }
};

class SimProcess {
 public:
  SimProcess(const scenario::Scenario& s, const ProcessOptions& o, std::shared_ptr<spdlog::logger> log,
             const StopFlag& stop, pid_t parent)
      : s_(s),
        o_(o),
        log_(*log),
        stop_(stop),
        parent_(parent),
        ids_(s.ids()),
        n_(ids_.size()),
        p2p_(s.transport.topology == scenario::Topology::P2p),
        indoor_(s.mode == scenario::Mode::Indoor),
        topology_(scenario::to_string(s.transport.topology)),
        phase0_(indoor_ ? "INDOOR" : "INIT"),
        status_{o.status_file},
        cfg_(dds_config(s, o, ProcessRole::Sim, log)),
        bus_(transport::BusRole::sim(), cfg_),
        answer_timeout_(std::max(s.lockstep_timeout, cfg_.hold_timeout + 2.0)),
        rejections_(o.log_dir.empty() ? "" : o.log_dir + "/sim.rejected.json") {}

  ~SimProcess() { rejections_.update(bus_.rejections(), true); }  // on every return

  int run() { return indoor_ ? run_indoor() : run_outdoor(); }

  /// For the caller's error path: the status file says "failed".
  static void write_failed(const std::string& status_file) {
    Status{status_file}.write("failed", 0, 0.0, 0, 0, 0, "INIT", 0.0);
  }

 private:
  /// Waits until every agent is ready and matched from this side too. 0 when all are, else the exit code.
  int wait_ready() {
    const auto t_ready = Clock::now();
    std::set<core::AgentId> ready;
    std::vector<core::RunEvent> events;
    const int ni = static_cast<int>(n_);
    for (;;) {
      if (stop_.stop) {
        status_.write("failed", 0, 0.0, 0, n_, ready.size(), phase0_, since(t_ready));
        log_.warn("signal before the run started");
        return 1;
      }
      events.clear();
      bus_.take_events(events);
      for (const auto& e : events)
        if (e.kind == "ready") {
          ready.insert(e.id);
          log_.debug("agent {} ready: {}", e.id, e.detail);
        }
      const auto m = bus_.matched();
      // p2p: no entry endpoint; relay: every entry writer, and outdoors every relay (batch) reader.
      const bool entries_ok = p2p_ || (m.entry_writers >= ni && (indoor_ || m.relay_readers >= ni));
      if (ready.size() == n_ && entries_ok && m.command_writers >= ni && m.state_readers >= ni && m.tick_readers >= ni)
        break;
      const std::string not_ready = missing_ids(ids_, ready);  // the first 20
      const std::string matched = std::to_string(m.entry_writers) + "/" + std::to_string(m.relay_readers) + "/" +
                                  std::to_string(m.command_writers) + "/" + std::to_string(m.state_readers) + "/" +
                                  std::to_string(m.tick_readers);
      const std::string extra = (not_ready.empty() ? "" : "not_ready=" + not_ready + " ") + "matched=" + matched;
      if (since(t_ready) > o_.ready_timeout) {
        std::string unknown;  // agents whose participant the sim never discovered (by name)
        const auto names = bus_.discovered_names();
        for (auto id : ids_)
          if (!std::binary_search(names.begin(), names.end(), "swarmnav-agent-" + std::to_string(id)))
            unknown += (unknown.empty() ? "" : ",") + std::to_string(id);
        if (!unknown.empty()) log_.error("participants of agents {} never discovered by the sim", unknown);
        status_.write("failed", 0, 0.0, 0, n_, ready.size(), phase0_, since(t_ready),
                      extra + (unknown.empty() ? "" : " undiscovered=" + unknown));
        log_.error(
            "only {}/{} agents ready after {} s (not ready: {}; matched of {}: entry writers {}, relay readers {}, "
            "command writers {}, state readers {}, tick readers {}; topology {})",
            ready.size(), n_, o_.ready_timeout, not_ready.empty() ? "none" : not_ready, n_, m.entry_writers,
            m.relay_readers, m.command_writers, m.state_readers, m.tick_readers, topology_);
        return 3;
      }
      status_.write("waiting", 0, 0.0, 0, n_, ready.size(), phase0_, since(t_ready), extra);
      bus_.wait(0.02);
    }
    log_.info("all {} agents ready in {:.2f} s: starting (topology {}, {} participants discovered)", n_, since(t_ready),
              topology_, bus_.discovered_participants());
    servers_at_start_ = bus_.discovery_servers_known();
    log_.info("discovery servers known at the start: {}", servers_at_start_.size());
    return 0;
  }

  // Why the run ended when a signal stopped it (summary.json "interrupted"): the launcher stops the
  // sim with SIGTERM, and so does the kernel when the launcher dies (PR_SET_PDEATHSIG): then the
  // parent is no longer the one that started the sim.
  nlohmann::json interrupted(std::uint64_t tick, double t) const {
    const bool parent_gone = getppid() != parent_;
    const int sig = stop_.signal;
    const std::string what = sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "signal";
    log_.warn("{} at t = {:.1f} s: stopping{}", what, t, parent_gone ? " (the launcher is gone)" : "");
    return {{"signal", sig},
            {"tick", tick},
            {"t", t},
            {"parent_gone", parent_gone},
            {"detail", what + (parent_gone ? ": the process that started the sim (pid " + std::to_string(parent_) +
                                                 ", the launcher) died"
                                           : ": stopped by the launcher or a user")}};
  }

  // Discovery servers (DdsConfig::discovery_server): one the sim knew at the start and no longer
  // knows (its lease expired) goes to "discovery_lost"; the matched participants go on talking
  // directly (docs/TRANSPORT.md section 11). True when a new one was lost.
  bool watch_discovery(std::uint64_t tick, double t) {
    const std::vector<int> now = bus_.discovery_servers_known();
    bool changed = false;
    for (int id : servers_at_start_) {
      if (servers_lost_.count(id) || std::binary_search(now.begin(), now.end(), id)) continue;
      servers_lost_.insert(id);
      discovery_lost_.push_back({{"id", id}, {"tick", tick}, {"t", t}});
      changed = true;
      log_.warn(
          "discovery server {} lost at tick {}, t = {:.1f} s ({} of {} still known): the matched participants go "
          "on; none can join through it",
          id, tick, t, now.size(), servers_at_start_.size());
    }
    return changed;
  }

  int run_outdoor() {
    const sim::MissionConfig mission = scenario::mission_config(s_);
    sim::SimNode sim(mission, bus_, o_.out_dir);
    if (!o_.out_dir.empty()) add_json_key(o_.out_dir + "/meta.json", "topology", topology_);
    sim.note_summary("topology", topology_);
    log_.info("profiles {}", bus_.profiles_file());
    log_.info("participant up: scenario {} ({} agents, clock {}, topology {}, answer timeout {} s)", s_.name, n_,
              scenario::to_string(s_.clock), topology_, answer_timeout_);
    if (const int rc = wait_ready(); rc != 0) return rc;
    const bool realtime = s_.clock == scenario::ClockMode::Realtime;
    const auto Tw =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(mission.outdoor.Ts / o_.speed));
    const auto t0 = Clock::now();
    sim.start();
    std::uint64_t ticks = 0, missed = 0, tick = sim.tick();
    std::map<core::AgentId, std::pair<std::uint64_t, Clock::time_point>> last_cmd;  // real time: tick, arrival
    std::map<core::AgentId, Clock::time_point> paused_seen;  // last wall time each agent was seen in a pause
    // Marks the agents in a scheduled pause now; thawing(id): its pause ended less than kResumeGrace
    // ago (the launcher SIGCONTs it, its participant may be discovered again after a freeze longer
    // than the participant lease).
    auto note_pauses = [&](Clock::time_point now) {
      for (const auto& p : cfg_.pauses)
        if (sim.paused(p.agent)) paused_seen[p.agent] = now;
    };
    auto thawing = [&](core::AgentId id, Clock::time_point now) {
      auto ps = paused_seen.find(id);
      return ps != paused_seen.end() && std::chrono::duration<double>(now - ps->second).count() < kResumeGrace;
    };
    auto tick_since = Clock::now();
    auto last_status = Clock::now() - std::chrono::seconds(1);
    auto status = [&](const char* state) {
      status_.write(state, sim.tick(), sim.t(), sim.alive_count(), n_, n_, to_string(sim.metrics().phase()), since(t0));
    };
    while (!sim.done()) {
      if (realtime) {
        const auto due = t0 + Tw * static_cast<long>(ticks + 1);
        while (!stop_.stop && Clock::now() < due)
          std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(20)));
        if (!stop_.stop && Clock::now() - due > Tw / 2) ++missed;
      }
      if (stop_.stop) {
        sim.note_summary("interrupted", interrupted(sim.tick(), sim.t()));
        sim.finish(since(t0));
        status("failed");
        return 1;
      }
      if (realtime) {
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
        note_pauses(now);
        for (auto id : bus_.not_alive_agents(kLivelinessGrace)) {
          const std::size_t i = sim.world().index_of(id);
          if (i == sim.world().size() || !sim.world().bodies()[i].alive) continue;
          if (sim.paused(id)) {  // a scheduled pause (SIGSTOP): its silence counts from the end of it
            last_cmd[id].second = now;
            continue;
          }
          if (thawing(id, now)) continue;
          auto it = last_cmd.find(id);
          if (it != last_cmd.end() && std::chrono::duration<double>(now - it->second.second).count() < kRealtimeSilence)
            continue;
          log_.warn("agent {}: liveliness lost at t = {:.1f} s", id, sim.t());
          sim.fail_agent(id, kLivelinessLost);
        }
      } else {
        bus_.wait(0.01);
        // Liveliness lost for kLivelinessGrace and late for the current tick: gone (kill -9). A
        // live agent starved of CPU can miss its 0.5 s lease; it asserts again and is not late for long.
        const auto waiting = sim.waiting_for();
        const auto now = Clock::now();
        note_pauses(now);
        for (auto id : bus_.not_alive_agents(kLivelinessGrace)) {
          if (!std::binary_search(waiting.begin(), waiting.end(), id)) continue;
          if (thawing(id, now)) continue;
          log_.warn("agent {}: liveliness lost at t = {:.1f} s", id, sim.t());
          sim.fail_agent(id, kLivelinessLost);
        }
        sim.poll();
        if (sim.tick() != tick) {
          tick = sim.tick();
          tick_since = Clock::now();
        } else if (!sim.done() && since(tick_since) > answer_timeout_) {
          for (auto id : sim.waiting_for()) {
            log_.warn("agent {}: no answer to tick {} within {} s", id, tick, answer_timeout_);
            sim.fail_agent(id, "no answer within the answer timeout");
          }
          tick_since = Clock::now();
        }
      }
      if (since(last_status) > 0.2) {
        if (watch_discovery(sim.tick(), sim.t())) sim.note_summary("discovery_lost", discovery_lost_);
        status("running");
        last_status = Clock::now();
        rejections_.update(bus_.rejections());
      }
    }
    std::uint64_t agents_missed = 0;
    if (realtime) {
      nlohmann::json per_agent = nlohmann::json::object();
      for (const auto& [id, count] : sim.agent_missed_periods()) {
        per_agent[std::to_string(id)] = count;
        agents_missed += count;
      }
      sim.note_summary("missed_periods", {{"sim", missed},
                                          {"sim_ticks", ticks},
                                          {"agents", agents_missed},
                                          {"per_agent", per_agent},
                                          {"speed", o_.speed}});
    }
    const double wall = since(t0);
    const auto summary = sim.finish(wall);
    rejections_.update(bus_.rejections(), true);
    const auto r = bus_.relay_stats();
    log_.info("relay: {} entries in {} batches ({:.2f} per batch, largest {}), {} batches refused", r.entries,
              r.batches, r.batches ? static_cast<double>(r.entries) / static_cast<double>(r.batches) : 0.0, r.max_batch,
              r.failed);
    status("done");
    if (realtime)
      log_.info(
          "done at t = {:.1f} s after {:.2f} s wall ({} ticks, speed {}): success {}; missed periods: sim {}, "
          "agents {}",
          sim.t(), wall, sim.tick(), o_.speed, summary.value("success", false), missed, agents_missed);
    else
      log_.info("done at t = {:.1f} s after {:.2f} s wall ({} ticks): success {}", sim.t(), wall, sim.tick(),
                summary.value("success", false));
    return 0;
  }

  int run_indoor() {
    sim::IndoorSimNode sim(scenario::indoor_sim_config(s_), bus_, o_.out_dir);
    if (!o_.out_dir.empty()) add_json_key(o_.out_dir + "/meta.json", "topology", topology_);  // DDS runs only
    log_.info("indoor participant up: scenario {} ({} agents, answer timeout {} s)", s_.name, n_, answer_timeout_);
    if (const int rc = wait_ready(); rc != 0) return rc;
    const double cpu0 = process_cpu_seconds();
    const auto t0 = Clock::now();
    const bool realtime = s_.clock == scenario::ClockMode::Realtime;
    // summary.json's keys beyond IndoorSimNode's, written after finish().
    nlohmann::json notes = {{"topology", topology_}};
    auto finish = [&](const char* state) {
      const double wall = since(t0);
      const auto r = sim.finish(wall);
      if (!o_.out_dir.empty())
        for (const auto& [key, value] : notes.items()) add_json_key(o_.out_dir + "/summary.json", key, value);
      status_.write(state, sim.tick(), sim.t(), sim.alive_count(), n_, n_, "INDOOR", wall);
      return r;
    };
    sim.start();
    std::uint64_t tick = sim.tick();
    std::set<core::AgentId> lost;
    auto tick_since = Clock::now();
    auto last_status = Clock::now() - std::chrono::seconds(1);
    while (!sim.done()) {
      if (stop_.stop) {
        notes["interrupted"] = interrupted(sim.tick(), sim.t());
        finish("failed");
        return 1;
      }
      bus_.wait(0.01);
      if (!sim.done()) {
        // Not alive for the grace time and late for the current tick: the process is gone.
        const auto late = sim.waiting_for();
        for (auto id : bus_.not_alive_agents(kIndoorLivelinessGrace)) {
          if (lost.count(id) || std::find(late.begin(), late.end(), id) == late.end()) continue;
          lost.insert(id);
          log_.warn("agent {}: liveliness lost at t = {:.2f} s", id, sim.t());
          sim.fail_agent(id, kLivelinessLost);
        }
      }
      const bool paced_out = realtime && since(t0) < static_cast<double>(sim.tick() + 1) * s_.indoor.Ts;
      if (!paced_out) sim.poll();
      if (sim.tick() != tick) {
        tick = sim.tick();
        tick_since = Clock::now();
      } else if (!sim.done() && since(tick_since) > answer_timeout_) {
        for (auto id : sim.waiting_for()) {
          log_.warn("agent {}: no answer to tick {} within {} s (command {}, report {})", id, tick, answer_timeout_,
                    sim.has_command(id) ? "arrived" : "missing", sim.has_report(id) ? "arrived" : "missing");
          sim.fail_agent(id, "no answer within the answer timeout");
        }
        sim.poll();
        tick_since = Clock::now();
      }
      if (since(last_status) > 0.2) {
        if (watch_discovery(sim.tick(), sim.t())) notes["discovery_lost"] = discovery_lost_;
        status_.write("running", sim.tick(), sim.t(), sim.alive_count(), n_, n_, "INDOOR", since(t0));
        last_status = Clock::now();
        rejections_.update(bus_.rejections());
      }
    }
    const auto r = finish("done");
    const auto rs = bus_.relay_stats();
    log_.info(
        "indoor stats: topology={} ticks={} wall={:.3f} ms_per_tick={:.3f} cpu_run={:.3f} success={} cause={} "
        "relay_entries={} relay_batches={} heard_timeouts={}",
        topology_, r.ticks, r.wall_seconds,
        1e3 * r.wall_seconds / static_cast<double>(std::max<std::uint64_t>(1, r.ticks)), process_cpu_seconds() - cpu0,
        r.success, r.failure_cause, rs.entries, rs.batches, bus_.hold_timeouts());
    return 0;
  }

  const scenario::Scenario& s_;
  const ProcessOptions& o_;
  spdlog::logger& log_;
  const StopFlag& stop_;
  const pid_t parent_;
  const std::vector<core::AgentId> ids_;
  const std::size_t n_;
  const bool p2p_, indoor_;
  const char* const topology_;
  const char* const phase0_;  // the status file's phase before the run
  const Status status_;
  const transport::DdsConfig cfg_;
  transport::DdsBus bus_;
  // s wall clock, lockstep: an agent may hold a tick up to the bus hold timeout for its peers'
  // entries before it answers; only after that (and 2 s of slack) is it late and declared failed.
  const double answer_timeout_;
  RejectionsFile rejections_;
  std::vector<int> servers_at_start_;
  std::set<int> servers_lost_;
  nlohmann::json discovery_lost_ = nlohmann::json::array();
};

}  // namespace

int run_sim_process(const ProcessOptions& o) {
  const pid_t parent = getppid();  // the launcher, when it started the sim
  auto log = make_process_logger("sim", o.log_dir.empty() ? "" : o.log_dir + "/sim.log", o.log_level);
  const StopFlag& stop = install_stop_signals();
  try {
    const scenario::Scenario s = scenario::load_scenario_file(o.scenario_file);
    SimProcess p(s, o, log, stop, parent);
    return p.run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    SimProcess::write_failed(o.status_file);
    return 1;
  }
}

}  // namespace swarmnav::process
