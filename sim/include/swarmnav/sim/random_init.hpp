#pragma once
// Random eligible initial states for the indoor tests (thesis 5.4: "random eligible initial agent
// positions (i.e., the swarm is connected in the initial state)... the leader is not necessarily
// at the front of the swarm").
//
// Drawing (our choice; the thesis does not say how): agents are placed one after another, each
// at a point drawn uniformly in the start area and accepted when it is >= d_c + pair_margin from
// every placed agent (5.2), >= wall_margin from every wall (5.3) and has a G_n edge (distance <= d_n
// and LOS clearance d_l, 5.8 and 5.12) to at least one placed agent, so G_n is connected by
// construction. The default margins (pair 2 u_sat, wall 2 d_o >= d_o + u_sat) make the state
// eligible in the sense that no admissible first step (|u_i| <= u_sat, 5.30) can violate (5.2) or
// (5.3) at k = 1: a pair closes by at most 2 u_sat per step, an agent nears a wall by at most u_sat.
// A point that fails is redrawn, at most max_tries_per_agent times; then the whole draw restarts,
// at most max_restarts times, before std::runtime_error. The positions are finally shuffled, so
// every agent (the leader included) is equally likely to be anywhere in the swarm. Deterministic
// for a given seed (own uniform draws from std::mt19937_64, independent of the standard library's
// distributions).
#include "swarmnav/agent/indoor_params.hpp"
#include "swarmnav/sim/map.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmnav::sim {

struct RandomInitOptions {
  std::size_t max_tries_per_agent = 20000;  ///< redraws of one agent before a restart, >= 1
  std::size_t max_restarts = 20;            ///< restarts of the whole draw before giving up, >= 0
  double wall_margin = -1.0;                ///< m, min distance to walls; < 0 = 2*d_o
  /// m, min pair distance above d_c (pairs >= d_c + pair_margin); < 0 = 2*u_sat (no first-step
  /// collision, see above); 0 = the bare (5.2) d_c. Finite.
  double pair_margin = -1.0;
};

/// N positions (by agent index) in `area` with G_n connected and no pair closer than d_c.
/// Throws std::invalid_argument on n == 0, an empty/non-finite area or bad options, and
/// std::runtime_error (saying n, the area and the tries) when no eligible state was found.
std::vector<Vec2> random_initial_positions(const Map& map, const Box& area, std::size_t n,
                                           const agent::IndoorParams& params, std::uint64_t seed,
                                           const RandomInitOptions& opts = {});

/// Same in the map's own start area (throws std::invalid_argument if the map has none).
std::vector<Vec2> random_initial_positions(const Map& map, std::size_t n, const agent::IndoorParams& params,
                                           std::uint64_t seed, const RandomInitOptions& opts = {});

/// True when positions form an eligible initial state: G_n (radius d_n, LOS d_l) connected, no
/// pair closer than d_c + pair_margin (< 0 = 2*u_sat), every agent >= wall_margin (< 0 = 2*d_o)
/// from every wall.
bool eligible_initial_state(const Map& map, const std::vector<Vec2>& positions, const agent::IndoorParams& params,
                            double wall_margin = -1.0, double pair_margin = -1.0);

}  // namespace swarmnav::sim
