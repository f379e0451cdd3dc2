#pragma once
// Translational control of one quadrotor (thesis 3.2): per-axis discrete-time laws for the ZOH
// double-integrator design model (3.21)-(3.22), their gain synthesis by pole placement and the
// velocity limiter.
//
//   velocity law (3.23)-(3.26): integral action, feed-forward, anti-windup, symmetric saturation
//   position law (3.29)-(3.32): integral action, feed-forward, anti-windup
//   tracker law  (3.41)-(3.44): follows a target's offset position, velocity and control input
//   velocity limiter (3.45): inserted between u_inf and the saturation of the position and
//                            tracker laws, u = sat(u_lim)
//   gain synthesis: velocity from two real poles (3.28); position and tracker from
//                   (omega, xi) (3.36)-(3.40)
//
// The laws are discrete: the gains embed the sampling period Ts used for their synthesis, so a
// controller must be stepped exactly once per Ts. Nothing here reads a clock or throws while
// stepping: a step with a non-finite input (state, reference, u_sat, NaN limit) returns u = 0 and
// holds the integrator; u_sat = +inf means "no saturation", v_lim = +inf means "no limit".
// Gain synthesis and controller construction validate their inputs and throw
// std::invalid_argument naming the parameter and its value.
#include "swarmnav/agent/params.hpp"

#include <Eigen/Core>

#include <array>
#include <complex>
#include <cstddef>
#include <limits>

