// Indoor algorithm (thesis 5.3): shaping functions at their boundaries, (5.17), saturation (5.30),
// the follower and leader laws, Algorithm 1 and parameter validation.
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace sa = swarmnav::agent;
using sa::Vec2;
using swarmnav::core::Perception;
using swarmnav::core::SensedAgent;

namespace {

constexpr double kTol = 1e-12;
const sa::IndoorParams kP{};  // Table 5.1

Perception perception_of(const std::vector<Vec2>& rel) {
  Perception p;
  for (std::size_t k = 0; k < rel.size(); ++k) p.agents.push_back({static_cast<std::uint32_t>(k + 1), rel[k]});
  return p;
}

}  // namespace

// ---- psi boundaries (5.34, 5.36, 5.38, 5.40, 5.42) ----

TEST(IndoorPsi, ObstacleIsMinusKAtDo) { EXPECT_NEAR(sa::psi_obs(kP.d_o, kP), -kP.K_obs, 1e-9); }
TEST(IndoorPsi, ObstacleIsZeroAtLo) { EXPECT_NEAR(sa::psi_obs(kP.l_o, kP), 0.0, kTol); }
TEST(IndoorPsi, ObstacleIsZeroBeyondLo) {
  EXPECT_EQ(sa::psi_obs(kP.l_o + 1e-9, kP), 0.0);
  EXPECT_EQ(sa::psi_obs(kP.d_s, kP), 0.0);
}
TEST(IndoorPsi, ObstacleHeldAtMinusKBelowDo) { EXPECT_NEAR(sa::psi_obs(0.5 * kP.d_o, kP), -kP.K_obs, 1e-9); }
TEST(IndoorPsi, ObstacleIsRepulsiveAndIncreasingOnItsRange) {
  constexpr int kSamples = 1000;
  double prev = sa::psi_obs(kP.d_o, kP);
  for (int s = 1; s <= kSamples; ++s) {
    const double z = kP.d_o + (kP.l_o - kP.d_o) * s / kSamples;
    const double v = sa::psi_obs(z, kP);
    EXPECT_LE(v, 0.0);
    EXPECT_GT(v, prev - kTol) << "z = " << z;
    prev = v;
  }
}
TEST(IndoorPsi, ObstacleMidRangeEqualsKEpsTimesShape) {
  // Halfway through [d_o, l_o] the normalised distance is 1/2: psi = -K eps ((1+eps)/(1/2+eps) - 1).
  const double z = 0.5 * (kP.d_o + kP.l_o);
  const double e = kP.eps_obs;
  EXPECT_NEAR(sa::psi_obs(z, kP), -kP.K_obs * e * ((1 + e) / (0.5 + e) - 1), 1e-12);
}

TEST(IndoorPsi, CollisionIsMinusKAtDc) { EXPECT_NEAR(sa::psi_col(kP.d_c, kP), -kP.K_col, 1e-9); }
TEST(IndoorPsi, CollisionIsZeroAtLc) { EXPECT_NEAR(sa::psi_col(kP.l_c, kP), 0.0, kTol); }
TEST(IndoorPsi, CollisionIsZeroBeyondLc) { EXPECT_EQ(sa::psi_col(kP.l_c + 1e-9, kP), 0.0); }
TEST(IndoorPsi, CollisionHeldAtMinusKBelowDc) { EXPECT_NEAR(sa::psi_col(0.5 * kP.d_c, kP), -kP.K_col, 1e-9); }

