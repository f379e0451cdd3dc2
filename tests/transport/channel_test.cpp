// Receiver-side channel model (transport/channel.hpp): exact delivery ticks on hand-built graphs,
// loss statistics, burst lengths, independence from the push order.
#include "swarmnav/transport/channel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

namespace swarmnav::transport {
namespace {

constexpr double kTs = 0.1;       // s, outdoor sampling period (Table 4.3)
constexpr double kTauCom = 0.2;   // s, one-hop delay (4.5.3) = 2 ticks
constexpr double kRange = 10.0;   // m, d_com of the hand-built graphs
constexpr double kSpacing = 8.0;  // m, < kRange: neighbours on a chain are one hop apart
constexpr std::uint64_t kSeed = 42;
constexpr core::AgentId kSelf = 1;

core::ChannelParams params(double tau_com = kTauCom, double d_com = kRange) {
  core::ChannelParams p;
  p.tau_com = tau_com;
  p.d_com = d_com;
  return p;
}

core::SwarmEntry entry(core::AgentId id, std::uint64_t s, const core::Vec3& r_o) {
  core::SwarmEntry e;
  e.agent_id = id;
  e.seq = s;
  e.stamp = static_cast<double>(s) * kTs;
  e.r_o = r_o;
  return e;
}

core::Vec3 on_chain(int i) { return core::Vec3(0.0, i * kSpacing, 0.0); }

// Runs ticks 0..last: own position fixed at the origin; `senders` push entries at `send_tick`.
// Returns (delivery tick, sender) pairs.
struct Delivery {
  std::uint64_t k;
  core::AgentId id;
  std::uint64_t s;
};
std::vector<Delivery> run(ReceiverChannel& ch, const std::vector<core::SwarmEntry>& raw, std::uint64_t last) {
  for (const auto& e : raw) ch.push(e);
  std::vector<Delivery> out;
  for (std::uint64_t k = 0; k <= last; ++k) {
    ch.set_own(k, core::Vec3::Zero());
    for (const auto& e : ch.deliver(k)) out.push_back({k, e.agent_id, e.seq});
  }
  return out;
}

TEST(Channel, OneHopDeliveredAfterTauCom) {
  constexpr std::uint64_t kSend = 3;
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  auto d = run(ch, {entry(2, kSend, on_chain(1))}, 20);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].k, kSend + 2);  // 0.2 s / 0.1 s = 2 ticks
  EXPECT_EQ(d[0].id, 2u);
}

TEST(Channel, TwoHopChainDoublesTheDelay) {
  constexpr std::uint64_t kSend = 0;
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  // self at 0 m, agent 2 at 8 m (1 hop), agent 3 at 16 m (2 hops, 16 m > d_com).
  auto d = run(ch, {entry(3, kSend, on_chain(2)), entry(2, kSend, on_chain(1))}, 20);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].id, 2u);
  EXPECT_EQ(d[0].k, kSend + 2);
  EXPECT_EQ(d[1].id, 3u);
  EXPECT_EQ(d[1].k, kSend + 4);
}

// Partitions (fault kind partition): messages across the group sent in [from, to) are dropped.
constexpr std::uint64_t kCutFrom = 5, kCutTo = 10;  // send ticks

TEST(Channel, PartitionDropsMessagesAcrossItsWindowOnly) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  ch.add_partition({kCutFrom, kCutTo, {2}});  // agent 2 cut from the rest, self included
  std::vector<core::SwarmEntry> raw;
  for (std::uint64_t s = 0; s < 15; ++s) raw.push_back(entry(2, s, on_chain(1)));
  const auto d = run(ch, raw, 30);
  std::vector<std::uint64_t> sent;
  for (const auto& x : d) sent.push_back(x.s);
  for (std::uint64_t s = 0; s < 15; ++s)
    EXPECT_EQ(std::count(sent.begin(), sent.end(), s), (s >= kCutFrom && s < kCutTo) ? 0 : 1) << "send tick " << s;
  EXPECT_EQ(ch.stats().partitioned, kCutTo - kCutFrom);
}

