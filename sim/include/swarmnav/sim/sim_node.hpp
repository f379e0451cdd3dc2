#pragma once
// The outdoor world over any Bus (MemoryBus in one process, DdsBus in the swarmnav-sim process):
// owns World3D, is the lockstep clock, applies the scenario's faults, records the run folder and
// the metrics.
//
// Lockstep protocol, tick k (t = k Ts):
//   start()/advance: publish every live agent's own state of tick k, then Tick{k, t, alive}.
//   poll(): takes commands and events; once every live agent has answered tick k: writes the rows of
//           tick k (state at k, command applied at k, reported task state), updates the metrics,
//           checks the end (every live agent finished, or t >= duration), else integrates to k+1
//           (3.21-3.22), applies the faults due at t_{k+1} and publishes tick k+1.
// Each agent's state is published as the sim's estimate (EstimateNoise: the true state when the
// noise is off); the run folder and the metrics keep the true state. With proximity sensing
// (outdoor.proximity_range > 0) each live agent's perception of tick k (the vehicles within the
// range) is published with its state, before the Tick.
// A fault "kill" removes the agent from the alive list from that tick on (its node stops answering;
// the DDS launcher also kills its process); the world then lets it hover or land (on_failure).
// fail_agent() does the same for an agent that stopped answering (DDS lockstep timeout).
// A fault "pause" (a frozen companion computer, issue 13) keeps the agent alive in the world but
// frozen from t to t + duration: the sim does not wait for its answers and its vehicle, without
// commands, brakes to a hover where it is (u = -v/Ts within u_max) and holds there, its reported
// state stays the last one; its node does not step in those ticks (pause_windows(), the node's
// AgentNodeConfig::pauses) and drops what was sent in them (a frozen process reads nothing), in one
// process and over DDS alike (there the launcher also SIGSTOPs the process, then SIGCONTs it). From
// t + duration on it answers again.
// (Holding the last command instead let a frozen leader cruise on into its stopped followers:
// docs/RELIABILITY.md "Pauses".)
//
// Real time (asynchronous sampling, thesis 2.3.6; only the swarmnav-sim process, the in-process
// runner stays lockstep): the process calls step_realtime() every Ts of wall time instead of
// poll(). It takes the commands and events received so far, keeps each agent's newest command
// (greatest command tick = the agent's own period counter) and integrates tick k -> k+1 with it
// (zero-order hold; an agent that has sent nothing yet gets u = 0, hover; a paused agent's command
// is dropped and its vehicle brakes as in lockstep, until it sends again), writes the rows of tick
// k exactly as complete_tick() does, then publishes the states and Tick of k+1. Agents report each
// period they missed as an event "missed_period" (kept in events.csv); they are counted per agent.
#include "swarmnav/agent/params.hpp"
#include "swarmnav/core/channel_params.hpp"
#include "swarmnav/node/agent_node.hpp"
#include "swarmnav/sim/estimate_noise.hpp"
#include "swarmnav/sim/outdoor_metrics.hpp"
#include "swarmnav/sim/run_writer.hpp"
#include "swarmnav/sim/world3d.hpp"
#include "swarmnav/transport/bus.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace swarmnav::sim {

struct FaultConfig {
  double t = 0.0;  ///< s, sim time
  AgentId agent = 0;
  std::string kind = "kill";  ///< "kill", "pause" (outdoor lockstep in one process, see SimNode) or "partition"
  double duration = 0.0;      ///< s, pause: how long the agent is frozen; partition: how long it lasts; > 0
  /// partition: one side (the agents' receiver channels drop the messages across, agent_node_config)
  std::vector<AgentId> group{};
};

/// Everything an outdoor run needs, independent of the scenario file format (tools/ builds it from
/// a scenario::Scenario: swarmnav::tools::mission_config()).
struct MissionConfig {
  std::string name = "outdoor";
  std::string scenario_yaml;       ///< written as scenario.yaml (the scenario as run)
  std::string clock = "lockstep";  ///< for meta.json
  std::uint64_t seed = 1;          ///< run seed (channel model)
  double duration = 600.0;         ///< s, time limit, > 0
  std::uint32_t swarm_id = 1;
  std::vector<AgentId> ids;   ///< in id order
  std::vector<Vec3> homes_o;  ///< m, world NED, same order as ids
  AgentId leader = 1;
  std::vector<Vec3> waypoints_o;  ///< m, world NED
  agent::OutdoorParams outdoor{};
  core::ChannelParams channel{};
  std::vector<FaultConfig> faults;  ///< sorted by t
  DeadBehaviour on_failure = DeadBehaviour::Hover;
  VehicleParams vehicle{};  ///< the world's vehicle model (point: the double integrator)
  NoiseParams noise{};      ///< what each agent is told of its own state (none: the true state)
};

