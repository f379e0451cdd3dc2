// Sensing model (5.4-5.10), the closest visible obstacle point (5.32) and the grids that make a
// step ~O(N): hand-worked cases, then grid == brute force on random configurations.
#include "swarmnav/sim/sensing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace swarmnav::sim {
namespace {

constexpr double kTol = 1e-12;
const SensingParams kThesis{};  // Table 5.1: d_s = 2 m, d_l = 0.05 m

Map map_of(std::vector<Segment> walls) {
  Map m("test");
  for (const auto& w : walls) m.add_segment(w.a, w.b);
  return m;
}

TEST(AgentSensing, WallBetweenHidesTheAgent) {
  const Map m = map_of({{{1.0, -1.0}, {1.0, 1.0}}});
  const Sensor s(m, kThesis);
  EXPECT_FALSE(s.agent_sensed({0.0, 0.0}, {1.5, 0.0}));
  EXPECT_FALSE(agent_sensed(m.walls(), {0.0, 0.0}, {1.5, 0.0}, kThesis));
}

TEST(AgentSensing, ClearanceExactlyDlIsSensed) {
  // Wall parallel to L_ij at exactly d_l: (5.8) asks for >= d_l, so j is sensed.
  const double d_l = kThesis.d_l;
  const Map m = map_of({{{0.0, d_l}, {1.0, d_l}}});
  const Sensor s(m, kThesis);
  EXPECT_TRUE(s.agent_sensed({0.0, 0.0}, {1.0, 0.0}));
}

TEST(AgentSensing, ClearanceJustBelowDlIsNotSensed) {
  constexpr double kBelow = 1e-6;
  const double d_l = kThesis.d_l;
  const Map m = map_of({{{0.0, d_l - kBelow}, {1.0, d_l - kBelow}}});
  const Sensor s(m, kThesis);
  EXPECT_FALSE(s.agent_sensed({0.0, 0.0}, {1.0, 0.0}));
}

TEST(AgentSensing, WallCornerNearTheLineBlocksWithinDl) {
  // The end of a wall 0.03 m from the segment (< d_l) blocks; 0.07 m (> d_l) does not.
  const Map near = map_of({{{0.5, 0.03}, {0.5, 1.0}}});
  const Map far = map_of({{{0.5, 0.07}, {0.5, 1.0}}});
  EXPECT_FALSE(Sensor(near, kThesis).agent_sensed({0.0, 0.0}, {1.0, 0.0}));
  EXPECT_TRUE(Sensor(far, kThesis).agent_sensed({0.0, 0.0}, {1.0, 0.0}));
}

TEST(AgentSensing, AgentBehindAThirdAgentIsStillSensed) {
  const Map m("empty");
  const Sensor s(m, kThesis);
  const std::vector<core::AgentId> ids{1, 2, 3};
  const std::vector<Vec2> r{{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}};  // 2 is between 1 and 3
  std::vector<core::Perception> out;
  s.perceive_all(ids, r, nullptr, 0, out);
  ASSERT_EQ(out[0].agents.size(), 2u);
  EXPECT_EQ(out[0].agents[1].id, 3u);
  EXPECT_NEAR(out[0].agents[1].r_rel.x(), 1.0, kTol);
}

TEST(AgentSensing, RangeIsInclusiveAtDs) {
  const Map m("empty");
  const Sensor s(m, kThesis);
  EXPECT_TRUE(s.agent_sensed({0.0, 0.0}, {kThesis.d_s, 0.0}));
  EXPECT_FALSE(s.agent_sensed({0.0, 0.0}, {kThesis.d_s + 1e-9, 0.0}));
}

TEST(AgentSensing, IsSymmetric) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  const Map m = map_of({{{1, 1}, {3, 1.2}}, {{2, 2}, {2, 3.5}}, {{0.5, 3}, {1, 3}}});
  const Sensor s(m, kThesis);
  constexpr int kPairs = 2000;
  for (int k = 0; k < kPairs; ++k) {
    const Vec2 a(u(rng), u(rng)), b(u(rng), u(rng));
    EXPECT_EQ(s.agent_sensed(a, b), s.agent_sensed(b, a));
  }
}

