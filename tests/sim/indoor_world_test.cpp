// Indoor world (5.1-5.3): single-integrator dynamics with the input bound, collision and wall
// contact detection (never resolved), perception, and the success monitor of docs/DESIGN.md.
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/indoor_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

constexpr double kTol = 1e-12;
const agent::IndoorParams kThesis{};  // Table 5.1

Map wall_map() {
  Map m("wall");
  m.add_segment({1.0, -5.0}, {1.0, 5.0});  // wall x = 1
  return m;
}

TEST(Dynamics, PositionAdvancesByTheInput) {
  IndoorWorld w(Map("empty"), kThesis, {1, 2}, {{0.0, 0.0}, {5.0, 5.0}});
  const Vec2 u1(0.01, -0.02), u2(-0.015, 0.0);  // both within u_max = 0.025 m
  const auto rep = w.step({u1, u2});
  EXPECT_EQ(w.tick(), 1u);
  EXPECT_EQ(rep.tick, 1u);
  EXPECT_EQ(w.positions()[0], Vec2(0.0, 0.0) + u1);  // (5.1)
  EXPECT_EQ(w.positions()[1], Vec2(5.0, 5.0) + u2);
  EXPECT_EQ(rep.clamped_inputs, 0u);
  EXPECT_NEAR(w.time(), kThesis.Ts, kTol);
}

TEST(Dynamics, InputAboveUmaxIsScaledOntoTheBound) {
  IndoorWorld w(Map("empty"), kThesis, {1}, {{0.0, 0.0}});
  const Vec2 u(0.3, 0.4);  // |u| = 0.5 m > u_max
  const auto rep = w.step({u});
  EXPECT_EQ(rep.clamped_inputs, 1u);
  EXPECT_NEAR(w.last_inputs()[0].norm(), kThesis.u_max, kTol);
  EXPECT_NEAR(w.positions()[0].x() / w.positions()[0].y(), 0.75, kTol);  // direction kept
}

TEST(Dynamics, NonFiniteInputIsRejectedNotThrown) {
  IndoorWorld w(Map("empty"), kThesis, {1}, {{1.0, 2.0}});
  StepReport rep;
  EXPECT_NO_THROW(rep = w.step({Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0)}));
  EXPECT_EQ(rep.rejected_inputs, 1u);
  EXPECT_EQ(w.positions()[0], Vec2(1.0, 2.0));
}

TEST(Dynamics, DeadAgentDoesNotMoveAndIsNotSensed) {
  IndoorWorld w(Map("empty"), kThesis, {1, 2}, {{0.0, 0.0}, {1.0, 0.0}});
  w.set_alive(1, false);
  w.step({Vec2(0.01, 0.0), Vec2(0.01, 0.0)});
  EXPECT_EQ(w.positions()[1], Vec2(1.0, 0.0));
  std::vector<core::Perception> out;
  w.perceive_all(out);
  EXPECT_TRUE(out[0].agents.empty());
  EXPECT_TRUE(out[1].agents.empty());
}

TEST(Collisions, PairCloserThanDcIsRecordedAndNotResolved) {
  const double start = kThesis.d_c + 0.01;
  IndoorWorld w(Map("empty"), kThesis, {4, 9}, {{0.0, 0.0}, {start, 0.0}});
  EXPECT_TRUE(w.check().collisions.empty());
  const auto rep = w.step({Vec2(0.02, 0.0), Vec2(0.0, 0.0)});  // distance d_c - 0.01
  ASSERT_EQ(rep.collisions.size(), 1u);
  EXPECT_EQ(rep.collisions[0].tick, 1u);
  EXPECT_EQ(rep.collisions[0].a, 4u);
  EXPECT_EQ(rep.collisions[0].b, 9u);
  EXPECT_NEAR(rep.collisions[0].distance, start - 0.02, kTol);
  EXPECT_NEAR(w.positions()[0].x(), 0.02, kTol);  // not pushed apart
  EXPECT_EQ(w.collision_count(), 1u);
  ASSERT_TRUE(w.first_collision());
}