/// The configuration of the node of agent `id` (throws std::invalid_argument if id is unknown).
node::AgentNodeConfig agent_node_config(const MissionConfig& m, AgentId id);

/// The tick at which the sim applies a fault of time t: the first k with k Ts >= t (apply_faults).
std::uint64_t fault_tick(const MissionConfig& m, double t);

/// Every pause fault as its ticks [fault_tick(t), fault_tick(t + duration)): the ticks in which the
/// sim does not wait for the agent, which then neither steps nor sends (its AgentNodeConfig::pauses),
/// and for which nobody waits for its entries (DdsConfig::pauses).
std::vector<transport::Pause> pause_windows(const MissionConfig& m);

class SimNode {
 public:
  /// out_dir empty: no run folder. Throws std::invalid_argument on a bad mission, std::runtime_error
  /// if the run folder cannot be written.
  SimNode(const MissionConfig& m, transport::Bus& bus, const std::string& out_dir = "");

  void start();  ///< publishes tick 0 (call once)
  bool poll();   ///< true when a tick was completed by this call
  /// Real time: completes the current tick with the newest command of every agent (see above).
  void step_realtime();
  /// Extra key written into summary.json by finish() (e.g. real-time missed periods).
  /// Real time: the newest command received from each agent (the one held).
  const std::map<AgentId, core::Command>& latest_commands() const { return latest_; }
  /// Real time: "missed_period" events received, per agent id.
  const std::map<AgentId, std::uint64_t>& agent_missed_periods() const { return agent_missed_; }
  void note_summary(const std::string& key, nlohmann::json value) { extra_summary_[key] = std::move(value); }
  bool done() const { return done_; }
  /// Declares a live agent failed (stopped answering): removed from the alive list at once.
  void fail_agent(AgentId id, const std::string& reason);
  /// True while agent id is frozen by a pause fault (it neither steps nor answers).
  bool paused(AgentId id) const;
  /// Agents that have not answered the current tick yet.
  std::vector<AgentId> waiting_for() const;
  /// Writes summary.json (if a run folder) and returns it; wall_time in s (0 if unknown).
  nlohmann::json finish(double wall_time);

  std::uint64_t tick() const { return k_; }
  double t() const { return double(k_) * m_.outdoor.Ts; }
  bool timed_out() const { return timed_out_; }
  std::size_t alive_count() const;
  const World3D& world() const { return world_; }
  const OutdoorMetrics& metrics() const { return metrics_; }
  const MissionConfig& mission() const { return m_; }

 private:
  void publish_tick();
  void publish_proximity();  ///< outdoor proximity sensing: one perception per live agent
  void apply_faults();
  void complete_tick();
  void record_event(const core::RunEvent& e);

  MissionConfig m_;
  transport::Bus& bus_;
  World3D world_;
  EstimateNoise noise_;
  OutdoorMetrics metrics_;
  std::unique_ptr<RunWriter> writer_;
  std::uint64_t k_ = 0;
  bool started_ = false;
  bool done_ = false;
  bool timed_out_ = false;
  std::size_t next_fault_ = 0;
  std::map<AgentId, core::Command> answers_;    // commands of tick k_
  std::vector<TaskState> state_;                // last reported, per body
  std::vector<bool> finished_;                  // last reported, per body
  std::vector<double> paused_until_;            // s, per body: frozen while t < this (pause faults)
  std::vector<core::RunEvent> pending_events_;  // of the current tick, written sorted
  std::vector<core::Command> cmd_buf_;
  std::vector<core::RunEvent> ev_buf_;
  std::map<AgentId, std::uint64_t> agent_missed_;  // real time: "missed_period" events per agent
  std::map<AgentId, core::Command> latest_;        // real time: newest command per agent
  nlohmann::json extra_summary_ = nlohmann::json::object();
};

}  // namespace swarmnav::sim