TEST(IndoorPsi, ConnectivityIsZeroAtLn) { EXPECT_NEAR(sa::psi_con(kP.l_n, kP), 0.0, kTol); }
TEST(IndoorPsi, ConnectivityIsPlusKAtDn) { EXPECT_NEAR(sa::psi_con(kP.d_n, kP), kP.K_con, 1e-9); }
TEST(IndoorPsi, ConnectivityIsZeroOutsideItsRange) {
  EXPECT_EQ(sa::psi_con(kP.l_n - 1e-9, kP), 0.0);
  EXPECT_EQ(sa::psi_con(kP.d_n + 1e-9, kP), 0.0);
}
TEST(IndoorPsi, ConnectivityIsAttractiveAndIncreasing) {
  constexpr int kSamples = 1000;
  double prev = 0.0;
  for (int s = 0; s <= kSamples; ++s) {
    const double z = kP.l_n + (kP.d_n - kP.l_n) * s / kSamples;
    const double v = sa::psi_con(z, kP);
    EXPECT_GE(v, 0.0);
    EXPECT_GE(v, prev - kTol);
    prev = v;
  }
}

TEST(IndoorPsi, CompactnessIsMinusKAtDc) { EXPECT_NEAR(sa::psi_com(kP.d_c, kP), -kP.K_com, kTol); }
TEST(IndoorPsi, CompactnessIsZeroAtItsSetPoint) {
  const double z0 = kP.d_c + kP.alpha_com * (kP.d_n - kP.d_c);
  EXPECT_NEAR(sa::psi_com(z0, kP), 0.0, kTol);
}
TEST(IndoorPsi, CompactnessAtDn) { EXPECT_NEAR(sa::psi_com(kP.d_n, kP), kP.K_com * (1.0 / kP.alpha_com - 1.0), kTol); }
TEST(IndoorPsi, CompactnessIsZeroOutsideDcDn) {
  EXPECT_EQ(sa::psi_com(kP.d_c - 1e-9, kP), 0.0);
  EXPECT_EQ(sa::psi_com(kP.d_n + 1e-9, kP), 0.0);
}
TEST(IndoorPsi, LeaderTractionIsLinear) {
  constexpr double kZ = 0.8;
  EXPECT_NEAR(sa::psi_led(kZ, kP), kP.K_led * kZ, kTol);
  EXPECT_EQ(sa::psi_led(0.0, kP), 0.0);
}
TEST(IndoorPsi, NaNDistanceGivesZero) {
  const double nan = std::nan("");
  EXPECT_EQ(sa::psi_obs(nan, kP), 0.0);
  EXPECT_EQ(sa::psi_col(nan, kP), 0.0);
  EXPECT_EQ(sa::psi_con(nan, kP), 0.0);
  EXPECT_EQ(sa::psi_com(nan, kP), 0.0);
}

// ---- (5.17) ----

TEST(IndoorPhi, AbsValueIsDistanceToLineOverEdgeLength) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int t = 0; t < 1000; ++t) {
    const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng));
    // Distance of p to the line through 0 and q, by projection.
    const Vec2 foot = q * (p.dot(q) / q.squaredNorm());
    EXPECT_NEAR(std::abs(sa::phi(p, q)), (p - foot).norm() / q.norm(), 1e-9);
  }
}
TEST(IndoorPhi, SignGivesTheSide) {
  const Vec2 q(1.0, 0.0);
  // H q = (0, 1) rotated +90 deg: p^T H q > 0 for p on the +y side.
  EXPECT_GT(sa::phi(Vec2(0.5, 0.3), q), 0.0);
  EXPECT_LT(sa::phi(Vec2(0.5, -0.3), q), 0.0);
}
TEST(IndoorPhi, SeenFromTheOtherEndTheSignFlips) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int t = 0; t < 1000; ++t) {
    const Vec2 r_mi(u(rng), u(rng)), r_ji(u(rng), u(rng));
    // phi(r_mj, r_ij) = -phi(r_mi, r_ji): i and j agree on |phi| in (5.18), disagree on the side.
    EXPECT_NEAR(sa::phi(r_mi - r_ji, -r_ji), -sa::phi(r_mi, r_ji), 1e-9);
  }
}
TEST(IndoorPhi, ZeroEdgeGivesZero) { EXPECT_EQ(sa::phi(Vec2(1, 1), Vec2::Zero()), 0.0); }

// ---- (5.30) ----

