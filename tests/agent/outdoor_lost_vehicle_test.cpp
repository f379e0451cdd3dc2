// Lost vehicles kept as obstacles by the outdoor agent (OutdoorParams::lost_vehicles, swarmnav's
// extension, docs/FIDELITY.md "Failed vehicles as obstacles"): an expired entry stays as an
// obstacle at its last position until the agent is heard again; the APF avoids it, the formation
// does not put a slot on it, a FLOW follower and a moving leader pass over it. Synthetic entries,
// the agent's own dynamics a double integrator (3.21-3.22) where it moves.
#include "../support/outdoor_inputs.hpp"
#include "swarmnav/agent/apf.hpp"
#include "swarmnav/agent/outdoor_agent.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace {
using namespace swarmnav::agent;
using swarmnav::core::SwarmEntry;
using swarmnav::testing::entry;
using swarmnav::testing::own;

constexpr double kTs = swarmnav::testing::kInputTs;
constexpr AgentId kLeader = 1;
constexpr AgentId kSelf = 2;
constexpr AgentId kLost = 9;     // the vehicle that goes silent
constexpr double kDq = 0.55;     // m, quadrotor diameter (Table 4.3): closer is a collision
constexpr double kMargin = 1.0;  // m, what the tests ask of the closest approach to a lost vehicle
const Vec3 kLeaderAt(0.0, 0.0, -4.0);
const std::vector<Vec3> kPath = {Vec3(30.0, 0.0, -4.0)};

OutdoorAgentConfig config(AgentId id, LostVehicles l = LostVehicles::Obstacle) {
  OutdoorAgentConfig c;
  c.id = id;
  c.swarm_id = swarmnav::testing::kInputSwarm;
  c.is_leader = id == kLeader;
  c.waypoints_o = kPath;
  c.params.lost_vehicles = l;
  return c;
}

// The double integrator of the point-mass world (3.21-3.22), u held over Ts.
struct Body {
  Vec3 r, v = Vec3::Zero();
  void step(const Vec3& u) {
    r += kTs * v + 0.5 * kTs * kTs * u;
    v += kTs * u;
  }
};

std::uint64_t periods(double seconds) { return static_cast<std::uint64_t>(seconds / kTs + 0.5); }

// A follower in INIT hears the leader and, for one period, agent kLost at `at`; then only the
// leader, for `seconds`. Returns the next period.
std::uint64_t hear_once_then_silence(OutdoorAgent& a, const Vec3& self_at, const Vec3& at, double seconds) {
  std::uint64_t k = 0;
  a.step(own(kSelf, self_at, k),
         {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0), entry(kLost, TaskState::Flow, at, k)}, 0.0);
  for (++k; k < periods(seconds); ++k)
    a.step(own(kSelf, self_at, k), {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)}, double(k) * kTs);
  return k;
}

TEST(OutdoorLostVehicle, AnExpiredEntryStaysAnObstacleAtItsLastPosition) {
  OutdoorAgent a(config(kSelf));
  const Vec3 at(3.0, 4.0, -4.0);
  hear_once_then_silence(a, Vec3(0.0, 1.5, -4.0), at, 2.0 * a.config().params.T_msg);
  EXPECT_EQ(a.map().find(kLost), nullptr);  // expired from the swarm map (4.3.1)
  ASSERT_EQ(a.lost().count(kLost), 1u);
  EXPECT_EQ(a.lost().at(kLost).r_o, at);
}

TEST(OutdoorLostVehicle, ForgetIsTheThesisMapOnly) {
  OutdoorAgent a(config(kSelf, LostVehicles::Forget));
  hear_once_then_silence(a, Vec3(0.0, 1.5, -4.0), Vec3(3.0, 4.0, -4.0), 2.0 * a.config().params.T_msg);
  EXPECT_TRUE(a.lost().empty());
}

TEST(OutdoorLostVehicle, AVehicleHeardAgainIsNoLongerLost) {
  OutdoorAgent a(config(kSelf));
  const Vec3 self_at(0.0, 1.5, -4.0);
  std::uint64_t k = hear_once_then_silence(a, self_at, Vec3(3.0, 4.0, -4.0), 2.0 * a.config().params.T_msg);
  ASSERT_EQ(a.lost().count(kLost), 1u);
  a.step(own(kSelf, self_at, k),
         {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0), entry(kLost, TaskState::Form, Vec3(6.0, 4.0, -4.0), k)},
         double(k) * kTs);
  EXPECT_TRUE(a.lost().empty());
  EXPECT_NE(a.map().find(kLost), nullptr);
}

