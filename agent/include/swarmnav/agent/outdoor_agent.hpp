#pragma once
// The outdoor swarming algorithm of one agent (thesis 4.3.1, Figs 4.1-4.4): the leader and follower
// state machines INIT, FORM, FLOW, LEAD, STOP with every timer of Table 4.3, the formation and
// assignment of 4.3.2 recomputed every Ts during FORM, APF navigation (4.3.3) and the controllers of
// chapter 3.
//
// step() is the whole algorithm for one sampling period: own state and the swarm-map entries
// received this period in, control input, entry to broadcast and debug information out. No I/O,
// no clock, no randomness: the same inputs give the same outputs on every bus.
//
// Leader (is_leader):
//   init  state LEAD, holds its home (position law), waits for a first entry of its swarm; none
//         after T_led -> aborts (STOP, finished after T_end).
//   wait  stands still (velocity limiter set to 0, 3.45) until every follower it does not ignore is
//         FLOW and the catch-up condition ||Delta_W|| < Delta_W,th (4.1-4.2) holds. A follower seen
//         out of FLOW (in FORM, or in STOP) for more than T_for is ignored (T_for bounds the time a
//         follower takes to "switch to state FLOW", counted from the first time the leader sees it
//         in FORM, not from the leader's own start: INIT lasts T_ini and is bounded by T_fol); followers of W still
//         moving with respect to the leader (their own Delta_i >= Delta_W,th, see below) after T_del are ignored. No
//         follower at all in the map for T_led -> aborts.
//   move  position law towards the current waypoint, limiter released; a waypoint is visited when
//         (4.28) holds; back to `wait` as soon as the condition above fails.
//   stop  after the last waypoint: state STOP, holds the last waypoint, finished after T_end.
// Follower:
//   INIT  holds its home until the map composition has not changed for T_ini and a leader (an
//         entry with state LEAD) has been seen -> FORM. No leader after T_fol -> STOP.
//   FORM  every Ts: formation for N = followers in the map + itself + leader (4.8-4.11), slots by
//         the optimal assignment (4.12) of the followers ordered by id, target = leader position +
//         own slot at the leader's altitude; APF navigation (4.21-4.27); arrived (4.28) -> FLOW with
//         that offset fixed.
//   FLOW  tracker law (3.41) on r_bar = r_leader + offset, v_bar = v_leader, u_bar = u_leader (the
//         leader's entry).
//   STOP  APF navigation back home; arrived -> finished, then holds home.
//   From INIT, FORM or FLOW: no LEAD and at least one STOP in the map, or the recorded leader not
//   seen as LEAD for T_fol -> STOP.
//
// Leader failover (OutdoorParams::failover = Elect, swarmnav's extension, docs/FIDELITY.md "Leader
// failover"; None is the thesis, which stops the mission, 6.2):
//   election  a follower in FORM or FLOW that has had no LEAD entry of its leader for T_elect takes
//         the lowest id among the FLOW followers of its own map (itself included when FLOW, the lost
//         leader excluded); if that is itself it becomes the leader (state LEAD, phase `wait` where it
//         stands, waypoint index of the lost leader's last entry; a follower's FLOW counts once it
//         has been seen out of FLOW since, or after T_msg), otherwise it keeps its state.
//   new leader  a follower whose recorded leader is not LEAD (or is a higher id than another LEAD of
//         the map) records the lowest LEAD id of the map and, from FORM or FLOW, goes back to FORM:
//         the slots are assigned again around the new leader (4.12).
//   two leaders  a leader that hears a LEAD entry of a lower id steps back into FORM and follows it.
// Followers need the mission path (waypoints_o) to be elected; without it they only vote.
// Back after a freeze (more than T_msg since its previous step: a paused computer), an agent
// restarts its loss timers: no election before T_elect, no STOP before T_fol, no abort before T_led
// counted from then, as it has heard nothing meanwhile; a FLOW follower goes back to FORM to rejoin.
//
// Lost vehicles (OutdoorParams::lost_vehicles = Obstacle, swarmnav's extension, docs/FIDELITY.md
// "Failed vehicles as obstacles"; Forget is the thesis): the last entry of an agent that expires
// from the map (T_msg) is kept as an obstacle at its position until an entry of that agent is heard
// again. The APF avoids obstacles as it does agents, with half the range (v_obs, apf.hpp); a FORM
// follower does not take a formation node whose hexagonal cell holds one at the formation's level
// or flight level (the formation grows by as many nodes, 4.8-4.11); a FLOW follower, and a moving
// leader, whose way passes within d_c of one on its level (ahead within 2 d_c + 2 s of its speed,
// or closer than d_c) flies at d_c above it until it is behind (4.3.3's flight level; heard again
// meanwhile, it is passed over at its live position to the end of the pass); the leader
// first stops (velocity limiter at 0 on north and east) until it is d_c/3 from that altitude, so
// that its followers, which track its altitude, climb with it. A leader whose last waypoint, and a
// follower whose home, is within d_c of one holds 2 d_c above it, off the followers' flight level.
// With proximity sensing (OutdoorParams::proximity_range > 0) the lost vehicles are what the agent
// senses: a sensed vehicle without a map entry is an obstacle at its sensed position, a lost vehicle
// not sensed where it would be is forgotten (docs/FIDELITY.md "Proximity sensing").
//
// Catch-up per follower (interpretation, docs/FIDELITY.md): (4.1-4.2) define Delta_W for the whole
// set W; to know WHICH followers to ignore after T_del the leader runs the same filter on each
// follower alone, Delta_i(k+1) = (Delta_i(k) + eps_i(k+1) - eps_i(k)) / 2 with eps_i = r_i - r_N.
#include "swarmnav/agent/apf.hpp"
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/agent/control.hpp"
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/agent/params.hpp"
#include "swarmnav/agent/swarm_map.hpp"
#include "swarmnav/core/messages.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swarmnav::agent {

