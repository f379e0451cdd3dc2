// Random eligible initial states (thesis 5.4): connected G_n, no pair closer than d_c + 2 u_sat (so
// no admissible first step can break (5.2)), inside the start area, reproducible from a seed, the
// leader anywhere in the swarm.
#include "swarmnav/sim/random_init.hpp"

#include "swarmnav/sim/indoor_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

const agent::IndoorParams kThesis{};          // Table 5.1
constexpr std::size_t kCorridorAgents = 30;   // Fig. 5.13
constexpr std::size_t kBuildingAgents = 100;  // 5.4, third test

void expect_eligible(const Map& m, const std::vector<Vec2>& r, std::size_t n) {
  ASSERT_EQ(r.size(), n);
  for (const auto& p : r) EXPECT_TRUE(m.start_area()->contains(p));
  EXPECT_TRUE(eligible_initial_state(m, r, kThesis));
  // Independently of eligible_initial_state: through the world's own metrics.
  std::vector<core::AgentId> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back(static_cast<core::AgentId>(i + 1));
  IndoorWorld w(m, kThesis, ids, r);
  const auto t = measure(w);
  EXPECT_TRUE(t.gn_connected);
  EXPECT_GE(t.min_pair_distance, kThesis.d_c + 2.0 * kThesis.u_sat);  // default pair margin
  EXPECT_GE(t.min_wall_distance, kThesis.d_o);
}

TEST(RandomInit, CorridorStartAreasHoldThirtyEligibleAgents) {
  constexpr std::uint64_t kSeeds = 10;
  for (double width : {0.5, 0.9}) {
    const Map straight = corridor_straight(width), ell = corridor_L(width);
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      expect_eligible(straight, random_initial_positions(straight, kCorridorAgents, kThesis, seed), kCorridorAgents);
      expect_eligible(ell, random_initial_positions(ell, kCorridorAgents, kThesis, seed), kCorridorAgents);
    }
  }
}

TEST(RandomInit, BuildingStartAreaHoldsAHundredEligibleAgents) {
  const Map m = building();
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    expect_eligible(m, random_initial_positions(m, kBuildingAgents, kThesis, seed), kBuildingAgents);
}

TEST(RandomInit, SameSeedSameStateOtherSeedOtherState) {
  const Map m = corridor_straight(0.7);
  const auto a = random_initial_positions(m, kCorridorAgents, kThesis, 42);
  const auto b = random_initial_positions(m, kCorridorAgents, kThesis, 42);
  const auto c = random_initial_positions(m, kCorridorAgents, kThesis, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RandomInit, LeaderIsAnywhereInTheSwarm) {
  // The leader is the last agent (index N-1). Over many seeds its rank along the path direction
  // (x) among the N agents must take many values, front and back included.
  constexpr std::size_t kN = 10;
  constexpr std::uint64_t kSeeds = 200;
  const Map m = corridor_straight(0.9);
  std::set<std::size_t> ranks;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const auto r = random_initial_positions(m, kN, kThesis, seed);
    std::size_t ahead = 0;
    for (std::size_t i = 0; i + 1 < kN; ++i) ahead += r[i].x() > r[kN - 1].x() ? 1 : 0;
    ranks.insert(ahead);
  }
  EXPECT_TRUE(ranks.count(0));       // leader at the front
  EXPECT_TRUE(ranks.count(kN - 1));  // leader at the back
  EXPECT_GE(ranks.size(), kN - 2);
}

TEST(RandomInit, ImpossibleRequestFailsWithAClearError) {
  const Map m = corridor_straight(0.9);
  RandomInitOptions few;
  few.max_tries_per_agent = 200;
  few.max_restarts = 1;
  const Box tiny{{-2.0, -0.5}, {-1.0, 0.5}};  // 1 m^2 cannot hold 100 agents 0.3 m apart
  try {
    random_initial_positions(m, tiny, 100, kThesis, 1, few);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no eligible initial state of 100 agents"), std::string::npos);
  }
}

TEST(RandomInit, RejectsBadArguments) {
  const Map m = corridor_straight(0.9);
  EXPECT_THROW(random_initial_positions(m, 0, kThesis, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_positions(m, Box{{0, 0}, {0, 1}}, 5, kThesis, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_positions(Map("no area"), 5, kThesis, 1), std::invalid_argument);
}

TEST(RandomInit, NoAdmissibleFirstStepBreaksTheCollisionCondition) {
  // Property: from a default draw, every pair is >= d_c + 2 u_sat apart, so for any inputs with
  // |u_i| <= u_sat (5.30) the state r(1) = r(0) + u(0) (5.1) keeps |r_i - r_j| >= d_c (5.2). The worst
  // inputs move each agent of the closest pair straight at the other.
  const Map m = building();
  constexpr std::uint64_t kSeeds = 10;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    auto r = random_initial_positions(m, kBuildingAgents, kThesis, seed);
    std::size_t a = 0, b = 1;
    double best = INFINITY;
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = i + 1; j < r.size(); ++j)
        if ((r[i] - r[j]).norm() < best) {
          best = (r[i] - r[j]).norm();
          a = i;
          b = j;
        }
    const Vec2 towards = (r[b] - r[a]).normalized();
    r[a] += kThesis.u_sat * towards;
    r[b] -= kThesis.u_sat * towards;
    EXPECT_GE((r[a] - r[b]).norm(), kThesis.d_c - 1e-12) << "seed " << seed;
  }
}

TEST(RandomInit, ZeroPairMarginAllowsPairsDownToTheCollisionDistance) {
  // With pair_margin = 0 the only spacing rule is (5.2) itself: over many dense draws some pair
  // comes closer than d_c + 2 u_sat, none closer than d_c; eligible_initial_state agrees per margin.
  const Map m = building();
  RandomInitOptions bare;
  bare.pair_margin = 0.0;
  constexpr std::uint64_t kSeeds = 5;
  bool some_tight = false;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const auto r = random_initial_positions(m, kBuildingAgents, kThesis, seed, bare);
    EXPECT_TRUE(eligible_initial_state(m, r, kThesis, -1.0, 0.0));
    double best = INFINITY;
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = i + 1; j < r.size(); ++j) best = std::min(best, (r[i] - r[j]).norm());
    EXPECT_GE(best, kThesis.d_c);
    if (best < kThesis.d_c + 2.0 * kThesis.u_sat) {
      some_tight = true;
      EXPECT_FALSE(eligible_initial_state(m, r, kThesis));  // default margin rejects it
    }
  }
  EXPECT_TRUE(some_tight);
}

TEST(RandomInit, RejectsNonFinitePairMargin) {
  const Map m = corridor_straight(0.9);
  RandomInitOptions bad;
  bad.pair_margin = NAN;
  EXPECT_THROW(random_initial_positions(m, 5, kThesis, 1, bad), std::invalid_argument);
}

TEST(RandomInit, SingleAgentIsEligible) {
  const Map m = corridor_L(0.6);
  const auto r = random_initial_positions(m, 1, kThesis, 9);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(m.start_area()->contains(r[0]));
}

}  // namespace
}  // namespace swarmnav::sim