TEST(IndoorSaturation, NormNeverExceedsUsatAndDirectionIsKept) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int t = 0; t < 1000; ++t) {
    const Vec2 w(u(rng), u(rng));
    const Vec2 s = sa::saturate(w, kP.u_sat);
    EXPECT_LE(s.norm(), kP.u_sat * (1 + 1e-12));
    EXPECT_NEAR(s.x() * w.y() - s.y() * w.x(), 0.0, 1e-12);  // parallel
    EXPECT_GE(s.dot(w), 0.0);                                // same way
  }
}
TEST(IndoorSaturation, SmallInputPassesUnchanged) {
  const Vec2 w(0.3 * kP.u_sat, -0.4 * kP.u_sat);
  EXPECT_EQ(sa::saturate(w, kP.u_sat), w);
}
TEST(IndoorSaturation, NonFiniteGivesZero) {
  EXPECT_EQ(sa::saturate(Vec2(std::nan(""), 1.0), kP.u_sat), Vec2::Zero());
  EXPECT_EQ(sa::saturate(Vec2(INFINITY, 1.0), kP.u_sat), Vec2::Zero());
}

// ---- follower law ----

TEST(IndoorFollower, AloneAndNoObstacleStaysStillWithRankN) {
  constexpr std::size_t kN = 30;
  sa::IndoorFollower f(kP, kN);
  EXPECT_EQ(f.rank(), static_cast<int>(kN) - 1);  // (5.26) initial value
  const auto s = f.step(Perception{}, {});
  EXPECT_EQ(s.u, Vec2::Zero());
  EXPECT_EQ(s.rank, static_cast<int>(kN));
  EXPECT_FALSE(s.has_target);
}
TEST(IndoorFollower, NearWallMovesAwayAtUsat) {
  sa::IndoorFollower f(kP, 30);
  Perception p;
  p.has_obstacle = true;
  p.obstacle_rel = Vec2(0.0, 0.15);  // wall 0.15 m east
  const auto s = f.step(p, {});
  EXPECT_NEAR(s.u.norm(), kP.u_sat, 1e-12);
  EXPECT_LT(s.u.y(), 0.0);
  EXPECT_NEAR(s.u.x(), 0.0, 1e-12);
}
TEST(IndoorFollower, WallBeyondLoIsIgnored) {
  sa::IndoorFollower f(kP, 30);
  Perception p;
  p.has_obstacle = true;
  p.obstacle_rel = Vec2(kP.l_o + 0.01, 0.0);
  EXPECT_EQ(f.step(p, {}).u, Vec2::Zero());
}
TEST(IndoorFollower, FarNeighbourNearerTheLeaderAttracts) {
  sa::IndoorFollower f(kP, 30);
  const Vec2 r_rel(0.9, 0.1);
  const auto s = f.step(perception_of({r_rel}), {0});
  EXPECT_GT(s.u.dot(r_rel), 0.0);
  EXPECT_LE(s.u.norm(), kP.u_sat + 1e-15);
  EXPECT_EQ(s.rank, 1);
}
TEST(IndoorFollower, CloseNeighbourRepelsEvenWhenItIsTheSurrogate) {
  sa::IndoorFollower f(kP, 30);
  const Vec2 r_rel(0.35, 0.0);
  const auto s = f.step(perception_of({r_rel}), {0});
  EXPECT_LT(s.u.dot(r_rel), 0.0);
}
TEST(IndoorFollower, VirtualLeaderIsCentroidOfLowestRankNeighbours) {
  sa::IndoorFollower f(kP, 30);
  // Equilateral-ish, no flat triangles, all pairs farther apart than the edge to i: every edge kept.
  const std::vector<Vec2> rel = {Vec2(0.8, 0.0), Vec2(-0.4, 0.7), Vec2(-0.4, -0.7)};
  const auto s = f.step(perception_of(rel), {4, 4, 6});
  ASSERT_TRUE(s.has_target);
  EXPECT_NEAR((s.target_rel - 0.5 * (rel[0] + rel[1])).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.rank, 5);
  EXPECT_EQ(f.sigma_neighbours().size(), 3u);
}
TEST(IndoorFollower, UnknownRanksTakeNoPartInTheRank) {
  sa::IndoorFollower f(kP, 30);
  const auto s = f.step(perception_of({Vec2(0.8, 0.0)}), {sa::kRankUnknown});
  EXPECT_EQ(s.rank, 30);
  EXPECT_FALSE(s.has_target);
}
TEST(IndoorFollower, AgentsBeyondDnAreNotNeighbours) {
  sa::IndoorFollower f(kP, 30);
  const auto s = f.step(perception_of({Vec2(kP.d_n + 0.05, 0.0)}), {0});
  EXPECT_EQ(s.u, Vec2::Zero());
  EXPECT_TRUE(f.sigma_neighbours().empty());
}
TEST(IndoorFollower, NonFiniteInputIsRejected) {
  sa::IndoorFollower f(kP, 30);
  Perception p = perception_of({Vec2(std::nan(""), 0.0), Vec2(0.8, 0.0)});
  p.has_obstacle = true;
  p.obstacle_rel = Vec2(INFINITY, 0.0);
  const auto s = f.step(p, {0, 0});
  EXPECT_TRUE(s.u.allFinite());
  EXPECT_EQ(f.sigma_neighbours().size(), 1u);
}
TEST(IndoorFollower, OutputNeverExceedsUsatOnRandomPerceptions) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::uniform_int_distribution<int> rk(0, 29), cnt(0, 12);
  sa::IndoorFollower f(kP, 30);
  for (int t = 0; t < 2000; ++t) {
    std::vector<Vec2> rel;
    std::vector<std::int32_t> ranks;
    const int n = cnt(rng);
    for (int k = 0; k < n; ++k) {
      rel.emplace_back(u(rng), u(rng));
      ranks.push_back(rk(rng));
    }
    Perception p = perception_of(rel);
    p.has_obstacle = true;
    p.obstacle_rel = Vec2(u(rng), u(rng));
    const auto s = f.step(p, ranks);
    EXPECT_LE(s.u.norm(), kP.u_sat * (1 + 1e-12));
  }
}

