// Translational control laws and gain synthesis, thesis 3.2. See control.hpp.
#include "swarmnav/agent/control.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& name, double value, const std::string& rule) {
  std::ostringstream os;
  os.precision(10);
  os << name << " = " << value << " is invalid: " << rule;
  throw std::invalid_argument(os.str());
}

void require_Ts(double Ts) {
  if (!(std::isfinite(Ts) && Ts > 0.0)) fail("Ts", Ts, "must be finite and > 0 s");
}

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) fail(name, value, "must be finite");
}

void require_anti_windup(const std::string& name, double K_W) {
  if (!(std::isfinite(K_W) && K_W >= 0.0)) fail(name, K_W, "must be finite and >= 0");
}

void require_limiter(const LimiterParams& p) {
  if (!(std::isfinite(p.K_lim) && p.K_lim > 0.0)) fail("K_lim", p.K_lim, "must be finite and > 0 1/s");
  if (!(std::isfinite(p.eps_lim) && p.eps_lim >= 0.0)) fail("eps_lim", p.eps_lim, "must be finite and >= 0 m/s");
}

void require_omega_xi(double Ts, double omega, double xi, const std::string& omega_name, const std::string& xi_name) {
  require_Ts(Ts);
  const double omega_max = 2.0 * kPi / Ts;
  if (!(omega > 0.0 && omega < omega_max)) {
    std::ostringstream rule;
    rule << "must be in (0, 2*pi/Ts) = (0, " << omega_max << ") rad/s";
    fail(omega_name, omega, rule.str());
  }
  if (!(xi > 0.0 && xi < 1.0)) fail(xi_name, xi, "must be in (0, 1)");
}

// The error integrals are sums; an overflowing update (only with absurd inputs) keeps the old
// value so that the state never becomes non-finite.
double integrate(double x_I, double increment) {
  const double next = x_I + increment;
  return std::isfinite(next) ? next : x_I;
}

}  // namespace

PositionPoles poles_from_omega_xi(double Ts, double omega, double xi) {
  require_omega_xi(Ts, omega, xi, "omega", "xi");
  // (3.40): s_r = -omega (xi + j sqrt(1 - xi^2)), p_12 = exp(Ts s_r), p_3 = |p_12|.
  const std::complex<double> s_r = -omega * std::complex<double>(xi, std::sqrt(1.0 - xi * xi));
  PositionPoles poles;
  poles.p_12 = std::exp(Ts * s_r);
  poles.p_3 = std::abs(poles.p_12);
  return poles;
}

VelocityGains synthesize_velocity_gains(double Ts, double p_1, double p_2, double K_W) {
  require_Ts(Ts);
  if (!(p_1 > 0.0 && p_1 < 1.0)) fail("p_v1", p_1, "must be in (0, 1)");
  if (!(p_2 > 0.0 && p_2 < 1.0)) fail("p_v2", p_2, "must be in (0, 1)");
  if (!(p_1 <= p_2)) fail("p_v2", p_2, "must be >= p_v1 (the zero compensates the slowest pole)");
  require_anti_windup("K_Wv", K_W);
  VelocityGains g;
  // (3.28): the denominator of (3.27) equals (z - p_1)(z - p_2); the zero 1 - K_I/K_F equals p_2.
  g.K_P = (2.0 - p_1 - p_2) / Ts;
  g.K_I = g.K_P + (p_1 * p_2 - 1.0) / Ts;
  g.K_F = g.K_I / (1.0 - p_2);
  g.K_W = K_W;
  return g;
}

PositionGains synthesize_position_gains(double Ts, const PositionPoles& poles, double K_W) {
  require_Ts(Ts);
  const double modulus = std::abs(poles.p_12);
  if (!(modulus < 1.0)) fail("|p_12|", modulus, "the conjugate poles must lie inside the unit circle");
  if (!(poles.p_3 > 0.0 && poles.p_3 < 1.0)) fail("p_3", poles.p_3, "must be in (0, 1)");
  require_anti_windup("K_Wr", K_W);
  // (3.38)-(3.39): coefficients of (z - p_1)(z - p_1*)(z - p_3) = z^3 + a_2 z^2 + a_1 z + a_0.
  const double re = poles.p_12.real();
  const double mod2 = std::norm(poles.p_12);
  const double a_2 = -(2.0 * re + poles.p_3);
  const double a_1 = mod2 + 2.0 * re * poles.p_3;
  const double a_0 = -mod2 * poles.p_3;
  const double b_0 = poles.p_3;
  PositionGains g;
  // (3.36)-(3.37): solve (3.34)-(3.35) for the gains; the zero b_r0 of (3.33) goes on p_3.
  g.K_D = (a_0 - a_1 + a_2 + 7.0) / (4.0 * Ts);
  g.K_I = 2.0 / (Ts * Ts) * (a_1 + 2.0 * Ts * g.K_D - 3.0);
  g.K_P = 2.0 / (Ts * Ts) * (a_2 - Ts * g.K_D + 3.0);
  g.K_F = g.K_I / (1.0 - b_0);
  g.K_W = K_W;
  return g;
}