TEST(Collisions, PairExactlyAtDcIsNoCollision) {
  // (5.2) asks for >= d_c: a pair exactly d_c apart is not a collision.
  IndoorWorld w(Map("empty"), kThesis, {1, 2}, {{0.0, 0.0}, {kThesis.d_c, 0.0}});
  EXPECT_TRUE(w.check().collisions.empty());
}

TEST(WallContacts, CloserThanDoIsRecorded) {
  IndoorWorld w(wall_map(), kThesis, {1}, {{1.0 - kThesis.d_o - 0.01, 0.0}});
  EXPECT_TRUE(w.check().wall_contacts.empty());
  const auto rep = w.step({Vec2(0.02, 0.0)});
  ASSERT_EQ(rep.wall_contacts.size(), 1u);
  EXPECT_EQ(rep.wall_contacts[0].id, 1u);
  EXPECT_FALSE(rep.wall_contacts[0].crossed);
  EXPECT_NEAR(rep.wall_contacts[0].distance, kThesis.d_o - 0.01, 1e-12);
}

TEST(WallContacts, CrossingAWallIsRecordedAndTheWallIsNotSolid) {
  // Agents pass through walls in the sim; the crossing is a failure the monitor sees.
  agent::IndoorParams p = kThesis;
  p.d_o = 0.0;  // isolate the crossing from the d_o check
  IndoorWorld w(wall_map(), p, {1}, {{0.99, 0.0}});
  const auto rep = w.step({Vec2(0.02, 0.0)});
  EXPECT_NEAR(w.positions()[0].x(), 1.01, kTol);
  ASSERT_EQ(rep.wall_contacts.size(), 1u);
  EXPECT_TRUE(rep.wall_contacts[0].crossed);
  EXPECT_EQ(w.wall_crossing_count(), 1u);
}

TEST(Perception, MatchesTheSensorAndIsRelative) {
  IndoorWorld w(wall_map(), kThesis, {7, 3, 5}, {{0.0, 0.0}, {0.5, 0.5}, {1.5, 0.0}});
  std::vector<core::Perception> out;
  w.perceive_all(out);
  // Agent 7 senses 3 (clear) but not 5 (behind the wall x = 1).
  ASSERT_EQ(out[0].agents.size(), 1u);
  EXPECT_EQ(out[0].agents[0].id, 3u);
  EXPECT_EQ(out[0].agents[0].r_rel, Vec2(0.5, 0.5));
  ASSERT_TRUE(out[0].has_obstacle);
  EXPECT_NEAR(out[0].obstacle_rel.x(), 1.0, kTol);  // closest wall point (1, 0)
  EXPECT_NEAR(out[0].obstacle_rel.y(), 0.0, kTol);
  const auto one = w.perceive(0);
  EXPECT_EQ(one.agents.size(), out[0].agents.size());
}

TEST(Construction, RejectsBadInputsNamingTheField) {
  EXPECT_THROW(IndoorWorld(Map("e"), kThesis, {1, 2}, {{0, 0}}), std::invalid_argument);
  EXPECT_THROW(IndoorWorld(Map("e"), kThesis, {1, 1}, {{0, 0}, {1, 1}}), std::invalid_argument);
  agent::IndoorParams bad = kThesis;
  bad.u_max = -1.0;
  try {
    IndoorWorld(Map("e"), bad, {1}, {{0, 0}});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("u_max"), std::string::npos);
  }
  EXPECT_THROW(IndoorWorld(Map("e"), kThesis, {1}, {{NAN, 0}}), std::invalid_argument);
  IndoorWorld ok(Map("e"), kThesis, {1}, {{0, 0}});
  EXPECT_THROW(ok.step({}), std::invalid_argument);
}