TEST(Channel, PartitionKeepsMessagesOnTheSameSide) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  ch.add_partition({kCutFrom, kCutTo, {kSelf, 2}});  // self and 2 on the same side
  const auto d = run(ch, {entry(2, kCutFrom, on_chain(1)), entry(3, kCutFrom, on_chain(1))}, 20);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].id, 2u);  // 3 is across
}

TEST(Channel, PartitionCutsBothWays) {
  const Partition p{kCutFrom, kCutTo, {4, 7}};
  EXPECT_TRUE(p.cuts(4, 1, kCutFrom));
  EXPECT_TRUE(p.cuts(1, 4, kCutTo - 1));
  EXPECT_FALSE(p.cuts(4, 7, kCutFrom));
  EXPECT_FALSE(p.cuts(1, 2, kCutFrom));
  EXPECT_FALSE(p.cuts(4, 1, kCutTo));
  EXPECT_FALSE(p.cuts(4, 1, kCutFrom - 1));
}

TEST(Channel, UnreachableSenderNeverDelivered) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  // Agent 3 at 16 m without agent 2 to relay: no path.
  auto d = run(ch, {entry(3, 0, on_chain(2))}, 50);
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(ch.stats().unreachable, 1u);
}

TEST(Channel, RelayAbsentAtSendTickBreaksThePath) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  // Relay 2 present at tick 0 only; agent 3 sends at ticks 0 and 1.
  auto d = run(ch, {entry(2, 0, on_chain(1)), entry(3, 0, on_chain(2)), entry(3, 1, on_chain(2))}, 20);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1].id, 3u);
  EXPECT_EQ(d[1].s, 0u);
}

TEST(Channel, ExactlyAtRangeIsNotOneHop) {
  ReceiverChannel ch(kSelf, params(kTauCom, kRange), kTs, kSeed);
  // (4.2) neighbours when the distance is below d_com: exactly d_com is not a link.
  auto d = run(ch, {entry(2, 0, core::Vec3(kRange, 0.0, 0.0))}, 20);
  EXPECT_TRUE(d.empty());
}

TEST(Channel, TauNotMultipleOfTsRoundsUp) {
  constexpr double kTau = 0.25;  // s = 2.5 ticks -> 3 ticks
  ReceiverChannel ch(kSelf, params(kTau), kTs, kSeed);
  auto d = run(ch, {entry(2, 5, on_chain(1)), entry(3, 5, on_chain(2))}, 30);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].k, 5u + 3u);  // ceil(2.5)
  EXPECT_EQ(d[1].k, 5u + 5u);  // 2 hops: 0.5 s = 5 ticks exactly, not 6
}

TEST(Channel, ZeroDelayStillTakesOneTick) {
  ReceiverChannel ch(kSelf, params(0.0), kTs, kSeed);
  auto d = run(ch, {entry(2, 7, on_chain(1))}, 20);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].k, 8u);
}

TEST(Channel, DeliveryAtOrBeforeKWhenTicksAreSkipped) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  ch.set_own(0, core::Vec3::Zero());
  ch.push(entry(2, 0, on_chain(1)));
  EXPECT_TRUE(ch.deliver(1).empty());
  const auto out = ch.deliver(10);  // due at 2, returned at the first call past it
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(ch.deliver(11).empty());  // returned once only
}

TEST(Channel, OutputSortedBySendTickThenSender) {
  ReceiverChannel ch(kSelf, params(0.0), kTs, kSeed);
  ch.set_own(0, core::Vec3::Zero());
  ch.set_own(1, core::Vec3::Zero());
  ch.push(entry(4, 1, on_chain(1)));
  ch.push(entry(3, 0, on_chain(1)));
  ch.push(entry(2, 1, on_chain(1)));
  ch.push(entry(5, 0, on_chain(1)));
  const auto out = ch.deliver(5);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].seq, 0u);
  EXPECT_EQ(out[0].agent_id, 3u);
  EXPECT_EQ(out[1].agent_id, 5u);
  EXPECT_EQ(out[2].seq, 1u);
  EXPECT_EQ(out[2].agent_id, 2u);
  EXPECT_EQ(out[3].agent_id, 4u);
}

