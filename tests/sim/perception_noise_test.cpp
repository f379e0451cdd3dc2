// Indoor perception noise (sim/perception_noise.hpp): what is kept, what is drawn, and that the
// sensor applies it to every perception path alike while sensing itself stays exact.
#include "swarmnav/sim/perception_noise.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace {
using namespace swarmnav::sim;
using swarmnav::core::Perception;
using swarmnav::core::SensedAgent;
using ::testing::HasSubstr;

constexpr std::uint64_t kSeed = 7;
constexpr int kDraws = 20000;             // perceptions drawn for the statistical tests
constexpr double kSigma = 0.05;           // m
constexpr double kMiss = 0.2;             // probability
constexpr double kRateTolerance = 0.02;   // > 4 standard errors of a rate from kDraws draws
constexpr double kSigmaTolerance = 0.05;  // relative, > 6 standard errors of a std-dev from kDraws

Perception row(std::uint32_t id, std::uint64_t tick, int neighbours) {
  Perception p;
  p.id = id;
  p.tick = tick;
  for (int j = 0; j < neighbours; ++j) p.agents.push_back({static_cast<std::uint32_t>(100 + j), Vec2(0.5 + j, -0.25)});
  p.has_obstacle = true;
  p.obstacle_rel = Vec2(0.3, 0.4);
  return p;
}

PerceptionNoiseParams sigma_only(double s) {
  PerceptionNoiseParams p;
  p.relative.sigma = Vec3(s, s, 0.0);
  p.obstacle.sigma = Vec3(s, s, 0.0);
  return p;
}

TEST(PerceptionNoise, NoNoiseLeavesThePerceptionAsItIs) {
  const PerceptionNoise n(PerceptionNoiseParams{}, kSeed);
  Perception p = row(1, 3, 4);
  const Perception before = p;
  n.apply(p, nullptr);
  ASSERT_EQ(p.agents.size(), before.agents.size());
  for (std::size_t k = 0; k < p.agents.size(); ++k) EXPECT_EQ(p.agents[k].r_rel, before.agents[k].r_rel);
  EXPECT_EQ(p.obstacle_rel, before.obstacle_rel);
}

TEST(PerceptionNoise, SameSeedAgentAndTickDrawTheSameErrors) {
  PerceptionNoiseParams par = sigma_only(kSigma);
  par.miss = kMiss;
  const PerceptionNoise a(par, kSeed), b(par, kSeed), other(par, kSeed + 1);
  Perception pa = row(1, 9, 6), pb = row(1, 9, 6), po = row(1, 9, 6);
  a.apply(pa, nullptr), b.apply(pb, nullptr), other.apply(po, nullptr);
  ASSERT_EQ(pa.agents.size(), pb.agents.size());
  for (std::size_t k = 0; k < pa.agents.size(); ++k) EXPECT_EQ(pa.agents[k].r_rel, pb.agents[k].r_rel);
  EXPECT_EQ(pa.obstacle_rel, pb.obstacle_rel);
  EXPECT_NE(pa.obstacle_rel, po.obstacle_rel);
}

TEST(PerceptionNoise, RelativeErrorHasTheGivenSigmaAndNoMean) {
  const PerceptionNoise n(sigma_only(kSigma), kSeed);
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < kDraws; ++k) {
    Perception p = row(2, static_cast<std::uint64_t>(k), 1);
    const double truth = p.agents[0].r_rel.x();
    n.apply(p, nullptr);
    const double e = p.agents[0].r_rel.x() - truth;
    sum += e, sum2 += e * e;
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum2 / kDraws - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * kSigma / std::sqrt(kDraws));
  EXPECT_NEAR(sd, kSigma, kSigmaTolerance * kSigma);
}