// ---- report range of the perceptions (what the agents consume: N_i(G_n), 5.11-5.12) ----

TEST(ReportRange, DefaultIsDnAndRowsStopThere) {
  const double kBeyondDn = 0.5 * (kThesis.d_n + kThesis.d_s);  // m, sensed (within d_s) but not in G_n
  IndoorWorld w(Map("empty"), kThesis, {1, 2, 3}, {{0.0, 0.0}, {0.8, 0.0}, {-kBeyondDn, 0.0}});
  EXPECT_EQ(w.report_range(), kThesis.d_n);
  std::vector<core::Perception> out;
  w.perceive_all(out);
  ASSERT_EQ(out[0].agents.size(), 1u);  // 3 is sensed by 1 (5.7-5.8) but beyond d_n
  EXPECT_EQ(out[0].agents[0].id, 2u);
  EXPECT_TRUE(w.sensor().agent_sensed(w.positions()[0], w.positions()[2]));
  EXPECT_EQ(w.perceive(0).agents.size(), 1u);
}

TEST(ReportRange, DsGivesEverySensedAgent) {
  const double kBeyondDn = 0.5 * (kThesis.d_n + kThesis.d_s);
  IndoorWorld w(Map("empty"), kThesis, {1, 2, 3}, {{0.0, 0.0}, {0.8, 0.0}, {-kBeyondDn, 0.0}}, kThesis.d_s);
  std::vector<core::Perception> out;
  w.perceive_all(out);
  ASSERT_EQ(out[0].agents.size(), 2u);
  EXPECT_EQ(out[0].agents[1].id, 3u);
}

TEST(ReportRange, OutsideDnDsIsRejectedNamingTheField) {
  for (double bad : {0.5 * kThesis.d_n, 1.01 * kThesis.d_s, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      IndoorWorld(Map("e"), kThesis, {1}, {{0, 0}}, bad);
      ADD_FAILURE() << "expected std::invalid_argument for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("report_range"), std::string::npos);
    }
  }
}

// ---- metrics and success monitor ----

TEST(Metrics, ConnectedChainAndItsNumbers) {
  // Chain 1 - 2 - 3 spaced 0.8 m (<= d_n): connected, 2 edges, mean degree 4/3.
  IndoorWorld w(Map("empty"), kThesis, {1, 2, 3}, {{0, 0}, {0.8, 0}, {1.6, 0}});
  const auto m = measure(w);
  EXPECT_TRUE(m.gn_connected);
  EXPECT_EQ(m.gn_edges, 2u);
  EXPECT_NEAR(m.mean_neighbour_distance, 0.8, kTol);
  EXPECT_NEAR(m.mean_neighbours, 4.0 / 3.0, kTol);
  EXPECT_NEAR(m.min_pair_distance, 0.8, kTol);
  EXPECT_FALSE(std::isfinite(m.min_wall_distance));
}

TEST(Metrics, WallCutsGnEvenWithinDn) {
  Map m("wall");
  m.add_segment({0.4, -1.0}, {0.4, 1.0});
  IndoorWorld w(m, kThesis, {1, 2}, {{0, 0}, {0.8, 0}});
  const auto t = measure(w);
  EXPECT_FALSE(t.gn_connected);
  EXPECT_EQ(t.gn_components, 2u);
  EXPECT_NEAR(t.min_wall_distance, 0.4, kTol);
}

