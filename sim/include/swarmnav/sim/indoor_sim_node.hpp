#pragma once
// The indoor world over any Bus (MemoryBus in one process, DdsBus in the
// swarmnav-sim process): owns IndoorWorld and IndoorMonitor, is the lockstep clock, applies the
// scenario's faults and records the run through IndoorRecord (indoor_record.hpp), as IndoorRunner
// does, so that a lockstep run of IndoorNodes over any bus gives the same files as the in-process
// runner.
//
// Lockstep protocol, tick k (t = k Ts):
//   publish: apply the faults due at t (event "killed"), compute every perception from one snapshot
//            r(k) (5.2.4), publish for every live agent its AgentState (true position: the bus may
//            use it for its spatial partitions, the leader for Algorithm 1) and its Perception, then
//            Tick{k, t, alive}.
//   poll():  takes commands and report events (node::kIndoorReportKind); once every live agent
//            sent both for tick k: reductions in agent order (rank convergence, G_sigma degree and
//            asymmetry, edges.csv), with failover elect the leader changes the reports tell
//            ("lead" / "yield" events, summary.json leaders), the leading agent's way-point event
//            (the lowest live index that leads), the rows of tick k, then
//            r(k+1) = r(k) + u(k) (5.1), the monitor (success criterion from the true state), the
//            "passed_end" events, and, unless the run is over, tick k+1.
// Rank column of row k: the estimate made by step k (what the agent broadcasts for k + 1), as
// IndoorRunner; the final row repeats the last estimate.
// fail_agent() removes an agent that stopped answering (DDS lockstep timeout, liveliness lost).
#include "swarmnav/agent/indoor_params.hpp"
#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/indoor_record.hpp"
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/perception_noise.hpp"
#include "swarmnav/sim/sim_node.hpp"
#include "swarmnav/transport/bus.hpp"

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace swarmnav::sim {

/// Everything an indoor run needs, independent of the scenario file format (built from a scenario by
/// scenario::indoor_sim_config()).
struct IndoorSimConfig {
  std::string name = "indoor";
  std::string scenario_yaml;        ///< written as scenario.yaml (the scenario as run)
  std::string clock = "lockstep";   ///< for meta.json
  Map map;                          ///< walls, goal region, start area
  agent::IndoorParams params{};     ///< Table 5.1
  std::vector<AgentId> ids;         ///< by agent index, unique
  std::vector<Vec2> r0;             ///< m, world frame (north, east), initial positions by index
  AgentId leader = 0;               ///< must be one of ids
  std::vector<Vec2> path_o;         ///< m, the leader's path (meta.json way-points, way-point events)
  double duration = 120.0;          ///< s, time limit, > 0
  std::vector<FaultConfig> faults;  ///< kill at t (sorted here)
  bool stop_on_failure = true;      ///< stop at the first failure (else run to success or the time limit)
  PerceptionNoiseParams noise{};    ///< measurement errors of the perceptions (default: exact, the thesis)
  std::uint64_t noise_seed = 1;     ///< seed of those errors' draws (the scenario's seed)
  /// Record the leader-failover metrics (summary.json leaders, failover_s, two_leaders_s, way-points):
  /// scenario indoor.failover elect and a fault in the scenario (as outdoors).
  bool failover_metrics = false;
};

/// c checked (throws std::invalid_argument naming the field and its value), its faults sorted by
/// time (stable): what IndoorSimNode and IndoorRunner run.
IndoorSimConfig checked(IndoorSimConfig c);

class IndoorSimNode {
 public:
  /// out_dir empty: no run folder. Throws std::invalid_argument on a bad config,
  /// std::runtime_error if the folder cannot be written.
  IndoorSimNode(const IndoorSimConfig& c, transport::Bus& bus, const std::string& out_dir = "");
  ~IndoorSimNode();
  IndoorSimNode(const IndoorSimNode&) = delete;
  IndoorSimNode& operator=(const IndoorSimNode&) = delete;

  void start();  ///< publishes tick 0 (call once)
  bool poll();   ///< true when a tick was completed by this call
  bool done() const { return over_; }
  void fail_agent(AgentId id, const std::string& reason);
  std::vector<AgentId> waiting_for() const;
  /// Whether the command / the report of agent id for the current tick arrived (logs).
  bool has_command(AgentId id) const;
  bool has_report(AgentId id) const;
  /// Closes the run folder (final row, success/failure event, summary.json) and returns the result.
  IndoorResult finish(double wall_seconds);

  std::uint64_t tick() const { return k_; }
  double t() const { return static_cast<double>(k_) * c_.params.Ts; }
  std::size_t alive_count() const { return world_->alive_count(); }
  std::size_t passed_count() const { return monitor_->outcome().passed; }
  const IndoorWorld& world() const { return *world_; }
  const IndoorSimConfig& config() const { return c_; }

 private:
  void publish_tick();
  void complete_tick();
  void write_ticks(std::uint64_t tick, bool with_input);

  IndoorSimConfig c_;
  transport::Bus& bus_;
  std::unique_ptr<IndoorWorld> world_;
  std::unique_ptr<IndoorMonitor> monitor_;
  std::size_t N_ = 0;
  std::size_t leader_ = 0;
  std::map<AgentId, std::size_t> index_;
  std::unique_ptr<IndoorRecord> record_;
  std::uint64_t k_ = 0;
  std::uint64_t max_ticks_ = 0;
  bool started_ = false;
  bool over_ = false;
  bool finished_ = false;
  std::size_t next_fault_ = 0;
  // Per agent index.
  std::vector<std::int32_t> rank_now_;   // broadcast at k-1 (row k)
  std::vector<std::int32_t> rank_next_;  // from the reports of tick k
  std::vector<Vec2> u_;
  std::vector<char> has_target_;
  std::vector<Vec2> target_rel_;
  std::vector<std::vector<AgentId>> sigma_;
  std::vector<char> have_cmd_, have_rep_;
  std::vector<char> led_;                 // led in step k (ticks.csv state of row k)
  std::vector<char> leads_;               // leads after its last step (a dead agent: when it died)
  std::vector<char> took_, yielded_;      // step k took the lead / stepped back
  std::vector<std::uint64_t> waypoint_;   // its target way-point index after its last step
  std::size_t wp_agent_ = 0;              // the agent whose way-point is recorded
  void leader_changes(double t);
  std::vector<core::Perception> perc_;
  IndoorResult res_;
  std::vector<core::Command> cmd_buf_;
  std::vector<core::RunEvent> ev_buf_;
};

}  // namespace swarmnav::sim
