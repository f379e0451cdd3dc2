// Leader and follower state machines of thesis 4.3.1 (Figs 4.1-4.4) with the timers of Table 4.3.
// The agent is driven with synthetic swarm-map entries: no bus, no channel.
#include "swarmnav/agent/outdoor_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {
using namespace swarmnav::agent;
using swarmnav::core::AgentState;
using swarmnav::core::SwarmEntry;

constexpr double kTs = 0.1;
constexpr AgentId kLeader = 1;
constexpr AgentId kSelf = 2;
constexpr std::uint32_t kSwarm = 1;
const Vec3 kLeaderHome(0.0, 0.0, -4.0);
const Vec3 kSelfHome(0.0, 1.5, -4.0);

OutdoorAgentConfig follower_config() {
  OutdoorAgentConfig c;
  c.id = kSelf;
  c.swarm_id = kSwarm;
  return c;
}

OutdoorAgentConfig leader_config() {
  OutdoorAgentConfig c;
  c.id = kLeader;
  c.swarm_id = kSwarm;
  c.is_leader = true;
  c.waypoints_o = {Vec3(0.0, 0.0, -4.0), Vec3(11.0, 0.0, -4.0)};
  return c;
}

SwarmEntry entry(AgentId id, TaskState s, const Vec3& r, std::uint64_t k, std::uint32_t swarm = kSwarm) {
  SwarmEntry e;
  e.agent_id = id;
  e.swarm_id = swarm;
  e.seq = k;
  e.stamp = double(k) * kTs;
  e.state = s;
  e.r_o = r;
  return e;
}

AgentState own(AgentId id, const Vec3& r, std::uint64_t k, const Vec3& v = Vec3::Zero()) {
  AgentState s;
  s.id = id;
  s.tick = k;
  s.t = double(k) * kTs;
  s.r_o = r;
  s.v_o = v;
  return s;
}

bool has_event(const AgentOutput& o, const std::string& kind) {
  for (const auto& e : o.events)
    if (e.kind == kind) return true;
  return false;
}

TEST(OutdoorAgent, RejectsInvalidParameters) {
  auto c = follower_config();
  c.params.d_c = c.params.d_q;  // d_c must exceed d_q
  EXPECT_THROW(OutdoorAgent{c}, std::invalid_argument);
  auto l = leader_config();
  l.waypoints_o.clear();
  EXPECT_THROW(OutdoorAgent{l}, std::invalid_argument);
}

TEST(OutdoorAgent, EntryCarriesOwnStateAndCommand) {
  OutdoorAgent a(follower_config());
  const auto o = a.step(own(kSelf, kSelfHome, 7), {}, 0.7);
  EXPECT_EQ(o.entry.agent_id, kSelf);
  EXPECT_EQ(o.entry.swarm_id, kSwarm);
  EXPECT_EQ(o.entry.seq, 7u);
  EXPECT_DOUBLE_EQ(o.entry.stamp, 0.7);
  EXPECT_EQ(o.entry.state, TaskState::Init);
  EXPECT_EQ(o.entry.r_o, kSelfHome);
  EXPECT_EQ(o.entry.u_o, o.u_o);
}

TEST(OutdoorAgent, HoldsHomeAtRestInInit) {
  OutdoorAgent a(follower_config());
  const auto o = a.step(own(kSelf, kSelfHome, 0), {}, 0.0);
  EXPECT_NEAR(o.u_o.norm(), 0.0, 1e-12);  // bumpless start: at rest at the reference
}

TEST(OutdoorAgent, FollowerFormsAfterSwarmStableForTini) {
  OutdoorAgent a(follower_config());
  const double T_ini = a.config().params.T_ini;
  std::uint64_t k_form = 0;
  for (std::uint64_t k = 0; k < 200 && !k_form; ++k) {
    std::vector<SwarmEntry> in;
    if (k >= 2) in.push_back(entry(kLeader, TaskState::Lead, kLeaderHome, k - 2));  // leader seen from t = 0.2 s
    const auto o = a.step(own(kSelf, kSelfHome, k), in, double(k) * kTs);
    if (o.state == TaskState::Form) k_form = k;
  }
  EXPECT_NEAR(double(k_form) * kTs, 0.2 + T_ini, 1e-9);
}

TEST(OutdoorAgent, NewAgentRestartsTheStabilityDelay) {
  OutdoorAgent a(follower_config());
  const double T_ini = a.config().params.T_ini;
  std::uint64_t k_form = 0;
  for (std::uint64_t k = 0; k < 300 && !k_form; ++k) {
    std::vector<SwarmEntry> in{entry(kLeader, TaskState::Lead, kLeaderHome, k)};
    if (k >= 30) in.push_back(entry(3, TaskState::Init, Vec3(0, 3, -4), k));  // joins at t = 3 s
    if (a.step(own(kSelf, kSelfHome, k), in, double(k) * kTs).state == TaskState::Form) k_form = k;
  }
  EXPECT_NEAR(double(k_form) * kTs, 3.0 + T_ini, 1e-9);
}