// ---- leader: Algorithm 1 and (5.43)-(5.44) ----

TEST(IndoorLeaderDirection, PointsAtFirstWaypointBeforeReachingIt) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  const auto d = sa::leader_direction(path, Vec2(-0.5, 0.2), 0);
  EXPECT_EQ(d.m, 0u);
  EXPECT_NEAR((d.w - Vec2(0.5, -0.2).normalized()).norm(), 0.0, 1e-12);
}
TEST(IndoorLeaderDirection, SwitchesOncePastTheWaypoint) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  EXPECT_EQ(sa::leader_direction(path, Vec2(0.5, 0.0), 0).m, 1u);
  EXPECT_EQ(sa::leader_direction(path, Vec2(1.5, 0.0), 0).m, 2u);  // several switches in one call
}
TEST(IndoorLeaderDirection, SwitchesExactlyAtTheWaypoint) {
  // (p_{m+1} - p_m)^T (r - p_m) = 0 satisfies 0 <= ...: the leader on p_m aims at p_{m+1}.
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(0, 1)};
  EXPECT_EQ(sa::leader_direction(path, Vec2(0, 0), 0).m, 1u);
}
TEST(IndoorLeaderDirection, StaysOnLastWaypoint) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0)};
  const auto d = sa::leader_direction(path, Vec2(3.0, 0.0), 0);
  EXPECT_EQ(d.m, 1u);
  EXPECT_NEAR((d.w - Vec2(-1, 0)).norm(), 0.0, 1e-12);
  const auto on = sa::leader_direction(path, Vec2(1.0, 0.0), 1);
  EXPECT_EQ(on.w, Vec2::Zero());
}
TEST(IndoorLeaderDirection, NeverGoesBack) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};  // U turn
  // Back near the start but short of p_2 along the third leg: the target stays p_2 (m only grows).
  EXPECT_EQ(sa::leader_direction(path, Vec2(1.2, 0.5), 2).m, 2u);
}
TEST(IndoorLeaderDirection, FollowsAnLTurn) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(5, 0), Vec2(5, 5)};
  // Before the corner: aims at it; past it along the second leg: aims at the end.
  EXPECT_EQ(sa::leader_direction(path, Vec2(4.0, -0.1), 1).m, 1u);
  EXPECT_EQ(sa::leader_direction(path, Vec2(4.9, 0.2), 1).m, 2u);
}

