// `swarmnav pki init` (tools/pki.hpp) and the resolution of a PKI folder into the files of one
// identity (transport/dds_security.hpp, docs/SECURITY.md).
#include "swarmnav/tools/pki.hpp"
#include "../support/cli.hpp"
#include "swarmnav/transport/dds_security.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::tools {
namespace {

namespace fs = std::filesystem;
using transport::Sender;

constexpr core::AgentId kFirst = 1;
constexpr core::AgentId kLast = 3;
constexpr core::AgentId kMissing = 9;

std::string error_of(const std::string& text) {
  try {
    parse_agent_ranges(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A fresh folder per test, removed at the end.
class PkiFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarmnav-pki-" + std::to_string(getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  PkiOptions options() const {
    PkiOptions o;
    o.dir = dir_.string();
    o.swarm = "alpha";
    o.agents = parse_agent_ranges(std::to_string(kFirst) + "-" + std::to_string(kLast));
    return o;
  }
  fs::path dir_;
};

TEST(PkiAgents, RangeGivesEveryIdOnce) {
  const auto ids = parse_agent_ranges("1-8");
  ASSERT_EQ(ids.size(), 8u);
  EXPECT_EQ(ids.front(), 1u);
  EXPECT_EQ(ids.back(), 8u);
}

TEST(PkiAgents, ListAndRangesCombine) {
  const std::vector<core::AgentId> expected{1, 3, 5, 6, 7};
  EXPECT_EQ(parse_agent_ranges("1,3,5-7"), expected);
}

TEST(PkiAgents, BadRangesNameTheValue) {
  for (const std::string bad : {"", "8-1", "0-3", "a", "1,,2", "1-3,2", "1-", "99999999999"}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("--agents \"" + bad + "\""), std::string::npos) << "'" << bad << "': " << e;
  }
}

TEST_F(PkiFolder, InitCreatesEveryIdentityAndResolves) {
  pki_init(options());
  for (const Sender who : {Sender::sim(), Sender::agent(kFirst), Sender::agent(kLast)}) {
    const transport::DdsSecurity s = transport::resolve_pki(dir_.string(), who);
    EXPECT_EQ(s.swarm, "alpha");
    EXPECT_TRUE(s.enabled());
    EXPECT_EQ(s.identity_ca, (dir_ / "ca.pem").string());
    EXPECT_EQ(s.certificate, (dir_ / transport::pki_identity_name(who) / "cert.pem").string());
    EXPECT_NE(slurp(s.governance).find("S/MIME"), std::string::npos) << "governance not signed";
    EXPECT_NE(slurp(s.permissions).find("S/MIME"), std::string::npos) << "permissions not signed";
  }
  EXPECT_EQ(fs::status(dir_ / "agent-1" / "key.pem").permissions() & fs::perms::others_read, fs::perms::none);
}

TEST_F(PkiFolder, PermissionsNameTheCertificateSubjectAndOwnPartition) {
  pki_init(options());
  const std::string perm = slurp(dir_ / "agent-3" / "permissions.xml");
  EXPECT_NE(perm.find("<subject_name>CN=agent-3,O=swarm alpha</subject_name>"), std::string::npos) << perm;
  EXPECT_NE(perm.find("<partition>swarmnav/alpha/agent/3</partition>"), std::string::npos) << perm;
  EXPECT_EQ(perm.find("swarmnav/alpha/agent/1<"), std::string::npos) << "agent 3 granted agent 1's partition";
  EXPECT_EQ(perm.find("swarmnav/tick"), perm.rfind("swarmnav/tick")) << "tick granted more than once";
  const std::string sim = slurp(dir_ / "sim" / "permissions.xml");
  EXPECT_NE(sim.find("<partition>swarmnav/alpha/sim</partition>"), std::string::npos) << sim;
}

TEST_F(PkiFolder, MissingIdentityNamesTheFile) {
  pki_init(options());
  try {
    transport::resolve_pki(dir_.string(), Sender::agent(kMissing));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "agent-9" / "cert.pem").string()), std::string::npos) << e.what();
  }
}

TEST_F(PkiFolder, MissingGovernanceNamesTheFile) {
  pki_init(options());
  fs::remove(dir_ / "governance.p7s");
  try {
    transport::resolve_pki(dir_.string(), Sender::sim());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("governance.p7s"), std::string::npos) << e.what();
  }
}

TEST_F(PkiFolder, NonEmptyFolderIsRefusedWithoutForce) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "something") << "x";
  EXPECT_THROW(pki_init(options()), std::runtime_error);
  PkiOptions o = options();
  o.force = true;
  pki_init(o);
  EXPECT_FALSE(fs::exists(dir_ / "something"));
}

TEST_F(PkiFolder, SharedCaSignsASecondSwarm) {
  pki_init(options());
  PkiOptions o = options();
  const fs::path bravo = dir_ / "bravo";
  o.dir = bravo.string();
  o.swarm = "bravo";
  o.ca_from = dir_.string();
  pki_init(o);
  EXPECT_EQ(slurp(bravo / "ca.pem"), slurp(dir_ / "ca.pem"));
  EXPECT_EQ(transport::resolve_pki(bravo.string(), Sender::agent(kFirst)).swarm, "bravo");
}

TEST_F(PkiFolder, BadSwarmNameIsAnError) {
  PkiOptions o = options();
  o.swarm = "al pha";
  try {
    pki_init(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--swarm = \"al pha\""), std::string::npos) << e.what();
  }
}

TEST(PkiCli, BadAgentsIsAUsageErrorNamingTheValue) {
  const auto r = swarmnav::testing::run_swarmnav("pki init /tmp/swarmnav-pki-never --swarm alpha --agents 5-2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--agents \"5-2\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/swarmnav-pki-never"));
}

TEST(PkiPartitions, WriterPartitionNamesItsIdentity) {
  const auto who = transport::identity_of_partition("alpha", transport::writer_partition("alpha", Sender::agent(5)));
  ASSERT_TRUE(who.has_value());
  EXPECT_EQ(who->kind, Sender::Kind::Agent);
  EXPECT_EQ(who->id, 5u);
  const auto sim = transport::identity_of_partition("alpha", transport::writer_partition("alpha", Sender::sim()));
  ASSERT_TRUE(sim.has_value());
  EXPECT_EQ(sim->kind, Sender::Kind::Sim);
}

TEST(PkiPartitions, OtherSwarmOrWildcardNamesNobody) {
  EXPECT_FALSE(transport::identity_of_partition("alpha", transport::writer_partition("bravo", Sender::agent(5))));
  EXPECT_FALSE(transport::identity_of_partition("alpha", transport::reader_partition("alpha")));
  EXPECT_FALSE(transport::identity_of_partition("alpha", "swarmnav/alpha/agent/5x"));
}

}  // namespace
}  // namespace swarmnav::tools