TEST(ObstacleSensing, PointHiddenByAnotherWallIsNotSensed) {
  // Near wall x = 1 for y in [-0.5, 0.5]; far wall x = 1.5. The far wall's point straight ahead is
  // behind the near wall (5.10); a far point off to the side is not.
  const Map m = map_of({{{1.0, -0.5}, {1.0, 0.5}}, {{1.5, -2.0}, {1.5, 2.0}}});
  EXPECT_FALSE(obstacle_point_visible(m.walls(), {0.0, 0.0}, {1.5, 0.0}, kThesis.d_s));
  EXPECT_TRUE(obstacle_point_visible(m.walls(), {0.0, 0.0}, {1.5, 1.0}, kThesis.d_s));
  EXPECT_TRUE(obstacle_point_visible(m.walls(), {0.0, 0.0}, {1.0, 0.2}, kThesis.d_s));
}

TEST(ObstacleSensing, PointBeyondDsIsNotSensed) {
  const Map m = map_of({{{3.0, -1.0}, {3.0, 1.0}}});
  EXPECT_FALSE(obstacle_point_visible(m.walls(), {0.0, 0.0}, {3.0, 0.0}, kThesis.d_s));
  const Sensor s(m, kThesis);
  EXPECT_FALSE(s.closest_obstacle({0.0, 0.0}));
}

TEST(ObstacleSensing, ClosestObstacleIsTheNearestWallPoint) {
  const Map m = map_of({{{1.0, -1.0}, {1.0, 1.0}}, {{-0.5, -1.0}, {-0.5, 1.0}}});
  const Sensor s(m, kThesis);
  const auto o = s.closest_obstacle({0.0, 0.3});
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->x(), -0.5, kTol);
  EXPECT_NEAR(o->y(), 0.3, kTol);
}

// Random walls and agents for the property tests.
struct RandomScene {
  std::vector<Segment> walls;
  std::vector<Vec2> agents;
  std::vector<core::AgentId> ids;
};

RandomScene random_scene(std::uint64_t seed, int n_walls, int n_agents, double size) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, size);
  std::uniform_real_distribution<double> len(-1.5, 1.5);
  RandomScene s;
  for (int k = 0; k < n_walls; ++k) {
    const Vec2 a(u(rng), u(rng));
    // Mostly axis-aligned walls (as in buildings), some diagonal, some degenerate.
    const int kind = k % 5;
    const Vec2 b = kind == 0   ? a
                   : kind < 3  ? Vec2(a.x() + len(rng), a.y())
                   : kind == 3 ? Vec2(a.x(), a.y() + len(rng))
                               : Vec2(a.x() + len(rng), a.y() + len(rng));
    s.walls.push_back({a, b});
  }
  for (int k = 0; k < n_agents; ++k) {
    s.agents.emplace_back(u(rng), u(rng));
    s.ids.push_back(static_cast<core::AgentId>(1000 - 3 * k));  // ids not in index order
  }
  return s;
}

// (5.32) closest visible obstacle vs a brute-force sampled check: sample every wall densely, keep
// the samples that are sensed by (5.9)-(5.10); the exact answer must be visible itself, no farther
// than any visible sample, and within the sampling step of the nearest visible sample.
TEST(ObstacleSensing, ClosestVisiblePointMatchesSampledBruteForce) {
  constexpr int kScenes = 20;
  constexpr int kSamplesPerMetre = 200;
  const double step = 1.0 / kSamplesPerMetre;
  for (int sc = 0; sc < kScenes; ++sc) {
    const RandomScene s = random_scene(100 + sc, 25, 15, 6.0);
    Map m("random");
    for (const auto& w : s.walls) m.add_segment(w.a, w.b);
    const Sensor sensor(m, kThesis);
    for (const Vec2& r : s.agents) {
      double sampled = std::numeric_limits<double>::infinity();
      for (const auto& w : s.walls) {
        const int n = std::max(1, static_cast<int>(std::ceil((w.b - w.a).norm() * kSamplesPerMetre)));
        for (int k = 0; k <= n; ++k) {
          const Vec2 q = w.a + (w.b - w.a) * (static_cast<double>(k) / n);
          if (obstacle_point_visible(s.walls, r, q, kThesis.d_s)) sampled = std::min(sampled, (q - r).norm());
        }
      }
      const auto o = sensor.closest_obstacle(r);
      if (!o) {
        EXPECT_FALSE(std::isfinite(sampled)) << "a visible sample exists but no obstacle reported";
        continue;
      }
      const double exact = (*o - r).norm();
      EXPECT_TRUE(obstacle_point_visible(s.walls, r, *o, kThesis.d_s));
      EXPECT_LE(exact, sampled + kTol);
      // The nearest visible sample is at most one step from the exact point (or the sampled set is
      // empty only if the exact point is within a step of the range limit).
      if (std::isfinite(sampled)) {
        EXPECT_LE(sampled, exact + step);
      } else {
        EXPECT_GT(exact, kThesis.d_s - step);
      }
    }
  }
}

