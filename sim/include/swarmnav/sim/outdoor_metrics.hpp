#pragma once
// Metrics of an outdoor mission computed by the sim from the TRUE state (agents never see them):
// the numbers of thesis 4.5.3 (Figs 4.21-4.24) and the milestones of the timeline.
//
// Phases (from the task states the agents report each tick):
//   init  until a follower leaves INIT;
//   form  until every live follower is FLOW ("formation reached"; with failover, agents in LEAD are
//         not counted as followers);
//   flow  until the leader is STOP (if the leader is dead: until a follower is STOP);
//   stop  afterwards.
// Slots: when a follower first reports FLOW, its slot is the formation node (make_formation over all
// the agents of the mission) nearest to its true offset from the leader, r_i - r_N (horizontal).
// Neighbour distance (Fig 4.21): at every tick of the flow phase, for every node of the formation
// graph in use (the leader at h_0 and every live FLOW follower at its slot), the mean distance to its
// formation-graph neighbours (the nodes whose slots are adjacent: hexagonal distance 1, Voronoi
// neighbours, 4.3.2). Reported: mean over nodes and ticks, min and max over nodes and ticks.
// Tracking error (Fig 4.24): ||r_i - (r_N + h_i)|| for every live FLOW follower at every tick of
// the flow phase, with h_i its slot offset at the leader's altitude; mean and max.
// Leader failover (failover = true: outdoor.failover elect and a fault in the scenario): the agents
// seen in state LEAD tick by tick give `leaders` (one {id, from, to} per LEAD interval, sim time; to
// null while it lasts) and `two_leaders_s` (ticks with more than one live LEAD agent, times Ts). A
// LEAD agent killed (or failed) opens a failover; it closes at the first tick with exactly one live
// LEAD agent X such that every other live agent not in STOP has reported X as its leader (its
// "leader" event, X's own "lead" event); failover_s = the latest of those reports - the kill time
// (null if it never closes). waypoints_visited counts the distinct waypoints any agent reported
// visited, all_waypoints means every waypoint of the path, and success drops formation_reached:
// every waypoint visited, every live agent home, no collision, no time-out.
// Minimum inter-agent distance (Fig 4.22): 3D, over every pair of agents that are alive or dead but
// still in the air (landed ones excluded), per phase and overall.
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/core/messages.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::sim {

using core::AgentId;
using core::TaskState;
using core::Vec3;

struct OutdoorMetricsConfig {
  std::vector<AgentId> ids;  ///< every agent of the mission, in id order
  AgentId leader = 0;
  std::size_t waypoints = 0;  ///< number of waypoints of the leader's path
  double d_r = 5.0;           ///< m, formation spacing
  double alpha_rad = 0.0;     ///< rad, formation yaw
  double d_q = 0.55;          ///< m, quadrotor diameter: collision when two agents are closer
  double Ts = 0.1;            ///< s
  bool failover = false;      ///< leader-failover metrics and waypoints by any leader (see above)
};

/// What the sim knows about one agent at one tick.
struct AgentSample {
  Vec3 r_o = Vec3::Zero();
  TaskState state = TaskState::Init;
  bool alive = true;
  bool airborne = true;  ///< false: dead and landed
  bool finished = false;
};

/// Running min/mean/max.
struct Stat {
  double sum = 0.0;
  std::uint64_t n = 0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double x) {
    sum += x;
    ++n;
    if (x < min) min = x;
    if (x > max) max = x;
  }
  double mean() const { return n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN(); }
};

enum class MissionPhase { Init = 0, Form = 1, Flow = 2, Stop = 3 };
const char* to_string(MissionPhase p);

class OutdoorMetrics {
 public:
  explicit OutdoorMetrics(const OutdoorMetricsConfig& c);

  /// One tick: samples in the order of config.ids.
  void on_tick(std::uint64_t k, double t, const std::vector<AgentSample>& samples);
  /// Agent or sim events (waypoints, finished, killed, ...).
  void on_event(const core::RunEvent& e);

  MissionPhase phase() const { return phase_; }
  bool formation_reached() const { return t_formation_.has_value(); }
  bool all_finished() const { return all_finished_; }
  std::size_t waypoints_visited() const { return t_waypoints_.size(); }
  const Stat& neighbour_distance() const { return neighbour_; }
  const Stat& tracking_error() const { return tracking_; }
  double min_distance(MissionPhase p) const { return min_dist_[static_cast<int>(p)]; }
  double min_distance() const;

  /// summary.json content (without wall-clock fields, which the caller adds).
  nlohmann::json summary(bool timed_out) const;

 private:
  void failover_tick(double t, const std::vector<AgentSample>& s);

  OutdoorMetricsConfig c_;
  agent::Formation formation_;
  std::size_t leader_index_ = 0;
  MissionPhase phase_ = MissionPhase::Init;
  std::vector<std::optional<int>> slot_;  // formation offset index per agent (followers)
  std::array<double, 4> min_dist_;
  std::array<std::pair<AgentId, AgentId>, 4> min_pair_{};  // the closest pair of each phase
  std::array<double, 4> min_t_{};                            // s, sim time it was closest
  Stat neighbour_, tracking_;
  std::optional<double> t_form_start_, t_formation_, t_flow_end_, t_followers_home_, t_leader_finished_, t_all_home_;
  std::vector<double> t_waypoints_;
  std::vector<std::string> failures_;
  // Failover.
  struct LeaderSpan {
    AgentId id = 0;
    double from = 0.0;
    std::optional<double> to;
  };
  struct Adopted {
    AgentId leader = 0;
    double t = 0.0;
  };
  std::vector<bool> lead_now_, lead_prev_;  // per agent: live and LEAD at this tick / the previous one
  std::vector<LeaderSpan> leaders_;
  std::uint64_t two_leader_ticks_ = 0;
  std::map<AgentId, Adopted> adopted_;   // each agent's leader as it reported it
  std::vector<double> failover_kill_t_;  // kill time of each lost leader
  std::vector<std::optional<double>> failover_s_;
  std::map<int, double> waypoint_first_t_;  // 0-based waypoint index -> first time any leader reached it
  bool all_finished_ = false;
  double t_last_ = 0.0;
  std::uint64_t ticks_ = 0;
};

}  // namespace swarmnav::sim
