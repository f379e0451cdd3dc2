#include "swarmnav/sim/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* field, double v, const char* what) {
  if (!ok || !std::isfinite(v))
    throw std::invalid_argument(std::string("QuadrotorParams: ") + field + " must be " + what + " (got " +
                                std::to_string(v) + ")");
}

/// The state derivative, packed as the state itself (q' as a quaternion's 4 coefficients).
struct Deriv {
  Vec3 r, v;
  Eigen::Vector4d q;  // (x, y, z, w) as Eigen's coeffs()
  Vec3 w;
  Eigen::Vector4d rotor;
};

Deriv derivative(const QuadrotorParams& p, const QuadrotorState& x, const Eigen::Vector4d& rotor_cmd) {
  // Rotor speeds acting: the lagged state, or the command itself with instant rotors (3.1.5).
  const Eigen::Vector4d w_rot = p.tau_motor > 0.0 ? x.rotor : rotor_cmd;
  const Eigen::Vector4d w2 = w_rot.cwiseProduct(w_rot);
  const double a = p.d * p.k_T / std::sqrt(2.0);
  const double T = p.k_T * w2.sum();  // (3.13)
  const Vec3 M(a * (-w2[0] + w2[1] + w2[2] - w2[3]), a * (w2[0] + w2[1] - w2[2] - w2[3]),
               p.k_D * (w2[0] - w2[1] + w2[2] - w2[3]));  // (3.14)
  const Eigen::Quaterniond q = x.q_ob;                    // not renormalised inside a step: RK4 is linear in q here
  // R F with F = [0, 0, -T] takes only R's third column: z_b in {o}, as q.toRotationMatrix() forms it.
  const double tx = 2 * q.x(), ty = 2 * q.y(), tz = 2 * q.z();
  const Vec3 z_b(tz * q.x() + ty * q.w(), tz * q.y() - tx * q.w(), 1 - (tx * q.x() + ty * q.y()));
  const Vec3 J(p.J_xx, p.J_yy, p.J_zz);
  Deriv d;
  d.r = x.v_o;                                           // (3.4)
  d.v = Vec3(0.0, 0.0, kGravity) + z_b * (-T / p.mass);  // (3.5)
  const Eigen::Quaterniond wq(0.0, x.w_b.x(), x.w_b.y(), x.w_b.z());
  d.q = 0.5 * (q * wq).coeffs();                                    // (3.6): q' = q (0, w) / 2
  d.w = (M - x.w_b.cross(J.cwiseProduct(x.w_b))).cwiseQuotient(J);  // (3.7)
  d.rotor = p.tau_motor > 0.0 ? Eigen::Vector4d((rotor_cmd - x.rotor) / p.tau_motor) : Eigen::Vector4d::Zero();
  return d;
}

QuadrotorState add(const QuadrotorState& x, const Deriv& d, double s) {
  QuadrotorState y = x;
  y.r_o += s * d.r;
  y.v_o += s * d.v;
  y.q_ob.coeffs() += s * d.q;
  y.w_b += s * d.w;
  y.rotor += s * d.rotor;
  return y;
}

}  // namespace

Quadrotor::Quadrotor(const QuadrotorParams& p, double Ts, const Vec3& r0_o) : p_(p), Ts_(Ts) {
  require(p.mass > 0.0, "mass", p.mass, "> 0");
  require(p.J_xx > 0.0, "J_xx", p.J_xx, "> 0");
  require(p.J_yy > 0.0, "J_yy", p.J_yy, "> 0");
  require(p.J_zz > 0.0, "J_zz", p.J_zz, "> 0");
  require(p.d > 0.0, "d", p.d, "> 0");
  require(p.k_T > 0.0, "k_T", p.k_T, "> 0");
  require(p.k_D > 0.0, "k_D", p.k_D, "> 0");
  require(p.rotor_min >= 0.0, "rotor_min", p.rotor_min, ">= 0");
  require(p.rotor_max > p.rotor_min, "rotor_max", p.rotor_max, "> rotor_min");
  require(p.tau_motor >= 0.0, "tau_motor", p.tau_motor, ">= 0");
  require(p.tilt_max_deg > 0.0 && p.tilt_max_deg < 90.0, "tilt_max_deg", p.tilt_max_deg, "in (0, 90)");
  require(p.K_att > 0.0, "K_att", p.K_att, "> 0");
  require(p.K_att_yaw > 0.0, "K_att_yaw", p.K_att_yaw, "> 0");
  require(p.K_rate_p > 0.0, "K_rate_p", p.K_rate_p, "> 0");
  require(p.K_rate_i >= 0.0, "K_rate_i", p.K_rate_i, ">= 0");
  require(p.K_rate_d >= 0.0, "K_rate_d", p.K_rate_d, ">= 0");
  require(p.rate_int_max >= 0.0, "rate_int_max", p.rate_int_max, ">= 0");
  require(p.h > 0.0, "h", p.h, "> 0");
  if (!(Ts > 0.0) || !std::isfinite(Ts))
    throw std::invalid_argument("Quadrotor: Ts must be > 0 (got " + std::to_string(Ts) + ")");
  const double n = std::round(Ts / p.h);
  if (n < 1.0 || std::abs(n * p.h - Ts) > 1e-9 * Ts)
    throw std::invalid_argument("QuadrotorParams: h must divide Ts = " + std::to_string(Ts) + " (got " +
                                std::to_string(p.h) + ")");
  if (!r0_o.allFinite()) throw std::invalid_argument("Quadrotor: initial position is not finite");
  n_sub_ = static_cast<int>(n);
  // (3.15): [T, M_x, M_y, M_z] = A [w_1^2 .. w_4^2]; T counted positive upward along -z_b (3.13).
  const double a = p.d * p.k_T / std::sqrt(2.0);
  Eigen::Matrix4d A;
  A << p.k_T, p.k_T, p.k_T, p.k_T,  //
      -a, a, a, -a,                 //
      a, a, -a, -a,                 //
      p.k_D, -p.k_D, p.k_D, -p.k_D;
  A_inv_ = A.inverse();  // (3.16)
  J_ = Vec3(p.J_xx, p.J_yy, p.J_zz).asDiagonal();
  x_.r_o = r0_o;
  x_.rotor.setConstant(hover_rotor_speed());
  tilt_max_ = p.tilt_max_deg * kPi / 180.0;
  tan_tilt_max_ = std::tan(tilt_max_);
}