TEST(Grids, PerceptionWithGridsEqualsBruteForce) {
  constexpr int kScenes = 15;
  for (int sc = 0; sc < kScenes; ++sc) {
    const RandomScene s = random_scene(200 + sc, 40, 120, 10.0);
    Map m("random");
    for (const auto& w : s.walls) m.add_segment(w.a, w.b);
    const Sensor sensor(m, kThesis);
    std::vector<char> alive(s.agents.size(), 1);
    alive[3] = 0;  // a dead agent is sensed by nobody
    std::vector<core::Perception> grid_out, brute_out;
    sensor.perceive_all(s.ids, s.agents, &alive, 7, grid_out);
    perceive_all_brute_force(s.walls, kThesis, s.ids, s.agents, &alive, 7, brute_out);
    ASSERT_EQ(grid_out.size(), brute_out.size());
    for (std::size_t i = 0; i < grid_out.size(); ++i) {
      const auto& g = grid_out[i];
      const auto& b = brute_out[i];
      EXPECT_EQ(g.id, b.id);
      EXPECT_EQ(g.tick, 7u);
      ASSERT_EQ(g.agents.size(), b.agents.size()) << "scene " << sc << " agent " << i;
      for (std::size_t k = 0; k < g.agents.size(); ++k) {
        EXPECT_EQ(g.agents[k].id, b.agents[k].id);
        EXPECT_EQ(g.agents[k].r_rel, b.agents[k].r_rel);
        if (k > 0) {
          EXPECT_LT(g.agents[k - 1].id, g.agents[k].id);
        }
        EXPECT_NE(g.agents[k].id, s.ids[3]);
      }
      EXPECT_EQ(g.has_obstacle, b.has_obstacle);
      if (g.has_obstacle) {
        EXPECT_NEAR((g.obstacle_rel - b.obstacle_rel).norm(), 0.0, kTol);
      }
    }
  }
}

TEST(Grids, PerceiveOneEqualsPerceiveAll) {
  const RandomScene s = random_scene(300, 30, 80, 8.0);
  Map m("random");
  for (const auto& w : s.walls) m.add_segment(w.a, w.b);
  const Sensor sensor(m, kThesis);
  std::vector<core::Perception> all;
  sensor.perceive_all(s.ids, s.agents, nullptr, 0, all);
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto one = sensor.perceive_one(i, s.ids, s.agents, nullptr, 0);
    ASSERT_EQ(one.agents.size(), all[i].agents.size());
    for (std::size_t k = 0; k < one.agents.size(); ++k) EXPECT_EQ(one.agents[k].id, all[i].agents[k].id);
    EXPECT_EQ(one.has_obstacle, all[i].has_obstacle);
  }
}

TEST(Grids, LosThroughWallGridEqualsBruteForceWithLongDiagonalWalls) {
  // Long walls at any angle cross many cells of the wall grid; none may be missed.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 40.0), d(-1.0, 1.0);
  Map m("long walls");
  for (int k = 0; k < 30; ++k) m.add_segment({u(rng), u(rng)}, {u(rng), u(rng)});
  const Sensor s(m, kThesis);
  constexpr int kQueries = 5000;
  int blocked = 0;
  for (int q = 0; q < kQueries; ++q) {
    const Vec2 a(u(rng), u(rng));
    const Vec2 b = a + Vec2(d(rng), d(rng)) * 1.5;
    const bool brute = los_clear(m.walls(), a, b, kThesis.d_l);
    EXPECT_EQ(s.los_clear(a, b), brute);
    blocked += brute ? 0 : 1;
  }
  EXPECT_GT(blocked, 0);  // the case is exercised
}