namespace swarmnav::agent {

/// Value of u_sat meaning "unsaturated" and of v_lim meaning "no velocity limit".
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// Gains of the velocity law (3.23)-(3.24). The integral is a plain sum of errors (3.24).
struct VelocityGains {
  double K_P = 0.0;  ///< 1/s, proportional gain K_Pv, >= 0, (3.28); thesis 9.0
  double K_I = 0.0;  ///< 1/s, integral gain K_Iv, finite, (3.28); thesis 1.4
  double K_F = 0.0;  ///< 1/s, feed-forward gain K_Fv, finite, (3.28); thesis 7.0
  double K_W = 0.0;  ///< s, anti-windup gain K_Wv, >= 0, tuned by simulation (3.2.3); thesis 0.5
};

/// Gains of the position law (3.29)-(3.30).
struct PositionGains {
  double K_P = 0.0;  ///< 1/s², proportional gain K_Pr, finite, (3.37); thesis 0.10
  double K_I = 0.0;  ///< 1/s², integral gain K_Ir, finite, (3.36); thesis 0.00084
  double K_D = 0.0;  ///< 1/s, derivative gain K_Dr, finite, (3.36); thesis 0.48
  double K_F = 0.0;  ///< 1/s², feed-forward gain K_Fr, finite, (3.37); thesis 0.052
  double K_W = 0.0;  ///< s², anti-windup gain K_Wr, >= 0, tuned by simulation (3.2.4); thesis 50
};

/// Gains of the tracker law (3.41)-(3.42). Same synthesis as the position law, no feed-forward
/// gain: the target's control input is fed forward with gain 1.
struct TrackerGains {
  double K_P = 0.0;  ///< 1/s², proportional gain K_Pt, finite, (3.37); thesis 4.1
  double K_I = 0.0;  ///< 1/s², integral gain K_It, finite, (3.36); thesis 0.20
  double K_D = 0.0;  ///< 1/s, derivative gain K_Dt, finite, (3.36); thesis 2.9
  double K_W = 0.0;  ///< s², anti-windup gain K_Wt, >= 0, tuned by simulation (3.2.5); thesis 5
};

/// Tuning of the velocity limiter (3.45).
struct LimiterParams {
  double K_lim = 2.5;    ///< 1/s, limiter gain, (0, 2/Ts), 3.2.6
  double eps_lim = 0.0;  ///< m/s, limits below it hold the agent still (u~), >= 0, 3.2.6 (3*sigma_v)
};

/// Closed-loop poles of the position/tracker error dynamics: the conjugate pair p_12, p_12* and
/// the real pole p_3 compensated by the zero of (3.33).
struct PositionPoles {
  std::complex<double> p_12;  ///< conjugate pair (one of them), |p_12| < 1
  double p_3 = 0.0;           ///< real pole, (0, 1)
};

/// (3.40): p_12 = exp(Ts s_r), s_r = -omega (xi + j sqrt(1 - xi²)), p_3 = |p_12|.
/// Throws std::invalid_argument unless Ts > 0, 0 < omega < 2 pi / Ts and 0 < xi < 1.
PositionPoles poles_from_omega_xi(double Ts, double omega, double xi);

/// (3.28): K_P, K_I place the closed-loop poles at p_1, p_2; K_F puts the zero on p_2.
/// Throws std::invalid_argument unless Ts > 0, 0 < p_1 <= p_2 < 1 and K_W >= 0.
VelocityGains synthesize_velocity_gains(double Ts, double p_1, double p_2, double K_W);

/// (3.36)-(3.39): K_P, K_I, K_D place the poles of (3.30)-(3.32) at p_12, p_12*, p_3; K_F puts the
/// zero of (3.33) on p_3. Throws std::invalid_argument unless Ts > 0, |p_12| < 1, 0 < p_3 < 1,
/// K_W >= 0.
PositionGains synthesize_position_gains(double Ts, const PositionPoles& poles, double K_W);
/// (3.36)-(3.40) with the poles from (omega, xi).
PositionGains synthesize_position_gains(double Ts, double omega, double xi, double K_W);

/// The tracker error dynamics (3.42)-(3.44) equal the position dynamics (3.30)-(3.32): same
/// K_P, K_I, K_D; no K_F.
TrackerGains synthesize_tracker_gains(double Ts, const PositionPoles& poles, double K_W);
TrackerGains synthesize_tracker_gains(double Ts, double omega, double xi, double K_W);

/// Every gain of chapter 3 for one sampling period.
struct ControlGains {
  double Ts = 0.1;  ///< s, sampling period the gains were synthesized for
  VelocityGains velocity{};
  PositionGains position{};
  TrackerGains tracker{};
  LimiterParams limiter{};
};

/// All gains from the tuning: velocity from (p_v1, p_v2), position from (omega_r, xi_r), tracker
/// from (omega_t, xi_t), anti-windup gains and limiter copied. Throws std::invalid_argument
/// naming the ControlTuning field (or Ts) and its value when out of range, including
/// K_lim outside (0, 2/Ts) and eps_lim < 0.
ControlGains synthesize_gains(const ControlTuning& tuning, double Ts);

/// (3.26): symmetric saturation at +-u_sat (u_sat = kUnbounded: identity).
double saturate(double a, double u_sat) noexcept;

/// Which expression of (3.45) produced u_lim.
enum class LimiterTerm : int {
  Unbounded = 0,  ///< u_lim = u_inf (limit not binding)
  Plus = 1,       ///< u_lim = u_+ = -K_lim (v - v_lim), case v > 0
  Minus = 2,      ///< u_lim = u_- = -K_lim (v + v_lim), case v <= 0
  Hold = 3,       ///< u_lim = u~ = -K_lim v, limit below eps_lim: the agent is held still
};

struct LimiterOutput {
  double u_lim = 0.0;  ///< m/s², limited unbounded command
  LimiterTerm term = LimiterTerm::Unbounded;
};

/// (3.45) velocity limiter. Cases: v_lim >= eps_lim and v > 0: min(u_inf, u_+); v_lim >= eps_lim
/// and v <= 0: max(u_inf, u_-); v_lim < eps_lim: u~. The boundary v_lim == eps_lim goes to the
/// switching cases (the thesis writes "<=" for u~, but its eps_lim = 0 "no precaution" case of
/// Fig. 3.16 only chatters that way; see docs/FIDELITY.md). A negative or NaN v_lim counts as 0;
/// v_lim = kUnbounded never binds. Inputs u_inf and v must be finite (the controllers ensure it).
LimiterOutput limit_velocity(double u_inf, double v, double v_lim, const LimiterParams& params) noexcept;

/// What one controller step computed (for logs and plots).
struct ControlStep {
  double u_inf = 0.0;  ///< m/s², unbounded law output (3.23)/(3.29)/(3.41)
  double u_lim = 0.0;  ///< m/s², after the velocity limiter (= u_inf for the velocity law)
  double u = 0.0;      ///< m/s², applied command sat(u_lim) (3.26)
  LimiterTerm term = LimiterTerm::Unbounded;
  bool valid = true;  ///< false: a non-finite input; u = 0 and the integrator was held
};

/// Velocity law of one axis (3.23)-(3.26).
class VelocityController {
 public:
  /// Throws std::invalid_argument if a gain is non-finite or K_W < 0.
  explicit VelocityController(const VelocityGains& gains);

  /// One sample: u_inf = -K_I x_I - K_P v + K_F v_ref (3.23), u = sat(u_inf) (3.26),
  /// x_I <- x_I + (v - v_ref) + K_W (u_inf - u) (3.24). Returns u (m/s²).
  /// v: measured velocity (m/s), v_ref: reference (m/s), u_sat: > 0 (m/s²) or kUnbounded.
  /// Non-finite v or v_ref, NaN or non-positive u_sat: returns 0, integrator held.
  double step(double v, double v_ref, double u_sat) noexcept;

