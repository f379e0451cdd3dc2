#pragma once
// Plain C++ messages exchanged between agents and the simulator. The DDS layer (idl/) mirrors them
// field for field; algorithms see only these structs. Units SI, frames named per field.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace swarmnav::core {

using AgentId = std::uint32_t;
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

/// Algorithm state broadcast in the swarm map (thesis 4.3.1).
enum class TaskState : std::uint8_t { Init = 0, Form = 1, Flow = 2, Lead = 3, Stop = 4 };

const char* to_string(TaskState s);

/// One swarm-map entry (thesis 4.3.1), broadcast by every agent every Ts.
struct SwarmEntry {
  AgentId agent_id = 0;        ///< key of the map
  std::uint32_t swarm_id = 0;  ///< lets several swarms share one network
  double stamp = 0.0;          ///< s, sender's clock (sim time in lockstep) when the entry was made
  std::uint64_t seq = 0;       ///< sender's counter, +1 per entry (the tick number in lockstep)
  TaskState state = TaskState::Init;
  Vec3 r_o = Vec3::Zero();  ///< m, world NED position
  Vec3 v_o = Vec3::Zero();  ///< m/s, world NED velocity
  Vec3 u_o = Vec3::Zero();  ///< m/s², world NED control input (outdoor); m per step (indoor, 5.1)
  std::int32_t rank = -1;   ///< indoor rank estimate (5.26); -1 outdoors
  /// Outdoor leader (state LEAD): 0-based index of the waypoint it is heading for (the last one once
  /// its path is done); -1 from followers. Lets a successor resume the path (swarmnav's leader
  /// failover, agent::OutdoorParams::failover). Indoors: the way-point index of the claim below
  /// (-1: none known).
  std::int32_t waypoint = -1;
  /// Indoor: ids of the G_n neighbours whose edge the sender's own rules (5.18, 5.21, 5.22) kept at
  /// this tick, ascending (the sigma agreement, agent::IndoorParams::sigma_agreement); empty outdoors.
  std::vector<AgentId> sigma_kept;
  /// Indoor leader failover (agent::IndoorClaim, IndoorParams::failover elect): the claim to the lead
  /// the sender broadcasts for the next tick. claim_id the claimant, 0 = no claim (ids start at 1;
  /// outdoors, failover none; all three fields are then 0, the IDL defaults); claim_key 0 a leader,
  /// >= 1 a candidate's remembered rank; claim_hops the hops from the claimant, [0, N).
  AgentId claim_id = 0;
  std::int32_t claim_key = 0;
  std::int32_t claim_hops = 0;
};

/// An agent's own state as its estimator gives it (the sim publishes it each tick).
struct AgentState {
  AgentId id = 0;
  std::uint64_t tick = 0;   ///< sim tick k
  double t = 0.0;           ///< s, sim time k*Ts
  Vec3 r_o = Vec3::Zero();  ///< m, world NED position
  Vec3 v_o = Vec3::Zero();  ///< m/s, world NED velocity
};

/// Another agent sensed: indoors in line of sight (5.6-5.8); outdoors by proximity sensing
/// (OutdoorParams::proximity_range).
struct SensedAgent {
  AgentId id = 0;
  Vec2 r_rel = Vec2::Zero();  ///< m, r_j - r_i in the world frame (north, east)
  double down_rel = 0.0;      ///< m, down component of r_j - r_i (world NED); 0 indoors (the plane)
};

/// Perception of one agent for one tick: indoors (5.2.4); outdoors the vehicles within the proximity
/// range (OutdoorParams::proximity_range), no obstacle.
struct Perception {
  AgentId id = 0;
  std::uint64_t tick = 0;
  std::vector<SensedAgent> agents;   ///< agents sensed (5.7-5.8) within the report range (d_n by default), sorted by id
  bool has_obstacle = false;         ///< a wall point is visible within d_s
  Vec2 obstacle_rel = Vec2::Zero();  ///< m, closest visible wall point minus own position (5.32)
};

/// Control input an agent sends to the sim for tick `tick`.
struct Command {
  AgentId id = 0;
  std::uint64_t tick = 0;
  Vec3 u_o = Vec3::Zero();  ///< outdoor: m/s² NED acceleration (3.18); indoor: m displacement (5.1)
  TaskState state = TaskState::Init;
  bool finished = false;  ///< the agent's task is over (home reached / mission done / aborted)
};

/// Lockstep clock published by the sim: agents step once per tick.
struct Tick {
  std::uint64_t k = 0;
  double t = 0.0;              ///< s, sim time k*Ts
  std::vector<AgentId> alive;  ///< agents the sim still integrates (sorted)
};

/// Something worth recording in the run's events (state change, fault, failure).
struct RunEvent {
  double t = 0.0;      ///< s, sim time
  AgentId id = 0;      ///< agent concerned (or 0 for the sim)
  std::string kind;    ///< short machine-readable kind, e.g. "state", "killed", "failed"
  std::string detail;  ///< human-readable detail
};

}  // namespace swarmnav::core
