// Indoor leader failover of one agent (agent::IndoorAgent, IndoorParams::failover, docs/FIDELITY.md
// "Indoor leader failover"): loss after T_lost at the rank cap, the claim order, the take-over after
// T_settle, the two-leader rule, the successor's start on the path and the thesis' fixed leader.
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sa = swarmnav::agent;
using sa::Vec2;
using swarmnav::core::AgentId;
using swarmnav::core::Perception;

namespace {

constexpr std::size_t kN = 5;  // swarm size: rank cap
constexpr AgentId kSelf = 3;
constexpr AgentId kLower = 1, kHigher = 4;
const std::vector<Vec2> kPath{{0.0, 0.0}, {4.0, 0.0}, {4.0, 4.0}, {8.0, 4.0}};
const Vec2 kNearSecondSegment{4.2, 2.0};  // beside the segment p2 -> p3 (0-based 1 -> 2)

sa::IndoorParams params(sa::Failover f = sa::Failover::Elect) {
  sa::IndoorParams p;
  p.failover = f;
  return p;
}
std::size_t steps(double seconds, double Ts) { return static_cast<std::size_t>(std::ceil(seconds / Ts - 1e-9)); }

// A lone agent (nothing sensed: its rank is the cap N at once) stepped n times; returns the step
// (1-based) at which it took the lead, 0 if never.
std::size_t steps_to_lead(sa::IndoorAgent& a, std::size_t n, const std::vector<sa::IndoorClaim>& heard = {},
                          const Vec2& r_o = Vec2::Zero()) {
  Perception alone;
  std::vector<std::int32_t> ranks;
  for (std::size_t k = 1; k <= n; ++k) {
    a.step(alone, ranks, heard, r_o);
    if (a.took_lead()) return k;
  }
  return 0;
}

// One sensed neighbour 0.5 m away broadcasting `claim` (and rank `rank`).
struct Neighbour {
  Perception perc;
  std::vector<std::int32_t> ranks;
  std::vector<sa::IndoorClaim> claims;
  Neighbour(const sa::IndoorClaim& claim, std::int32_t rank) {
    perc.agents.push_back({claim.id, Vec2(0.5, 0.0)});
    ranks.push_back(rank);
    claims.push_back(claim);
  }
};

}  // namespace

TEST(IndoorFailover, ClaimsOrderByKeyThenIdThenHops) {
  const sa::IndoorClaim lead_hi{0, kHigher, 3, 0}, lead_lo{0, kLower, 4, 0}, cand{1, kLower, 0, -1}, none{};
  EXPECT_TRUE(sa::better(lead_lo, lead_hi));
  EXPECT_FALSE(sa::better(lead_hi, lead_lo));
  EXPECT_TRUE(sa::better(lead_hi, cand));  // any leader before any candidate
  EXPECT_TRUE(sa::better(cand, none));
  EXPECT_FALSE(sa::better(none, cand));
  EXPECT_TRUE(sa::better(sa::IndoorClaim{0, kLower, 1, 0}, lead_lo));  // same claimant: fewer hops
}

TEST(IndoorFailover, LoneFollowerTakesTheLeadAfterTlostThenTsettle) {
  const auto p = params();
  sa::IndoorAgent a(p, kN, kSelf, false, kPath);
  // Rank N from the first step: lost after T_lost, its own claim the best from then, lead after T_settle.
  EXPECT_EQ(steps_to_lead(a, 1000), steps(p.T_lost, p.Ts) + steps(p.T_settle, p.Ts) - 1);
  EXPECT_TRUE(a.leading());
  EXPECT_EQ(a.rank(), 0);
  EXPECT_EQ(a.claim().key, 0);
  EXPECT_EQ(a.claim().id, kSelf);
}