namespace {
sa::IndoorLeader make_leader() { return sa::IndoorLeader(kP, 30, {Vec2(10.0, 0.0)}); }
}  // namespace

TEST(IndoorLeader, NoNeighbourMeansNoMotion) {
  auto l = make_leader();
  EXPECT_EQ(l.step(Perception{}, {}, Vec2::Zero()).u, Vec2::Zero());  // u_lcon = 0
}
TEST(IndoorLeader, CloseFollowerLetsItMoveAtUlsat) {
  auto l = make_leader();
  const auto s = l.step(perception_of({Vec2(-0.5, 0.0)}), {1}, Vec2::Zero());
  EXPECT_NEAR(s.u.norm(), kP.alpha_lsat * kP.u_sat, 1e-15);
  EXPECT_GT(s.u.x(), 0.0);
  EXPECT_EQ(s.rank, 0);
}
TEST(IndoorLeader, FarFollowerLimitsItToUlcon) {
  auto l = make_leader();
  constexpr double kDist = 0.94;
  const auto s = l.step(perception_of({Vec2(-kDist, 0.0)}), {1}, Vec2::Zero());
  EXPECT_NEAR(s.u.norm(), kP.alpha_lcon * kP.d_n - kDist, 1e-12);
}
TEST(IndoorLeader, FollowerBeyondAlphaLconDnStopsIt) {
  auto l = make_leader();
  EXPECT_EQ(l.step(perception_of({Vec2(-0.97, 0.0)}), {1}, Vec2::Zero()).u, Vec2::Zero());
}
TEST(IndoorLeader, NeverExceedsUlsat) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto l = make_leader();
  for (int t = 0; t < 1000; ++t) {
    const auto s = l.step(perception_of({Vec2(u(rng), u(rng))}), {1}, Vec2(u(rng), u(rng)));
    EXPECT_LE(s.u.norm(), kP.alpha_lsat * kP.u_sat * (1 + 1e-12));
  }
}
TEST(IndoorLeader, StopsOnTheLastWaypoint) {
  sa::IndoorLeader l(kP, 30, {Vec2(0.005, 0.0)});
  const auto s = l.step(perception_of({Vec2(-0.5, 0.0)}), {1}, Vec2::Zero());
  EXPECT_NEAR(s.u.x(), 0.005, 1e-15);  // not the full u_lsat past the end
}
TEST(IndoorLeader, RejectsAnEmptyPath) { EXPECT_THROW(sa::IndoorLeader(kP, 30, {}), std::invalid_argument); }

// ---- validation ----

TEST(IndoorParamsValidation, DefaultsAreValid) { EXPECT_NO_THROW(sa::validate_indoor_params(kP)); }
TEST(IndoorParamsValidation, MessageNamesTheField) {
  sa::IndoorParams p;
  p.d_n = 3.0;  // > d_s
  try {
    sa::validate_indoor_params(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d_n"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3"), std::string::npos) << e.what();
  }
}
TEST(IndoorParamsValidation, RejectsNaN) {
  sa::IndoorParams p;
  p.K_led = std::nan("");
  EXPECT_THROW(sa::validate_indoor_params(p), std::invalid_argument);
}
TEST(IndoorParamsValidation, RejectsUsatAboveUmax) {
  sa::IndoorParams p;
  p.u_sat = 2 * p.u_max;
  EXPECT_THROW(sa::IndoorFollower(p, 30), std::invalid_argument);
}
