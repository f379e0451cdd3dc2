// Sigma agreement (agent::IndoorParams::sigma_agreement): (5.13) asks sigma_ij = sigma_ji. With
// Either an edge that i's own rules (5.18, 5.21) drop stays in G_sigma while the other end's
// broadcast of the previous tick says its own rules kept it; with Own each agent uses only its own
// rules. Also the scenario key and the runner's asymmetry count.
#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace sa = swarmnav::agent;
namespace sc = swarmnav::scenario;
using sa::Vec2;
using swarmnav::core::AgentId;
using swarmnav::core::Perception;

namespace {

// Agent i at the origin, m halfway to j and 0.01 m off the line i-j: the triangle is flat
// (|phi| = 0.011 < phi_d = 0.2) and m is closer to both ends than |r_ji| = 0.9 m, so (5.18) drops
// (i, j) and keeps (i, m).
constexpr AgentId kM = 2, kJ = 3;
const Vec2 kRelM(0.45, 0.01), kRelJ(0.9, 0.0);
constexpr std::size_t kSwarm = 10;
constexpr std::size_t kIndexM = 0, kIndexJ = 1;  // positions in the perception (sorted by id)

Perception flat_triple() {
  Perception p;
  p.id = 1;
  p.agents.push_back({kM, kRelM});
  p.agents.push_back({kJ, kRelJ});
  return p;
}

sa::IndoorParams with(sa::SigmaAgreement a) {
  sa::IndoorParams p;
  p.sigma_agreement = a;
  return p;
}

bool has(const std::vector<AgentId>& v, AgentId id) { return std::find(v.begin(), v.end(), id) != v.end(); }

const std::vector<std::int32_t> kRanks{3, 3};

}  // namespace

TEST(SigmaAgreement, OwnRulesDropTheLongEdgeOfAFlatTriangle) {
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Own));
  EXPECT_FALSE(has(g.sigma_ids(), kJ));
  EXPECT_TRUE(has(g.sigma_ids(), kM));
}

TEST(SigmaAgreement, EitherKeepsAnEdgeThePeerKept) {
  const std::vector<std::uint8_t> j_kept_me{0, 1};  // aligned with the perception: m no, j yes
  const sa::PeerKeptFlags peer(j_kept_me);
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Either), &peer);
  EXPECT_TRUE(has(g.sigma_ids(), kJ));
  EXPECT_TRUE(has(g.sigma_ids(), kM));
}

TEST(SigmaAgreement, EitherDropsAnEdgeBothEndsDrop) {
  const std::vector<std::uint8_t> nobody_kept_me{1, 0};  // m kept me, j did not
  const sa::PeerKeptFlags peer(nobody_kept_me);
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Either), &peer);
  EXPECT_FALSE(has(g.sigma_ids(), kJ));
}

TEST(SigmaAgreement, NothingHeardLeavesTheOwnDecision) {
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Either), nullptr);
  EXPECT_FALSE(has(g.sigma_ids(), kJ));
}

TEST(SigmaAgreement, OwnIgnoresWhatThePeerKept) {
  const std::vector<std::uint8_t> j_kept_me{0, 1};
  const sa::PeerKeptFlags peer(j_kept_me);
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Own), &peer);
  EXPECT_FALSE(has(g.sigma_ids(), kJ));
}

TEST(SigmaAgreement, BroadcastListsTheOwnDecisionNotTheAgreedOne) {
  const std::vector<std::uint8_t> j_kept_me{0, 1};
  const sa::PeerKeptFlags peer(j_kept_me);
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Either), &peer);
  ASSERT_TRUE(has(g.sigma_ids(), kJ));                    // agreed: kept
  EXPECT_EQ(g.own_kept_ids(), std::vector<AgentId>{kM});  // own rules: only m
}

TEST(SigmaAgreement, PeerIsAskedOnlyAboutDroppedEdges) {
  struct Counting final : sa::PeerKept {
    mutable std::vector<std::size_t> asked;
    bool kept(std::size_t k) const override {
      asked.push_back(k);
      return false;
    }
  } peer;
  sa::IndoorLocalGraph g;
  g.build(flat_triple(), kRanks, with(sa::SigmaAgreement::Either), &peer);
  EXPECT_EQ(peer.asked, std::vector<std::size_t>{kIndexJ});
}