using core::TaskState;

/// Who the agent is and what its mission is.
struct OutdoorAgentConfig {
  AgentId id = 0;              ///< own id (swarm-map key)
  std::uint32_t swarm_id = 1;  ///< only entries of this swarm are used (4.3.1)
  bool is_leader = false;      ///< the user-selected leader (4.3.1)
  /// m, world NED, leader path (Table 4.2); non-empty for the leader; a follower holds it too when it
  /// may take the lead (failover Elect), else it may be empty.
  std::vector<Vec3> waypoints_o;
  OutdoorParams params{};  ///< Table 4.3 + chapter 3 tuning
  /// Shared memo of the slot assignment, owned by whoever runs many agents in one process (the
  /// in-process runner); null: every agent solves (4.12) itself. Same slots either way.
  SlotCache* slot_cache = nullptr;
};

/// Something worth logging (state change, waypoint, formation reached, ...).
struct AgentEvent {
  std::string kind;    ///< "state", "leader", "formation_reached", "waypoint", "path_done", "slot",
                       ///< "ignored", "aborted", "home", "finished"; failover: "lead" (took the
                       ///< lead), "yield" (stepped back), "leader" (detail: the new leader's id)
  std::string detail;  ///< human-readable
};

/// Output of one step.
struct AgentOutput {
  Vec3 u_o = Vec3::Zero();  ///< m/s², world NED control input to apply (3.18), |u_axis| <= u_sat
  core::SwarmEntry entry;   ///< swarm-map entry to broadcast this period (4.3.1)
  TaskState state = TaskState::Init;
  bool finished = false;         ///< task over: home reached (follower) / T_end elapsed (leader)
  bool has_target = false;       ///< debug: target_o is meaningful
  Vec3 target_o = Vec3::Zero();  ///< m, world NED: formation slot, APF target, waypoint or home
  std::vector<AgentEvent> events;
};

class OutdoorAgent {
 public:
  /// Validates the configuration (throws std::invalid_argument naming the field and value) and
  /// synthesizes the controller gains (3.28, 3.36-3.40).
  explicit OutdoorAgent(const OutdoorAgentConfig& config);