TEST(IndoorFailover, CandidateHearingABetterClaimNeverLeads) {
  const auto p = params();
  sa::IndoorAgent a(p, kN, kSelf, false, kPath);
  const std::vector<sa::IndoorClaim> better_candidate{{1, kLower, 0, -1}};
  EXPECT_EQ(steps_to_lead(a, 1000, better_candidate), 0u);
  EXPECT_FALSE(a.leading());
  EXPECT_EQ(a.claim().id, kLower);  // relays the better claim
  EXPECT_EQ(a.claim().hops, 1);
}

TEST(IndoorFailover, ClaimsAtTheHopCapAreDropped) {
  const auto p = params();
  sa::IndoorAgent a(p, kN, kSelf, false, kPath);
  const std::vector<sa::IndoorClaim> stale{{0, kLower, static_cast<std::int32_t>(kN) - 1, 2}};
  Perception alone;
  a.step(alone, {}, stale, Vec2::Zero());
  EXPECT_TRUE(a.claim().none());
}

TEST(IndoorFailover, LeaderHearingALowerLeaderStepsBack) {
  sa::IndoorAgent a(params(), kN, kSelf, true, kPath);
  Neighbour lower({0, kLower, 0, 1}, 0);
  a.step(lower.perc, lower.ranks, lower.claims, Vec2::Zero());
  EXPECT_TRUE(a.stepped_back());
  EXPECT_FALSE(a.leading());
  a.step(lower.perc, lower.ranks, lower.claims, Vec2::Zero());
  EXPECT_EQ(a.rank(), 1);  // follows the other leader by rank (5.26)
}

TEST(IndoorFailover, LeaderIgnoresAHigherLeader) {
  sa::IndoorAgent a(params(), kN, kSelf, true, kPath);
  Neighbour higher({0, kHigher, 0, 1}, 0);
  for (int k = 0; k < 10; ++k) a.step(higher.perc, higher.ranks, higher.claims, Vec2::Zero());
  EXPECT_TRUE(a.leading());
  EXPECT_EQ(a.claim().id, kSelf);
}

TEST(IndoorFailover, SuccessorResumesOnTheNearestSegmentFromTheLostLeadersWaypoint) {
  const auto p = params();
  sa::IndoorAgent a(p, kN, kSelf, false, kPath);
  // It heard the leader heading for way-point 2 (0-based), then lost it.
  Perception alone;
  a.step(alone, {}, {{0, kHigher, 0, 2}}, kNearSecondSegment);
  ASSERT_GT(steps_to_lead(a, 1000, {}, kNearSecondSegment), 0u);
  EXPECT_EQ(a.waypoint_index(), 2u);  // end of the segment 1 -> 2 beside it
}

TEST(IndoorFailover, ResumeSearchesOnlyFromTheGivenSegment) {
  sa::IndoorLeader l(params(), kN, kPath);
  l.resume(Vec2(0.5, 0.1), 2);  // nearest the first segment, but searched from segment 2 on
  EXPECT_EQ(l.waypoint_index(), 3u);
  l.resume(Vec2(0.5, 0.1), 0);
  EXPECT_EQ(l.waypoint_index(), 1u);
}

TEST(IndoorFailover, NoneNeverTakesTheLeadNorClaims) {
  sa::IndoorAgent a(params(sa::Failover::None), kN, kSelf, false, {});
  EXPECT_EQ(steps_to_lead(a, 1000), 0u);
  EXPECT_TRUE(a.claim().none());
  EXPECT_EQ(a.rank(), static_cast<std::int32_t>(kN));
}

TEST(IndoorFailover, ElectFollowerNeedsThePath) {
  EXPECT_THROW(sa::IndoorAgent(params(), kN, kSelf, false, {}), std::invalid_argument);
}

TEST(IndoorFailover, RejectsNonPositiveTimes) {
  auto p = params();
  p.T_lost = 0.0;
  EXPECT_THROW(sa::validate_indoor_params(p), std::invalid_argument);
  p = params();
  p.T_settle = -1.0;
  EXPECT_THROW(sa::validate_indoor_params(p), std::invalid_argument);
}