TEST(Metrics, FromThePerceptionPassEqualMeasuringAgain) {
  // A walled 12 m x 12 m room with inner walls, 300 agents at random, some dead: the metrics
  // from the tick's perception pass equal the ones measure(world) computes on its own.
  Map m("room");
  m.add_polygon({{0.0, 0.0}, {12.0, 0.0}, {12.0, 12.0}, {0.0, 12.0}});
  m.add_segment({4.0, 2.0}, {4.0, 9.0});
  m.add_segment({7.0, 5.0}, {11.0, 5.0});
  m.set_goal(Box{{9.0, 0.0}, {12.0, 4.0}});
  constexpr int kAgents = 300, kSeeds = 5;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937_64 rng(seed + 11);
    std::uniform_real_distribution<double> u(0.2, 11.8);
    std::vector<core::AgentId> ids;
    std::vector<Vec2> r;
    for (int i = 0; i < kAgents; ++i) {
      ids.push_back(static_cast<core::AgentId>(seed % 2 ? 2 * kAgents - i : i + 1));
      r.emplace_back(u(rng), u(rng));
    }
    IndoorWorld w(m, kThesis, ids, r);
    for (std::size_t i = 0; i < w.size(); i += 17) w.set_alive(i, false);
    std::vector<std::pair<std::size_t, std::size_t>> e_ref, e_pass;
    const IndoorTickMetrics ref = measure(w, &e_ref);
    std::vector<core::Perception> perc;
    SensingSummary summary;
    summary.edge_radius = kThesis.d_n;
    w.perceive_all(perc, &summary, nullptr);
    const IndoorTickMetrics got = measure(w, perc, summary, &e_pass);
    EXPECT_EQ(e_pass, e_ref);
    EXPECT_EQ(got.alive, ref.alive);
    EXPECT_EQ(got.gn_connected, ref.gn_connected);
    EXPECT_EQ(got.gn_components, ref.gn_components);
    EXPECT_EQ(got.gn_edges, ref.gn_edges);
    EXPECT_EQ(got.min_pair_distance, ref.min_pair_distance);
    EXPECT_EQ(got.closest_a, ref.closest_a);
    EXPECT_EQ(got.closest_b, ref.closest_b);
    EXPECT_EQ(got.min_wall_distance, ref.min_wall_distance);
    EXPECT_EQ(got.closest_to_wall, ref.closest_to_wall);
    EXPECT_EQ(got.mean_neighbour_distance, ref.mean_neighbour_distance);
    EXPECT_EQ(got.mean_neighbours, ref.mean_neighbours);
    EXPECT_EQ(got.in_goal, ref.in_goal);
  }
}

TEST(Metrics, FromThePerceptionPassFarFromEveryWallMeasuresTheWalls) {
  // No agent within d_s of a wall: the pass senses no wall point, the distance is still exact.
  Map m("far wall");
  m.add_segment({10.0, -5.0}, {10.0, 5.0});
  IndoorWorld w(m, kThesis, {1, 2}, {{0.0, 0.0}, {0.8, 0.0}});
  std::vector<core::Perception> perc;
  SensingSummary summary;
  summary.edge_radius = kThesis.d_n;
  w.perceive_all(perc, &summary, nullptr);
  const auto got = measure(w, perc, summary);
  EXPECT_NEAR(got.min_wall_distance, 9.2, kTol);
  EXPECT_EQ(got.closest_to_wall, 2u);
}

TEST(Metrics, FromThePerceptionPassWithNoPairWithinDnFindsTheClosestPairWithinDs) {
  // A sparse swarm (every pair beyond d_n, some within d_s): the rows stop at d_n, the closest
  // pair still equals measure(world)'s.
  constexpr double kGap = 1.4;  // m, in (d_n, d_s)
  IndoorWorld w(Map("empty"), kThesis, {5, 6, 7, 8}, {{0.0, 0.0}, {3.0 * kGap, 0.1}, {kGap, 0.05}, {2.0 * kGap, 0.0}});
  std::vector<core::Perception> perc;
  SensingSummary summary;
  summary.edge_radius = kThesis.d_n;
  w.perceive_all(perc, &summary, nullptr);
  const auto got = measure(w, perc, summary);
  const auto ref = measure(w);
  EXPECT_EQ(got.gn_edges, 0u);
  EXPECT_EQ(got.min_pair_distance, ref.min_pair_distance);
  EXPECT_EQ(got.closest_a, ref.closest_a);
  EXPECT_EQ(got.closest_b, ref.closest_b);
  EXPECT_LT(got.min_pair_distance, kThesis.d_s);
}