PositionGains synthesize_position_gains(double Ts, double omega, double xi, double K_W) {
  require_omega_xi(Ts, omega, xi, "omega_r", "xi_r");
  return synthesize_position_gains(Ts, poles_from_omega_xi(Ts, omega, xi), K_W);
}

TrackerGains synthesize_tracker_gains(double Ts, const PositionPoles& poles, double K_W) {
  require_anti_windup("K_Wt", K_W);
  // (3.42)-(3.44) are (3.30)-(3.32) written on the errors: the same K_P, K_I, K_D place the poles.
  const PositionGains p = synthesize_position_gains(Ts, poles, 0.0);
  TrackerGains g;
  g.K_P = p.K_P;
  g.K_I = p.K_I;
  g.K_D = p.K_D;
  g.K_W = K_W;
  return g;
}

TrackerGains synthesize_tracker_gains(double Ts, double omega, double xi, double K_W) {
  require_omega_xi(Ts, omega, xi, "omega_t", "xi_t");
  return synthesize_tracker_gains(Ts, poles_from_omega_xi(Ts, omega, xi), K_W);
}

ControlGains synthesize_gains(const ControlTuning& tuning, double Ts) {
  require_Ts(Ts);
  ControlGains gains;
  gains.Ts = Ts;
  gains.velocity = synthesize_velocity_gains(Ts, tuning.p_v1, tuning.p_v2, tuning.K_Wv);
  gains.position = synthesize_position_gains(Ts, tuning.omega_r, tuning.xi_r, tuning.K_Wr);
  gains.tracker = synthesize_tracker_gains(Ts, tuning.omega_t, tuning.xi_t, tuning.K_Wt);
  // 3.2.6: 0 < K_lim < 2/Ts keeps the held velocity dynamics v <- (1 - Ts K_lim) v stable.
  if (!(tuning.K_lim > 0.0 && tuning.K_lim < 2.0 / Ts)) {
    std::ostringstream rule;
    rule << "must be in (0, 2/Ts) = (0, " << 2.0 / Ts << ") 1/s";
    fail("K_lim", tuning.K_lim, rule.str());
  }
  if (!(std::isfinite(tuning.eps_lim) && tuning.eps_lim >= 0.0))
    fail("eps_lim", tuning.eps_lim, "must be finite and >= 0 m/s");
  gains.limiter.K_lim = tuning.K_lim;
  gains.limiter.eps_lim = tuning.eps_lim;
  return gains;
}

double saturate(double a, double u_sat) noexcept {
  if (std::isnan(a) || !(u_sat > 0.0)) return 0.0;
  // (3.26)
  return std::clamp(a, -u_sat, u_sat);
}

LimiterOutput limit_velocity(double u_inf, double v, double v_lim, const LimiterParams& params) noexcept {
  if (!(v_lim >= 0.0)) v_lim = 0.0;  // NaN or negative limit: stop, the safe reading
  const double K = params.K_lim;
  LimiterOutput out{u_inf, LimiterTerm::Unbounded};
  if (v_lim < params.eps_lim) {
    // (3.45) third case: u~ = -K_lim v drives v to 0 without switching.
    out.u_lim = -K * v;
    out.term = LimiterTerm::Hold;
  } else if (v > 0.0) {
    // (3.45) first case: u_+ = -K_lim (v - v_lim) caps the acceleration as v approaches +v_lim.
    const double u_plus = -K * (v - v_lim);
    if (u_plus < u_inf) out = {u_plus, LimiterTerm::Plus};
  } else {
    // (3.45) second case: u_- = -K_lim (v + v_lim) bounds the deceleration towards -v_lim.
    const double u_minus = -K * (v + v_lim);
    if (u_minus > u_inf) out = {u_minus, LimiterTerm::Minus};
  }
  return out;
}

// ---- velocity law --------------------------------------------------------------------------

VelocityController::VelocityController(const VelocityGains& gains) : gains_(gains) {
  require_finite("K_Pv", gains.K_P);
  require_finite("K_Iv", gains.K_I);
  require_finite("K_Fv", gains.K_F);
  require_anti_windup("K_Wv", gains.K_W);
}

double VelocityController::step(double v, double v_ref, double u_sat) noexcept {
  last_ = ControlStep{};
  const double u_inf = -gains_.K_I * x_I_ - gains_.K_P * v + gains_.K_F * v_ref;  // (3.23)
  if (!std::isfinite(v) || !std::isfinite(v_ref) || !(u_sat > 0.0) || !std::isfinite(u_inf)) {
    last_.valid = false;
    return 0.0;
  }
  const double u = saturate(u_inf, u_sat);                         // (3.26)
  x_I_ = integrate(x_I_, (v - v_ref) + gains_.K_W * (u_inf - u));  // (3.24)
  last_.u_inf = u_inf;
  last_.u_lim = u_inf;
  last_.u = u;
  return u;
}

void VelocityController::reset(double x_I) noexcept {
  x_I_ = std::isfinite(x_I) ? x_I : 0.0;
  last_ = ControlStep{};
}

// ---- position law --------------------------------------------------------------------------