TEST(Channel, OwnAndDuplicateEntriesIgnored) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  auto d = run(ch, {entry(kSelf, 0, on_chain(0)), entry(2, 0, on_chain(1)), entry(2, 0, on_chain(1))}, 10);
  EXPECT_EQ(d.size(), 1u);
  EXPECT_EQ(ch.stats().duplicate, 1u);
}

TEST(Channel, UsesOwnPositionOfTheSendTick) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  // Receiver far away at tick 0, next to the sender at tick 1: only the tick-1 entry arrives.
  ch.set_own(0, core::Vec3(0.0, 100.0, 0.0));
  ch.set_own(1, core::Vec3::Zero());
  ch.push(entry(2, 0, on_chain(1)));
  ch.push(entry(2, 1, on_chain(1)));
  std::vector<core::SwarmEntry> got;
  for (std::uint64_t k = 2; k < 10; ++k) {
    ch.set_own(k, core::Vec3::Zero());
    for (auto& e : ch.deliver(k)) got.push_back(e);
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 1u);
}

TEST(Channel, NonFinitePositionIsUnreachable) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  auto d = run(ch, {entry(2, 0, core::Vec3(std::nan(""), 0.0, 0.0))}, 10);
  EXPECT_TRUE(d.empty());
}

TEST(Channel, LossZeroDeliversAll) {
  constexpr std::uint64_t kTicks = 1000;
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  std::vector<core::SwarmEntry> raw;
  for (std::uint64_t s = 0; s < kTicks; ++s) raw.push_back(entry(2, s, on_chain(1)));
  EXPECT_EQ(run(ch, raw, kTicks + 10).size(), kTicks);
}

TEST(Channel, LossOneDeliversNothing) {
  constexpr std::uint64_t kTicks = 1000;
  core::ChannelParams p = params();
  p.loss = 1.0;
  ReceiverChannel ch(kSelf, p, kTs, kSeed);
  std::vector<core::SwarmEntry> raw;
  for (std::uint64_t s = 0; s < kTicks; ++s) raw.push_back(entry(2, s, on_chain(1)));
  EXPECT_TRUE(run(ch, raw, kTicks + 10).empty());
  EXPECT_EQ(ch.stats().lost, kTicks);
}

// Loss rate over n independent draws: |lost - n p| <= 5 sigma, sigma = sqrt(n p (1 - p)).
TEST(Channel, IndependentLossRateWithinBinomialBound) {
  constexpr std::uint64_t kDraws = 100000;
  constexpr double kP = 0.1;
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    LinkLoss link(kP, 1.0, seed, kSelf, 2);
    std::uint64_t lost = 0;
    for (std::uint64_t s = 0; s < kDraws; ++s) lost += link.lost(s) ? 1 : 0;
    const double sigma = std::sqrt(kDraws * kP * (1.0 - kP));
    EXPECT_NEAR(static_cast<double>(lost), kDraws * kP, 5.0 * sigma) << "seed " << seed;
  }
}

TEST(Channel, IndependentLossHasNoCorrelation) {
  constexpr std::uint64_t kDraws = 100000;
  constexpr double kP = 0.3;
  LinkLoss link(kP, 1.0, kSeed, kSelf, 2);
  std::uint64_t lost = 0, pairs = 0;
  bool prev = link.lost(0);
  for (std::uint64_t s = 1; s < kDraws; ++s) {
    bool cur = link.lost(s);
    lost += prev ? 1 : 0;
    pairs += (prev && cur) ? 1 : 0;
    prev = cur;
  }
  // P(loss | previous lost) = p: binomial bound on `lost` trials.
  const double sigma = std::sqrt(lost * kP * (1.0 - kP));
  EXPECT_NEAR(static_cast<double>(pairs), lost * kP, 5.0 * sigma);
}

