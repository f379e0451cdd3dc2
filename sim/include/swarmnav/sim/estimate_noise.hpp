#pragma once
// What an outdoor agent is told of its own state: the sim's estimate, not the true state (the
// thesis designs on a fully known state, 3.2.2, and shows the effect of noise in Fig. 3.16).
// Per axis a of position and of velocity:
//   x_est[a] = (1 + scale[a]) x[a] + bias[a] + sigma[a] n[a],  n[a] ~ N(0, 1),
// n drawn afresh at every tick (white), counter-based: it depends only on (run seed, agent id,
// tick, quantity, axis), so a run is deterministic whatever order the agents are served in, and a
// lockstep DDS run draws exactly what the in-process run draws. The metrics use the true state.
#include "swarmnav/core/messages.hpp"

#include <cstdint>

namespace swarmnav::sim {

using core::AgentId;
using core::Vec3;

struct AxisNoise {
  Vec3 sigma = Vec3::Zero();  ///< std-dev of the white noise per axis (m or m/s), >= 0 (Fig. 3.16: 0.1 m)
  Vec3 bias = Vec3::Zero();   ///< constant offset per axis (m or m/s), finite (choice)
  Vec3 scale = Vec3::Zero();  ///< scale-factor error per axis, -, > -1 (choice)
  bool active() const { return !sigma.isZero(0.0) || !bias.isZero(0.0) || !scale.isZero(0.0); }
};

struct NoiseParams {
  AxisNoise position;  ///< on r_o, m
  AxisNoise velocity;  ///< on v_o, m/s
  bool active() const { return position.active() || velocity.active(); }
};

class EstimateNoise {
 public:
  /// Throws std::invalid_argument naming the field on sigma < 0, scale <= -1 or a non-finite value.
  EstimateNoise(const NoiseParams& p, std::uint64_t seed);
  Vec3 position(AgentId id, std::uint64_t tick, const Vec3& r_o) const;
  Vec3 velocity(AgentId id, std::uint64_t tick, const Vec3& v_o) const;
  const NoiseParams& params() const { return p_; }

 private:
  Vec3 apply(const AxisNoise& n, std::uint64_t quantity, AgentId id, std::uint64_t tick, const Vec3& x) const;
  NoiseParams p_;
  std::uint64_t seed_;
};

}  // namespace swarmnav::sim