double Quadrotor::hover_rotor_speed() const { return std::sqrt(p_.mass * kGravity / (4.0 * p_.k_T)); }
double Quadrotor::thrust_min() const { return 4.0 * p_.k_T * p_.rotor_min * p_.rotor_min; }
double Quadrotor::thrust_max() const { return 4.0 * p_.k_T * p_.rotor_max * p_.rotor_max; }
double Quadrotor::u_max_horizontal() const {
  const double c = std::cos(p_.tilt_max_deg * kPi / 180.0);
  return thrust_max() / p_.mass * std::sqrt(1.0 - c * c * c * c);  // sin(acos(c^2))
}
double Quadrotor::u_max_up() const { return thrust_max() / p_.mass - kGravity; }

Vec3 Quadrotor::euler_zyx(const Eigen::Matrix3d& R) {
  // (3.2), with asin's argument clamped against rounding; (3.3) is not needed by the callers (the
  // tilt stays far from 90 deg).
  const double psi = std::atan2(R(1, 0), R(0, 0));
  const double theta = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  const double phi = std::atan2(R(2, 1), R(2, 2));
  return {psi, theta, phi};
}

Eigen::Vector4d Quadrotor::rotor_command(const Vec3& u_o) {
  const Eigen::Matrix3d R = x_.q_ob.toRotationMatrix();
  const double tilt_max = tilt_max_;
  // Inner-loop references from the outer loop's u: (3.19) inverted, or its small-angle form (3.20),
  // with the measured yaw psi = atan2(R_10, R_00) of (3.2); R_d of (3.1) = Rz(psi_r) Ry(theta_r) Rx(phi_r).
  double T_r;
  Eigen::Matrix3d R_d;
  if (p_.references == QuadrotorParams::References::Exact) {
    // cos psi and sin psi as the ratios they are (R_00 = cos theta cos psi, R_10 = cos theta sin psi).
    const double r_h = std::hypot(R(0, 0), R(1, 0));
    const double c = r_h > 0.0 ? R(0, 0) / r_h : 1.0, s = r_h > 0.0 ? R(1, 0) / r_h : 0.0;
    // a = Rz(psi)^T (g z_o - u): z_b of Ry(theta) Rx(phi) is [cos phi sin theta, -sin phi,
    // cos phi cos theta] in the yawed frame, along a. Unclamped, the sines and cosines are ratios
    // of a's components (no trigonometry) and T = m |a|.
    const double a_x = -(c * u_o.x() + s * u_o.y()), a_y = -(-s * u_o.x() + c * u_o.y());
    const double a_z = kGravity - u_o.z();
    const double a_zt = std::max(a_z, 0.0);  // more than free fall asked: tilt as for 0, thrust at its minimum
    const double n_xz = std::sqrt(a_x * a_x + a_zt * a_zt), n = std::sqrt(n_xz * n_xz + a_y * a_y);
    const double tan_max = tan_tilt_max_;
    double ct, st, cp, sp, T;
    if (n_xz > 0.0 && std::abs(a_x) <= tan_max * a_zt && std::abs(a_y) <= tan_max * n_xz) {
      ct = a_zt / n_xz, st = a_x / n_xz, cp = n_xz / n, sp = -a_y / n;
      T = p_.mass * (a_z == a_zt ? n : 0.0);
    } else {  // a tilt at its limit: keep the vertical part of the thrust
      const double theta = std::clamp(std::atan2(a_x, a_zt), -tilt_max, tilt_max);
      const double phi = std::clamp(std::atan2(-a_y, n_xz), -tilt_max, tilt_max);
      ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi);
      T = p_.mass * a_z / (ct * cp);
    }
    T_r = std::clamp(T, thrust_min(), thrust_max());
    R_d << ct, st * sp, st * cp,  //
        0.0, cp, -sp,             //
        -st, ct * sp, ct * cp;
    if (psi_ref_ != 0.0) R_d = Eigen::AngleAxisd(psi_ref_, Vec3::UnitZ()).toRotationMatrix() * R_d;
  } else {
    const double psi = std::atan2(R(1, 0), R(0, 0));
    const double c = std::cos(psi), s = std::sin(psi);
    const double theta_r = std::clamp(-(c * u_o.x() + s * u_o.y()) / kGravity, -tilt_max, tilt_max);
    const double phi_r = std::clamp(-(s * u_o.x() - c * u_o.y()) / kGravity, -tilt_max, tilt_max);
    T_r = std::clamp(p_.mass * (kGravity - u_o.z()), thrust_min(), thrust_max());
    R_d = (Eigen::AngleAxisd(psi_ref_, Vec3::UnitZ()) * Eigen::AngleAxisd(theta_r, Vec3::UnitY()) *
           Eigen::AngleAxisd(phi_r, Vec3::UnitX()))
              .toRotationMatrix();
  }
  // Attitude P on SO(3): error e_R = vee(R_d^T R - R^T R_d) / 2.
  // vee(S) needs S's entries (2,1), (0,2), (1,0) only: S(i,j) = R_d.col(i) . R.col(j) - R.col(i) . R_d.col(j).
  const auto S = [&](int i, int j) { return R_d.col(i).dot(R.col(j)) - R.col(i).dot(R_d.col(j)); };
  const Vec3 e_R = 0.5 * Vec3(S(2, 1), S(0, 2), S(1, 0));
  const Vec3 w_ref = -Vec3(p_.K_att, p_.K_att, p_.K_att_yaw).cwiseProduct(e_R);
  // Body-rate PID, integral clamped (anti-windup), D on the measured rate (no derivative kick).
  const double h = Ts_ / n_sub_;
  const Vec3 e_w = w_ref - x_.w_b;
  rate_int_ = (rate_int_ + h * e_w).cwiseMax(-p_.rate_int_max).cwiseMin(p_.rate_int_max);
  const Vec3 w_dot = (x_.w_b - w_prev_) / h;
  w_prev_ = x_.w_b;
  const Vec3 alpha = p_.K_rate_p * e_w + p_.K_rate_i * rate_int_ - p_.K_rate_d * w_dot;
  const Vec3 M = J_ * alpha + x_.w_b.cross(J_ * x_.w_b);
  // Mixer (3.16). Attitude first, as autopilots do: when a squared speed leaves its limits, the
  // collective (the same on the four rotors, i.e. the thrust) is shifted to bring it back, which
  // keeps the moments; what still does not fit is clamped.
  Eigen::Vector4d w2 = A_inv_ * Eigen::Vector4d(T_r, M.x(), M.y(), M.z());
  const double lo = p_.rotor_min * p_.rotor_min, hi = p_.rotor_max * p_.rotor_max;
  if (!w2.allFinite()) w2.setConstant(T_r / (4.0 * p_.k_T));
  if (w2.maxCoeff() > hi) w2.array() -= std::min(w2.maxCoeff() - hi, std::max(0.0, w2.minCoeff() - lo));
  if (w2.minCoeff() < lo) w2.array() += std::min(lo - w2.minCoeff(), std::max(0.0, hi - w2.maxCoeff()));
  for (int i = 0; i < 4; ++i) w2[i] = std::sqrt(std::clamp(w2[i], lo, hi));
  return w2;
}