TEST(Metrics, FromThePerceptionPassRejectsAnotherEdgeRadius) {
  IndoorWorld w(Map("empty"), kThesis, {1, 2}, {{0.0, 0.0}, {0.8, 0.0}});
  std::vector<core::Perception> perc;
  SensingSummary summary;
  summary.edge_radius = kThesis.d_s;  // not d_n: these edges are not G_n
  w.perceive_all(perc, &summary, nullptr);
  EXPECT_THROW(measure(w, perc, summary), std::invalid_argument);
}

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

TEST(WallContacts, ChunkedStepGivesTheSameReport) {
  // 200 agents in a walled room, random inputs for a few steps: contacts and crossings happen, and
  // the chunked checks report exactly what the serial ones do.
  Map m("room");
  m.add_polygon({{0.0, 0.0}, {6.0, 0.0}, {6.0, 6.0}, {0.0, 6.0}});
  m.add_segment({3.0, 1.0}, {3.0, 5.0});
  constexpr int kAgents = 200, kSteps = 8;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.05, 5.95), du(-0.02, 0.02);
  std::vector<core::AgentId> ids;
  std::vector<Vec2> r;
  for (int i = 0; i < kAgents; ++i) {
    ids.push_back(static_cast<core::AgentId>(i + 1));
    r.emplace_back(u(rng), u(rng));
  }
  IndoorWorld serial(m, kThesis, ids, r), chunked(m, kThesis, ids, r);
  ReverseChunks par(3);
  std::size_t contacts = 0;
  for (int k = 0; k < kSteps; ++k) {
    std::vector<Vec2> in(kAgents);
    for (auto& v : in) v = Vec2(du(rng), du(rng));
    const StepReport a = serial.step(in), b = chunked.step(in, &par);
    ASSERT_EQ(a.wall_contacts.size(), b.wall_contacts.size());
    for (std::size_t c = 0; c < a.wall_contacts.size(); ++c) {
      EXPECT_EQ(a.wall_contacts[c].id, b.wall_contacts[c].id);
      EXPECT_EQ(a.wall_contacts[c].distance, b.wall_contacts[c].distance);
      EXPECT_EQ(a.wall_contacts[c].crossed, b.wall_contacts[c].crossed);
    }
    EXPECT_EQ(a.collisions.size(), b.collisions.size());
    contacts += a.wall_contacts.size();
  }
  EXPECT_GT(contacts, 0u);  // the case is exercised
  EXPECT_EQ(serial.positions(), chunked.positions());
}

TEST(Collisions, ChunkedStepReportsTheSamePairsAndInputCounts) {
  // 300 agents packed in a 4 m x 4 m room (~0.05 m^2 each): many pairs closer than d_c, some inputs
  // above u_max and some non-finite; the chunked step reports exactly what the serial one does.
  const Map m("open");
  constexpr int kAgents = 300, kSteps = 5;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 4.0), du(-0.04, 0.04);
  std::vector<core::AgentId> ids;
  std::vector<Vec2> r;
  for (int i = 0; i < kAgents; ++i) {
    ids.push_back(static_cast<core::AgentId>(kAgents - i));  // ids not ascending with the index
    r.emplace_back(u(rng), u(rng));
  }
  IndoorWorld serial(m, kThesis, ids, r), chunked(m, kThesis, ids, r);
  serial.set_alive(7, false);
  chunked.set_alive(7, false);
  ReverseChunks par(4);
  std::size_t collisions = 0, clamped = 0;
  for (int k = 0; k < kSteps; ++k) {
    std::vector<Vec2> in(kAgents);
    for (auto& v : in) v = Vec2(du(rng), du(rng));
    in[3] = Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0);
    const StepReport a = serial.step(in), b = chunked.step(in, &par, nullptr);
    ASSERT_EQ(a.collisions.size(), b.collisions.size());
    for (std::size_t c = 0; c < a.collisions.size(); ++c) {
      EXPECT_EQ(a.collisions[c].a, b.collisions[c].a);
      EXPECT_EQ(a.collisions[c].b, b.collisions[c].b);
      EXPECT_EQ(a.collisions[c].distance, b.collisions[c].distance);
    }
    EXPECT_EQ(a.clamped_inputs, b.clamped_inputs);
    EXPECT_EQ(a.rejected_inputs, b.rejected_inputs);
    collisions += a.collisions.size();
    clamped += a.clamped_inputs;
  }
  EXPECT_GT(collisions, 0u);  // the case is exercised
  EXPECT_GT(clamped, 0u);
  EXPECT_EQ(serial.positions(), chunked.positions());
  EXPECT_EQ(serial.collision_count(), chunked.collision_count());
}

