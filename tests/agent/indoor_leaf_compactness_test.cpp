// Leaf compactness (agent::IndoorParams::leaf_compactness): with Attract a follower whose G_sigma has
// one neighbour j (a leaf) keeps only the attractive part of the compactness term (5.40), so it
// follows j closer; every other follower, and a leaf beyond the compactness set point, is unchanged.
// Also the scenario key and the L-corridor run where the thesis' law loses its tail agent.
#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace sa = swarmnav::agent;
namespace sc = swarmnav::scenario;
using sa::Vec2;
using swarmnav::core::AgentId;
using swarmnav::core::Perception;

namespace {

constexpr std::size_t kSwarm = 10;
constexpr AgentId kSelf = 1, kJ = 2, kM = 3;
constexpr std::int32_t kNeighbourRank = 3;  // below the follower's initial N - 1: j is its surrogate

sa::IndoorParams with(sa::LeafCompactness l) {
  sa::IndoorParams p;
  p.leaf_compactness = l;
  return p;
}

Perception leaf_at(double z) {
  Perception p;
  p.id = kSelf;
  p.agents.push_back({kJ, Vec2(z, 0.0)});
  return p;
}

// Input of a fresh follower (no wall) whose perception is p, every neighbour at kNeighbourRank.
Vec2 input(const Perception& p, sa::LeafCompactness l) {
  sa::IndoorFollower f(with(l), kSwarm);
  const std::vector<std::int32_t> ranks(p.agents.size(), kNeighbourRank);
  return f.step(p, ranks).u;
}

// The compactness set point d_c + alpha_com (d_n - d_c) of (5.40): 0.86 m with Table 5.1.
double set_point(const sa::IndoorParams& p) { return p.d_c + p.alpha_com * (p.d_n - p.d_c); }

// The distance at which a leaf's input along its link changes sign (scanned from d_c outwards).
double leaf_equilibrium(sa::LeafCompactness l) {
  const sa::IndoorParams p = with(l);
  constexpr double kStep = 0.001;  // m
  for (double z = p.d_c + kStep; z < p.d_n; z += kStep)
    if (input(leaf_at(z), l).x() > 0.0) return z;
  return p.d_n;
}

}  // namespace

TEST(LeafCompactness, DefaultIsAttract) {
  EXPECT_EQ(sa::IndoorParams{}.leaf_compactness, sa::LeafCompactness::Attract);
  EXPECT_STREQ(sa::to_string(sa::LeafCompactness::Attract), "attract");
  EXPECT_STREQ(sa::to_string(sa::LeafCompactness::Thesis), "thesis");
}

// At 0.5 m the printed (5.40) pushes a leaf away from j (compactness repulsion + collision term beat
// the traction K_led z); without the repulsive compactness the traction wins and it closes in.
TEST(LeafCompactness, LeafClosesInWhereThePrintedLawBacksOff) {
  constexpr double kZ = 0.5;  // m, between d_c and l_c
  EXPECT_LT(input(leaf_at(kZ), sa::LeafCompactness::Thesis).x(), 0.0);
  EXPECT_GT(input(leaf_at(kZ), sa::LeafCompactness::Attract).x(), 0.0);
}

