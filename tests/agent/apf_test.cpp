// APF navigation (thesis 4.3.3): psi functions (4.24, 4.26), v_col (4.23), saturation (4.21),
// switching (4.27) and arrival (4.28).
#include "swarmnav/agent/apf.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {
using namespace swarmnav::agent;

constexpr double kDc = 1.65;
constexpr double kVsat = 0.5;
constexpr double kTol = 1e-12;
const ApfParams kParams{kDc, kVsat, 0.5};

TEST(PsiCol, IsMinusTwoVsatAtContact) { EXPECT_NEAR(psi_col(0.0, kDc, kVsat), -2.0 * kVsat, kTol); }

TEST(PsiCol, IsMinusVsatAtCollisionDistance) { EXPECT_NEAR(psi_col(kDc, kDc, kVsat), -kVsat, kTol); }

TEST(PsiCol, VanishesFromTwiceCollisionDistance) {
  EXPECT_EQ(psi_col(2.0 * kDc, kDc, kVsat), 0.0);
  EXPECT_EQ(psi_col(10.0, kDc, kVsat), 0.0);
  EXPECT_NEAR(psi_col(2.0 * kDc - 1e-9, kDc, kVsat), 0.0, 1e-8);  // continuous at 2 d_c
}

TEST(PsiCol, AtMostMinusVsatInsideCollisionDistance) {
  for (double z = 0.0; z <= kDc; z += 0.01) EXPECT_LE(psi_col(z, kDc, kVsat), -kVsat + 1e-12) << z;
}

TEST(PsiTar, IsZeroAtTargetAndVsatFromCollisionDistance) {
  EXPECT_EQ(psi_tar(0.0, kDc, kVsat), 0.0);
  EXPECT_NEAR(psi_tar(kDc, kDc, kVsat), kVsat, kTol);
  EXPECT_NEAR(psi_tar(kDc - 1e-9, kDc, kVsat), kVsat, 1e-8);  // continuous at d_c
  EXPECT_EQ(psi_tar(100.0, kDc, kVsat), kVsat);
}

TEST(PsiTar, StaysInZeroVsat) {
  for (double z = 0.0; z < 5.0; z += 0.01) {
    EXPECT_GE(psi_tar(z, kDc, kVsat), 0.0);
    EXPECT_LE(psi_tar(z, kDc, kVsat), kVsat);
  }
}

TEST(VCol, IsAntisymmetricBetweenTwoAgents) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 r_i(u(rng), u(rng), 0.3 * u(rng));
    const Vec3 r_j(u(rng), u(rng), 0.3 * u(rng));
    const Vec2 ij = v_col(1, r_i, {{2, r_j}}, kParams);
    const Vec2 ji = v_col(2, r_j, {{1, r_i}}, kParams);
    EXPECT_NEAR((ij + ji).norm(), 0.0, 1e-12) << trial;
  }
}

TEST(VCol, IsAntisymmetricForCoincidentAgents) {
  const Vec3 r(1.0, 2.0, -4.0);
  const Vec2 ij = v_col(3, r, {{5, r}}, kParams);
  const Vec2 ji = v_col(5, r, {{3, r}}, kParams);
  EXPECT_GT(ij.norm(), 0.0);
  EXPECT_NEAR((ij + ji).norm(), 0.0, kTol);
}

TEST(VCol, PushesAwayFromNeighbour) {
  const Vec3 r_i(0.0, 0.0, -4.0);
  const Vec3 r_j(0.0, 1.0, -4.0);  // one metre east
  const Vec2 v = v_col(1, r_i, {{2, r_j}}, kParams);
  EXPECT_LT(v.y(), 0.0);  // goes west
  EXPECT_NEAR(v.x(), 0.0, kTol);
  EXPECT_NEAR(v.norm(), -psi_col(1.0, kDc, kVsat), kTol);
}