TEST(Metrics, ChunkedComponentCountEqualsTheSerialOne) {
  // Random graphs on 500 nodes (some dead), edges sorted as a perception pass gives them: the
  // chunked union-find counts the same components for several chunkings.
  constexpr std::size_t kNodes = 500;
  std::mt19937_64 rng(13);
  for (int g = 0; g < 20; ++g) {
    std::vector<char> alive(kNodes, 1);
    for (std::size_t i = 0; i < kNodes; i += 11) alive[i] = 0;
    std::uniform_int_distribution<std::size_t> span(1, g % 2 == 0 ? 8 : 400), node(0, kNodes - 1);
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    const std::size_t m = 150 + 40 * static_cast<std::size_t>(g);
    for (std::size_t e = 0; e < m; ++e) {
      const std::size_t i = node(rng), j = std::min(kNodes - 1, i + span(rng));
      if (i != j && alive[i] && alive[j]) edges.emplace_back(i, j);
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    const std::size_t expected = count_components(kNodes, edges, &alive);
    for (int chunks : {2, 3, 16}) {
      ReverseChunks par(chunks);
      EXPECT_EQ(count_components(kNodes, edges, &alive, &par), expected)
          << "graph " << g << ", " << chunks << " chunks";
    }
  }
}

TEST(Metrics, ChunkedMetricsFromThePassEqualTheSerialOnes) {
  // 400 agents in a walled room whose east half is the goal: the chunked scan finds the same
  // closest-to-wall agent, wall distance, goal count and components as the serial one.
  Map m("room");
  m.add_polygon({{0.0, 0.0}, {12.0, 0.0}, {12.0, 12.0}, {0.0, 12.0}});
  m.add_segment({6.0, 2.0}, {6.0, 10.0});
  m.set_goal(Box{{7.0, 0.0}, {12.0, 12.0}});
  constexpr int kAgents = 400;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.2, 11.8);
  std::vector<core::AgentId> ids;
  std::vector<Vec2> r;
  for (int i = 0; i < kAgents; ++i) {
    ids.push_back(static_cast<core::AgentId>(i + 1));
    r.emplace_back(u(rng), u(rng));
  }
  IndoorWorld w(m, kThesis, ids, r);
  w.set_alive(11, false);
  std::vector<core::Perception> perc;
  SensingSummary summary;
  summary.edge_radius = kThesis.d_n;
  w.perceive_all(perc, &summary, nullptr);
  const IndoorTickMetrics a = measure(w, perc, summary);
  ReverseChunks par(5);
  const IndoorTickMetrics b = measure(w, perc, summary, &par);
  EXPECT_GT(a.in_goal, 0u);  // the goal count is exercised
  EXPECT_EQ(a.in_goal, b.in_goal);
  EXPECT_EQ(a.min_wall_distance, b.min_wall_distance);
  EXPECT_EQ(a.closest_to_wall, b.closest_to_wall);
  EXPECT_EQ(a.gn_components, b.gn_components);
  EXPECT_EQ(a.gn_edges, b.gn_edges);
  EXPECT_EQ(a.mean_neighbour_distance, b.mean_neighbour_distance);
  EXPECT_EQ(a.min_pair_distance, b.min_pair_distance);
}