// A wall hides m from j but not from i: i's perception holds m and j, j's holds only i. i's own
// rules drop (i, j) (witness m), j's keep (j, i): the agents disagree (5.13 broken). After one
// exchange of broadcasts, Either makes both keep the edge; Own leaves them disagreeing.
TEST(SigmaAgreement, WallHiddenWitnessAgreesAfterOneExchange) {
  for (const auto mode : {sa::SigmaAgreement::Either, sa::SigmaAgreement::Own}) {
    const auto P = with(mode);
    sa::IndoorFollower fi(P, kSwarm), fj(P, kSwarm);
    Perception pi = flat_triple();
    Perception pj;
    pj.id = kJ;
    pj.agents.push_back({1, -kRelJ});
    // Tick 0: nothing heard yet.
    fi.step(pi, kRanks);
    fj.step(pj, {3});
    ASSERT_FALSE(has(fi.sigma_neighbours(), kJ));
    ASSERT_TRUE(has(fj.sigma_neighbours(), 1));
    // Tick 1: each hears the other's tick-0 broadcast (what its own rules kept).
    const std::vector<std::uint8_t> i_hears{0, has(fj.own_kept(), 1) ? std::uint8_t{1} : std::uint8_t{0}};
    const std::vector<std::uint8_t> j_hears{has(fi.own_kept(), kJ) ? std::uint8_t{1} : std::uint8_t{0}};
    const sa::PeerKeptFlags peer_i(i_hears), peer_j(j_hears);
    fi.step(pi, kRanks, &peer_i);
    fj.step(pj, {3}, &peer_j);
    const bool i_keeps = has(fi.sigma_neighbours(), kJ), j_keeps = has(fj.sigma_neighbours(), 1);
    if (mode == sa::SigmaAgreement::Either) {
      EXPECT_TRUE(i_keeps);
      EXPECT_TRUE(j_keeps);
    } else {
      EXPECT_NE(i_keeps, j_keeps);
    }
  }
}

TEST(SigmaAgreement, DefaultIsEither) {
  EXPECT_EQ(sa::IndoorParams{}.sigma_agreement, sa::SigmaAgreement::Either);
  EXPECT_STREQ(sa::to_string(sa::SigmaAgreement::Either), "either");
  EXPECT_STREQ(sa::to_string(sa::SigmaAgreement::Own), "own");
}

TEST(SigmaAgreementScenario, KeyIsReadAndWrittenBack) {
  const auto s = sc::load_scenario_text("mode: indoor\nindoor:\n  sigma_agreement: own\n", "own.yaml");
  EXPECT_EQ(s.indoor.sigma_agreement, sa::SigmaAgreement::Own);
  const auto back = sc::load_scenario_text(sc::to_yaml(s), "back.yaml");
  EXPECT_EQ(back.indoor.sigma_agreement, sa::SigmaAgreement::Own);
  EXPECT_EQ(back, s);
}

TEST(SigmaAgreementScenario, UnknownValueNamesTheKey) {
  try {
    sc::load_scenario_text("mode: indoor\nindoor:\n  sigma_agreement: both\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "indoor.sigma_agreement");
    EXPECT_NE(std::string(e.what()).find("both"), std::string::npos) << e.what();
  }
}

// In the w = 0.9 m straight corridor (seed 1) walls make the agents' own rules disagree on a few
// hundred agent-ticks; the agreement leaves only the one-tick lag of the exchange (measured 456 ->
// 92 when written).
TEST(SigmaAgreementRun, FewerAsymmetricEdgesThanOwnRules) {
  auto run = [](sa::SigmaAgreement a) {
    auto s = sc::default_indoor_corridor("straight", 0.9, 30, 1);
    s.indoor.sigma_agreement = a;
    swarmnav::sim::IndoorRunOptions o;
    o.record_every = 0;
    o.threads = 1;
    return swarmnav::sim::run_indoor(swarmnav::scenario::indoor_sim_config(s), o);
  };
  const auto own = run(sa::SigmaAgreement::Own);
  const auto either = run(sa::SigmaAgreement::Either);
  ASSERT_GT(own.sigma_asymmetric, 0u);
  EXPECT_LT(either.sigma_asymmetric * 2, own.sigma_asymmetric);
}