TEST(Grids, SensingEdgesWithinRadiusEqualBruteForce) {
  constexpr double kDn = 1.0;
  const RandomScene s = random_scene(400, 40, 150, 10.0);
  Map m("random");
  for (const auto& w : s.walls) m.add_segment(w.a, w.b);
  const Sensor sensor(m, kThesis);
  std::vector<std::pair<std::size_t, std::size_t>> edges, brute;
  sensor.sensing_edges(s.agents, nullptr, kDn, edges);
  for (std::size_t i = 0; i < s.agents.size(); ++i)
    for (std::size_t j = i + 1; j < s.agents.size(); ++j)
      if ((s.agents[i] - s.agents[j]).squaredNorm() <= kDn * kDn &&
          los_clear(s.walls, s.agents[i], s.agents[j], kThesis.d_l))
        brute.emplace_back(i, j);
  EXPECT_EQ(edges, brute);
}

TEST(Grids, WallDistanceEqualsBruteForce) {
  const RandomScene s = random_scene(500, 30, 200, 30.0);  // sparse: some agents far from walls
  Map m("random");
  for (const auto& w : s.walls) m.add_segment(w.a, w.b);
  const Sensor sensor(m, kThesis);
  for (const Vec2& r : s.agents) {
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& w : s.walls) brute = std::min(brute, point_segment_distance(r, w));
    EXPECT_EQ(sensor.wall_distance(r), brute);
  }
}

TEST(Grids, SpatialGridQueryEqualsBruteForce) {
  const RandomScene s = random_scene(600, 0, 500, 20.0);
  SpatialGrid g(2.0);
  g.build(s.agents);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 22.0), rad(0.0, 5.0);
  constexpr int kQueries = 200;
  for (int q = 0; q < kQueries; ++q) {
    const Vec2 p(u(rng), u(rng));
    const double r = rad(rng);
    std::vector<std::size_t> brute;
    for (std::size_t i = 0; i < s.agents.size(); ++i)
      if ((s.agents[i] - p).squaredNorm() <= r * r) brute.push_back(i);
    EXPECT_EQ(g.query(p, r), brute);
  }
}

TEST(Grids, PairsEqualBruteForceWhenPointsAreSpreadOut) {
  // Few points over a huge extent: the grid coarsens its cells; pairs must not be lost.
  std::vector<Vec2> pts{{0, 0}, {1.5, 0}, {1e5, 1e5}, {1e5 + 1.0, 1e5}, {-3e4, 7e4}};
  SpatialGrid g(2.0);
  g.build(pts);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  g.for_each_pair(2.0, [&](std::size_t i, std::size_t j, double) { pairs.emplace_back(i, j); });
  std::sort(pairs.begin(), pairs.end());
  const std::vector<std::pair<std::size_t, std::size_t>> expected{{0, 1}, {2, 3}};
  EXPECT_EQ(pairs, expected);
}

// ---- one perception pass with its summary, on several chunks ----

// Runs the chunks one after the other, last chunk first: what any thread schedule may do.
class ReverseChunks final : public ParallelFor {
 public:
  explicit ReverseChunks(int chunks) : chunks_(chunks) {}
  int chunks() const override { return chunks_; }
  void run(std::size_t n, const Chunk& f, std::size_t min_parallel) override {
    if (n < min_parallel || chunks_ == 1) {
      f(0, 0, n);
      return;
    }
    const std::size_t T = static_cast<std::size_t>(chunks_);
    for (int t = chunks_ - 1; t >= 0; --t)
      f(t, n * static_cast<std::size_t>(t) / T, n * static_cast<std::size_t>(t + 1) / T);
  }

 private:
  int chunks_;
};

void expect_same_perception(const std::vector<core::Perception>& a, const std::vector<core::Perception>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].tick, b[i].tick);
    ASSERT_EQ(a[i].agents.size(), b[i].agents.size()) << "agent " << i;
    for (std::size_t k = 0; k < a[i].agents.size(); ++k) {
      EXPECT_EQ(a[i].agents[k].id, b[i].agents[k].id);
      EXPECT_EQ(a[i].agents[k].r_rel, b[i].agents[k].r_rel);  // bit for bit
    }
    EXPECT_EQ(a[i].has_obstacle, b[i].has_obstacle);
    EXPECT_EQ(a[i].obstacle_rel, b[i].obstacle_rel);
  }
}

