// Sensor::wall_distance_lower_bound never exceeds the exact wall distance (the monitor's pruned
// minimum and the perception pass's skipped wall queries rely on it); the monitor's minimum and
// the pass equal their brute-force references; count_components equals a BFS count.
#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <limits>
#include <random>
#include <vector>

namespace swarmnav::sim {
namespace {

constexpr int kPoints = 20000;
constexpr double kSpread = 30.0;  // m beyond the map's box: points far from every wall too

Map pillar_hall() {
  const std::vector<std::array<double, 4>> walls = {{0, 0, 40, 0}, {40, 0, 40, 25}, {40, 25, 0, 25}, {0, 25, 0, 0}};
  std::vector<std::vector<Vec2>> polys;
  for (double x = 8; x < 40; x += 8)
    for (double y = 6; y < 25; y += 6)
      polys.push_back({{x - 0.5, y - 0.5}, {x + 0.5, y - 0.5}, {x + 0.5, y + 0.5}, {x - 0.5, y + 0.5}});
  return build_map("", 0.0, 0.0, walls, polys);
}

TEST(WallLowerBound, NeverAboveTheExactDistance) {
  for (const Map& map :
       {pillar_hall(), build_map("corridor_L", 0.8, 10.0, {}, {}), build_map("building", 0.0, 0.0, {}, {})}) {
    const Sensor sensor(map, SensingParams{});
    const Box b = map.bounds();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ux(b.min.x() - kSpread, b.max.x() + kSpread);
    std::uniform_real_distribution<double> uy(b.min.y() - kSpread, b.max.y() + kSpread);
    for (int k = 0; k < kPoints; ++k) {
      const Vec2 p(ux(rng), uy(rng));
      const double exact = closest_wall_point(map.walls(), p).has_value()
                               ? (p - *closest_wall_point(map.walls(), p)).norm()
                               : std::numeric_limits<double>::infinity();
      const double lb = sensor.wall_distance_lower_bound(p);
      ASSERT_LE(lb, sensor.wall_distance(p)) << map.name() << " at " << p.transpose();
      ASSERT_LE(lb, exact + 1e-12) << map.name() << " at " << p.transpose();
    }
  }
}

TEST(WallLowerBound, TightEnoughToPrune) {
  // Far inside a hall (10 m from every wall) the bound is within a cell's half-diagonal and margin.
  const Map map = pillar_hall();
  const Sensor sensor(map, SensingParams{});
  const Vec2 p(20.0, 12.5);
  EXPECT_GT(sensor.wall_distance_lower_bound(p), sensor.wall_distance(p) - 1.5);
}

TEST(WallLowerBound, NoWallsGiveInfinity) {
  const Map map = build_map("", 0.0, 0.0, {}, {});
  const Sensor sensor(map, SensingParams{});
  EXPECT_EQ(sensor.wall_distance_lower_bound(Vec2(1.0, 2.0)), std::numeric_limits<double>::infinity());
}

TEST(WallLowerBound, PassSkippingFarWallsEqualsBruteForce) {
  // The pass skips the wall queries of agents whose lower bound is beyond the gather radius or
  // d_s: in a hall with a few pillars most agents are such, some are near the pillars.
  constexpr int kAgents = 800;
  const Map map = pillar_hall();
  const SensingParams p{};
  const Sensor sensor(map, p);
  std::vector<core::AgentId> ids;
  std::vector<Vec2> r;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0.2, 39.8), uy(0.2, 24.8);
  for (int k = 0; k < kAgents; ++k) {
    ids.push_back(static_cast<core::AgentId>(k + 1));
    r.emplace_back(ux(rng), uy(rng));
  }
  std::vector<core::Perception> fast, brute;
  sensor.perceive_all(ids, r, nullptr, 3, fast);
  perceive_all_brute_force(map.walls(), p, ids, r, nullptr, 3, brute);
  ASSERT_EQ(fast.size(), brute.size());
  std::size_t far = 0, obstacles = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    far += sensor.wall_distance_lower_bound(r[i]) > p.d_s ? 1 : 0;
    obstacles += brute[i].has_obstacle ? 1 : 0;
    ASSERT_EQ(fast[i].agents.size(), brute[i].agents.size()) << "agent " << i;
    for (std::size_t k = 0; k < fast[i].agents.size(); ++k) {
      EXPECT_EQ(fast[i].agents[k].id, brute[i].agents[k].id);
      EXPECT_EQ(fast[i].agents[k].r_rel, brute[i].agents[k].r_rel);
    }
    EXPECT_EQ(fast[i].has_obstacle, brute[i].has_obstacle) << "agent " << i;
    EXPECT_EQ(fast[i].obstacle_rel, brute[i].obstacle_rel) << "agent " << i;
  }
  EXPECT_GT(far, 0u);        // the skip was exercised
  EXPECT_GT(obstacles, 0u);  // and so was the query
}