Map goal_map() {
  Map m("goal");
  m.set_goal(Box{{10.0, -5.0}, {20.0, 5.0}});
  return m;
}

TEST(Monitor, SuccessWhenEveryAgentPassedTheEnd) {
  IndoorWorld w(goal_map(), kThesis, {1, 2}, {{9.99, 0.0}, {9.99, 0.8}});
  IndoorMonitor mon(10.0);
  mon.observe(w);
  EXPECT_FALSE(mon.done());
  w.step({Vec2(0.02, 0.0), Vec2(0.0, 0.0)});
  mon.observe(w);
  EXPECT_FALSE(mon.done());
  EXPECT_EQ(mon.outcome().passed, 1u);
  w.step({Vec2(0.0, 0.0), Vec2(0.02, 0.0)});
  mon.observe(w);
  EXPECT_TRUE(mon.done());
  EXPECT_TRUE(mon.outcome().success);
  EXPECT_EQ(mon.outcome().success_tick, 2u);
}

TEST(Monitor, DisconnectionFailsWithItsTick) {
  IndoorWorld w(goal_map(), kThesis, {1, 2}, {{0.0, 0.0}, {0.99, 0.0}});
  IndoorMonitor mon(10.0);
  mon.observe(w);
  w.step({Vec2(0.0, 0.0), Vec2(0.02, 0.0)});  // 1.01 m > d_n
  mon.observe(w);
  ASSERT_TRUE(mon.done());
  EXPECT_FALSE(mon.outcome().success);
  EXPECT_EQ(mon.outcome().cause, IndoorFailure::Disconnected);
  EXPECT_EQ(mon.outcome().failure_tick, 1u);
  EXPECT_STREQ(to_string(mon.outcome().cause), "disconnected");
}

TEST(Monitor, CollisionFails) {
  IndoorWorld w(goal_map(), kThesis, {1, 2}, {{0.0, 0.0}, {0.29, 0.0}});
  IndoorMonitor mon(10.0);
  mon.observe(w);
  EXPECT_EQ(mon.outcome().cause, IndoorFailure::Collision);
  EXPECT_EQ(mon.outcome().failure_tick, 0u);
}

TEST(Monitor, WallCrossingFails) {
  Map m = goal_map();
  m.add_segment({0.5, -1.0}, {0.5, 1.0});
  agent::IndoorParams p = kThesis;
  p.d_o = 0.0;
  IndoorWorld w(m, p, {1}, {{0.49, 0.0}});
  IndoorMonitor mon(10.0);
  mon.observe(w);
  EXPECT_FALSE(mon.done());
  w.step({Vec2(0.02, 0.0)});
  mon.observe(w);
  EXPECT_EQ(mon.outcome().cause, IndoorFailure::WallContact);
}

TEST(Monitor, TimeLimitFails) {
  IndoorWorld w(goal_map(), kThesis, {1}, {{0.0, 0.0}});
  constexpr double kLimit = 0.045;  // reached at tick 5 (t = 0.05 s with Ts = 0.01 s)
  IndoorMonitor mon(kLimit);
  mon.observe(w);
  for (int k = 0; k < 10 && !mon.done(); ++k) {
    w.step({Vec2(0.0, 0.0)});
    mon.observe(w);
  }
  EXPECT_EQ(mon.outcome().cause, IndoorFailure::TimeLimit);
  EXPECT_EQ(mon.outcome().failure_tick, 5u);
}

TEST(Monitor, RejectsBadTimeLimit) {
  EXPECT_THROW(IndoorMonitor(0.0), std::invalid_argument);
  EXPECT_THROW(IndoorMonitor(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace swarmnav::sim
