#pragma once
// APF ("physicomimetic") navigation of thesis 4.3.3: the reference an agent follows while it moves
// to a target (its formation slot, or home) and avoids the agents on its flight level.
//
// Frames: every position is world NED (`_o`); "horizontal" is the (north, east) plane, H = [x_o y_o]^T
// of (4.26). Flight level: the agent flies at r_z = t_z - d_c (NED down coordinate minus d_c), i.e.
// d_c ABOVE the (common) target altitude, so that moving agents pass over the leader and over the
// agents already in place (which sit at the target altitude) instead of manoeuvring around them.
//
// Pure functions, no state: the caller owns the controllers that turn the reference into u.
#include "swarmnav/core/messages.hpp"

#include <vector>

namespace swarmnav::agent {

using core::AgentId;
using core::Vec2;
using core::Vec3;

/// Parameters of the APF navigation (all from Table 4.3).
struct ApfParams {
  double d_c = 1.65;   ///< m, collision-free distance, > 0, Table 4.3
  double v_sat = 0.5;  ///< m/s, velocity saturation of the reference (4.21), > 0, Table 4.3
  double eps_r = 0.5;  ///< m, arrival tolerance (4.28), > 0, Table 4.3
};

/// (4.24) psi_col(z) = v_sat (z/d_c - 2) for z < 2 d_c, 0 otherwise. Negative (repulsive) on [0, 2 d_c).
double psi_col(double z, double d_c, double v_sat);

/// (4.26) psi_tar(z) = v_sat z/d_c for z < d_c, v_sat otherwise. In [0, v_sat].
double psi_tar(double z, double d_c, double v_sat);

/// Flight level of an agent navigating towards a target whose down coordinate is t_z: t_z - d_c (4.3.3).
double flight_level(double t_z, double d_c);

/// True when agent j is on agent i's flight level: |(r_j - r_i)^T z_o| < 2/3 d_c (the set F_i of 4.3.3).
bool same_flight_level(const Vec3& r_i_o, const Vec3& r_j_o, double d_c);

/// One agent seen by the navigating agent (from its swarm map).
struct Neighbour {
  AgentId id = 0;
  Vec3 r_o = Vec3::Zero();  ///< m, world NED position
};

/// (4.23) v_col of agent i: sum over j in F_i of psi_col(||r_j - r_i||) (r_j - r_i)/||r_j - r_i||,
/// projected on the horizontal plane. Agents off the flight level (not in F_i) are skipped. Two agents
/// at exactly the same horizontal position repel along +/- north, the lower id going south, so that
/// v_col stays antisymmetric (i from j = - j from i) even then.
Vec2 v_col(AgentId self, const Vec3& r_i_o, const std::vector<Neighbour>& others, const ApfParams& p);

/// Repulsion from static obstacles (swarmnav: the lost vehicles of OutdoorParams::lost_vehicles,
/// docs/FIDELITY.md "Failed vehicles as obstacles"): (4.23) with psi_col(z, d_c/2, v_sat), i.e. half
/// the range (from d_c, not 2 d_c) and the same -2 v_sat at contact, for the obstacles on the flight
/// level (F_i). An obstacle does not move towards the agent, so the margin 2 d_c keeps against a
/// moving agent is not needed, and a target 1-2 d_c from an obstacle stays reachable.
Vec2 v_obs(const Vec3& r_i_o, const std::vector<Vec3>& obstacles, const ApfParams& p);

/// (4.25) v_tar = psi_tar(||H t - H r||) (H t - H r)/||H t - H r|| (zero at the target).
Vec2 v_tar(const Vec3& t_i_o, const Vec3& r_i_o, const ApfParams& p);

/// (4.21) scales v down to norm v_sat when ||v|| > v_sat; non-finite input gives zero.
Vec2 saturate_reference(const Vec2& v, double v_sat);

/// (4.27) close enough to switch to 3D position control: ||H (t - r)|| < d_c / 2.
bool close_enough(const Vec3& t_i_o, const Vec3& r_i_o, double d_c);

/// (4.28) arrived on target: ||t - r|| < eps_r.
bool arrived(const Vec3& t_i_o, const Vec3& r_i_o, double eps_r);

/// The reference produced by one APF step.
struct ApfReference {
  enum class Mode {
    Velocity,  ///< horizontal velocity law on v_bar_o, vertical position law on r_bar_o.z() (the flight level)
    Position,  ///< 3D position law on r_bar_o = t (4.27 satisfied)
  } mode = Mode::Velocity;
  Vec2 v_bar_o = Vec2::Zero();  ///< m/s, horizontal velocity reference (4.21-4.22), Velocity mode
  Vec3 r_bar_o = Vec3::Zero();  ///< m, position reference: (x, x, flight level) in Velocity mode, t in Position mode
  bool arrived = false;         ///< (4.28)
};

/// One APF navigation step for agent `self` at r_i towards t_i, avoiding `others` (4.21-4.28) and the
/// static `obstacles` (v_obs, added to (4.22)).
ApfReference apf_step(AgentId self, const Vec3& r_i_o, const Vec3& t_i_o, const std::vector<Neighbour>& others,
                      const ApfParams& p, const std::vector<Vec3>& obstacles = {});

}  // namespace swarmnav::agent
