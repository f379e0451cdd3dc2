// EstimateNoise: the own-state estimate an outdoor agent is told (bias, scale factor, white noise
// per axis, counter-based and seeded), and SimNode publishing it while keeping the true state.
#include "swarmnav/sim/estimate_noise.hpp"
#include "swarmnav/sim/sim_node.hpp"
#include "swarmnav/transport/memory_bus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {
using namespace swarmnav;
using sim::AxisNoise;
using sim::EstimateNoise;
using sim::NoiseParams;
using sim::Vec3;

constexpr double kSigma = 0.1;  // m, thesis Fig. 3.16
constexpr std::uint64_t kSeed = 7;

NoiseParams white(double sigma) {
  NoiseParams p;
  p.position.sigma = Vec3::Constant(sigma);
  p.velocity.sigma = Vec3::Constant(sigma);
  return p;
}

TEST(EstimateNoise, SameSeedAgentAndTickGiveTheSameDraw) {
  const EstimateNoise a(white(kSigma), kSeed), b(white(kSigma), kSeed);
  const Vec3 r(1.0, 2.0, -4.0);
  EXPECT_EQ(a.position(3, 42, r), b.position(3, 42, r));
  EXPECT_EQ(a.velocity(3, 42, r), b.velocity(3, 42, r));
}

TEST(EstimateNoise, DrawsDifferAcrossSeedsAgentsTicksAndQuantities) {
  const EstimateNoise a(white(kSigma), kSeed), b(white(kSigma), kSeed + 1);
  const Vec3 r = Vec3::Zero();
  EXPECT_NE(a.position(3, 42, r), b.position(3, 42, r));
  EXPECT_NE(a.position(3, 42, r), a.position(4, 42, r));
  EXPECT_NE(a.position(3, 42, r), a.position(3, 43, r));
  EXPECT_NE(a.position(3, 42, r), a.velocity(3, 42, r));
}

TEST(EstimateNoise, WhiteNoiseHasTheStatedMeanAndStdDevPerAxis) {
  // N draws: the sample mean is within 5 standard errors of 0, the sample std-dev within 3 %.
  constexpr int kN = 40000;
  const EstimateNoise n(white(kSigma), kSeed);
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (int k = 0; k < kN; ++k) {
    const Vec3 e = n.position(1, static_cast<std::uint64_t>(k), Vec3::Zero());
    sum += e;
    sum2 += e.cwiseProduct(e);
  }
  for (int a = 0; a < 3; ++a) {
    const double mean = sum[a] / kN;
    const double sd = std::sqrt(sum2[a] / kN - mean * mean);
    EXPECT_LT(std::abs(mean), 5.0 * kSigma / std::sqrt(double(kN))) << a;
    EXPECT_NEAR(sd, kSigma, 0.03 * kSigma) << a;
  }
}

TEST(EstimateNoise, BiasAndScaleApplyPerAxisExactly) {
  NoiseParams p;
  p.position.bias = Vec3(0.5, -0.25, 0.0);
  p.position.scale = Vec3(0.0, 0.5, -0.5);
  const EstimateNoise n(p, kSeed);
  EXPECT_EQ(n.position(1, 0, Vec3(2.0, 2.0, 2.0)), Vec3(2.5, 2.75, 1.0));
  EXPECT_EQ(n.velocity(1, 0, Vec3(2.0, 2.0, 2.0)), Vec3(2.0, 2.0, 2.0));
}

TEST(EstimateNoise, RejectsNegativeSigmaAndScaleAtMinusOne) {
  NoiseParams p;
  p.velocity.sigma.y() = -0.1;
  EXPECT_THROW(EstimateNoise(p, kSeed), std::invalid_argument);
  NoiseParams q;
  q.position.scale.z() = -1.0;
  EXPECT_THROW(EstimateNoise(q, kSeed), std::invalid_argument);
}

TEST(SimNode, PublishesTheNoisyEstimateAndKeepsTheTrueState) {
  sim::MissionConfig m;
  m.ids = {1, 2};
  m.homes_o = {Vec3(0.0, 0.0, -4.0), Vec3(0.0, 1.5, -4.0)};
  m.leader = 1;
  m.waypoints_o = {Vec3(5.0, 0.0, -4.0)};
  m.noise = white(kSigma);
  m.seed = kSeed;
  transport::MemoryHub hub;
  transport::MemoryBus sim_bus(hub, transport::BusRole::sim());
  transport::MemoryBus a2(hub, transport::BusRole::agent(2));
  sim::SimNode node(m, sim_bus);
  node.start();
  std::vector<core::AgentState> states;
  a2.take_states(states);
  ASSERT_EQ(states.size(), 1u);
  const EstimateNoise expected(m.noise, kSeed);
  EXPECT_EQ(states[0].r_o, expected.position(2, 0, m.homes_o[1]));
  EXPECT_EQ(states[0].v_o, expected.velocity(2, 0, Vec3::Zero()));
  EXPECT_NE(states[0].r_o, m.homes_o[1]);
  EXPECT_EQ(node.world().bodies()[1].r_o, m.homes_o[1]);  // the world keeps the truth
}

}  // namespace
