// Outdoor metrics: phases, neighbour distance on the formation graph (Fig 4.21), tracking error
// (Fig 4.24), minimum distance per phase (Fig 4.22).
#include "swarmnav/sim/outdoor_metrics.hpp"

#include <gtest/gtest.h>

namespace {
using namespace swarmnav::sim;

constexpr double kDr = 5.0;
constexpr int kN = 7;  // leader + one full ring of 6

OutdoorMetricsConfig config() {
  OutdoorMetricsConfig c;
  for (AgentId i = 1; i <= kN; ++i) c.ids.push_back(i);
  c.leader = 1;
  c.waypoints = 1;
  c.d_r = kDr;
  return c;
}

/// Leader at `leader`, followers exactly on the ring-1 slots (+ a perturbation on follower 2).
std::vector<AgentSample> formation(const Vec3& leader, TaskState follower_state, const Vec3& perturb = Vec3::Zero()) {
  const auto f = swarmnav::agent::make_formation(kN, kDr, 0.0);
  std::vector<AgentSample> s(kN);
  s[0].r_o = leader;
  s[0].state = TaskState::Lead;
  for (int i = 1; i < kN; ++i) {
    const auto& h = f.offsets[static_cast<std::size_t>(i - 1)].r_o;
    s[static_cast<std::size_t>(i)].r_o = leader + Vec3(h.x(), h.y(), 0.0) + (i == 1 ? perturb : Vec3::Zero());
    s[static_cast<std::size_t>(i)].state = follower_state;
  }
  return s;
}

TEST(OutdoorMetrics, PhasesFollowReportedStates) {
  OutdoorMetrics m(config());
  const Vec3 L(0, 0, -4);
  m.on_tick(0, 0.0, formation(L, TaskState::Init));
  EXPECT_EQ(m.phase(), MissionPhase::Init);
  m.on_tick(1, 0.1, formation(L, TaskState::Form));
  EXPECT_EQ(m.phase(), MissionPhase::Form);
  m.on_tick(2, 0.2, formation(L, TaskState::Flow));
  EXPECT_EQ(m.phase(), MissionPhase::Flow);
  EXPECT_TRUE(m.formation_reached());
  auto s = formation(L, TaskState::Flow);
  s[0].state = TaskState::Stop;
  m.on_tick(3, 0.3, s);
  EXPECT_EQ(m.phase(), MissionPhase::Stop);
}

TEST(OutdoorMetrics, PerfectFormationHasSpacingNeighbourDistanceAndNoTrackingError) {
  OutdoorMetrics m(config());
  for (std::uint64_t k = 0; k < 10; ++k)
    m.on_tick(k, 0.1 * double(k), formation(Vec3(0.5 * double(k), 0, -4), TaskState::Flow));
  EXPECT_NEAR(m.neighbour_distance().mean(), kDr, 1e-9);
  EXPECT_NEAR(m.neighbour_distance().min, kDr, 1e-9);
  EXPECT_NEAR(m.neighbour_distance().max, kDr, 1e-9);
  EXPECT_NEAR(m.tracking_error().max, 0.0, 1e-9);
}

TEST(OutdoorMetrics, TrackingErrorIsDistanceToSlot) {
  OutdoorMetrics m(config());
  const Vec3 L(0, 0, -4);
  m.on_tick(0, 0.0, formation(L, TaskState::Flow));  // slots recorded on entering FLOW
  const Vec3 err(0.3, -0.4, 0.0);                    // 0.5 m off for follower 2
  m.on_tick(1, 0.1, formation(L, TaskState::Flow, err));
  EXPECT_NEAR(m.tracking_error().max, 0.5, 1e-12);
}

TEST(OutdoorMetrics, MinimumDistancePerPhase) {
  OutdoorMetrics m(config());
  auto s = formation(Vec3(0, 0, -4), TaskState::Init);
  s[2].r_o = s[1].r_o + Vec3(0.0, 0.4, 0.0);
  m.on_tick(0, 0.0, s);
  EXPECT_NEAR(m.min_distance(MissionPhase::Init), 0.4, 1e-12);
  EXPECT_TRUE(std::isinf(m.min_distance(MissionPhase::Flow)));
  EXPECT_FALSE(m.summary(false)["no_collision"].get<bool>());  // 0.4 < d_q
}

// summary.json names the pair behind the overall minimum and when it was that close.
TEST(OutdoorMetrics, SummaryNamesTheClosestPairAndItsTime) {
  constexpr double kClose = 0.4;  // m, in FORM at t = 0.3 s, between followers 2 and 3
  constexpr double kCloseAt = 0.3;
  OutdoorMetrics m(config());
  const Vec3 L(0, 0, -4);
  m.on_tick(0, 0.0, formation(L, TaskState::Init));
  auto s = formation(L, TaskState::Form);
  s[2].r_o = s[1].r_o + Vec3(kClose, 0.0, 0.0);
  m.on_tick(3, kCloseAt, s);
  m.on_tick(4, kCloseAt + 0.1, formation(L, TaskState::Form));
  const auto c = m.summary(false)["closest_pair"];
  EXPECT_EQ(c["ids"][0].get<AgentId>(), 2u);
  EXPECT_EQ(c["ids"][1].get<AgentId>(), 3u);
  EXPECT_NEAR(c["t"].get<double>(), kCloseAt, 1e-12);
  EXPECT_EQ(c["phase"], "form");
  EXPECT_NEAR(c["distance"].get<double>(), kClose, 1e-12);
}

TEST(OutdoorMetrics, LandedAgentsDoNotCount) {
  OutdoorMetrics m(config());
  auto s = formation(Vec3(0, 0, -4), TaskState::Init);
  s[2].r_o = s[1].r_o;
  s[2].alive = false;
  s[2].airborne = false;
  m.on_tick(0, 0.0, s);
  EXPECT_GT(m.min_distance(), 1.0);
}

TEST(OutdoorMetrics, WaypointEventsOfTheLeaderCount) {
  OutdoorMetrics m(config());
  m.on_event({12.5, 2, "waypoint", "1/1"});  // not the leader
  EXPECT_EQ(m.waypoints_visited(), 0u);
  m.on_event({12.5, 1, "waypoint", "1/1"});
  EXPECT_EQ(m.waypoints_visited(), 1u);
}

}  // namespace