TEST(PerceptionPass, ChunksGiveTheSamePerceptionAsOnePassAndBruteForce) {
  constexpr int kScenes = 6, kAgents = 400;
  for (int sc = 0; sc < kScenes; ++sc) {
    RandomScene s = random_scene(500 + sc, 60, kAgents, 14.0);
    if (sc % 2 == 0)  // ids ascending with the index (rows need no sort) and not (odd scenes)
      for (std::size_t i = 0; i < s.ids.size(); ++i) s.ids[i] = static_cast<core::AgentId>(i + 1);
    const Map m = map_of(s.walls);
    const Sensor sensor(m, kThesis);
    std::vector<char> alive(s.agents.size(), 1);
    for (std::size_t i = 0; i < alive.size(); i += 13) alive[i] = 0;
    std::vector<core::Perception> one, chunked, brute;
    sensor.perceive_all(s.ids, s.agents, &alive, 3, one);
    ReverseChunks par(3);
    SensingSummary summary;
    summary.edge_radius = 1.0;
    sensor.perceive_all(s.ids, s.agents, &alive, 3, chunked, &summary, &par);
    perceive_all_brute_force(s.walls, kThesis, s.ids, s.agents, &alive, 3, brute);
    expect_same_perception(one, chunked);
    for (std::size_t i = 0; i < brute.size(); ++i) {
      ASSERT_EQ(one[i].agents.size(), brute[i].agents.size()) << "scene " << sc << " agent " << i;
      for (std::size_t k = 0; k < brute[i].agents.size(); ++k) EXPECT_EQ(one[i].agents[k].id, brute[i].agents[k].id);
    }
  }
}

TEST(PerceptionPass, SummaryEdgesEqualSensingEdges) {
  constexpr double kDn = 1.0;
  const RandomScene s = random_scene(600, 50, 300, 12.0);
  const Map m = map_of(s.walls);
  const Sensor sensor(m, kThesis);
  std::vector<char> alive(s.agents.size(), 1);
  alive[5] = 0;
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  sensor.sensing_edges(s.agents, &alive, kDn, edges);
  for (int chunks : {1, 2, 5}) {
    ReverseChunks par(chunks);
    SensingSummary summary;
    summary.edge_radius = kDn;
    std::vector<core::Perception> out;
    sensor.perceive_all(s.ids, s.agents, &alive, 0, out, &summary, &par);
    EXPECT_EQ(summary.edges, edges) << chunks << " chunks";
    EXPECT_FALSE(edges.empty());
  }
}

TEST(PerceptionPass, ClosestPairIsTheBruteForceClosestWithinDs) {
  const RandomScene s = random_scene(700, 20, 250, 15.0);
  const Map m = map_of(s.walls);
  const Sensor sensor(m, kThesis);
  std::vector<char> alive(s.agents.size(), 1);
  alive[0] = 0;
  double best = std::numeric_limits<double>::infinity();
  std::size_t bi = 0, bj = 0;
  for (std::size_t i = 0; i < s.agents.size(); ++i)
    for (std::size_t j = i + 1; j < s.agents.size(); ++j) {
      const double d2 = (s.agents[i] - s.agents[j]).squaredNorm();
      if (alive[i] && alive[j] && d2 < best) {
        best = d2;
        bi = i;
        bj = j;
      }
    }
  ReverseChunks par(4);
  SensingSummary summary;
  std::vector<core::Perception> out;
  sensor.perceive_all(s.ids, s.agents, &alive, 0, out, &summary, &par);
  ASSERT_TRUE(summary.closest.found);
  EXPECT_EQ(summary.closest.i, bi);
  EXPECT_EQ(summary.closest.j, bj);
  EXPECT_EQ(summary.closest.d2, best);
}