QuadrotorState Quadrotor::rk4(const QuadrotorParams& p, const QuadrotorState& x, const Eigen::Vector4d& rotor_cmd,
                              double dt) {
  const Deriv k1 = derivative(p, x, rotor_cmd);
  const Deriv k2 = derivative(p, add(x, k1, dt / 2), rotor_cmd);
  const Deriv k3 = derivative(p, add(x, k2, dt / 2), rotor_cmd);
  const Deriv k4 = derivative(p, add(x, k3, dt), rotor_cmd);
  QuadrotorState y = x;
  y.r_o += dt / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r);
  y.v_o += dt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
  y.q_ob.coeffs() += dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
  y.q_ob.normalize();  // back onto the unit sphere (SO(3))
  y.w_b += dt / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
  if (p.tau_motor > 0.0) y.rotor += dt / 6 * (k1.rotor + 2 * k2.rotor + 2 * k3.rotor + k4.rotor);
  else y.rotor = rotor_cmd;
  return y;
}

void Quadrotor::step(const Vec3& u_in) {
  Vec3 u = u_in;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(u[a])) u[a] = 0.0;
  const double h = Ts_ / n_sub_;
  for (int k = 0; k < n_sub_; ++k) {
    const Eigen::Vector4d cmd = rotor_command(u);
    const QuadrotorState next = rk4(p_, x_, cmd, h);
    // A non-finite state (impossible with checked parameters) is rejected: the step is dropped.
    if (next.r_o.allFinite() && next.v_o.allFinite() && next.q_ob.coeffs().allFinite() && next.w_b.allFinite() &&
        next.rotor.allFinite())
      x_ = next;
  }
}

}  // namespace swarmnav::sim