  void reset(double x_I = 0.0) noexcept;  ///< sets the error integral (m/s, sum of errors)
  double integrator() const noexcept { return x_I_; }
  const ControlStep& last() const noexcept { return last_; }
  const VelocityGains& gains() const noexcept { return gains_; }

 private:
  VelocityGains gains_;
  double x_I_ = 0.0;
  ControlStep last_{};
};

/// Position law of one axis (3.29)-(3.32) with the velocity limiter (3.45) before saturation.
class PositionController {
 public:
  /// Throws std::invalid_argument if a gain is non-finite, K_W < 0, K_lim <= 0 or eps_lim < 0.
  PositionController(const PositionGains& gains, const LimiterParams& limiter);

  /// One sample: u_inf = -K_I x_I - K_P r - K_D v + K_F r_ref (3.29), u_lim by (3.45),
  /// u = sat(u_lim) (3.26), x_I <- x_I + (r - r_ref) + K_W (u_inf - u) (3.30). Returns u (m/s²).
  /// The anti-windup term uses the applied u, so it also unwinds while the limiter holds u.
  /// Non-finite r, v or r_ref, NaN or non-positive u_sat: returns 0, integrator held.
  double step(double r, double v, double r_ref, double u_sat, double v_lim) noexcept;

  void reset(double x_I = 0.0) noexcept;  ///< sets the error integral (m, sum of errors)
  double integrator() const noexcept { return x_I_; }
  const ControlStep& last() const noexcept { return last_; }
  const PositionGains& gains() const noexcept { return gains_; }
  const LimiterParams& limiter() const noexcept { return limiter_; }

 private:
  PositionGains gains_;
  LimiterParams limiter_;
  double x_I_ = 0.0;
  ControlStep last_{};
};

/// Tracker law of one axis (3.41)-(3.44) with the velocity limiter (3.45) before saturation.
class TrackerController {
 public:
  /// Throws std::invalid_argument if a gain is non-finite, K_W < 0, K_lim <= 0 or eps_lim < 0.
  TrackerController(const TrackerGains& gains, const LimiterParams& limiter);

  /// One sample with e_r = r - r_ref, e_v = v - v_ref:
  /// u_inf = -K_I x_I - K_P e_r - K_D e_v + u_ref (3.41), u_lim by (3.45), u = sat(u_lim),
  /// x_I <- x_I + e_r + K_W (u_inf - u) (3.42). Returns u (m/s²).
  /// r_ref, v_ref, u_ref: the target's offset position, velocity and control input.
  /// Non-finite inputs, NaN or non-positive u_sat: returns 0, integrator held.
  double step(double r, double v, double r_ref, double v_ref, double u_ref, double u_sat, double v_lim) noexcept;

  void reset(double x_I = 0.0) noexcept;  ///< sets the error integral (m, sum of errors)
  double integrator() const noexcept { return x_I_; }
  const ControlStep& last() const noexcept { return last_; }
  const TrackerGains& gains() const noexcept { return gains_; }
  const LimiterParams& limiter() const noexcept { return limiter_; }

 private:
  TrackerGains gains_;
  LimiterParams limiter_;
  double x_I_ = 0.0;
  ControlStep last_{};
};

/// The velocity law on the three independent axes of {o} (3.19): per-axis saturation and state.
class VelocityController3d {
 public:
  explicit VelocityController3d(const VelocityGains& gains);
  Eigen::Vector3d step(const Eigen::Vector3d& v, const Eigen::Vector3d& v_ref, double u_sat) noexcept;
  void reset() noexcept;
  const VelocityController& axis(int i) const { return axes_.at(static_cast<std::size_t>(i)); }

 private:
  std::array<VelocityController, 3> axes_;
};

/// The position law on the three independent axes; u_sat and v_lim apply to each axis.
class PositionController3d {
 public:
  PositionController3d(const PositionGains& gains, const LimiterParams& limiter);
  Eigen::Vector3d step(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Eigen::Vector3d& r_ref, double u_sat,
                       double v_lim) noexcept;
  void reset() noexcept;
  const PositionController& axis(int i) const { return axes_.at(static_cast<std::size_t>(i)); }

 private:
  std::array<PositionController, 3> axes_;
};

/// The tracker law on the three independent axes; u_sat and v_lim apply to each axis.
class TrackerController3d {
 public:
  TrackerController3d(const TrackerGains& gains, const LimiterParams& limiter);
  Eigen::Vector3d step(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Eigen::Vector3d& r_ref,
                       const Eigen::Vector3d& v_ref, const Eigen::Vector3d& u_ref, double u_sat, double v_lim) noexcept;
  void reset() noexcept;
  const TrackerController& axis(int i) const { return axes_.at(static_cast<std::size_t>(i)); }

 private:
  std::array<TrackerController, 3> axes_;
};

}  // namespace swarmnav::agent
