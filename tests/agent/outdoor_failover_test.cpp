// Leader failover of the outdoor agent (swarmnav's extension, docs/FIDELITY.md "Leader failover"):
// election after T_elect, resume at the lost leader's waypoint, a new leader adopted from FORM, a
// leader that hears a lower LEAD id steps back. Synthetic swarm-map entries: no bus, no channel.
#include "../support/outdoor_inputs.hpp"
#include "swarmnav/agent/outdoor_agent.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace {
using namespace swarmnav::agent;
using swarmnav::core::AgentState;
using swarmnav::core::SwarmEntry;

constexpr double kTs = swarmnav::testing::kInputTs;
constexpr AgentId kLeader = 1;
constexpr std::uint32_t kSwarm = swarmnav::testing::kInputSwarm;
constexpr std::int32_t kHeadingFor = 1;  // waypoint index the lost leader's entries carry
const Vec3 kLeaderAt(0.0, 0.0, -4.0);
const std::vector<Vec3> kPath = {Vec3(0.0, 0.0, -4.0), Vec3(11.0, 0.0, -4.0), Vec3(11.0, 11.0, -4.0)};

OutdoorAgentConfig config(AgentId id, Failover f = Failover::Elect) {
  OutdoorAgentConfig c;
  c.id = id;
  c.swarm_id = kSwarm;
  c.waypoints_o = kPath;
  c.params.failover = f;
  return c;
}

using swarmnav::testing::entry;
using swarmnav::testing::own;

bool has_event(const AgentOutput& o, const std::string& kind) {
  for (const auto& e : o.events)
    if (e.kind == kind) return true;
  return false;
}

// Drives a follower with a leader at rest until FLOW; the follower is placed on its target every
// step (the dynamics are not under test). `others` are followers already FLOW in every period.
// Returns the next tick.
std::uint64_t fly_to_flow(OutdoorAgent& a, Vec3& r, const std::vector<SwarmEntry>& others) {
  std::uint64_t k = 0;
  for (; k < 400 && a.state() != TaskState::Flow; ++k) {
    std::vector<SwarmEntry> in{entry(kLeader, TaskState::Lead, kLeaderAt, k, kHeadingFor)};
    for (auto e : others) {
      e.seq = k;
      e.stamp = double(k) * kTs;
      in.push_back(e);
    }
    const AgentOutput o = a.step(own(a.config().id, r, k), in, double(k) * kTs);
    if (o.has_target) r = o.target_o;
  }
  return k;
}

TEST(OutdoorFailover, LeaderEntryCarriesTheWaypointItHeadsFor) {
  auto c = config(kLeader);
  c.is_leader = true;
  OutdoorAgent leader(c);
  EXPECT_EQ(leader.step(own(kLeader, kLeaderAt, 0), {}, 0.0).entry.waypoint, 0);
  OutdoorAgent follower(config(2));
  EXPECT_EQ(follower.step(own(2, Vec3(0, 1.5, -4), 0), {}, 0.0).entry.waypoint, -1);
}

TEST(OutdoorFailover, RejectsAnElectionDelayOutsideTmsgTfol) {
  auto c = config(2);
  c.params.T_elect = c.params.T_msg;
  EXPECT_THROW(OutdoorAgent{c}, std::invalid_argument);
  c.params.T_elect = c.params.T_fol;
  EXPECT_THROW(OutdoorAgent{c}, std::invalid_argument);
  c.params.failover = Failover::None;  // unused without failover
  EXPECT_NO_THROW(OutdoorAgent{c});
}

TEST(OutdoorFailover, LowestFlowFollowerTakesTheLeadAfterTelectAtTheLostWaypoint) {
  constexpr AgentId kSelf = 2;
  OutdoorAgent a(config(kSelf));
  Vec3 r(0.0, 1.5, -4.0);
  const SwarmEntry other = entry(3, TaskState::Flow, Vec3(-4.0, 2.5, -4.0), 0);
  std::uint64_t k = fly_to_flow(a, r, {other});
  ASSERT_EQ(a.state(), TaskState::Flow);
  const double t_lost = double(k - 1) * kTs;  // last LEAD entry
  std::uint64_t k_lead = 0;
  AgentOutput o;
  for (; k < 400 && !k_lead; ++k) {
    SwarmEntry e = other;
    e.seq = k;
    e.stamp = double(k) * kTs;
    o = a.step(own(kSelf, r, k), {e}, double(k) * kTs);
    if (o.state == TaskState::Lead) k_lead = k;
  }
  ASSERT_GT(k_lead, 0u);
  EXPECT_GT(double(k_lead) * kTs - t_lost, a.config().params.T_elect);
  EXPECT_LT(double(k_lead) * kTs - t_lost, a.config().params.T_elect + 2 * kTs);
  EXPECT_TRUE(has_event(o, "lead"));
  EXPECT_TRUE(a.leading());
  EXPECT_EQ(o.entry.waypoint, kHeadingFor);
}

