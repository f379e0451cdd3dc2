// SampleValidator and RejectCounter (transport/sample_check.hpp): one test per cause and per
// message kind, the sender's history, the window, the log rate.
#include "swarmnav/transport/sample_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmnav::transport {
namespace {

constexpr core::AgentId kSelf = 2;
constexpr core::AgentId kPeer = 3;
constexpr double kTs = 0.1;
constexpr double kBox = 100.0;
constexpr double kVMax = 4.0;
constexpr double kUMax = 4.0;
constexpr std::uint64_t kWindow = 20;
constexpr std::uint64_t kLastTick = 3000;
constexpr double kMaxAge = 2.0;
constexpr std::uint64_t kNow = 100;  // the receiver's own tick in most tests
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SampleLimits limits() {
  SampleLimits l;
  l.agents = {1, 2, 3, 4};
  l.swarm_id = 1;
  l.box_min = core::Vec3::Constant(-kBox);
  l.box_max = core::Vec3::Constant(kBox);
  l.v_max = kVMax;
  l.u_max = kUMax;
  l.rel_max = 2 * kBox;
  l.Ts = kTs;
  l.last_tick = kLastTick;
  l.window = kWindow;
  l.max_age = kMaxAge;
  return l;
}

// A validator of agent kSelf whose own clock is at tick kNow.
SampleValidator agent_validator() {
  SampleValidator v(limits(), kSelf);
  v.own_tick(kNow);
  return v;
}

core::SwarmEntry entry(std::uint64_t seq = kNow, core::AgentId id = kPeer) {
  core::SwarmEntry e;
  e.agent_id = id;
  e.swarm_id = 1;
  e.seq = seq;
  e.stamp = static_cast<double>(seq) * kTs;
  e.r_o = core::Vec3(1.0, 2.0, -4.0);
  e.v_o = core::Vec3(0.5, 0.0, 0.0);
  e.u_o = core::Vec3(0.1, 0.0, 0.0);
  return e;
}
core::AgentState state(std::uint64_t k = kNow) {
  core::AgentState s;
  s.id = kSelf;
  s.tick = k;
  s.t = static_cast<double>(k) * kTs;
  s.r_o = core::Vec3(1.0, 2.0, -4.0);
  return s;
}
core::Tick tick(std::uint64_t k) {
  core::Tick t;
  t.k = k;
  t.t = static_cast<double>(k) * kTs;
  t.alive = {1, 2, 3, 4};
  return t;
}
core::Command command(std::uint64_t k = kNow, core::AgentId id = kPeer) {
  core::Command c;
  c.id = id;
  c.tick = k;
  c.u_o = core::Vec3(1.0, -1.0, 0.5);
  return c;
}
core::RunEvent event(double t = static_cast<double>(kNow) * kTs) { return {t, kPeer, "state", "FORM"}; }

const Sender kFromPeer = Sender::agent(kPeer);
const Sender kFromSim = Sender::sim();

TEST(SampleCheck, GenuineSamplesPass) {
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(), kFromPeer), std::nullopt);
  EXPECT_EQ(v.state(state(), kFromSim), std::nullopt);
  EXPECT_EQ(v.tick(tick(kNow), kFromSim), std::nullopt);
  core::Perception p;
  p.id = kSelf;
  p.tick = kNow;
  p.agents = {{1, core::Vec2(1.0, 0.0)}, {3, core::Vec2(0.0, 1.0)}};
  EXPECT_EQ(v.perception(p, kFromSim), std::nullopt);
  SampleValidator sim(limits(), 0);
  sim.own_tick(kNow);
  EXPECT_EQ(sim.command(command(), kFromPeer), std::nullopt);
  EXPECT_EQ(sim.event(event(), kFromPeer), std::nullopt);
}

TEST(SampleCheck, NaNPositionIsNonFinite) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.r_o.x() = kNaN;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::NonFinite);
}

TEST(SampleCheck, InfiniteStampIsNonFinite) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.stamp = std::numeric_limits<double>::infinity();
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::NonFinite);
}

TEST(SampleCheck, FarPositionRejected) {
  constexpr double kFar = 1e12;  // m, the forged position of the issue
  SampleValidator v = agent_validator();
  auto e = entry();
  e.r_o.y() = kFar;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::Position);
  auto s = state();
  s.r_o.z() = -kFar;
  EXPECT_EQ(v.state(s, kFromSim), RejectCause::Position);
}

TEST(SampleCheck, FastVelocityRejected) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.v_o.x() = 2 * kVMax;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::Velocity);
}

