// IdentityBook (transport/identity_book.hpp): who is bound to which identity, and when.
#include "swarmnav/transport/identity_book.hpp"

#include <gtest/gtest.h>

namespace swarmnav::transport {
namespace {

IdentityBook::Key key(std::uint8_t n) {
  IdentityBook::Key k{};
  k[0] = n;
  return k;
}
const IdentityBook::Key kGenuine = key(1);
const IdentityBook::Key kRogue = key(2);
const IdentityBook::Key kRejoined = key(3);

bool is(const Sender& s, Sender::Kind kind, core::AgentId id = 0) {
  return s.kind == kind && (kind != Sender::Kind::Agent || s.id == id);
}

TEST(IdentityClaim, RoundTrips) {
  EXPECT_EQ(identity_claim(Sender::sim()), "sim");
  EXPECT_EQ(identity_claim(Sender::agent(12)), "agent:12");
  ASSERT_TRUE(parse_identity_claim("agent:12"));
  EXPECT_TRUE(is(*parse_identity_claim("agent:12"), Sender::Kind::Agent, 12));
  EXPECT_TRUE(is(*parse_identity_claim("sim"), Sender::Kind::Sim));
}

TEST(IdentityClaim, GarbageIsNoClaim) {
  for (const char* bad : {"", "agent:", "agent:x", "agent:-1", "agent:99999999999", "Sim", "agent 3"})
    EXPECT_FALSE(parse_identity_claim(bad)) << bad;
}

TEST(IdentityBook, FirstClaimantIsBound) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.discovered(kRogue, "agent:1");
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Agent, 1));
  EXPECT_TRUE(is(b.who(kRogue), Sender::Kind::Unbound));
}

TEST(IdentityBook, ParticipantWithoutClaimIsUnbound) {
  IdentityBook b;
  b.discovered(kRogue, "");
  EXPECT_TRUE(is(b.who(kRogue), Sender::Kind::Unbound));
  EXPECT_TRUE(is(b.who(key(9)), Sender::Kind::Unbound));  // never discovered
}

TEST(IdentityBook, OwnIdentityIsNeverBoundToAnother) {
  IdentityBook b;
  b.reserve(Sender::agent(4));
  b.discovered(kRogue, "agent:4");
  EXPECT_TRUE(is(b.who(kRogue), Sender::Kind::Unbound));
}

TEST(IdentityBook, RejoinBeforeTheSealTakesOver) {
  IdentityBook b;
  b.discovered(kGenuine, "sim");
  b.discovered(kRejoined, "sim");  // the new participant is discovered before the old one leaves
  b.removed(kGenuine);
  EXPECT_TRUE(is(b.who(kRejoined), Sender::Kind::Sim));
}

TEST(IdentityBook, AfterTheSealNoNewcomerIsBound) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.seal();
  b.discovered(kRogue, "agent:1");
  b.removed(kGenuine);  // the genuine agent died
  EXPECT_TRUE(is(b.who(kRogue), Sender::Kind::Unbound));
  b.discovered(kRejoined, "agent:2");  // not even for a free identity
  EXPECT_TRUE(is(b.who(kRejoined), Sender::Kind::Unbound));
}

TEST(IdentityBook, RemovedParticipantIsUnbound) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.removed(kGenuine);
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Unbound));
}

TEST(IdentityBook, ReannouncedParticipantKeepsItsBinding) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.discovered(kGenuine, "agent:1");
  b.discovered(kRogue, "agent:1");
  b.removed(kRogue);
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Agent, 1));
}

TEST(IdentityBook, ParticipantThatLeftAfterTheSealTakesItsIdentityBackWhenItReturns) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.seal();
  b.removed(kGenuine);                 // frozen past its participant lease
  b.discovered(kGenuine, "agent:1");  // thawed: the same GUID prefix announces again
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Agent, 1));
}

TEST(IdentityBook, ReturningParticipantCannotTakeAnotherIdentity) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.seal();
  b.removed(kGenuine);
  b.discovered(kGenuine, "agent:2");  // it held agent:1, not agent:2
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Unbound));
}

TEST(IdentityBook, ReturningParticipantDoesNotDisplaceTheOneThatTookItsIdentity) {
  IdentityBook b;
  b.discovered(kGenuine, "agent:1");
  b.discovered(kRejoined, "agent:1");  // claimed before the seal: takes agent:1 when kGenuine leaves
  b.seal();
  b.removed(kGenuine);
  ASSERT_TRUE(is(b.who(kRejoined), Sender::Kind::Agent, 1));
  b.discovered(kGenuine, "agent:1");
  EXPECT_TRUE(is(b.who(kGenuine), Sender::Kind::Unbound));
  EXPECT_TRUE(is(b.who(kRejoined), Sender::Kind::Agent, 1));
}

}  // namespace
}  // namespace swarmnav::transport