TEST(OutdoorAgent, FollowerStopsWhenNoLeaderAfterTfol) {
  OutdoorAgent a(follower_config());
  const double T_fol = a.config().params.T_fol;
  std::uint64_t k_stop = 0;
  for (std::uint64_t k = 0; k < 300 && !k_stop; ++k) {
    std::vector<SwarmEntry> in{entry(3, TaskState::Init, Vec3(0, 3, -4), k)};  // another follower, no leader
    if (a.step(own(kSelf, kSelfHome, k), in, double(k) * kTs).state == TaskState::Stop) k_stop = k;
  }
  EXPECT_GT(double(k_stop) * kTs, T_fol);
  EXPECT_LT(double(k_stop) * kTs, T_fol + 2 * kTs);
}

TEST(OutdoorAgent, IgnoresEntriesOfAnotherSwarm) {
  OutdoorAgent a(follower_config());
  for (std::uint64_t k = 0; k < 100; ++k) {
    const auto o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k, kSwarm + 1)},
                          double(k) * kTs);
    ASSERT_EQ(o.state, TaskState::Init) << k;  // the other swarm's leader is not ours
  }
}

TEST(OutdoorAgent, FormingFollowerClimbsToItsFlightLevelTowardsItsSlot) {
  OutdoorAgent a(follower_config());
  AgentOutput o;
  std::uint64_t k = 0;
  for (; k < 100 && a.state() != TaskState::Form; ++k)
    o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  ASSERT_EQ(a.state(), TaskState::Form);
  ASSERT_TRUE(o.has_target);
  // N = 2: one slot at distance d_r from the leader, at the leader's altitude.
  EXPECT_NEAR((o.target_o - kLeaderHome).norm(), a.config().params.d_r, 1e-9);
  EXPECT_NEAR(o.target_o.z(), kLeaderHome.z(), 1e-12);
  o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  EXPECT_LT(o.u_o.z(), 0.0);  // NED: climbs to t_z - d_c
}

TEST(OutdoorAgent, FollowerInFlowFeedsForwardTheLeaderInput) {
  OutdoorAgent a(follower_config());
  // Bring the follower to its slot: FORM, then place it exactly on the target so that it arrives.
  std::uint64_t k = 0;
  AgentOutput o;
  for (; k < 100 && a.state() != TaskState::Form; ++k)
    o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  const Vec3 slot = o.target_o;
  ++k;
  o = a.step(own(kSelf, slot, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  ASSERT_EQ(a.state(), TaskState::Flow);
  ASSERT_TRUE(a.flow_offset().has_value());
  ++k;
  auto L = entry(kLeader, TaskState::Lead, kLeaderHome, k);
  L.v_o = Vec3(0.3, 0.0, 0.0);
  L.u_o = Vec3(0.4, -0.2, 0.1);
  o = a.step(own(kSelf, slot, k, L.v_o), {L}, double(k) * kTs);
  EXPECT_NEAR((o.u_o - L.u_o).norm(), 0.0, 1e-12);  // zero error: u = u_bar (3.41)
}

TEST(OutdoorAgent, FollowerStopsOnNoLeadAndOneStop) {
  OutdoorAgent a(follower_config());
  std::uint64_t k = 0;
  for (; k < 10; ++k)
    a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Lead, kLeaderHome, k)}, double(k) * kTs);
  const auto o = a.step(own(kSelf, kSelfHome, k), {entry(kLeader, TaskState::Stop, kLeaderHome, k)}, double(k) * kTs);
  EXPECT_EQ(o.state, TaskState::Stop);
  EXPECT_TRUE(has_event(o, "state"));
}

TEST(OutdoorAgent, StoppedFollowerAtHomeFinishes) {
  OutdoorAgent a(follower_config());
  a.step(own(kSelf, kSelfHome, 0), {entry(kLeader, TaskState::Lead, kLeaderHome, 0)}, 0.0);
  auto o = a.step(own(kSelf, kSelfHome, 1), {entry(kLeader, TaskState::Stop, kLeaderHome, 1)}, kTs);
  ASSERT_EQ(o.state, TaskState::Stop);
  EXPECT_TRUE(o.finished);  // already home: (4.28) holds in the same period
  EXPECT_TRUE(has_event(o, "home"));
  o = a.step(own(kSelf, kSelfHome, 2), {}, 2 * kTs);
  EXPECT_TRUE(o.finished);
  EXPECT_EQ(o.state, TaskState::Stop);  // keeps broadcasting STOP once done
}

TEST(OutdoorAgent, LeaderAbortsWhenAloneAfterTled) {
  OutdoorAgent a(leader_config());
  const auto& p = a.config().params;
  double t_stop = -1.0, t_finished = -1.0;
  for (std::uint64_t k = 0; k < 400 && t_finished < 0; ++k) {
    const double t = double(k) * kTs;
    const auto o = a.step(own(kLeader, kLeaderHome, k), {}, t);
    if (o.state == TaskState::Stop && t_stop < 0) t_stop = t;
    if (o.finished) t_finished = t;
  }
  EXPECT_GT(t_stop, p.T_led);
  EXPECT_LT(t_stop, p.T_led + 2 * kTs);
  EXPECT_NEAR(t_finished - t_stop, p.T_end, kTs + 1e-9);
}