  /// One sampling period. own: estimated own state (own.tick is the period counter, broadcast as
  /// entry.seq); received: entries delivered this period (any order); t: s, current time (clock of
  /// the entries' stamps). Never throws.
  AgentOutput step(const core::AgentState& own, const std::vector<core::SwarmEntry>& received, double t);
  /// The same with proximity sensing (OutdoorParams::proximity_range > 0): sensed lists the vehicles
  /// the world senses within the range this period (any order; relative positions r_j - r_i, world
  /// NED); ignored when the range is 0.
  AgentOutput step(const core::AgentState& own, const std::vector<core::SwarmEntry>& received,
                   const std::vector<core::SensedAgent>& sensed, double t);

  TaskState state() const { return state_; }
  /// Leads now: the user-selected leader, or a follower that took the lead (failover).
  bool leading() const { return leading_; }
  /// Follower: the id of the leader it follows, if known.
  std::optional<AgentId> leader_id() const { return leader_id_; }
  /// Leader: 0-based index of the waypoint it is heading for.
  std::size_t waypoint_index() const { return waypoint_; }
  bool finished() const { return finished_; }
  const SwarmMap& map() const { return map_; }
  const OutdoorAgentConfig& config() const { return cfg_; }
  /// Follower: the offset (north, east relative to the leader) fixed when entering FLOW.
  std::optional<Vec2> flow_offset() const { return flow_offset_; }
  /// Leader: followers ignored so far (4.3.1, T_del / T_for).
  const std::set<AgentId>& ignored() const { return ignored_; }
  /// Lost vehicles kept as obstacles (LostVehicles::Obstacle): the last entry of each, by id.
  const std::map<AgentId, core::SwarmEntry>& lost() const { return lost_; }
  /// The lost vehicles the agent is passing over now (ids).
  const std::set<AgentId>& passing() const { return passing_; }

 private:
  enum class Phase { Init, Wait, Move, Form, Flow, Stop, Done };
  enum class Law { None, Position, ApfVelocity, Tracker };

  void step_leader(const core::AgentState& own, double t, AgentOutput& out);
  void step_follower(const core::AgentState& own, double t, AgentOutput& out);
  void set_state(TaskState s, AgentOutput& out);
  // Failover (Elect).
  const core::SwarmEntry* lowest_lead() const;  ///< the LEAD entry of the map with the lowest id, or null
  void follow(const core::SwarmEntry& leader, double t, AgentOutput& out);     ///< records a new leader
  void step_back(const core::SwarmEntry& leader, double t, AgentOutput& out);  ///< leader -> FORM
  /// A leader's entry in STOP at the last waypoint (another leader finished the path), or null.
  const core::SwarmEntry* path_done_by_other() const;
  /// Ends this leader's path where it is (stop sequence, Fig 4.3): the path is done by `other`.
  void end_path(const core::AgentState& own, const core::SwarmEntry& other, double t, AgentOutput& out);
  void take_lead(const core::AgentState& own, double t, AgentOutput& out);  ///< follower -> LEAD

  Vec3 law_position(const core::AgentState& own, const Vec3& r_ref, double v_lim);
  /// Position law with the limiter v_lim_h on north and east and v_lim_z on down (3.45).
  Vec3 law_position(const core::AgentState& own, const Vec3& r_ref, double v_lim_h, double v_lim_z);
  Vec3 law_apf(const core::AgentState& own, const Vec3& target, AgentOutput& out, bool& arrived);
  Vec3 law_tracker(const core::AgentState& own, const Vec3& r_ref, const Vec3& v_ref, const Vec3& u_ref);
  void switch_law(Law law, const core::AgentState& own);

  /// Follower FORM: target from the formation and the assignment of the current map.
  std::optional<Vec3> formation_target(const core::AgentState& own);
  std::vector<Neighbour> neighbours() const;
  // Lost vehicles (LostVehicles::Obstacle).
  void update_lost(const std::vector<core::SwarmEntry>& expired);
  /// Proximity sensing: the sensed vehicles without an entry in the map become (or move) obstacles
  /// at their sensed positions; lost vehicles not sensed within the range are forgotten.
  void sense(const core::AgentState& own, const std::vector<core::SensedAgent>& sensed, double t);
  /// The down coordinate to fly at to pass over the lost vehicles in the way of an agent at r
  /// moving along the unit (or zero) horizontal direction dir at speed (m/s), flying at level_z, or
  /// none; updates passing_.
  std::optional<double> pass_over(const Vec3& r, const Vec2& dir, double speed, double level_z);
  /// True when the lost vehicle at g stands in the column of a formation at down coordinate level_z:
  /// on its level or on the FORM flight level d_c above (within 2/3 d_c, 4.3.3).
  bool in_formation_column(const Vec3& g, double level_z) const;
  /// Home, or, with a lost vehicle within d_c of it (in its column), 2 d_c above that vehicle.
  Vec3 home_target() const;