struct BurstStats {
  double loss_rate;
  double mean_burst;
  std::uint64_t bursts;
};
BurstStats burst_stats(LinkLoss& link, std::uint64_t n) {
  std::uint64_t lost = 0, bursts = 0;
  bool prev = false;
  for (std::uint64_t s = 0; s < n; ++s) {
    const bool cur = link.lost(s);
    lost += cur ? 1 : 0;
    if (cur && !prev) ++bursts;
    prev = cur;
  }
  return {static_cast<double>(lost) / n, static_cast<double>(lost) / bursts, bursts};
}

TEST(Channel, BurstLossKeepsRateAndMeanBurstLength) {
  constexpr std::uint64_t kDraws = 200000;
  constexpr double kP = 0.2;
  constexpr double kBurst = 4.0;
  LinkLoss link(kP, kBurst, kSeed, kSelf, 2);
  const BurstStats st = burst_stats(link, kDraws);
  // Burst lengths are geometric with mean L: std of the mean ~ sqrt(L (L - 1) / bursts).
  const double sigma_burst = std::sqrt(kBurst * (kBurst - 1.0) / st.bursts);
  EXPECT_NEAR(st.mean_burst, kBurst, 5.0 * sigma_burst);
  // Correlated draws widen the rate's spread: bound with the effective sample count n / (2L).
  const double sigma_rate = std::sqrt(kP * (1.0 - kP) * 2.0 * kBurst / kDraws);
  EXPECT_NEAR(st.loss_rate, kP, 5.0 * sigma_rate);
}

TEST(Channel, IndependentLossBurstsAreShort) {
  constexpr std::uint64_t kDraws = 200000;
  constexpr double kP = 0.2;
  LinkLoss link(kP, 1.0, kSeed, kSelf, 2);
  const BurstStats st = burst_stats(link, kDraws);
  const double expected = 1.0 / (1.0 - kP);  // geometric run of a Bernoulli(p)
  EXPECT_NEAR(st.mean_burst, expected, 0.05);
}

TEST(Channel, LinkLossAnswerDoesNotDependOnQueryOrder) {
  constexpr std::uint64_t kN = 500;
  LinkLoss forward(0.3, 3.0, kSeed, kSelf, 2);
  LinkLoss backward(0.3, 3.0, kSeed, kSelf, 2);
  std::vector<bool> a(kN), b(kN);
  for (std::uint64_t s = 0; s < kN; ++s) a[s] = forward.lost(s);
  for (std::uint64_t s = kN; s-- > 0;) b[s] = backward.lost(s);
  EXPECT_EQ(a, b);
}

TEST(Channel, LossDependsOnSeedAndLink) {
  constexpr std::uint64_t kN = 2000;
  LinkLoss base(0.5, 1.0, kSeed, kSelf, 2), other_seed(0.5, 1.0, kSeed + 1, kSelf, 2),
      other_link(0.5, 1.0, kSeed, kSelf, 3);
  int diff_seed = 0, diff_link = 0;
  for (std::uint64_t s = 0; s < kN; ++s) {
    const bool x = base.lost(s);
    diff_seed += x != other_seed.lost(s);
    diff_link += x != other_link.lost(s);
  }
  EXPECT_GT(diff_seed, static_cast<int>(kN / 4));
  EXPECT_GT(diff_link, static_cast<int>(kN / 4));
}