TEST(SampleCheck, LargeInputRejected) {
  SampleValidator sim(limits(), 0);
  auto c = command();
  c.u_o.z() = -2 * kUMax;
  EXPECT_EQ(sim.command(c, kFromPeer), RejectCause::Input);
}

TEST(SampleCheck, UnknownAgentRejected) {
  constexpr core::AgentId kStranger = 99;
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(kNow, kStranger), Sender::agent(kStranger)), RejectCause::UnknownAgent);
  auto t = tick(kNow);
  t.alive.push_back(kStranger);
  EXPECT_EQ(v.tick(t, kFromSim), RejectCause::UnknownAgent);
}

TEST(SampleCheck, StateForAnotherAgentRejected) {
  SampleValidator v = agent_validator();
  auto s = state();
  s.id = kPeer;
  EXPECT_EQ(v.state(s, kFromSim), RejectCause::UnknownAgent);
}

TEST(SampleCheck, OtherSwarmRejected) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.swarm_id = 7;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::UnknownSwarm);
}

TEST(SampleCheck, ClaimOfAKnownAgentWithinNHopsIsAccepted) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.claim_id = kPeer;
  e.claim_key = 1;   // a candidate's remembered rank
  e.claim_hops = 1;  // relayed once
  EXPECT_EQ(v.entry(e, kFromPeer), std::nullopt);
}

TEST(SampleCheck, ClaimOfAnUnknownAgentIsRejected) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.claim_id = 999;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::UnknownAgent);
}

TEST(SampleCheck, ClaimWithNegativeKeyOrTooManyHopsIsMalformed) {
  for (auto [key, hops] : {std::pair{-1, 0}, {0, -1}, {0, 1000}}) {
    SampleValidator v = agent_validator();
    auto e = entry();
    e.claim_id = kPeer;
    e.claim_key = key;
    e.claim_hops = hops;
    EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::Malformed) << "key " << key << " hops " << hops;
  }
}

TEST(SampleCheck, NoClaimWithKeyOrHopsSetIsMalformed) {
  SampleValidator v = agent_validator();
  auto e = entry();
  e.claim_hops = 3;  // claimant 0: no claim, so nothing else may be set
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::Malformed);
}

TEST(SampleCheck, UnsortedAliveListIsMalformed) {
  SampleValidator v = agent_validator();
  auto t = tick(kNow);
  t.alive = {3, 1, 2};
  EXPECT_EQ(v.tick(t, kFromSim), RejectCause::Malformed);
}

TEST(SampleCheck, EventKindThatIsNoKindIsMalformed) {
  SampleValidator sim(limits(), 0);
  auto e = event();
  e.kind = "Collision! ";
  EXPECT_EQ(sim.event(e, kFromPeer), RejectCause::Malformed);
}

TEST(SampleCheck, HugeCommandTickOutsideTheWindow) {
  SampleValidator sim(limits(), 0);
  sim.own_tick(kNow);
  EXPECT_EQ(sim.command(command(~std::uint64_t{0}), kFromPeer), RejectCause::TickWindow);
  EXPECT_EQ(sim.command(command(kNow + kWindow + 1), kFromPeer), RejectCause::TickWindow);
  EXPECT_EQ(sim.command(command(kNow + kWindow), kFromPeer), std::nullopt);
}

TEST(SampleCheck, MaxSeqRejectedEvenWithoutAClock) {
  SampleValidator v(limits(), kSelf);  // no own tick yet
  EXPECT_EQ(v.entry(entry(~std::uint64_t{0}), kFromPeer), RejectCause::TickWindow);
  EXPECT_EQ(v.tick(tick(kLastTick + 1), kFromSim), RejectCause::TickWindow);
}

TEST(SampleCheck, OldSeqOutsideTheWindow) {
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(kNow - kWindow - 1), kFromPeer), RejectCause::TickWindow);
}

TEST(SampleCheck, RepeatedSeqIsBackwards) {
  SampleValidator v = agent_validator();
  ASSERT_EQ(v.entry(entry(kNow - 1), kFromPeer), std::nullopt);
  ASSERT_EQ(v.entry(entry(kNow), kFromPeer), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow), kFromPeer), RejectCause::Backwards);  // same id and seq: no displacement
  EXPECT_EQ(v.entry(entry(kNow - 1), kFromPeer), RejectCause::Backwards);
  EXPECT_EQ(v.entry(entry(kNow + 1), kFromPeer), std::nullopt);
}