  OutdoorAgentConfig cfg_;
  ApfParams apf_;
  ControlGains gains_;
  std::array<PositionController, 3> pos_;
  std::array<VelocityController, 2> vel_;
  std::array<TrackerController, 3> trk_;
  Law law_ = Law::None;

  SwarmMap map_;
  std::map<AgentId, core::SwarmEntry> lost_;  ///< lost vehicles kept as obstacles, last entry of each
  std::set<AgentId> passing_;                 ///< vehicles being passed over (lost, or heard again since)
  std::vector<core::SwarmEntry> expired_buf_;
  std::vector<Vec3> obstacles_buf_;
  bool leading_ = false;  ///< runs the leader's rules (cfg_.is_leader, or took the lead)
  bool started_ = false;
  double t_start_ = 0.0;
  double t_last_step_ = 0.0;                                     ///< time of the previous step
  double t_resumed_ = -std::numeric_limits<double>::infinity();  ///< back from a freeze (> T_msg without a step)
  Vec3 home_o_ = Vec3::Zero();
  TaskState state_ = TaskState::Init;
  Phase phase_ = Phase::Init;
  bool finished_ = false;
  double t_phase_ = 0.0;  ///< time the current phase started

  // Follower.
  std::optional<AgentId> leader_id_;
  double t_leader_seen_ = 0.0;
  double t_composition_ = 0.0;  ///< last time an agent was added to or removed from the map
  std::optional<Vec2> flow_offset_;
  std::optional<Vec3> last_target_;
  core::SwarmEntry last_leader_entry_;
  bool have_leader_entry_ = false;
  static constexpr std::size_t kOwnHistory = 64;  ///< periods of own positions kept (6.4 s at Ts = 0.1 s)
  std::deque<std::pair<std::uint64_t, Eigen::Vector2d>> own_history_;
  int formation_n_ = 0;
  Formation formation_{};
  std::optional<HexFrame> hex_frame_;                ///< {h} of the formation (4.3-4.5)
  std::map<std::pair<int, int>, int> slot_of_node_;  ///< formation_ slot index of each axial node (a, b)
  Formation free_formation_{};                       ///< formation_ without the slots of followers already FLOW
  std::vector<int> free_slot_index_;                 ///< index in formation_ of each slot of free_formation_
  std::vector<int> slots_;                           ///< the last solve of (4.12) when there is no slot cache

  // Leader.
  std::size_t waypoint_ = 0;
  std::set<AgentId> ignored_;
  bool formation_reached_ = false;
  double t_followers_seen_ = 0.0;
  std::map<AgentId, double> not_flow_since_;  ///< T_for timers: since when each follower is out of FLOW
  double t_in_place_ = 0.0;                   ///< last time ||Delta_W|| < Delta_W,th
  bool have_eps_ = false;
  Vec3 eps_w_ = Vec3::Zero();    ///< (4.2) at the previous period
  Vec3 delta_w_ = Vec3::Zero();  ///< (4.1)
  struct FollowerFilter {
    Vec3 eps = Vec3::Zero();
    Vec3 delta = Vec3::Zero();
  };
  std::map<AgentId, FollowerFilter> per_follower_;
  Vec3 hold_o_ = Vec3::Zero();  ///< leader: position reference while stopped at the end
  double reform_until_ = -std::numeric_limits<double>::infinity();  ///< took the lead: time + T_msg
  std::set<AgentId> reformed_;                                      ///< took the lead: followers seen out of FLOW since
  Vec3 wait_o_ =
      Vec3::Zero();  ///< leader: reference while waiting before the formation (home, or where it took the lead)
};

}  // namespace swarmnav::agent