// count_components follows the first node's root through its run of edges: against a BFS count on
// random graphs, sorted (as the pass gives them) and shuffled.
TEST(ComponentCount, EqualsBreadthFirstSearch) {
  constexpr std::size_t kNodes = 400;
  std::mt19937_64 rng(21);
  for (int g = 0; g < 30; ++g) {
    std::vector<char> alive(kNodes, 1);
    for (std::size_t i = 0; i < kNodes; i += 9) alive[i] = 0;
    std::uniform_int_distribution<std::size_t> node(0, kNodes - 1), span(1, g % 3 == 0 ? 5 : 60);
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    for (std::size_t e = 0; e < 100 + 15 * static_cast<std::size_t>(g); ++e) {
      const std::size_t i = node(rng), j = std::min(kNodes - 1, i + span(rng));
      if (i != j && alive[i] && alive[j]) edges.emplace_back(i, j);
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::vector<std::size_t>> adj(kNodes);
    for (const auto& [i, j] : edges) {
      adj[i].push_back(j);
      adj[j].push_back(i);
    }
    std::vector<char> seen(kNodes, 0);
    std::size_t bfs = 0;
    for (std::size_t s0 = 0; s0 < kNodes; ++s0) {
      if (!alive[s0] || seen[s0]) continue;
      ++bfs;
      std::vector<std::size_t> todo{s0};
      seen[s0] = 1;
      while (!todo.empty()) {
        const std::size_t x = todo.back();
        todo.pop_back();
        for (std::size_t y : adj[x])
          if (!seen[y]) {
            seen[y] = 1;
            todo.push_back(y);
          }
      }
    }
    EXPECT_EQ(count_components(kNodes, edges, &alive), bfs) << "graph " << g;
    std::shuffle(edges.begin(), edges.end(), rng);
    EXPECT_EQ(count_components(kNodes, edges, &alive), bfs) << "graph " << g << " shuffled";
  }
}

TEST(WallLowerBound, MonitorMinimumEqualsBruteForce) {
  // Agents all farther than d_s from the walls: the monitor measures the minimum itself.
  const Map map = pillar_hall();
  agent::IndoorParams P;
  std::vector<core::AgentId> ids;
  std::vector<Vec2> r;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(11.0, 13.0), uy(8.5, 9.5);
  for (int k = 0; k < 40; ++k) {
    ids.push_back(static_cast<core::AgentId>(k + 1));
    r.emplace_back(ux(rng), uy(rng));
  }
  const IndoorWorld world(map, P, ids, r);
  double best = std::numeric_limits<double>::infinity();
  core::AgentId best_id = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto q = closest_wall_point(map.walls(), r[i]);
    const double d = (r[i] - *q).norm();
    if (d < best) {
      best = d;
      best_id = ids[i];
    }
  }
  const IndoorTickMetrics m = measure(world);
  EXPECT_DOUBLE_EQ(m.min_wall_distance, best);
  EXPECT_EQ(m.closest_to_wall, best_id);
}

}  // namespace
}  // namespace swarmnav::sim