TEST(VCol, IgnoresAgentsOffTheFlightLevel) {
  const Vec3 r_i(0.0, 0.0, -4.0);
  const Vec3 above(0.0, 0.5, -4.0 - 2.0 / 3.0 * kDc - 1e-6);
  EXPECT_EQ(v_col(1, r_i, {{2, above}}, kParams).norm(), 0.0);
  const Vec3 level(0.0, 0.5, -4.0 - 2.0 / 3.0 * kDc + 1e-3);
  EXPECT_GT(v_col(1, r_i, {{2, level}}, kParams).norm(), 0.0);
}

TEST(VCol, IgnoresItself) {
  const Vec3 r_i(0.0, 0.0, -4.0);
  EXPECT_EQ(v_col(1, r_i, {{1, r_i}}, kParams).norm(), 0.0);
}

TEST(VTar, PointsToTargetAtFullSpeedWhenFar) {
  const Vec3 r(0.0, 0.0, -4.0), t(3.0, 4.0, -4.0);
  const Vec2 v = v_tar(t, r, kParams);
  EXPECT_NEAR(v.norm(), kVsat, kTol);
  EXPECT_NEAR(v.x() / v.y(), 3.0 / 4.0, kTol);
}

TEST(VTar, IgnoresAltitudeDifference) {
  const Vec3 r(0.0, 0.0, -4.0), t(0.0, 0.0, 10.0);
  EXPECT_EQ(v_tar(t, r, kParams).norm(), 0.0);
}

TEST(Saturation, BoundsNormByVsat) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec2 v(u(rng), u(rng));
    const Vec2 s = saturate_reference(v, kVsat);
    EXPECT_LE(s.norm(), kVsat + 1e-12);
    if (v.norm() <= kVsat) EXPECT_EQ(s, v);
    else EXPECT_NEAR(s.normalized().dot(v.normalized()), 1.0, 1e-12);
  }
}

TEST(Saturation, RejectsNonFinite) { EXPECT_EQ(saturate_reference(Vec2(std::nan(""), 1.0), kVsat), Vec2::Zero()); }

TEST(ApfStep, ReferenceNeverExceedsVsatWithManyNeighbours) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Neighbour> others;
    for (AgentId j = 2; j < 10; ++j) others.push_back({j, Vec3(u(rng), u(rng), -5.65)});
    const ApfReference ref = apf_step(1, Vec3(0, 0, -5.65), Vec3(20.0, 0.0, -4.0), others, kParams);
    ASSERT_EQ(ref.mode, ApfReference::Mode::Velocity);
    EXPECT_LE(ref.v_bar_o.norm(), kVsat + 1e-12);
  }
}

TEST(ApfStep, FliesCollisionDistanceAboveTheTarget) {
  const Vec3 t(10.0, 0.0, -4.0);
  const ApfReference ref = apf_step(1, Vec3(0, 0, -4.0), t, {}, kParams);
  EXPECT_EQ(ref.mode, ApfReference::Mode::Velocity);
  EXPECT_NEAR(ref.r_bar_o.z(), -4.0 - kDc, kTol);  // NED: more negative = higher
}

TEST(ApfStep, SwitchesToPositionControlInsideHalfCollisionDistance) {
  const Vec3 t(0.0, 0.0, -4.0);
  const ApfReference far = apf_step(1, Vec3(kDc / 2.0 + 1e-6, 0.0, -5.65), t, {}, kParams);
  EXPECT_EQ(far.mode, ApfReference::Mode::Velocity);
  const ApfReference near = apf_step(1, Vec3(kDc / 2.0 - 1e-6, 0.0, -5.65), t, {}, kParams);
  EXPECT_EQ(near.mode, ApfReference::Mode::Position);
  EXPECT_EQ(near.r_bar_o, t);
  EXPECT_FALSE(near.arrived);  // still d_c above the target
}

TEST(ApfStep, ArrivesWithinEpsR) {
  const Vec3 t(0.0, 0.0, -4.0);
  EXPECT_TRUE(apf_step(1, Vec3(0.3, 0.0, -4.3), t, {}, kParams).arrived);
  EXPECT_FALSE(apf_step(1, Vec3(0.3, 0.0, -4.45), t, {}, kParams).arrived);
}

}  // namespace