TEST(PerceptionPass, NoPairWithinDsMeansNoClosestPair) {
  const Map m("empty");
  const Sensor sensor(m, kThesis);
  const std::vector<core::AgentId> ids{1, 2};
  const std::vector<Vec2> r{{0.0, 0.0}, {kThesis.d_s * 1.5, 0.0}};
  SensingSummary summary;
  std::vector<core::Perception> out;
  sensor.perceive_all(ids, r, nullptr, 0, out, &summary, nullptr);
  EXPECT_FALSE(summary.closest.found);
  EXPECT_TRUE(summary.edges.empty());
}

TEST(SensorParams, RejectsBadValues) {
  const Map m("empty");
  EXPECT_THROW(Sensor(m, SensingParams{0.0, 0.05}), std::invalid_argument);
  EXPECT_THROW(Sensor(m, SensingParams{2.0, -0.1}), std::invalid_argument);
  EXPECT_THROW(Sensor(m, SensingParams{NAN, 0.05}), std::invalid_argument);
  EXPECT_THROW(Sensor(m, SensingParams{2.0, 0.05, 0.0}), std::invalid_argument);
  EXPECT_THROW(Sensor(m, SensingParams{2.0, 0.05, NAN}), std::invalid_argument);
}

// ---- report range: rows limited to the sensed agents within it, sensing unchanged ----

constexpr double kReportRange = 1.0;  // m, d_n of Table 5.1: what the indoor agents consume

SensingParams with_report_range(double range) {
  SensingParams p = kThesis;
  p.report_range = range;
  return p;
}

// Brute-force rows (every sensed agent, 5.7-5.8) cut to |r_rel| <= range.
std::vector<core::Perception> cut_rows(std::vector<core::Perception> full, double range) {
  for (auto& p : full) {
    std::vector<core::SensedAgent> kept;
    for (const auto& a : p.agents)
      if (a.r_rel.squaredNorm() <= range * range) kept.push_back(a);
    p.agents = kept;
  }
  return full;
}

TEST(ReportRange, RowsAreTheBruteForceRowsWithinTheRangeForAnyChunking) {
  constexpr int kScenes = 4, kAgents = 400;
  for (int sc = 0; sc < kScenes; ++sc) {
    RandomScene s = random_scene(900 + sc, 60, kAgents, 14.0);
    if (sc % 2 == 0)
      for (std::size_t i = 0; i < s.ids.size(); ++i) s.ids[i] = static_cast<core::AgentId>(i + 1);
    const Map m = map_of(s.walls);
    const Sensor sensor(m, with_report_range(kReportRange));
    std::vector<char> alive(s.agents.size(), 1);
    for (std::size_t i = 0; i < alive.size(); i += 11) alive[i] = 0;
    std::vector<core::Perception> brute, one, chunked;
    perceive_all_brute_force(s.walls, kThesis, s.ids, s.agents, &alive, 5, brute);
    const auto expected = cut_rows(brute, kReportRange);
    sensor.perceive_all(s.ids, s.agents, &alive, 5, one);
    ReverseChunks par(3);
    sensor.perceive_all(s.ids, s.agents, &alive, 5, chunked, nullptr, &par);
    expect_same_perception(one, chunked);
    std::size_t cut = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      cut += brute[i].agents.size() - expected[i].agents.size();
      ASSERT_EQ(one[i].agents.size(), expected[i].agents.size()) << "scene " << sc << " agent " << i;
      for (std::size_t k = 0; k < expected[i].agents.size(); ++k)
        EXPECT_EQ(one[i].agents[k].id, expected[i].agents[k].id);
      EXPECT_EQ(one[i].has_obstacle, brute[i].has_obstacle);  // (5.32) still within d_s
      const auto single = sensor.perceive_one(i, s.ids, s.agents, &alive, 5);
      ASSERT_EQ(single.agents.size(), one[i].agents.size());
      for (std::size_t k = 0; k < single.agents.size(); ++k) EXPECT_EQ(single.agents[k].r_rel, one[i].agents[k].r_rel);
    }
    EXPECT_GT(cut, 0u) << "the scene must have sensed pairs beyond the range";
  }
}

