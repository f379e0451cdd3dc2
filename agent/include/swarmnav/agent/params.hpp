#pragma once
// Parameters of the outdoor swarming algorithm (thesis chapter 4, Table 4.3) and of its
// controllers (chapter 3). Plain structs: every default is the thesis value; each field says its
// unit, valid range and source. Validation happens once, in validate(), which throws
// std::invalid_argument naming the field and the value; the control loop never checks again.
#include <cstddef>

namespace swarmnav::agent {

/// Tuning of the three translational control laws and the velocity limiter (thesis 3.2).
struct ControlTuning {
  // Velocity control (3.23-3.28).
  double p_v1 = 0.30;  ///< fast closed-loop pole, (0, 1), 3.2.3 tuning
  double p_v2 = 0.80;  ///< slow closed-loop pole compensated by the zero, [p_v1, 1), 3.2.3 tuning
  double K_Wv = 0.5;   ///< s, anti-windup gain of the velocity law, >= 0, 3.2.3
  // Position control (3.29-3.40).
  double omega_r = 0.23;  ///< rad/s, natural pulsation of the position poles, (0, 2*pi/Ts), 3.2.4
  double xi_r = 0.71;     ///< damping of the position poles, (0, 1), 3.2.4
  double K_Wr = 50.0;     ///< s², anti-windup gain of the position law, >= 0, 3.2.4
  // Tracker control (3.41-3.44).
  double omega_t = 1.5;  ///< rad/s, natural pulsation of the tracker poles, (0, 2*pi/Ts), 3.2.5
  double xi_t = 0.71;    ///< damping of the tracker poles, (0, 1), 3.2.5
  double K_Wt = 5.0;     ///< s², anti-windup gain of the tracker law, >= 0, 3.2.5
  // Velocity limiter (3.45).
  double K_lim = 2.5;    ///< 1/s, limiter gain, (0, 2/Ts), 3.2.6
  double eps_lim = 0.0;  ///< m/s, limit below which the agent is held still (3*sigma of velocity noise), >= 0, 3.2.6
};

/// What followers do when the leader is lost (the thesis stops the mission, 6.2).
/// - None: the thesis: a follower that has not seen its leader as LEAD for T_fol goes home (STOP).
/// - Elect: swarmnav's extension (docs/FIDELITY.md "Leader failover"): after T_elect without a LEAD
///   entry of its leader, the lowest id among the FLOW followers of each agent's own swarm map takes
///   the lead and resumes the path at the lost leader's waypoint; a leader that hears a LEAD entry of
///   a lower id steps back into FORM.
enum class Failover { None, Elect };
const char* to_string(Failover f);  ///< "none" | "elect"

/// What an agent does with a vehicle whose swarm-map entry has expired (no entry for T_msg).
/// - Forget: the thesis (4.3.1): the entry is removed and nothing is left of the vehicle.
/// - Obstacle: swarmnav's extension (docs/FIDELITY.md "Failed vehicles as obstacles"): its last
///   known position is kept as an obstacle until an entry of it is heard again. A failed vehicle
///   hovers there or lands below it, so the position bounds where it can be. The obstacle repels
///   the APF (4.23), blocks the formation node it stands on (4.12), and an agent that would fly
///   within d_c of it passes over it at d_c above (the flight-level rule of 4.3.3).
enum class LostVehicles { Forget, Obstacle };
const char* to_string(LostVehicles l);  ///< "forget" | "obstacle"

/// Outdoor swarming parameters, Table 4.3 (thesis 4.5.2).
struct OutdoorParams {
  double Ts = 0.1;                      ///< s, sampling period, (0, 1], Table 4.3
  double d_q = 0.55;                    ///< m, quadrotor diameter, > 0, Table 4.3
  double d_i = 1.5;                     ///< m, initial spacing of the homes along East, > 0, Table 4.3
  double d_c = 1.65;                    ///< m, collision-free distance, > d_q, Table 4.3
  double d_r = 5.0;                     ///< m, formation spacing, > d_c, Table 4.3
  double alpha_deg = 0.0;               ///< deg, formation yaw, [-180, 180], Table 4.3
  double u_sat = 2.0;                   ///< m/s², command saturation, > 0, Table 4.3
  double v_sat = 0.5;                   ///< m/s, APF velocity saturation, > 0, Table 4.3
  double eps_r = 0.5;                   ///< m, control tolerance (arrival, 4.28), > 0, Table 4.3
  double delta_w_th = 2.0;              ///< m, catch-up threshold Delta_W,th (4.1-4.2), > 0, Table 4.3
  double T_msg = 2.0;                   ///< s, swarm-map entry expiry, > 0, Table 4.3
  double T_ini = 5.0;                   ///< s, initialization delay (swarm stable), > 0, Table 4.3
  double T_fol = 10.0;                  ///< s, follower delay (no leader => stop), > 0, Table 4.3
  double T_led = 10.0;                  ///< s, leader delay (no follower => abort), > 0, Table 4.3
  double T_del = 5.0;                   ///< s, catch-up delay, > 0, Table 4.3
  double T_for = 40.0;                  ///< s, formation delay, > 0, Table 4.3
  double T_end = 10.0;                  ///< s, end delay, > 0, Table 4.3
  ControlTuning control{};              ///< chapter 3 tuning
  Failover failover = Failover::Elect;  ///< leader-loss behaviour, swarmnav (the thesis: None)
  /// s, leader-loss delay before an election (Failover::Elect), (T_msg, T_fol): longer than T_msg so
  /// that the lost leader's last entry has expired from every map, shorter than T_fol so that the
  /// election comes before the thesis' STOP. swarmnav, docs/FIDELITY.md "Leader failover".
  double T_elect = 4.0;
  /// Vehicles whose entry expired: kept as obstacles at their last known position (swarmnav), or
  /// forgotten (the thesis). docs/FIDELITY.md "Failed vehicles as obstacles".
  LostVehicles lost_vehicles = LostVehicles::Obstacle;
  /// m, >= 0, proximity sensing range (swarmnav, docs/FIDELITY.md "Proximity sensing"; the thesis
  /// senses nothing outdoors: 0, off). Each period the world tells the agent the vehicles within this
  /// distance of it (relative position, not through the radio). With LostVehicles::Obstacle, a sensed
  /// vehicle without an entry in the map is an obstacle at its sensed position, and a lost vehicle
  /// not sensed where it would be (last known position within the range) is forgotten.
  double proximity_range = 0.0;
};

}  // namespace swarmnav::agent