// A genuine entry that arrives after the next one of its sender (out of order) is accepted once.
TEST(SampleCheck, LateSeqNotSeenYetIsAcceptedOnce) {
  SampleValidator v = agent_validator();
  ASSERT_EQ(v.entry(entry(kNow), kFromPeer), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow - 2), kFromPeer), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow - 2), kFromPeer), RejectCause::Backwards);
  EXPECT_EQ(v.entry(entry(kNow - 1), kFromPeer), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow - 1), kFromPeer), RejectCause::Backwards);
}

// Only the last 64 seqs of a sender are remembered: older ones count as backwards whatever the window.
TEST(SampleCheck, SeqSixtyFourBehindTheNewestIsBackwards) {
  constexpr std::uint64_t kSpan = 64;
  SampleLimits wide = limits();
  wide.window = 4 * kSpan;
  wide.max_age = static_cast<double>(wide.window) * kTs;  // stamps 64 ticks old are not stale here
  SampleValidator v(wide, kSelf);
  v.own_tick(kNow + kSpan);
  ASSERT_EQ(v.entry(entry(kNow + kSpan), kFromPeer), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow), kFromPeer), RejectCause::Backwards);
  EXPECT_EQ(v.entry(entry(kNow + 1), kFromPeer), std::nullopt);
}

// A late entry from a writer that may not speak for its agent is refused for that, and does not
// use up the seq for the genuine one.
TEST(SampleCheck, LateSeqFromAnotherWriterDoesNotTakeItsPlace) {
  SampleValidator v = agent_validator();
  ASSERT_EQ(v.entry(entry(kNow), kFromPeer), std::nullopt);
  EXPECT_NE(v.entry(entry(kNow - 1), Sender::agent(kPeer + 1)), std::nullopt);
  EXPECT_EQ(v.entry(entry(kNow - 1), kFromPeer), std::nullopt);
}

TEST(SampleCheck, TickNeverBackwards) {
  SampleValidator v = agent_validator();
  ASSERT_EQ(v.tick(tick(kNow), kFromSim), std::nullopt);
  EXPECT_EQ(v.tick(tick(kNow), kFromSim), RejectCause::Backwards);
  EXPECT_EQ(v.tick(tick(kNow - 1), kFromSim), RejectCause::Backwards);
  EXPECT_EQ(v.tick(tick(kNow + 1), kFromSim), std::nullopt);
}

TEST(SampleCheck, TickMayJumpAheadWithinTheRun) {
  constexpr std::uint64_t kJump = 3 * kWindow;  // ticks a real-time agent starved of CPU missed
  SampleValidator v = agent_validator();
  ASSERT_EQ(v.tick(tick(kNow), kFromSim), std::nullopt);
  EXPECT_EQ(v.tick(tick(kNow + kJump), kFromSim), std::nullopt);
  EXPECT_EQ(v.reference(), kNow + kJump);  // the other samples' windows follow
  EXPECT_EQ(v.tick(tick(kLastTick + 1), kFromSim), RejectCause::TickWindow);
}

// The own state is the sim's clock too: after a freeze it may come before its tick, far ahead.
TEST(SampleCheck, OwnStateMayJumpAheadWithinTheRun) {
  constexpr std::uint64_t kJump = 3 * kWindow;  // ticks a frozen agent missed
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.state(state(kNow + kJump), kFromSim), std::nullopt);
  EXPECT_EQ(v.reference(), kNow + kJump);
  EXPECT_EQ(v.state(state(kLastTick + 1), kFromSim), RejectCause::TickWindow);
}

TEST(SampleCheck, FirstTickMayComeLate) {
  constexpr std::uint64_t kLateJoin = 500;  // a real-time agent that joined after tick 0
  SampleValidator v(limits(), kSelf);
  EXPECT_EQ(v.tick(tick(kLateJoin), kFromSim), std::nullopt);
  EXPECT_EQ(v.reference(), kLateJoin);
}

TEST(SampleCheck, CommandNeverBackwardsPerAgent) {
  SampleValidator sim(limits(), 0);
  sim.own_tick(kNow);
  ASSERT_EQ(sim.command(command(kNow, 3), Sender::agent(3)), std::nullopt);
  EXPECT_EQ(sim.command(command(kNow, 3), Sender::agent(3)), RejectCause::Backwards);
  EXPECT_EQ(sim.command(command(kNow, 4), Sender::agent(4)), std::nullopt);  // another agent's own history
}

TEST(SampleCheck, FutureStampRejected) {
  SampleValidator v = agent_validator();
  auto e = entry(kNow + 1);
  e.stamp = 1e6;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::FutureStamp);
  SampleValidator sim(limits(), 0);
  sim.own_tick(kNow);
  EXPECT_EQ(sim.event(event(static_cast<double>(kNow + kWindow + 1) * kTs), kFromPeer), RejectCause::FutureStamp);
}

