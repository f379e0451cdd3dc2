#include "swarmnav/sim/random_init.hpp"

#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {

// Uniform double in [0, 1) from the 53 high bits of one mt19937_64 draw: the same sequence on
// every platform (std::uniform_real_distribution is implementation-defined).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, n) by rejection (no modulo bias), n >= 1.
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return static_cast<std::size_t>(x % range);
}

double margin_of(double wall_margin, const agent::IndoorParams& p) {
  return wall_margin < 0.0 ? 2.0 * p.d_o : wall_margin;
}

// Pair margin: 2 u_sat by default, the most two agents can close in one step (5.30), so that the
// first step of any admissible inputs keeps (5.2).
double pair_margin_of(double pair_margin, const agent::IndoorParams& p) {
  return pair_margin < 0.0 ? 2.0 * p.u_sat : pair_margin;
}

std::string describe(const Box& b) {
  std::ostringstream os;
  os << "[" << b.min.x() << ", " << b.max.x() << "] x [" << b.min.y() << ", " << b.max.y() << "]";
  return os.str();
}

}  // namespace

std::vector<Vec2> random_initial_positions(const Map& map, const Box& area, std::size_t n,
                                           const agent::IndoorParams& params, std::uint64_t seed,
                                           const RandomInitOptions& opts) {
  if (n == 0) throw std::invalid_argument("random init count: must be >= 1 (got 0)");
  if (!std::isfinite(area.min.x()) || !std::isfinite(area.min.y()) || !std::isfinite(area.max.x()) ||
      !std::isfinite(area.max.y()) || !(area.min.x() < area.max.x()) || !(area.min.y() < area.max.y()))
    throw std::invalid_argument("random init area: empty or non-finite box " + describe(area));
  if (opts.max_tries_per_agent == 0)
    throw std::invalid_argument("random init max_tries_per_agent: must be >= 1 (got 0)");
  if (!std::isfinite(opts.wall_margin)) throw std::invalid_argument("random init wall_margin: must be finite");
  if (!std::isfinite(opts.pair_margin)) throw std::invalid_argument("random init pair_margin: must be finite");
  if (!(params.d_c > 0.0) || !(params.d_n > 0.0) || !(params.d_s >= params.d_n) || !(params.d_l >= 0.0))
    throw std::invalid_argument("random init params: need d_c > 0, 0 < d_n <= d_s, d_l >= 0");
  const double margin = margin_of(opts.wall_margin, params);
  const double d_pair = params.d_c + pair_margin_of(opts.pair_margin, params);
  const Sensor sensor(map, SensingParams{params.d_s, params.d_l});
  std::mt19937_64 rng(seed);

  // Dense grid over the area with cells of max(d_pair, d_n): both tests look at the 3 x 3 block.
  const double cell = std::max(d_pair, params.d_n);
  const long nx = static_cast<long>(std::floor(area.size().x() / cell)) + 1;
  const long ny = static_cast<long>(std::floor(area.size().y() / cell)) + 1;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx * ny));
  auto cell_of = [&](const Vec2& p, long& cx, long& cy) {
    cx = std::clamp(static_cast<long>(std::floor((p.x() - area.min.x()) / cell)), 0L, nx - 1);
    cy = std::clamp(static_cast<long>(std::floor((p.y() - area.min.y()) / cell)), 0L, ny - 1);
  };

  std::vector<Vec2> r;
  r.reserve(n);
  const double dc2 = d_pair * d_pair, dn2 = params.d_n * params.d_n;
  for (std::size_t attempt = 0; attempt <= opts.max_restarts; ++attempt) {
    r.clear();
    for (auto& c : cells) c.clear();
    bool complete = true;
    while (r.size() < n) {
      bool placed = false;
      for (std::size_t t = 0; t < opts.max_tries_per_agent && !placed; ++t) {
        const Vec2 p(area.min.x() + uniform01(rng) * area.size().x(), area.min.y() + uniform01(rng) * area.size().y());
        if (sensor.wall_distance(p) < margin) continue;  // (5.3) with a margin
        long cx, cy;
        cell_of(p, cx, cy);
        bool too_close = false, linked = r.empty();
        for (long y = std::max(0L, cy - 1); y <= std::min(ny - 1, cy + 1) && !too_close; ++y)
          for (long x = std::max(0L, cx - 1); x <= std::min(nx - 1, cx + 1) && !too_close; ++x)
            for (auto j : cells[static_cast<std::size_t>(y * nx + x)]) {
              const double d2 = (r[j] - p).squaredNorm();
              if (d2 < dc2) {  // (5.2) with the pair margin
                too_close = true;
                break;
              }
              // A G_n edge (5.12): within d_n and in line of sight (5.8).
              if (!linked && d2 <= dn2 && sensor.los_clear(p, r[j])) linked = true;
            }
        if (too_close || !linked) continue;
        cells[static_cast<std::size_t>(cy * nx + cx)].push_back(static_cast<std::uint32_t>(r.size()));
        r.push_back(p);
        placed = true;
      }
      if (!placed) {
        complete = false;
        break;
      }
    }
    if (!complete) continue;
    // Fisher-Yates: the draw order says nothing about where an agent (the leader) ends up.
    for (std::size_t i = n - 1; i > 0; --i) std::swap(r[i], r[uniform_index(rng, i + 1)]);
    return r;
  }
  std::ostringstream os;
  os << "random init: no eligible initial state of " << n << " agents in the area " << describe(area)
     << " (d_c = " << params.d_c << " m, pair distance >= " << d_pair << " m, d_n = " << params.d_n
     << " m, wall margin = " << margin << " m) after " << opts.max_restarts + 1 << " draws of up to "
     << opts.max_tries_per_agent << " tries per agent; enlarge the area or reduce the number of agents";
  throw std::runtime_error(os.str());
}

std::vector<Vec2> random_initial_positions(const Map& map, std::size_t n, const agent::IndoorParams& params,
                                           std::uint64_t seed, const RandomInitOptions& opts) {
  if (!map.start_area()) throw std::invalid_argument("random init area: map '" + map.name() + "' has no start area");
  return random_initial_positions(map, *map.start_area(), n, params, seed, opts);
}

bool eligible_initial_state(const Map& map, const std::vector<Vec2>& r, const agent::IndoorParams& params,
                            double wall_margin, double pair_margin) {
  const Sensor sensor(map, SensingParams{params.d_s, params.d_l});
  const double margin = margin_of(wall_margin, params);
  const double d_pair = params.d_c + pair_margin_of(pair_margin, params);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (sensor.wall_distance(r[i]) < margin) return false;
    for (std::size_t j = i + 1; j < r.size(); ++j)
      if ((r[i] - r[j]).squaredNorm() < d_pair * d_pair) return false;
  }
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  sensor.sensing_edges(r, nullptr, params.d_n, edges);
  return count_components(r.size(), edges) <= 1;
}

}  // namespace swarmnav::sim