TEST(OutdoorFailover, HigherFollowerWaitsThenFormsAroundTheNewLeader) {
  constexpr AgentId kSelf = 3;
  constexpr AgentId kLower = 2;
  OutdoorAgent a(config(kSelf));
  Vec3 r(0.0, 3.0, -4.0);
  const Vec3 r_lower(-4.0, 2.5, -4.0);
  std::uint64_t k = fly_to_flow(a, r, {entry(kLower, TaskState::Flow, r_lower, 0)});
  ASSERT_EQ(a.state(), TaskState::Flow);
  const std::uint64_t k_elect = k + static_cast<std::uint64_t>(a.config().params.T_elect / kTs) + 5;
  for (; k < k_elect; ++k) {
    const auto o = a.step(own(kSelf, r, k), {entry(kLower, TaskState::Flow, r_lower, k)}, double(k) * kTs);
    ASSERT_EQ(o.state, TaskState::Flow) << k;  // 2 is the lower FLOW id: 3 does not lead
  }
  const auto o = a.step(own(kSelf, r, k), {entry(kLower, TaskState::Lead, r_lower, k, kHeadingFor)}, double(k) * kTs);
  EXPECT_EQ(o.state, TaskState::Form);  // slots assigned again around the new leader
  ASSERT_TRUE(a.leader_id().has_value());
  EXPECT_EQ(*a.leader_id(), kLower);
}

TEST(OutdoorFailover, LeaderHearingALowerLeadIdStepsBackIntoForm) {
  constexpr AgentId kSelf = 3;
  auto c = config(kSelf);
  c.is_leader = true;
  OutdoorAgent a(c);
  const Vec3 r(0.0, 3.0, -4.0);
  for (std::uint64_t k = 0; k < 5; ++k)
    ASSERT_EQ(a.step(own(kSelf, r, k), {entry(4, TaskState::Init, Vec3(0, 4.5, -4), k)}, double(k) * kTs).state,
              TaskState::Lead);
  const auto o = a.step(own(kSelf, r, 5), {entry(2, TaskState::Lead, Vec3(0, 1.5, -4), 5)}, 0.5);
  EXPECT_TRUE(has_event(o, "yield"));
  EXPECT_EQ(o.state, TaskState::Form);
  EXPECT_FALSE(a.leading());
  EXPECT_EQ(*a.leader_id(), 2u);
}

TEST(OutdoorFailover, LeaderIgnoresAHigherLeadId) {
  auto c = config(kLeader);
  c.is_leader = true;
  OutdoorAgent a(c);
  for (std::uint64_t k = 0; k < 5; ++k)
    ASSERT_EQ(a.step(own(kLeader, kLeaderAt, k), {entry(3, TaskState::Lead, Vec3(0, 3, -4), k)}, double(k) * kTs).state,
              TaskState::Lead);
}

TEST(OutdoorFailover, NoneKeepsTheThesisStopAfterTfol) {
  constexpr AgentId kSelf = 2;
  OutdoorAgent a(config(kSelf, Failover::None));
  Vec3 r(0.0, 1.5, -4.0);
  const SwarmEntry other = entry(3, TaskState::Flow, Vec3(-4.0, 2.5, -4.0), 0);
  std::uint64_t k = fly_to_flow(a, r, {other});
  ASSERT_EQ(a.state(), TaskState::Flow);
  const double t_lost = double(k - 1) * kTs;
  TaskState s = TaskState::Flow;
  for (; k < 400 && s == TaskState::Flow; ++k) {
    SwarmEntry e = other;
    e.seq = k;
    e.stamp = double(k) * kTs;
    s = a.step(own(kSelf, r, k), {e}, double(k) * kTs).state;
  }
  EXPECT_EQ(s, TaskState::Stop);
  EXPECT_GT(double(k - 1) * kTs - t_lost, a.config().params.T_fol);
}

}  // namespace