TEST(SampleCheck, StampOlderThanMaxAgeIsStale) {
  SampleValidator v = agent_validator();
  auto e = entry(kNow);
  e.stamp = static_cast<double>(kNow) * kTs - kMaxAge - kTs;
  EXPECT_EQ(v.entry(e, kFromPeer), RejectCause::StaleStamp);
  e.stamp = static_cast<double>(kNow) * kTs - kMaxAge + kTs;
  EXPECT_EQ(v.entry(e, kFromPeer), std::nullopt);
}

TEST(SampleCheck, StateStampMustMatchItsTick) {
  SampleValidator v = agent_validator();
  auto s = state();
  s.t += kTs;
  EXPECT_EQ(v.state(s, kFromSim), RejectCause::FutureStamp);
  s.t -= 2 * kTs;
  EXPECT_EQ(v.state(s, kFromSim), RejectCause::StaleStamp);
}

TEST(SampleCheck, OldEventIsStillARecord) {
  SampleValidator sim(limits(), 0);
  sim.own_tick(kNow);
  EXPECT_EQ(sim.event(event(0.0), kFromPeer), std::nullopt);  // reliable repair can delay a genuine event
  EXPECT_EQ(sim.event(event(-1.0), kFromPeer), RejectCause::StaleStamp);
}

TEST(SampleCheck, UnboundWriterRejected) {
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(), Sender::unbound()), RejectCause::UnboundWriter);
  EXPECT_EQ(v.tick(tick(kNow), Sender::unbound()), RejectCause::UnboundWriter);
}

TEST(SampleCheck, AgentSpeakingForAnotherIsWrongWriter) {
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(kNow, 4), Sender::agent(kPeer)), RejectCause::WrongWriter);
  EXPECT_EQ(v.tick(tick(kNow), Sender::agent(kPeer)), RejectCause::WrongWriter);  // only the sim ticks
  SampleValidator sim(limits(), 0);
  EXPECT_EQ(sim.command(command(kNow, 1), Sender::agent(kPeer)), RejectCause::WrongWriter);
}

TEST(SampleCheck, RejectedSampleDoesNotMoveTheHistory) {
  SampleValidator v = agent_validator();
  EXPECT_EQ(v.entry(entry(kNow + 5), Sender::unbound()), RejectCause::UnboundWriter);
  EXPECT_EQ(v.entry(entry(kNow), kFromPeer), std::nullopt);  // the forged seq kNow + 5 did not count
}

TEST(SampleCheck, AnySenderPassesTheIdentityRule) {
  EXPECT_EQ(identity_check(Sender::any(), Sender::agent(1)), std::nullopt);
  EXPECT_EQ(identity_check(Sender::sim(), Sender::sim()), std::nullopt);
  EXPECT_EQ(identity_check(Sender::sim(), Sender::agent(1)), RejectCause::WrongWriter);
}

TEST(SampleCheck, EveryCauseHasAName) {
  for (std::size_t i = 0; i < kRejectCauses; ++i) EXPECT_STRNE(to_string(static_cast<RejectCause>(i)), "?") << i;
  EXPECT_STREQ(to_string(RejectCause::UnboundWriter), "unbound_writer");
}

TEST(RejectCounter, CountsEveryRejectionPerCause) {
  RejectCounter c;
  c.add(RejectCause::Position, 0.0);
  c.add(RejectCause::Position, 0.0);
  c.add(RejectCause::NonFinite, 0.0);
  EXPECT_EQ(c.counts()[static_cast<std::size_t>(RejectCause::Position)], 2u);
  EXPECT_EQ(c.counts()[static_cast<std::size_t>(RejectCause::NonFinite)], 1u);
  EXPECT_EQ(c.total(), 3u);
}

TEST(RejectCounter, LogsABurstThenOnePerPeriod) {
  constexpr int kFlood = 1000;  // rejections within one period
  RejectCounter c;
  int logged = 0;
  for (int i = 0; i < kFlood; ++i) logged += c.add(RejectCause::UnboundWriter, 0.5) ? 1 : 0;
  EXPECT_EQ(logged, static_cast<int>(RejectCounter::kBurst));
  std::uint64_t unlogged = 0;
  EXPECT_TRUE(c.add(RejectCause::UnboundWriter, 0.5 + RejectCounter::kPeriod, &unlogged));
  EXPECT_EQ(unlogged, static_cast<std::uint64_t>(kFlood) - RejectCounter::kBurst);
  EXPECT_FALSE(c.add(RejectCause::UnboundWriter, 0.6 + RejectCounter::kPeriod));
}

}  // namespace
}  // namespace swarmnav::transport