// Property: with loss and jitter on, the deliveries are the same whatever the push order.
TEST(Channel, IndependentOfPushOrder) {
  constexpr std::uint64_t kTicks = 200;
  constexpr int kAgents = 8;
  core::ChannelParams p = params(0.15, 12.0);
  p.loss = 0.2;
  p.burst_length = 2.0;
  p.jitter = 0.05;
  std::vector<core::SwarmEntry> raw;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-15.0, 15.0);
  for (std::uint64_t s = 0; s < kTicks; ++s)
    for (core::AgentId j = 2; j < 2 + kAgents; ++j) raw.push_back(entry(j, s, core::Vec3(pos(rng), pos(rng), 0.0)));

  auto collect = [&](std::vector<core::SwarmEntry> order) {
    ReceiverChannel ch(kSelf, p, kTs, kSeed);
    std::vector<Delivery> out;
    // Push each tick's entries (shuffled) just before the deliver that evaluates it.
    std::size_t next = 0;
    std::stable_sort(order.begin(), order.end(), [](auto& a, auto& b) { return a.seq < b.seq; });
    for (std::uint64_t k = 0; k <= kTicks + 20; ++k) {
      ch.set_own(k, core::Vec3::Zero());
      while (next < order.size() && order[next].seq < k) ch.push(order[next++]);
      for (const auto& e : ch.deliver(k)) out.push_back({k, e.agent_id, e.seq});
    }
    return out;
  };
  auto ref = collect(raw);
  std::vector<core::SwarmEntry> shuffled = raw;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  auto other = collect(shuffled);
  ASSERT_EQ(ref.size(), other.size());
  ASSERT_GT(ref.size(), 0u);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(ref[i].k, other[i].k);
    EXPECT_EQ(ref[i].id, other[i].id);
    EXPECT_EQ(ref[i].s, other[i].s);
  }
}

TEST(Channel, HopsAreSymmetric) {
  constexpr int kNodes = 40;
  constexpr double kDcom = 4.0;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(0.0, 20.0);
  std::vector<core::Vec3> r(kNodes);
  for (auto& x : r) x = core::Vec3(pos(rng), pos(rng), pos(rng) * 0.1);
  std::vector<std::vector<int>> h;
  for (int i = 0; i < kNodes; ++i) h.push_back(hop_counts(r, i, kDcom));
  for (int i = 0; i < kNodes; ++i)
    for (int j = 0; j < kNodes; ++j) EXPECT_EQ(h[i][j], h[j][i]) << i << "," << j;
}

TEST(Channel, GridBfsMatchesBruteForce) {
  constexpr int kNodes = 300;  // above the brute-force size: the grid path runs
  constexpr double kDcom = 3.0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 40.0);
  std::vector<core::Vec3> r(kNodes);
  for (auto& x : r) x = core::Vec3(pos(rng), pos(rng), 0.0);
  const auto h = hop_counts(r, 0, kDcom);
  // Brute-force BFS by relaxation.
  std::vector<int> ref(kNodes, -1);
  ref[0] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < kNodes; ++i)
      for (int j = 0; j < kNodes; ++j)
        if (ref[i] >= 0 && (r[i] - r[j]).norm() < kDcom && (ref[j] < 0 || ref[j] > ref[i] + 1)) {
          ref[j] = ref[i] + 1;
          changed = true;
        }
  }
  EXPECT_EQ(h, ref);
  EXPECT_GT(*std::max_element(h.begin(), h.end()), 2);  // the case really is multi-hop
}

TEST(Channel, JitterNeverDeliversBeforeOneTick) {
  constexpr std::uint64_t kTicks = 2000;
  core::ChannelParams p = params(0.0);
  p.jitter = 0.5;
  ReceiverChannel ch(kSelf, p, kTs, kSeed);
  for (std::uint64_t s = 0; s < kTicks; ++s) EXPECT_GE(ch.delay_ticks(2, s, 1), 1u);
}

