#include "swarmnav/sim/estimate_noise.hpp"

#include "swarmnav/transport/channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
// Streams of the counter-based hash, apart from the channel model's (0..2).
constexpr std::uint64_t kStreamBase = 64;

void check(const AxisNoise& n, const char* name) {
  for (int a = 0; a < 3; ++a) {
    const std::string axis = std::string(name) + "[" + std::to_string(a) + "]";
    if (!(n.sigma[a] >= 0.0) || !std::isfinite(n.sigma[a]))
      throw std::invalid_argument("NoiseParams: " + axis + ".sigma must be >= 0 (got " + std::to_string(n.sigma[a]) +
                                  ")");
    if (!std::isfinite(n.bias[a]))
      throw std::invalid_argument("NoiseParams: " + axis + ".bias must be finite (got " + std::to_string(n.bias[a]) +
                                  ")");
    if (!(n.scale[a] > -1.0) || !std::isfinite(n.scale[a]))
      throw std::invalid_argument("NoiseParams: " + axis + ".scale must be > -1 (got " + std::to_string(n.scale[a]) +
                                  ")");
  }
}
}  // namespace

EstimateNoise::EstimateNoise(const NoiseParams& p, std::uint64_t seed) : p_(p), seed_(seed) {
  check(p.position, "position");
  check(p.velocity, "velocity");
}

Vec3 EstimateNoise::apply(const AxisNoise& n, std::uint64_t quantity, AgentId id, std::uint64_t tick,
                          const Vec3& x) const {
  Vec3 y;
  for (int a = 0; a < 3; ++a) {
    double g = 0.0;
    if (n.sigma[a] > 0.0) {
      // Box-Muller from two uniforms of the hash; 1 - u1 in (0, 1] keeps the log finite.
      const std::uint64_t stream = kStreamBase + 8 * quantity + 2 * static_cast<std::uint64_t>(a);
      const double u1 = transport::channel_uniform(seed_, id, tick, 0, stream);
      const double u2 = transport::channel_uniform(seed_, id, tick, 0, stream + 1);
      g = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
    }
    y[a] = (1.0 + n.scale[a]) * x[a] + n.bias[a] + n.sigma[a] * g;
  }
  return y;
}

Vec3 EstimateNoise::position(AgentId id, std::uint64_t tick, const Vec3& r_o) const {
  return apply(p_.position, 0, id, tick, r_o);
}
Vec3 EstimateNoise::velocity(AgentId id, std::uint64_t tick, const Vec3& v_o) const {
  return apply(p_.velocity, 1, id, tick, v_o);
}

}  // namespace swarmnav::sim
