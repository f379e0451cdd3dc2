#include "swarmnav/sim/perception_noise.hpp"

#include "swarmnav/transport/channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
// Streams of the counter-based hash: the channel model uses 0..2, EstimateNoise 64..79.
constexpr std::uint64_t kRelative = 96;   // + 2 a, + 1: the two uniforms of axis a
constexpr std::uint64_t kObstacle = 104;  // + 2 a
constexpr std::uint64_t kMiss = 112;

void check(const AxisNoise& n, const char* name) {
  for (int a = 0; a < 3; ++a) {
    const std::string axis = std::string("PerceptionNoiseParams: ") + name + "[" + std::to_string(a) + "]";
    if (!(n.sigma[a] >= 0.0) || !std::isfinite(n.sigma[a]))
      throw std::invalid_argument(axis + ".sigma must be >= 0 (got " + std::to_string(n.sigma[a]) + ")");
    if (!std::isfinite(n.bias[a]))
      throw std::invalid_argument(axis + ".bias must be finite (got " + std::to_string(n.bias[a]) + ")");
    if (!(n.scale[a] > -1.0) || !std::isfinite(n.scale[a]))
      throw std::invalid_argument(axis + ".scale must be > -1 (got " + std::to_string(n.scale[a]) + ")");
  }
}

// Box-Muller from two uniforms of the hash; 1 - u1 in (0, 1] keeps the log finite.
double normal(std::uint64_t seed, std::uint64_t i, std::uint64_t k, std::uint64_t j, std::uint64_t stream) {
  const double u1 = transport::channel_uniform(seed, i, k, j, stream);
  const double u2 = transport::channel_uniform(seed, i, k, j, stream + 1);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
}

core::Vec2 perturb(const AxisNoise& n, std::uint64_t seed, std::uint64_t i, std::uint64_t k, std::uint64_t j,
                   std::uint64_t stream, const core::Vec2& x) {
  core::Vec2 y;
  for (int a = 0; a < 2; ++a) {
    const double g = n.sigma[a] > 0.0 ? normal(seed, i, k, j, stream + 2 * static_cast<std::uint64_t>(a)) : 0.0;
    y[a] = (1.0 + n.scale[a]) * x[a] + n.bias[a] + n.sigma[a] * g;
  }
  return y;
}
}  // namespace

PerceptionNoise::PerceptionNoise(const PerceptionNoiseParams& p, std::uint64_t seed) : p_(p), seed_(seed) {
  check(p.relative, "relative");
  check(p.obstacle, "obstacle");
  if (!(p.miss >= 0.0 && p.miss < 1.0))
    throw std::invalid_argument("PerceptionNoiseParams: miss must be in [0, 1) (got " + std::to_string(p.miss) + ")");
}

void PerceptionNoise::apply(core::Perception& p, std::vector<std::uint32_t>* sensed) const {
  const std::uint64_t i = p.id, k = p.tick;
  std::size_t kept = 0;
  for (std::size_t s = 0; s < p.agents.size(); ++s) {
    core::SensedAgent a = p.agents[s];
    if (p_.miss > 0.0 && transport::channel_uniform(seed_, i, k, a.id, kMiss) < p_.miss) continue;
    if (p_.relative.active()) a.r_rel = perturb(p_.relative, seed_, i, k, a.id, kRelative, a.r_rel);
    if (sensed) (*sensed)[kept] = (*sensed)[s];
    p.agents[kept++] = a;
  }
  p.agents.resize(kept);
  if (sensed) sensed->resize(kept);
  if (p.has_obstacle && p_.obstacle.active())
    p.obstacle_rel = perturb(p_.obstacle, seed_, i, k, 0, kObstacle, p.obstacle_rel);
}

}  // namespace swarmnav::sim
