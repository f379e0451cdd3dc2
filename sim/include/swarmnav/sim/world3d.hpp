#pragma once
// The outdoor world: one 3D double integrator per agent (3.17-3.18), discretized exactly with a
// zero-order hold at Ts (3.21-3.22) on each axis, with the command clamped per axis to |u| <= u_max
// (3.26: the attitude controller cannot give more). Agents the sim declared dead no longer take
// commands: they hover in place (velocity zero) or land (straight down at land_speed until the
// ground d = ground_d).
//
// Vehicle (scenario key `vehicle`): Point is the double integrator above, exactly as the thesis
// designs on it; Quadrotor integrates each live agent's rigid body with its inner attitude loop
// (quadrotor.hpp) over the period, with the same clamped command held (zero-order hold), and
// reports its position and velocity. Dead agents keep the kinematic hover/land behaviour of both.
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/parallel_for.hpp"
#include "swarmnav/sim/quadrotor.hpp"

#include <vector>

namespace swarmnav::sim {

using core::AgentId;
using core::Vec3;

struct World3DParams {
  double Ts = 0.1;          ///< s, integration period, > 0 (Table 4.3)
  double u_max = 2.0;       ///< m/s², per-axis clamp of the applied command, > 0 (Table 4.3 u_sat)
  double land_speed = 0.5;  ///< m/s, descent speed of a dead agent with policy "land", > 0 (choice)
  double ground_d = 0.0;    ///< m, NED down coordinate of the ground (choice: the local frame's origin level)
};

enum class DeadBehaviour { Hover, Land };

enum class Vehicle { Point, Quadrotor };

struct VehicleParams {
  Vehicle kind = Vehicle::Point;  ///< point: double integrator (3.17-3.22); quadrotor: rigid body (3.4-3.16)
  QuadrotorParams quadrotor{};    ///< used when kind = Quadrotor
};

struct Body {
  AgentId id = 0;
  Vec3 r_o = Vec3::Zero();  ///< m, world NED
  Vec3 v_o = Vec3::Zero();  ///< m/s
  Vec3 u_o = Vec3::Zero();  ///< m/s², command applied during the last step
  bool alive = true;
  bool landed = false;  ///< dead, policy land, on the ground
};

class World3D {
 public:
  /// ids and homes in the same order (agents at rest at their homes). Throws std::invalid_argument
  /// on size mismatch, duplicate ids, non-finite homes or bad params.
  World3D(const std::vector<AgentId>& ids, const std::vector<Vec3>& homes_o, const World3DParams& p,
          DeadBehaviour dead = DeadBehaviour::Hover, const VehicleParams& vehicle = {});

  /// Integrates one period. u_o[i] is the command of body i (ignored for dead bodies); non-finite
  /// commands count as zero. With par, the bodies are split into par's chunks (each body is
  /// integrated on its own, so the result is the same bit for bit for any split or thread).
  void step(const std::vector<Vec3>& u_o, ParallelFor* par = nullptr);
  /// Marks body i dead (it stops taking commands).
  void kill(std::size_t i);

  const std::vector<Body>& bodies() const { return bodies_; }
  std::size_t size() const { return bodies_.size(); }
  /// Index of the body with this id, or size() if none.
  std::size_t index_of(AgentId id) const;
  const World3DParams& params() const { return p_; }
  Vehicle vehicle() const { return vehicle_; }
  /// The rigid body of body i (vehicle Quadrotor), else nullptr.
  const Quadrotor* quadrotor(std::size_t i) const { return i < quads_.size() ? &quads_[i] : nullptr; }

 private:
  World3DParams p_;
  DeadBehaviour dead_;
  Vehicle vehicle_ = Vehicle::Point;
  std::vector<Body> bodies_;
  std::vector<Quadrotor> quads_;  // one per body with vehicle Quadrotor, else empty
  void step_body(std::size_t i, const Vec3& u_in);
};

}  // namespace swarmnav::sim