TEST(OutdoorAgent, LeaderStandsStillUntilFollowersFlowThenMoves) {
  OutdoorAgent a(leader_config());
  const Vec3 moving(0.2, 0.0, 0.0);
  std::uint64_t k = 0;
  AgentOutput o;
  for (; k < 50; ++k) {
    o = a.step(own(kLeader, kLeaderHome, k, moving), {entry(kSelf, TaskState::Form, Vec3(0, 5, -4), k)},
               double(k) * kTs);
    // Velocity limiter at zero (3.45): u opposes the velocity, u = -K_lim v.
    ASSERT_NEAR(o.u_o.x(), -a.config().params.control.K_lim * moving.x(), 1e-12) << k;
  }
  EXPECT_FALSE(has_event(o, "formation_reached"));
  o = a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, Vec3(0, 5, -4), k)}, double(k) * kTs);
  EXPECT_TRUE(has_event(o, "formation_reached"));
  EXPECT_TRUE(has_event(o, "waypoint"));  // waypoint 1 is the start point
  ++k;
  o = a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, Vec3(0, 5, -4), k)}, double(k) * kTs);
  EXPECT_GT(o.u_o.x(), 0.0);  // towards waypoint 2, 11 m north
}

TEST(OutdoorAgent, LeaderWaitsWhileTheBarycentreOfWMoves) {
  OutdoorAgent a(leader_config());
  const double th = a.config().params.delta_w_th;
  const Vec3 r_f(0.0, 5.0, -4.0);
  const Vec3 jump(0.0, 4.0 * th, 0.0);  // Delta_W = jump / 2 = 2 th after one period (4.1)
  std::uint64_t k = 0;
  for (; k < 5; ++k) a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, r_f, k)}, double(k) * kTs);
  auto o = a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, r_f + jump, k)}, double(k) * kTs);
  EXPECT_TRUE(has_event(o, "wait"));
  // Delta_W halves every period while eps_W stays put: in place again once 2 th / 2^m < th.
  int waited = 1;
  for (++k; waited < 10; ++k, ++waited) {
    o = a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, r_f + jump, k)}, double(k) * kTs);
    if (o.u_o.x() > 0.0) break;  // moving north again, towards waypoint 2
  }
  EXPECT_EQ(waited, 2);
  EXPECT_TRUE(a.ignored().empty());
}

TEST(OutdoorAgent, LeaderIgnoresFollowerStuckInFormAfterTfor) {
  OutdoorAgent a(leader_config());
  const double T_for = a.config().params.T_for;
  double t_ignored = -1.0;
  for (std::uint64_t k = 0; k < 600 && t_ignored < 0; ++k) {
    const double t = double(k) * kTs;
    const auto o =
        a.step(own(kLeader, kLeaderHome, k),
               {entry(kSelf, TaskState::Form, Vec3(0, 5, -4), k), entry(3, TaskState::Flow, Vec3(5, 0, -4), k)}, t);
    if (has_event(o, "ignored")) t_ignored = t;
  }
  EXPECT_GT(t_ignored, T_for);
  EXPECT_LT(t_ignored, T_for + 2 * kTs);
  EXPECT_EQ(a.ignored().count(kSelf), 1u);
  EXPECT_EQ(a.ignored().count(3), 0u);
}

TEST(OutdoorAgent, LeaderStopsAfterLastWaypointAndFinishesAfterTend) {
  auto c = leader_config();
  c.waypoints_o = {kLeaderHome};  // a path that ends where it starts
  OutdoorAgent a(c);
  double t_stop = -1.0, t_finished = -1.0;
  for (std::uint64_t k = 0; k < 300 && t_finished < 0; ++k) {
    const double t = double(k) * kTs;
    const auto o = a.step(own(kLeader, kLeaderHome, k), {entry(kSelf, TaskState::Flow, Vec3(0, 5, -4), k)}, t);
    if (o.state == TaskState::Stop && t_stop < 0) t_stop = t;
    if (o.finished) t_finished = t;
  }
  ASSERT_GE(t_stop, 0.0);
  EXPECT_NEAR(t_finished - t_stop, a.config().params.T_end, 1e-9);
}

TEST(OutdoorAgent, SameInputsGiveSameOutputs) {
  OutdoorAgent a(follower_config()), b(follower_config());
  for (std::uint64_t k = 0; k < 200; ++k) {
    const Vec3 r = kSelfHome + Vec3(0.01 * double(k), 0.0, 0.0);
    std::vector<SwarmEntry> in{entry(kLeader, TaskState::Lead, kLeaderHome, k),
                               entry(3, TaskState::Form, Vec3(0, 3, -4), k)};
    const auto oa = a.step(own(kSelf, r, k), in, double(k) * kTs);
    const auto ob = b.step(own(kSelf, r, k), in, double(k) * kTs);
    ASSERT_EQ(oa.u_o, ob.u_o) << k;
    ASSERT_EQ(oa.state, ob.state);
  }
}

}  // namespace