TEST(PerceptionNoise, MissRateIsTheGivenProbability) {
  PerceptionNoiseParams par;
  par.miss = kMiss;
  const PerceptionNoise n(par, kSeed);
  constexpr int kNeighbours = 5;
  long kept = 0;
  for (int k = 0; k < kDraws / kNeighbours; ++k) {
    Perception p = row(3, static_cast<std::uint64_t>(k), kNeighbours);
    n.apply(p, nullptr);
    kept += static_cast<long>(p.agents.size());
  }
  EXPECT_NEAR(1.0 - static_cast<double>(kept) / (kDraws / kNeighbours * kNeighbours), kMiss, kRateTolerance);
}

TEST(PerceptionNoise, SensedIndicesStayAlignedWithTheKeptAgents) {
  PerceptionNoiseParams par;
  par.miss = 0.5;
  const PerceptionNoise n(par, kSeed);
  for (std::uint64_t k = 0; k < 50; ++k) {
    Perception p = row(4, k, 8);
    std::vector<std::uint32_t> sensed;
    for (const SensedAgent& a : p.agents) sensed.push_back(a.id - 100);  // index j of agent 100 + j
    n.apply(p, &sensed);
    ASSERT_EQ(sensed.size(), p.agents.size());
    for (std::size_t q = 0; q < sensed.size(); ++q) EXPECT_EQ(sensed[q], p.agents[q].id - 100);
    for (std::size_t q = 1; q < p.agents.size(); ++q) EXPECT_LT(p.agents[q - 1].id, p.agents[q].id);  // order kept
  }
}

TEST(PerceptionNoise, BadParametersNameTheField) {
  PerceptionNoiseParams miss;
  miss.miss = 1.0;
  EXPECT_THROW(PerceptionNoise(miss, kSeed), std::invalid_argument);
  PerceptionNoiseParams sigma;
  sigma.obstacle.sigma = Vec3(-0.1, 0.0, 0.0);
  try {
    PerceptionNoise(sigma, kSeed);
    FAIL() << "a negative sigma was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("obstacle[0].sigma"));
  }
}

// The sensor applies the noise to perceive_all's rows and to perceive_one alike (bit for bit), and
// the pass's summary (G_n edges for the metrics) stays the exact one.
TEST(PerceptionNoise, SensorRowsAreNoisyAlikeAndTheSummaryStaysExact) {
  Map m("noise");
  m.add_segment(Vec2(-5.0, 1.0), Vec2(5.0, 1.0));
  const SensingParams sp{2.0, 0.05};
  Sensor exact(m, sp), noisy(m, sp);
  PerceptionNoiseParams par = sigma_only(kSigma);
  par.miss = kMiss;
  noisy.set_noise(PerceptionNoise(par, kSeed));
  std::vector<swarmnav::core::AgentId> ids;
  std::vector<Vec2> r;
  for (int i = 0; i < 12; ++i)
    ids.push_back(static_cast<swarmnav::core::AgentId>(i + 1)), r.emplace_back(0.4 * i, 0.3 * (i % 3));
  constexpr std::uint64_t kTick = 42;
  std::vector<Perception> pe, pn;
  SensingSummary se, sn;
  se.edge_radius = sn.edge_radius = 1.0;
  exact.perceive_all(ids, r, nullptr, kTick, pe, &se, nullptr);
  noisy.perceive_all(ids, r, nullptr, kTick, pn, &sn, nullptr);
  EXPECT_EQ(se.edges, sn.edges);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const Perception one = noisy.perceive_one(i, ids, r, nullptr, kTick);
    ASSERT_EQ(one.agents.size(), pn[i].agents.size()) << "agent " << ids[i];
    for (std::size_t q = 0; q < one.agents.size(); ++q) {
      EXPECT_EQ(one.agents[q].id, pn[i].agents[q].id);
      EXPECT_EQ(one.agents[q].r_rel, pn[i].agents[q].r_rel);
    }
    EXPECT_EQ(one.obstacle_rel, pn[i].obstacle_rel);
    changed += pn[i].agents.size() != pe[i].agents.size() || pn[i].obstacle_rel != pe[i].obstacle_rel;
  }
  EXPECT_GT(changed, 0u);
}

}  // namespace
