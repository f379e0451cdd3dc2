#pragma once
// The rigid-body quadrotor of thesis 3.1 with the inner attitude loop that 3.2.1-3.2.2 assume.
//
// Plant (continuous time, frames: {o} world NED, {b} body FRD):
//   r' = v                                   (3.4)
//   m v' = m g z_o + R_ob F,  F = [0, 0, -T]  (3.5), (3.13)
//   R_ob' = R_ob [w_b x]                      (3.6), carried as a unit quaternion q_ob
//   J w_b' = -w_b x J w_b + M                 (3.7), M of the x configuration (3.12)-(3.14)
//   T = k_T sum(w_i^2); [T, M_x, M_y, M_z] = A [w_1^2 .. w_4^2]  (3.13)-(3.15)
//   rotor i: w_i' = (w_i,cmd - w_i) / tau_motor; tau_motor = 0: w_i = w_i,cmd (the thesis' 3.1.5).
// The rotor inertia J_m is taken as 0 as in 3.1.5 (no gyroscopic moment G, no J_m w_i' term).
//
// Why a quaternion: it stays on SO(3) by a renormalisation of 4 numbers after each sub-step (exact
// projection onto the unit sphere, which is the double cover of SO(3)); a rotation matrix would need
// a polar decomposition or Gram-Schmidt of 9 numbers, which also biases the axes it treats first.
// R_ob = q_ob.toRotationMatrix() is orthonormal to rounding by construction.
//
// Inner loop, what an autopilot does and the thesis assumes away (3.2.1-3.2.2), at every sub-step h:
//   references from the agent's u (held over Ts, zero-order hold), with the measured yaw psi and
//   a = Rz(psi)^T (g z_o - u) (the thrust per unit mass the vehicle must produce, in the yawed frame):
//     references Exact, the inverse of (3.19): theta_r = atan2(a_x, a_z),
//       phi_r = atan2(-a_y, sqrt(a_x^2 + a_z^2)), T_r = m (g - u_z) / (cos theta_r cos phi_r)
//       (= m |g z_o - u| unless a tilt is clamped: the vertical part is kept);
//     references SmallAngle, (3.20): theta_r = -(cos psi u_x + sin psi u_y) / g,
//       phi_r = -(sin psi u_x - cos psi u_y) / g, T_r = m (g - u_z);
//     psi_r = psi_ref (0: the agents do not command yaw);
//   tilt saturation |theta_r|, |phi_r| <= tilt_max, thrust saturation by the rotor limits;
//   attitude P: R_d = Rz(psi_r) Ry(theta_r) Rx(phi_r) (3.1), e_R = vee(R_d^T R - R^T R_d) / 2,
//     w_ref = -K_att e_R (per axis: roll, pitch K_att, yaw K_att_yaw);
//   body-rate PID: alpha = K_rate_p e_w + K_rate_i int(e_w) - K_rate_d w', e_w = w_ref - w;
//     M = J alpha + w x J w;
//   mixer (3.16): [w_1^2 .. w_4^2] = A^-1 [T_r, M]; out of [rotor_min^2, rotor_max^2], the
//     collective is shifted first (keeps M: attitude before thrust), then each is clamped.
// Integration: classical RK4 of (r, v, q, w, rotors) over h with the rotor commands held over h; the
// quaternion is renormalised after each RK4 step. h = Ts / n_sub (n_sub integer).
#include "swarmnav/core/messages.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swarmnav::sim {

using core::Vec3;

constexpr double kGravity = 9.80665;  ///< m/s², standard gravity (the thesis' g)