TEST(Channel, JitterSpreadsTheDelay) {
  constexpr std::uint64_t kTicks = 20000;
  constexpr double kJitter = 0.1;       // s
  core::ChannelParams p = params(1.0);  // 10 ticks mean: clamping at 0 is negligible
  p.jitter = kJitter;
  ReceiverChannel ch(kSelf, p, kTs, kSeed);
  double sum = 0.0, sum2 = 0.0;
  for (std::uint64_t s = 0; s < kTicks; ++s) {
    const double d = static_cast<double>(ch.delay_ticks(2, s, 1));
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / kTicks;
  const double sd = std::sqrt(sum2 / kTicks - mean * mean);
  // ceil() adds ~0.5 tick on average; the spread is jitter/Ts = 1 tick (plus rounding ~0.29).
  EXPECT_NEAR(mean, 10.5, 0.1);
  EXPECT_NEAR(sd, std::sqrt(1.0 + 1.0 / 12.0), 0.1);
}

TEST(Channel, LateEntryStillDelivered) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  ch.set_own(0, core::Vec3::Zero());
  ch.set_own(1, core::Vec3::Zero());
  EXPECT_TRUE(ch.deliver(1).empty());  // tick 0 evaluated with no entry
  ch.push(entry(2, 0, on_chain(1)));   // arrives after
  const auto out = ch.deliver(2);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(ch.stats().late, 1u);
}

TEST(Channel, EntriesBeforeFirstOwnPositionDropped) {
  ReceiverChannel ch(kSelf, params(), kTs, kSeed);
  ch.push(entry(2, 0, on_chain(1)));
  ch.set_own(1, core::Vec3::Zero());
  EXPECT_TRUE(ch.deliver(5).empty());
  EXPECT_EQ(ch.stats().no_own, 1u);
}

TEST(Channel, InvalidParamsNamed) {
  core::ChannelParams p;
  p.d_com = -1.0;
  try {
    ReceiverChannel ch(kSelf, p, kTs, kSeed);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d_com"), std::string::npos);
  }
  core::ChannelParams q;
  q.loss = 0.9;
  q.burst_length = 2.0;  // < 0.9 / 0.1 = 9: no Gilbert chain has this rate and burst
  EXPECT_THROW(ReceiverChannel(kSelf, q, kTs, kSeed), std::invalid_argument);
  EXPECT_THROW(ReceiverChannel(kSelf, core::ChannelParams{}, 0.0, kSeed), std::invalid_argument);
  core::ChannelParams r;
  r.loss = std::nan("");
  EXPECT_THROW(ReceiverChannel(kSelf, r, kTs, kSeed), std::invalid_argument);
}

// ---- indoor: one hop to sensed agents, one tick ----
TEST(SensedChannel, SensedAgentDeliveredNextTick) {
  SensedChannel ch(kSelf, core::ChannelParams{}, 0.01, kSeed);
  ch.push(entry(2, 4, on_chain(5)));  // position irrelevant indoors
  ch.push(entry(3, 4, on_chain(1)));
  ch.set_sensed(4, {2});
  EXPECT_TRUE(ch.deliver(4).empty());
  const auto out = ch.deliver(5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].agent_id, 2u);
  EXPECT_EQ(ch.stats().unreachable, 1u);
}

TEST(SensedChannel, LossAppliesIndoors) {
  core::ChannelParams p;
  p.loss = 1.0;
  SensedChannel ch(kSelf, p, 0.01, kSeed);
  ch.push(entry(2, 0, on_chain(1)));
  ch.set_sensed(0, {2});
  EXPECT_TRUE(ch.deliver(1).empty());
  EXPECT_EQ(ch.stats().lost, 1u);
}

TEST(SensedChannel, SensedSetOfTheSendTickCounts) {
  SensedChannel ch(kSelf, core::ChannelParams{}, 0.01, kSeed);
  ch.push(entry(2, 0, on_chain(1)));
  ch.push(entry(2, 1, on_chain(1)));
  ch.set_sensed(0, {});
  ch.set_sensed(1, {2});
  std::vector<core::SwarmEntry> got;
  for (std::uint64_t k = 0; k < 4; ++k)
    for (auto& e : ch.deliver(k)) got.push_back(e);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 1u);
}

}  // namespace
}  // namespace swarmnav::transport
