#pragma once
// What an indoor agent perceives (5.2.4) with measurement errors; the thesis' sensing is exact and
// its 6.2 lists measurement errors as not modelled. For the perception of agent i at tick k:
//   - every sensed agent j is missing from it with probability `miss` (independently per i, j, k);
//   - each kept relative position r_ji (5.6), per axis a of (north, east):
//       r_est[a] = (1 + scale[a]) r_ji[a] + bias[a] + sigma[a] n,  n ~ N(0, 1) drawn for (i, j, k, a);
//   - the closest obstacle point o_i - r_i (5.32) likewise with its own sigma, bias, scale.
// The draws are counter-based on (run seed, i, j, k): deterministic whatever order or thread the
// rows are made in, and a lockstep DDS run draws exactly what the in-process run draws. Sensing
// itself (which agents are sensed, G_s) and every metric use the true state.
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/estimate_noise.hpp"

#include <cstdint>
#include <vector>

namespace swarmnav::sim {

struct PerceptionNoiseParams {
  AxisNoise relative;  ///< on each sensed agent's r_ji, m (north, east; the down axis is unused indoors)
  AxisNoise obstacle;  ///< on the closest obstacle point o_i - r_i, m (north, east)
  double miss = 0.0;   ///< probability that a sensed agent is left out of a perception, in [0, 1) (choice)
  bool active() const { return relative.active() || obstacle.active() || miss > 0.0; }
};

class PerceptionNoise {
 public:
  /// Throws std::invalid_argument naming the field and the value on sigma < 0, scale <= -1, a
  /// non-finite value or miss outside [0, 1).
  PerceptionNoise(const PerceptionNoiseParams& p, std::uint64_t seed);
  /// Applies the errors to p (agent p.id's perception of tick p.tick): drops the missed agents
  /// (keeping the order of the rest) and perturbs what is kept. `sensed`, when not null, is a list
  /// aligned with p.agents (Sensor's agent indices) and is compacted the same way.
  void apply(core::Perception& p, std::vector<std::uint32_t>* sensed) const;
  const PerceptionNoiseParams& params() const { return p_; }

 private:
  PerceptionNoiseParams p_;
  std::uint64_t seed_;
};

}  // namespace swarmnav::sim