/// Parameters of the rigid body, its rotors and its inner loop. Defaults: a quadrotor of the
/// thesis' size (Table 4.3, d_q = 0.55 m: 2 d + one 0.2 m propeller); numbers derived in
/// docs/FIDELITY.md "Vehicle: rigid-body quadrotor".
struct QuadrotorParams {
  double mass = 1.0;           ///< kg, > 0 (choice: a 1 kg class airframe of that size)
  double J_xx = 0.0071;        ///< kg m², roll inertia, > 0 (estimate: 0.6 kg body cube + 4 x 0.1 kg rotors at d)
  double J_yy = 0.0071;        ///< kg m², pitch inertia, > 0 (same estimate)
  double J_zz = 0.0133;        ///< kg m², yaw inertia, > 0 (same estimate)
  double d = 0.175;            ///< m, arm length, centre to rotor axis, > 0 (3.12; d_q = 2 d + 0.2 m)
  double k_T = 6.0e-6;         ///< N s²/rad², rotor thrust coefficient, > 0 (3.9; hover near 640 rad/s)
  double k_D = 1.0e-7;         ///< N m s²/rad², rotor drag-torque coefficient, > 0 (3.11; k_D/k_T = 0.017 m)
  double rotor_min = 0.0;      ///< rad/s, lowest rotor speed, >= 0, < rotor_max (choice: rotors may stop)
  double rotor_max = 900.0;    ///< rad/s, highest rotor speed, > 0 (thrust-to-weight 1.98)
  double tau_motor = 0.02;     ///< s, first-order rotor lag, >= 0; 0 = the thesis' instant rotors (3.1.5)
  double tilt_max_deg = 25.0;  ///< deg, roll and pitch reference limit, in (0, 90) (choice)
  double K_att = 8.0;          ///< 1/s, attitude P gain, roll and pitch, > 0 (choice, 3.2.1: inner loop fast)
  double K_att_yaw = 2.0;      ///< 1/s, attitude P gain, yaw, > 0 (choice)
  double K_rate_p = 25.0;      ///< 1/s, body-rate P gain, > 0 (choice: damping 0.71 with tau_motor = 0.02)
  double K_rate_i = 5.0;       ///< 1/s², body-rate I gain, >= 0 (choice)
  double K_rate_d = 0.0;       ///< -, body-rate D gain on the measured rate derivative, >= 0 (choice)
  double rate_int_max = 0.5;   ///< rad, clamp of each body-rate error integral, >= 0 (anti-windup, choice)
  double h = 0.001;            ///< s, integration sub-step, > 0, Ts/h an integer (choice: 1 kHz, autopilot rate)
  /// Inner-loop references from u: Exact inverts (3.19) u = g z_o + R F / m (tilt and thrust of
  /// the thrust vector m (g z_o - u), as autopilots' position controllers do); SmallAngle is its
  /// small-angle form (3.20), T = m (g - u_z), which loses g (1 - cos theta cos phi) vertically.
  enum class References { Exact, SmallAngle } references = References::Exact;
};

/// The continuous state of one quadrotor.
struct QuadrotorState {
  Vec3 r_o = Vec3::Zero();                                   ///< m, world NED
  Vec3 v_o = Vec3::Zero();                                   ///< m/s, world NED
  Eigen::Quaterniond q_ob = Eigen::Quaterniond::Identity();  ///< body -> world
  Vec3 w_b = Vec3::Zero();                                   ///< rad/s, body rate w_b/o in {b}
  Eigen::Vector4d rotor = Eigen::Vector4d::Zero();           ///< rad/s, rotor speeds w_1..w_4 (3.12 numbering)
};

class Quadrotor {
 public:
  /// At rest at r0_o, level, yaw 0, rotors at the hover speed. Throws std::invalid_argument naming
  /// the field and the value on a bad parameter, Ts <= 0 or Ts / h not an integer.
  Quadrotor(const QuadrotorParams& p, double Ts, const Vec3& r0_o);

  /// One sampling period Ts with the agent's command u_o (m/s², world NED) held (zero-order hold):
  /// n_sub sub-steps of inner loop + RK4. Non-finite components of u_o count as zero.
  void step(const Vec3& u_o);

  /// One RK4 step of the plant alone over dt with rotor commands held (rad/s): no controller.
  /// For tests (rotors off: rotor_cmd = 0, tau_motor = 0).
  static QuadrotorState rk4(const QuadrotorParams& p, const QuadrotorState& x, const Eigen::Vector4d& rotor_cmd,
                            double dt);

  const QuadrotorState& state() const { return x_; }
  void set_state(const QuadrotorState& x) { x_ = x; }
  const QuadrotorParams& params() const { return p_; }
  int substeps() const { return n_sub_; }

  /// rad/s, the rotor speed of hover, sqrt(m g / (4 k_T)).
  double hover_rotor_speed() const;
  /// N, thrust bounds of the rotor limits, 4 k_T rotor_min² and 4 k_T rotor_max².
  double thrust_min() const;
  double thrust_max() const;
  /// m/s², the largest horizontal acceleration (norm, so also per axis) the saturations allow:
  /// thrust_max/m sin(tilt), tilt = acos(cos² tilt_max) the tilt with both roll and pitch at their
  /// limit (the thesis' u_max of (3.22) on x and y; a command on one axis gets thrust_max/m sin(tilt_max)).
  double u_max_horizontal() const;
  /// m/s², the largest upward acceleration: thrust_max/m - g (u_max of (3.22) on -z).
  double u_max_up() const;

  /// (3.2): yaw, pitch, roll of a rotation (ZYX), rad.
  static Vec3 euler_zyx(const Eigen::Matrix3d& R_ob);

 private:
  Eigen::Vector4d rotor_command(const Vec3& u_o);

  QuadrotorParams p_;
  double Ts_;
  int n_sub_;
  Eigen::Matrix4d A_inv_;  // (3.16)
  Eigen::Matrix3d J_;
  QuadrotorState x_;
  Vec3 rate_int_ = Vec3::Zero();  // rad, integral of the body-rate error
  Vec3 w_prev_ = Vec3::Zero();    // rad/s, body rate at the previous sub-step (D term)
  double psi_ref_ = 0.0;          // rad
  double tilt_max_ = 0.0;         // rad, tilt_max_deg
  double tan_tilt_max_ = 0.0;     // tan(tilt_max_)
};

}  // namespace swarmnav::sim
