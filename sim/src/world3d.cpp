#include "swarmnav/sim/world3d.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {

World3D::World3D(const std::vector<AgentId>& ids, const std::vector<Vec3>& homes_o, const World3DParams& p,
                 DeadBehaviour dead, const VehicleParams& vehicle)
    : p_(p), dead_(dead), vehicle_(vehicle.kind) {
  if (ids.size() != homes_o.size())
    throw std::invalid_argument("World3D: " + std::to_string(ids.size()) + " ids but " +
                                std::to_string(homes_o.size()) + " homes");
  if (!(p.Ts > 0.0) || !std::isfinite(p.Ts))
    throw std::invalid_argument("World3D: Ts must be > 0 (got " + std::to_string(p.Ts) + ")");
  if (!(p.u_max > 0.0)) throw std::invalid_argument("World3D: u_max must be > 0 (got " + std::to_string(p.u_max) + ")");
  if (!(p.land_speed > 0.0) || !std::isfinite(p.land_speed))
    throw std::invalid_argument("World3D: land_speed must be > 0 (got " + std::to_string(p.land_speed) + ")");
  std::set<AgentId> seen;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!seen.insert(ids[i]).second) throw std::invalid_argument("World3D: duplicate id " + std::to_string(ids[i]));
    if (!homes_o[i].allFinite())
      throw std::invalid_argument("World3D: home of agent " + std::to_string(ids[i]) + " is not finite");
    Body b;
    b.id = ids[i];
    b.r_o = homes_o[i];
    bodies_.push_back(b);
    if (vehicle_ == Vehicle::Quadrotor) quads_.emplace_back(vehicle.quadrotor, p.Ts, b.r_o);
  }
}

std::size_t World3D::index_of(AgentId id) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].id == id) return i;
  return bodies_.size();
}

void World3D::kill(std::size_t i) {
  if (i >= bodies_.size()) return;
  Body& b = bodies_[i];
  b.alive = false;
  b.v_o = Vec3::Zero();
  b.u_o = Vec3::Zero();
}

void World3D::step(const std::vector<Vec3>& u_o, ParallelFor* par) {
  const auto command = [&u_o](std::size_t i) { return i < u_o.size() ? u_o[i] : Vec3::Zero(); };
  if (!par) {
    for (std::size_t i = 0; i < bodies_.size(); ++i) step_body(i, command(i));
    return;
  }
  // Below this many bodies (point mass: always) the fork-join costs more than the integration.
  constexpr std::size_t kMinParallelQuadrotors = 16;
  const std::size_t min_parallel = vehicle_ == Vehicle::Quadrotor ? kMinParallelQuadrotors : bodies_.size() + 1;
  par->run(
      bodies_.size(),
      [&](int, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) step_body(i, command(i));
      },
      min_parallel);
}

void World3D::step_body(std::size_t i, const Vec3& u_in) {
  const double Ts = p_.Ts;
  Body& b = bodies_[i];
  if (!b.alive) {
    b.u_o = Vec3::Zero();
    if (dead_ == DeadBehaviour::Land && !b.landed) {
      b.v_o = Vec3(0.0, 0.0, p_.land_speed);
      b.r_o.z() = std::min(p_.ground_d, b.r_o.z() + p_.land_speed * Ts);
      if (b.r_o.z() >= p_.ground_d) {
        b.landed = true;
        b.v_o = Vec3::Zero();
      }
    } else {
      b.v_o = Vec3::Zero();
    }
    return;
  }
  Vec3 u = u_in;
  for (int a = 0; a < 3; ++a) u[a] = std::isfinite(u[a]) ? std::clamp(u[a], -p_.u_max, p_.u_max) : 0.0;
  b.u_o = u;
  if (vehicle_ == Vehicle::Quadrotor) {
    quads_[i].step(u);  // rigid body + inner loop over Ts, u held (zero-order hold)
    b.r_o = quads_[i].state().r_o;
    b.v_o = quads_[i].state().v_o;
    return;
  }
  b.r_o += Ts * b.v_o + 0.5 * Ts * Ts * u;  // (3.21)
  b.v_o += Ts * u;                          // (3.22)
}

}  // namespace swarmnav::sim