// Where the along-link terms of (5.31) cancel for a leaf, K_led z + psi_col + psi_con + psi_com = 0
// (only the attractive part of psi_com with Attract), by bisection on the psi functions.
double rest_from_psi(sa::LeafCompactness l) {
  const sa::IndoorParams p = with(l);
  auto f = [&](double z) {
    const double com = sa::psi_com(z, p);
    return sa::psi_led(z, p) + sa::psi_col(z, p) + sa::psi_con(z, p) +
           (l == sa::LeafCompactness::Attract ? std::max(0.0, com) : com);
  };
  double lo = p.d_c, hi = p.d_n;  // f(d_c) < 0 < f(d_n)
  for (int k = 0; k < 60; ++k) (f(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

// The leaf's resting distance from the follower's step matches the psi balance: 0.655 m with the
// printed law; with Attract where traction meets the collision term, still clear of d_c and well
// below the printed one.
TEST(LeafCompactness, LeafRestsCloserButClearOfTheCollisionDistance) {
  const sa::IndoorParams p;
  constexpr double kTol = 0.002;            // m, the scan's step is 0.001 m
  constexpr double kCollisionMargin = 0.1;  // m beyond d_c
  const double thesis = leaf_equilibrium(sa::LeafCompactness::Thesis);
  const double attract = leaf_equilibrium(sa::LeafCompactness::Attract);
  EXPECT_NEAR(thesis, rest_from_psi(sa::LeafCompactness::Thesis), kTol);
  EXPECT_NEAR(attract, rest_from_psi(sa::LeafCompactness::Attract), kTol);
  EXPECT_GT(attract, p.d_c + kCollisionMargin);
  EXPECT_LT(attract, thesis - kCollisionMargin);
}

// Beyond the set point compactness attracts in both modes: the same input.
TEST(LeafCompactness, LeafBeyondTheSetPointIsUnchanged) {
  const double z = set_point(sa::IndoorParams{}) + 0.05;
  const Vec2 thesis = input(leaf_at(z), sa::LeafCompactness::Thesis);
  const Vec2 attract = input(leaf_at(z), sa::LeafCompactness::Attract);
  EXPECT_EQ(thesis, attract);
}

// A follower with two G_sigma neighbours is not a leaf: the same input in both modes.
TEST(LeafCompactness, FollowerWithTwoNeighboursIsUnchanged) {
  Perception p = leaf_at(0.5);
  p.agents.push_back({kM, Vec2(0.0, 0.6)});  // |r_m| > |r_j|: not a witness against (i, j), both kept
  const Vec2 thesis = input(p, sa::LeafCompactness::Thesis);
  const Vec2 attract = input(p, sa::LeafCompactness::Attract);
  ASSERT_GT(thesis.norm(), 0.0);
  EXPECT_EQ(thesis, attract);
}

TEST(LeafCompactnessScenario, KeyIsReadAndWrittenBack) {
  const auto s = sc::load_scenario_text("mode: indoor\nindoor:\n  leaf_compactness: thesis\n", "thesis.yaml");
  EXPECT_EQ(s.indoor.leaf_compactness, sa::LeafCompactness::Thesis);
  const auto back = sc::load_scenario_text(sc::to_yaml(s), "back.yaml");
  EXPECT_EQ(back.indoor.leaf_compactness, sa::LeafCompactness::Thesis);
  EXPECT_EQ(back, s);
}

TEST(LeafCompactnessScenario, UnknownValueNamesTheKey) {
  try {
    sc::load_scenario_text("mode: indoor\nindoor:\n  leaf_compactness: repel\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "indoor.leaf_compactness");
    EXPECT_NE(std::string(e.what()).find("repel"), std::string::npos) << e.what();
  }
}

// L corridor, w = 0.8 m, seed 11 (Fig. 5.13 study): with the printed law the swarm's last agent,
// alone behind the inner corner, loses line of sight to its one neighbour round the corner
// (docs/FIDELITY.md "Leaf compactness"); following it closer, the whole swarm arrives.
TEST(LeafCompactnessRun, LCorridorTailAgentStaysConnected) {
  constexpr double kWidth = 0.8;  // m
  constexpr std::uint64_t kSeed = 11;
  auto run = [](sa::LeafCompactness l) {
    auto s = sc::default_indoor_corridor("L", kWidth, 30, kSeed);
    s.indoor.leaf_compactness = l;
    swarmnav::sim::IndoorRunOptions o;
    o.record_every = 0;
    o.threads = 1;
    return swarmnav::sim::run_indoor(swarmnav::scenario::indoor_sim_config(s), o);
  };
  const auto thesis = run(sa::LeafCompactness::Thesis);
  const auto attract = run(sa::LeafCompactness::Attract);
  EXPECT_FALSE(thesis.success);
  EXPECT_EQ(thesis.failure_cause, "disconnected") << thesis.failure_detail;
  EXPECT_TRUE(attract.success) << attract.failure_cause << ": " << attract.failure_detail;
}