TEST(ReportRange, SummaryIsTheFullRangeSummary) {
  const RandomScene s = random_scene(950, 50, 300, 12.0);
  const Map m = map_of(s.walls);
  const Sensor full(m, kThesis), limited(m, with_report_range(kReportRange));
  std::vector<char> alive(s.agents.size(), 1);
  alive[3] = 0;
  for (int chunks : {1, 4}) {
    ReverseChunks par(chunks);
    SensingSummary a, b;
    a.edge_radius = b.edge_radius = kReportRange;
    std::vector<core::Perception> out;
    full.perceive_all(s.ids, s.agents, &alive, 0, out, &a, &par);
    limited.perceive_all(s.ids, s.agents, &alive, 0, out, &b, &par);
    EXPECT_EQ(a.edges, b.edges);
    ASSERT_TRUE(a.closest.found);
    EXPECT_TRUE(b.closest.found);
    EXPECT_EQ(a.closest.i, b.closest.i);
    EXPECT_EQ(a.closest.j, b.closest.j);
    EXPECT_EQ(a.closest.d2, b.closest.d2);
  }
}

TEST(ReportRange, EdgeRadiusBeyondTheRangeStillGivesWholeEdges) {
  constexpr double kEdgeRadius = 1.6;  // m, > report range
  const RandomScene s = random_scene(960, 40, 250, 12.0);
  const Map m = map_of(s.walls);
  const Sensor limited(m, with_report_range(kReportRange));
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  limited.sensing_edges(s.agents, nullptr, kEdgeRadius, edges);
  SensingSummary summary;
  summary.edge_radius = kEdgeRadius;
  std::vector<core::Perception> out;
  limited.perceive_all(s.ids, s.agents, nullptr, 0, out, &summary, nullptr);
  EXPECT_EQ(summary.edges, edges);
  EXPECT_FALSE(edges.empty());
}

// No pair within the range, pairs within d_s: the closest pair comes from its own exact search,
// ties to the smallest (i, j).
TEST(ReportRange, ClosestPairBeyondTheRangeIsStillFound) {
  constexpr double kGap = 1.5;  // m, in (report range, d_s]
  const Map m("empty");
  const Sensor limited(m, with_report_range(kReportRange));
  // Four agents on a line kGap apart (three tied pairs), a fifth far away; index order != x order.
  const std::vector<Vec2> r{{3 * kGap, 0.0}, {kGap, 0.0}, {50.0, 50.0}, {0.0, 0.0}, {2 * kGap, 0.0}};
  const std::vector<core::AgentId> ids{10, 11, 12, 13, 14};
  for (int chunks : {1, 3}) {
    ReverseChunks par(chunks);
    SensingSummary summary;
    summary.edge_radius = kReportRange;
    std::vector<core::Perception> out;
    limited.perceive_all(ids, r, nullptr, 0, out, &summary, &par);
    for (const auto& p : out) EXPECT_TRUE(p.agents.empty());
    EXPECT_TRUE(summary.edges.empty());
    ASSERT_TRUE(summary.closest.found);
    EXPECT_EQ(summary.closest.i, 0u);  // (0, 4) ties with (1, 3) and (1, 4): smallest (i, j)
    EXPECT_EQ(summary.closest.j, 4u);
    EXPECT_EQ(summary.closest.d2, (r[0] - r[4]).squaredNorm());
  }
}

TEST(ReportRange, SensingItselfIsUnchanged) {
  const RandomScene s = random_scene(970, 60, 200, 10.0);
  const Map m = map_of(s.walls);
  const Sensor full(m, kThesis), limited(m, with_report_range(kReportRange));
  std::vector<std::pair<std::size_t, std::size_t>> a, b;
  full.sensing_edges(s.agents, nullptr, kThesis.d_s, a);
  limited.sensing_edges(s.agents, nullptr, kThesis.d_s, b);
  EXPECT_EQ(a, b);  // G_s
  for (std::size_t i = 0; i + 1 < s.agents.size(); ++i) {
    EXPECT_EQ(full.agent_sensed(s.agents[i], s.agents[i + 1]), limited.agent_sensed(s.agents[i], s.agents[i + 1]));
    const auto oa = full.closest_obstacle(s.agents[i]), ob = limited.closest_obstacle(s.agents[i]);
    ASSERT_EQ(oa.has_value(), ob.has_value());
    if (oa) {
      EXPECT_EQ(*oa, *ob);
    }
  }
}

}  // namespace
}  // namespace swarmnav::sim
