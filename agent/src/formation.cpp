#include "swarmnav/agent/formation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {

namespace {

const double kPi = std::acos(-1.0);

// Largest swarm accepted: keeps M_max = 3 rho_max (rho_max + 1) far inside int (about 1e7).
constexpr int kMaxAgents = 10'000'000;

std::string num(double x) { return std::to_string(x); }

}  // namespace

HexFrame::HexFrame(double d_r, double alpha_rad) : d_r_(d_r), alpha_rad_(alpha_rad) {
  if (!std::isfinite(d_r) || d_r <= 0.0)
    throw std::invalid_argument("formation: d_r must be finite and > 0 m, got " + num(d_r));
  if (!std::isfinite(alpha_rad)) throw std::invalid_argument("formation: alpha must be finite, got " + num(alpha_rad));
  const double c = std::cos(alpha_rad), s = std::sin(alpha_rad);
  const double c60 = std::cos(alpha_rad + kPi / 3.0), s60 = std::sin(alpha_rad + kPi / 3.0);
  // (4.3): x_h = d_r R_a x_o, y_h = d_r/2 R_a (x_o + sqrt3 y_o) = d_r R_{a+pi/3} x_o.
  x_h_ = d_r * Eigen::Vector2d(c, s);
  y_h_ = d_r * Eigen::Vector2d(c60, s60);
  // (4.7): S = [0 1; -1 0], x~ = S y_h / (x_h^T S y_h), y~ = -S x_h / (x_h^T S y_h).
  Eigen::Matrix2d S;
  S << 0.0, 1.0, -1.0, 0.0;
  const double det = x_h_.dot(S * y_h_);  // = d_r^2 sqrt(3)/2
  x_dual_ = S * y_h_ / det;
  y_dual_ = -(S * x_h_) / det;
  // (4.5): T_h^o = [x_h y_h]; T_o^h = 2/(sqrt3 d_r) [sin(a+pi/3) -cos(a+pi/3); -sin a cos a],
  // whose rows are the dual basis.
  T_h_o_.col(0) = x_h_;
  T_h_o_.col(1) = y_h_;
  T_o_h_.row(0) = x_dual_.transpose();
  T_o_h_.row(1) = y_dual_.transpose();
}

Eigen::Vector2d HexFrame::to_world(int a, int b) const {
  return static_cast<double>(a) * x_h_ + static_cast<double>(b) * y_h_;
}

double HexFrame::distance(const Eigen::Vector2d& dr_o) const {
  // (4.6) with the dual basis (4.7).
  const double p = dr_o.dot(x_dual_), q = dr_o.dot(y_dual_);
  return 0.5 * (std::abs(p) + std::abs(q) + std::abs(p + q));
}

int hex_distance(int da, int db) {
  // (4.6) on integer axial coordinates.
  return (std::abs(da) + std::abs(db) + std::abs(da + db)) / 2;
}

int hex_kappa(int a, int b) {
  // (4.11)
  return std::min(std::abs(a), std::min(std::abs(b), std::abs(a + b)));
}

int formation_rho_max(int n_agents) {
  if (n_agents < 2) throw std::invalid_argument("formation: n_agents must be >= 2, got " + std::to_string(n_agents));
  if (n_agents > kMaxAgents) {
    throw std::invalid_argument("formation: n_agents must be <= " + std::to_string(kMaxAgents) + ", got " +
                                std::to_string(n_agents));
  }
  // (4.8) in floating point, then corrected to the exact integer: the least R with
  // M_max(R) = 3R(R+1) >= N-1 (the ceiling can be off by one when the root is an integer).
  const long long need = static_cast<long long>(n_agents) - 1;
  long long r = static_cast<long long>(std::ceil(std::sqrt(0.25 + static_cast<double>(need) / 3.0) - 0.5));
  if (r < 1) r = 1;
  while (3 * r * (r + 1) < need) ++r;
  while (r > 1 && 3 * (r - 1) * r >= need) --r;
  return static_cast<int>(r);
}

int formation_m_max(int rho_max) {
  return 3 * rho_max * (rho_max + 1);  // (4.9)
}

int formation_chi(int m_max, int n_agents) {
  // (4.11): floor((M_max - N + 7) / 12); the numerator is >= 6 > 0, so integer division floors.
  return (m_max - n_agents + 7) / 12;
}

Formation make_formation(int n_agents, double d_r, double alpha_rad) {
  const HexFrame frame(d_r, alpha_rad);  // validates d_r and alpha
  Formation f;
  f.n_agents = n_agents;
  f.d_r = d_r;
  f.alpha_rad = alpha_rad;
  f.rho_max = formation_rho_max(n_agents);
  f.m_max = formation_m_max(f.rho_max);
  f.chi = formation_chi(f.m_max, n_agents);
  f.offsets.reserve(static_cast<std::size_t>(f.m_max));
  // Walk each ring R from the corner (R, 0) towards y_h: six sides of R steps each, directions
  // (-1,+1), (-1,0), (0,-1), (+1,-1), (+1,0), (0,+1) in axial coordinates.
  static constexpr int kSideDir[6][2] = {{-1, 1}, {-1, 0}, {0, -1}, {1, -1}, {1, 0}, {0, 1}};
  for (int rho = 1; rho <= f.rho_max; ++rho) {
    int a = rho, b = 0;
    for (const auto& dir : kSideDir) {
      for (int step = 0; step < rho; ++step) {
        // (4.10): on the rho_max ring keep only the nodes with kappa >= chi.
        if (rho < f.rho_max || hex_kappa(a, b) >= f.chi) f.offsets.push_back({a, b, frame.to_world(a, b), rho});
        a += dir[0];
        b += dir[1];
      }
    }
  }
  f.m = static_cast<int>(f.offsets.size());
  return f;
}

}  // namespace swarmnav::agent