PositionController::PositionController(const PositionGains& gains, const LimiterParams& limiter)
    : gains_(gains), limiter_(limiter) {
  require_finite("K_Pr", gains.K_P);
  require_finite("K_Ir", gains.K_I);
  require_finite("K_Dr", gains.K_D);
  require_finite("K_Fr", gains.K_F);
  require_anti_windup("K_Wr", gains.K_W);
  require_limiter(limiter);
}

double PositionController::step(double r, double v, double r_ref, double u_sat, double v_lim) noexcept {
  last_ = ControlStep{};
  const double u_inf = -gains_.K_I * x_I_ - gains_.K_P * r - gains_.K_D * v + gains_.K_F * r_ref;  // (3.29)
  if (!std::isfinite(r) || !std::isfinite(v) || !std::isfinite(r_ref) || !(u_sat > 0.0) || !std::isfinite(u_inf)) {
    last_.valid = false;
    return 0.0;
  }
  const LimiterOutput lim = limit_velocity(u_inf, v, v_lim, limiter_);  // (3.45)
  const double u = saturate(lim.u_lim, u_sat);                          // (3.26)
  x_I_ = integrate(x_I_, (r - r_ref) + gains_.K_W * (u_inf - u));       // (3.30)
  last_ = {u_inf, lim.u_lim, u, lim.term, true};
  return u;
}

void PositionController::reset(double x_I) noexcept {
  x_I_ = std::isfinite(x_I) ? x_I : 0.0;
  last_ = ControlStep{};
}

// ---- tracker law ---------------------------------------------------------------------------

TrackerController::TrackerController(const TrackerGains& gains, const LimiterParams& limiter)
    : gains_(gains), limiter_(limiter) {
  require_finite("K_Pt", gains.K_P);
  require_finite("K_It", gains.K_I);
  require_finite("K_Dt", gains.K_D);
  require_anti_windup("K_Wt", gains.K_W);
  require_limiter(limiter);
}

double TrackerController::step(double r, double v, double r_ref, double v_ref, double u_ref, double u_sat,
                               double v_lim) noexcept {
  last_ = ControlStep{};
  const double e_r = r - r_ref;
  const double e_v = v - v_ref;
  const double u_inf = -gains_.K_I * x_I_ - gains_.K_P * e_r - gains_.K_D * e_v + u_ref;  // (3.41)
  if (!std::isfinite(e_r) || !std::isfinite(e_v) || !std::isfinite(u_ref) || !(u_sat > 0.0) || !std::isfinite(u_inf)) {
    last_.valid = false;
    return 0.0;
  }
  const LimiterOutput lim = limit_velocity(u_inf, v, v_lim, limiter_);  // (3.45)
  const double u = saturate(lim.u_lim, u_sat);                          // (3.26)
  x_I_ = integrate(x_I_, e_r + gains_.K_W * (u_inf - u));               // (3.42)
  last_ = {u_inf, lim.u_lim, u, lim.term, true};
  return u;
}

void TrackerController::reset(double x_I) noexcept {
  x_I_ = std::isfinite(x_I) ? x_I : 0.0;
  last_ = ControlStep{};
}

// ---- three axes ----------------------------------------------------------------------------

VelocityController3d::VelocityController3d(const VelocityGains& gains)
    : axes_{VelocityController(gains), VelocityController(gains), VelocityController(gains)} {}

Eigen::Vector3d VelocityController3d::step(const Eigen::Vector3d& v, const Eigen::Vector3d& v_ref,
                                           double u_sat) noexcept {
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i) u[i] = axes_[static_cast<std::size_t>(i)].step(v[i], v_ref[i], u_sat);
  return u;
}

void VelocityController3d::reset() noexcept {
  for (auto& a : axes_) a.reset();
}

PositionController3d::PositionController3d(const PositionGains& gains, const LimiterParams& limiter)
    : axes_{PositionController(gains, limiter), PositionController(gains, limiter),
            PositionController(gains, limiter)} {}

Eigen::Vector3d PositionController3d::step(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                                           const Eigen::Vector3d& r_ref, double u_sat, double v_lim) noexcept {
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i) u[i] = axes_[static_cast<std::size_t>(i)].step(r[i], v[i], r_ref[i], u_sat, v_lim);
  return u;
}

void PositionController3d::reset() noexcept {
  for (auto& a : axes_) a.reset();
}

TrackerController3d::TrackerController3d(const TrackerGains& gains, const LimiterParams& limiter)
    : axes_{TrackerController(gains, limiter), TrackerController(gains, limiter), TrackerController(gains, limiter)} {}

Eigen::Vector3d TrackerController3d::step(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                                          const Eigen::Vector3d& r_ref, const Eigen::Vector3d& v_ref,
                                          const Eigen::Vector3d& u_ref, double u_sat, double v_lim) noexcept {
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i)
    u[i] = axes_[static_cast<std::size_t>(i)].step(r[i], v[i], r_ref[i], v_ref[i], u_ref[i], u_sat, v_lim);
  return u;
}

void TrackerController3d::reset() noexcept {
  for (auto& a : axes_) a.reset();
}

}  // namespace swarmnav::agent