TEST(OutdoorLostVehicle, ApfObstacleRepelsWithinDcOnItsFlightLevelOnly) {
  const ApfParams p;
  const Vec3 r(0.0, 0.0, -4.0);
  const Vec3 near(0.5 * p.d_c, 0.0, -4.0);           // north of r, closer than d_c
  const Vec3 far(1.5 * p.d_c, 0.0, -4.0);            // within 2 d_c: a moving agent would repel, an obstacle does not
  const Vec3 above(0.5 * p.d_c, 0.0, -4.0 - p.d_c);  // off the flight level (F_i, 4.3.3)
  EXPECT_LT(v_obs(r, {near}, p).x(), 0.0);           // pushed south, away from it
  EXPECT_EQ(v_obs(r, {far}, p), Vec2::Zero());
  EXPECT_EQ(v_obs(r, {above}, p), Vec2::Zero());
}

TEST(OutdoorLostVehicle, FormFollowerTakesNoSlotOnALostVehicle) {
  // Leader + this follower: formation of ring 1 (4.8-4.11). The follower stands 0.5 m short of
  // the node north of the leader (d_r, 0), its slot without the obstacle; a lost vehicle is there.
  OutdoorAgent a(config(kSelf));
  const double d_r = a.config().params.d_r;
  const Vec3 node(d_r, 0.0, -4.0);
  const Vec3 self_at(d_r - 0.5, 0.0, -4.0);
  OutdoorAgent control(config(kSelf, LostVehicles::Forget));
  std::uint64_t k = 0;
  AgentOutput o, o_control;
  const double t_end = 2.0 * a.config().params.T_msg + 2.0 * a.config().params.T_ini;  // expiry, then FORM
  for (; k < periods(t_end); ++k) {
    std::vector<SwarmEntry> in{entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)};
    if (k == 0) in.push_back(entry(kLost, TaskState::Flow, node, k));
    o = a.step(own(kSelf, self_at, k), in, double(k) * kTs);
    o_control = control.step(own(kSelf, self_at, k), in, double(k) * kTs);
  }
  ASSERT_EQ(o.state, TaskState::Form);
  ASSERT_TRUE(o.has_target && o_control.has_target);
  EXPECT_LT((o_control.target_o - node).head<2>().norm(), 1e-9);      // the slot it would take
  EXPECT_GT((o.target_o - node).head<2>().norm(), d_r / 2.0);         // another node
  EXPECT_NEAR((o.target_o - kLeaderAt).head<2>().norm(), d_r, 1e-9);  // still in ring 1
}

// A follower brought to FLOW next to a leader at rest (placed on its target every period).
std::uint64_t to_flow(OutdoorAgent& a, Vec3& r) {
  std::uint64_t k = 0;
  for (; k < 400 && a.state() != TaskState::Flow; ++k) {
    const AgentOutput o = a.step(own(kSelf, r, k), {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)}, double(k) * kTs);
    if (o.has_target) r = o.target_o;
  }
  return k;
}

// The FLOW pass-over scene: the follower in FLOW next to the leader, the leader flying north at
// 1 m/s, a vehicle 10 m north of the follower.
const Vec3 kFlowStart(0.0, 1.5, -4.0);
const Vec3 kLostAhead(10.0, 0.0, 0.0);
const Vec3 kLeaderNorth(1.0, 0.0, 0.0);  // m/s

// The leader's LEAD entry of period k, `since` s after it left kLeaderAt at velocity v.
SwarmEntry leader_moving(const Vec3& v, double since, std::uint64_t k) {
  SwarmEntry lead = entry(kLeader, TaskState::Lead, kLeaderAt + since * v, k, 0);
  lead.v_o = v;
  return lead;
}

TEST(OutdoorLostVehicle, FlowFollowerPassesOverALostVehicleInItsWay) {
  OutdoorAgent a(config(kSelf));
  Vec3 r_start = kFlowStart;
  std::uint64_t k = to_flow(a, r_start);
  ASSERT_EQ(a.state(), TaskState::Flow);
  const double d_c = a.config().params.d_c;
  // A vehicle heard once, ahead of the follower, goes silent.
  const Vec3 lost_at = r_start + kLostAhead;
  const Vec3 v_leader = kLeaderNorth;
  Body self{r_start};
  double closest = std::numeric_limits<double>::infinity(), highest = 0.0;
  const std::uint64_t k0 = k;
  for (; k < k0 + periods(25.0); ++k) {
    const double t = double(k) * kTs, since = double(k - k0) * kTs;
    std::vector<SwarmEntry> in{leader_moving(v_leader, since, k)};
    if (k == k0) in.push_back(entry(kLost, TaskState::Flow, lost_at, k));
    const AgentOutput o = a.step(own(kSelf, self.r, k, self.v), in, t);
    self.step(o.u_o);
    closest = std::min(closest, (self.r - lost_at).norm());
    highest = std::max(highest, lost_at.z() - self.r.z());  // NED: height above the lost vehicle
  }
  EXPECT_GT(closest, kMargin);
  EXPECT_GT(highest, 2.0 / 3.0 * d_c);             // it climbed over
  EXPECT_GT(self.r.x(), lost_at.x() + 2.0 * d_c);  // and went on past it
  EXPECT_NEAR(self.r.z(), kLeaderAt.z(), 0.1);     // back at the leader's altitude
  EXPECT_TRUE(a.passing().empty());
}

