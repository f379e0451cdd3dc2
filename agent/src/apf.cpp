#include "swarmnav/agent/apf.hpp"

#include <cmath>

namespace swarmnav::agent {

double psi_col(double z, double d_c, double v_sat) {
  // (4.24): linear from -2 v_sat at contact to 0 at 2 d_c; <= -v_sat for z <= d_c.
  if (z < 2.0 * d_c) return v_sat * (z / d_c - 2.0);
  return 0.0;
}

double psi_tar(double z, double d_c, double v_sat) {
  // (4.26): full speed beyond d_c, linear slow-down inside d_c.
  if (z < d_c) return v_sat * z / d_c;
  return v_sat;
}

double flight_level(double t_z, double d_c) { return t_z - d_c; }  // 4.3.3, NED: d_c above the target

bool same_flight_level(const Vec3& r_i_o, const Vec3& r_j_o, double d_c) {
  return std::abs(r_j_o.z() - r_i_o.z()) < 2.0 / 3.0 * d_c;  // definition of F_i, 4.3.3
}

Vec2 v_col(AgentId self, const Vec3& r_i_o, const std::vector<Neighbour>& others, const ApfParams& p) {
  // (4.23): the distance is the 3D one of the thesis; only the horizontal component of the unit vector
  // is kept because APF only produces the horizontal reference.
  Vec2 sum = Vec2::Zero();
  for (const auto& n : others) {
    if (n.id == self || !same_flight_level(r_i_o, n.r_o, p.d_c)) continue;
    const Vec3 d = n.r_o - r_i_o;
    const double dist = d.norm();
    if (!std::isfinite(dist)) continue;
    const double psi = psi_col(dist, p.d_c, p.v_sat);
    if (psi == 0.0) continue;
    const Vec2 d_h = d.head<2>();
    const double dist_h = d_h.norm();
    Vec2 dir;
    if (dist_h > 1e-9) {
      dir = d_h / dist;  // horizontal part of (r_j - r_i)/||r_j - r_i||
    } else {
      // Stacked vertically or coincident: no horizontal direction. Break the tie by id so that the
      // pair still separates (the lower id sees j to the north and goes south).
      dir = Vec2(self < n.id ? 1.0 : -1.0, 0.0);
    }
    sum += psi * dir;
  }
  return sum;
}

Vec2 v_obs(const Vec3& r_i_o, const std::vector<Vec3>& obstacles, const ApfParams& p) {
  Vec2 sum = Vec2::Zero();
  for (const auto& o : obstacles) {
    if (!same_flight_level(r_i_o, o, p.d_c)) continue;
    const Vec3 d = o - r_i_o;
    const double dist = d.norm();
    if (!std::isfinite(dist)) continue;
    const double psi = psi_col(dist, p.d_c / 2.0, p.v_sat);  // zero from d_c on
    if (psi == 0.0) continue;
    const Vec2 d_h = d.head<2>();
    const double dist_h = d_h.norm();
    // Stacked vertically on it: no horizontal direction; goes south (as the lower id of v_col).
    sum += psi * (dist_h > 1e-9 ? Vec2(d_h / dist) : Vec2(1.0, 0.0));
  }
  return sum;
}

Vec2 v_tar(const Vec3& t_i_o, const Vec3& r_i_o, const ApfParams& p) {
  const Vec2 d = (t_i_o - r_i_o).head<2>();  // H t - H r
  const double z = d.norm();
  if (!(z > 0.0) || !std::isfinite(z)) return Vec2::Zero();
  return psi_tar(z, p.d_c, p.v_sat) * d / z;  // (4.25)
}

Vec2 saturate_reference(const Vec2& v, double v_sat) {
  const double n = v.norm();
  if (!std::isfinite(n)) return Vec2::Zero();
  if (n > v_sat) return v / n * v_sat;  // (4.21)
  return v;
}

bool close_enough(const Vec3& t_i_o, const Vec3& r_i_o, double d_c) {
  return (t_i_o - r_i_o).head<2>().norm() < d_c / 2.0;  // (4.27)
}

bool arrived(const Vec3& t_i_o, const Vec3& r_i_o, double eps_r) {
  return (t_i_o - r_i_o).norm() < eps_r;  // (4.28)
}

ApfReference apf_step(AgentId self, const Vec3& r_i_o, const Vec3& t_i_o, const std::vector<Neighbour>& others,
                      const ApfParams& p, const std::vector<Vec3>& obstacles) {
  ApfReference ref;
  ref.arrived = arrived(t_i_o, r_i_o, p.eps_r);
  if (close_enough(t_i_o, r_i_o, p.d_c)) {
    ref.mode = ApfReference::Mode::Position;  // (4.27): 3D position control on r_bar = t
    ref.r_bar_o = t_i_o;
    return ref;
  }
  ref.mode = ApfReference::Mode::Velocity;
  // (4.22) then (4.21)
  Vec2 v = v_col(self, r_i_o, others, p) + v_tar(t_i_o, r_i_o, p);
  if (!obstacles.empty()) v += v_obs(r_i_o, obstacles, p);
  ref.v_bar_o = saturate_reference(v, p.v_sat);
  ref.r_bar_o = Vec3(r_i_o.x(), r_i_o.y(), flight_level(t_i_o.z(), p.d_c));
  return ref;
}

}  // namespace swarmnav::agent