// The vehicle being passed over is heard again while it is below (a paused agent thawed) and
// climbs to its FORM flight level, d_c up: the follower stays d_c above its live position until it
// is no longer below, instead of descending onto it as it climbs (the collisions of the 5 s pause
// campaign, docs/RELIABILITY.md "Pauses").
TEST(OutdoorLostVehicle, FlowFollowerStaysAboveAVehicleHeardAgainBelowIt) {
  constexpr double kClimbRate = 0.5;  // m/s, the thawed vehicle's climb
  OutdoorAgent a(config(kSelf));
  Vec3 r_start = kFlowStart;
  std::uint64_t k = to_flow(a, r_start);
  ASSERT_EQ(a.state(), TaskState::Flow);
  const double d_c = a.config().params.d_c;
  const Vec3 lost_at = r_start + kLostAhead;
  const double flight_level = lost_at.z() - d_c;  // NED: where the thawed vehicle climbs to
  const Vec3 v_leader = kLeaderNorth;
  Body self{r_start};
  Vec3 other = lost_at;
  bool heard_again = false;
  double closest = std::numeric_limits<double>::infinity();
  const std::uint64_t k0 = k;
  for (; k < k0 + periods(30.0); ++k) {
    const double t = double(k) * kTs, since = double(k - k0) * kTs;
    std::vector<SwarmEntry> in{leader_moving(v_leader, since, k)};
    if (k == k0) in.push_back(entry(kLost, TaskState::Flow, lost_at, k));
    // Heard again once the follower is over it (after its entry expired: it was passed as lost).
    if (!heard_again && !a.passing().empty() && (self.r - lost_at).head<2>().norm() < d_c / 2.0) heard_again = true;
    if (heard_again) {
      other.z() = std::max(flight_level, other.z() - kClimbRate * kTs);
      in.push_back(entry(kLost, TaskState::Form, other, k));
    }
    const AgentOutput o = a.step(own(kSelf, self.r, k, self.v), in, t);
    self.step(o.u_o);
    closest = std::min(closest, (self.r - other).norm());
  }
  ASSERT_TRUE(heard_again);
  EXPECT_GT(closest, kMargin);
  EXPECT_GT(self.r.x(), lost_at.x() + 2.0 * d_c);  // it went on past it
  EXPECT_NEAR(self.r.z(), kLeaderAt.z(), 0.1);     // back at the leader's altitude
  EXPECT_TRUE(a.passing().empty());
}

TEST(OutdoorLostVehicle, LeaderStopsClimbsAndPassesOverALostVehicleOnItsPath) {
  OutdoorAgent a(config(kLeader));
  const double d_c = a.config().params.d_c;
  const Vec3 offset(0.0, 5.0, 0.0);     // a follower in FLOW east of it, moving with it
  const Vec3 lost_at(10.0, 0.0, -4.0);  // on the way to the waypoint (30, 0)
  Body self{kLeaderAt};
  double closest = std::numeric_limits<double>::infinity(), v_north_near = 0.0;
  std::uint64_t k = 0;
  for (; k < periods(60.0); ++k) {
    std::vector<SwarmEntry> in{entry(kSelf, TaskState::Flow, self.r + offset, k)};
    if (k == 0) in.push_back(entry(kLost, TaskState::Flow, lost_at, k));
    const AgentOutput o = a.step(own(kLeader, self.r, k, self.v), in, double(k) * kTs);
    self.step(o.u_o);
    closest = std::min(closest, (self.r - lost_at).norm());
    // Still on the lost vehicle's level within 2 d_c of it: the leader must not be moving on.
    if ((self.r - lost_at).head<2>().norm() < 2.0 * d_c && lost_at.z() - self.r.z() < d_c / 3.0)
      v_north_near = std::max(v_north_near, self.v.x());
  }
  EXPECT_GT(closest, kMargin);
  EXPECT_LT(v_north_near, 0.2);                    // m/s: it waited for its altitude
  EXPECT_GT(self.r.x(), lost_at.x() + 2.0 * d_c);  // and went on towards the waypoint
  static_assert(kMargin > kDq, "the margin is above a collision");
}

}  // namespace
