// DDS-Security over the real processes (docs/SECURITY.md): the default mission with every process
// authenticated and its traffic encrypted runs in lockstep to the same ticks.csv as the in-process
// run, byte for byte, in both topologies; and a rogue participant (tests/integration/rogue) that
// joins a running secure mission and publishes every forgery of issue 14 gets none of them to an
// agent or the sim, checked at the data level (ticks.csv and events.csv equal the in-process run's)
// - without a certificate, with a certificate of another CA, with the identity of another swarm
// under the same CA, and with agent 3's own identity forging agent 5's samples.
#include "swarmnav/transport/dds_security.hpp"
#include "../support/rogue_run.hpp"
#include "../support/run_files.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"
#include "swarmnav/tools/pki.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;
using swarmnav::testing::slurp;
using transport::Sender;

constexpr int kAgents = 8;               // the thesis outdoor test (4.5.2)
constexpr core::AgentId kLeader = 1;     // the default mission's leader
constexpr core::AgentId kThief = 3;      // the agent whose identity the rogue holds
constexpr core::AgentId kVictim = 5;     // the agent whose samples it forges
constexpr int kPeerRange = kAgents + 3;  // participant ids a secure run announces to (process/security.hpp)
constexpr double kStartTimeout = 90.0;   // s for the mission to start
constexpr double kRogueSeconds = 3.0;    // s of wall time the rogue publishes
constexpr double kTickWait = 3.0;        // s a rogue the swarm ignores waits for a tick before forging blind
constexpr double kRogueTimeout = 60.0;   // s for the rogue to finish
constexpr int kMinTicksAhead = 1;        // the mission has started when the rogue joins
constexpr int kLaps = 4;                 // the leader flies its path this many times: long enough to attack

// The key material of the tests, made once: the run's swarm "alpha" (CA A), a swarm "alpha" of
// another CA (B), and a swarm "bravo" under CA A.
struct Pki {
  fs::path root, alpha, other_ca, bravo;
};

const Pki& pki() {
  static const Pki p = [] {
    Pki k;
    k.root = fs::temp_directory_path() / ("swarmnav-security-" + std::to_string(getpid()));
    fs::remove_all(k.root);
    k.alpha = k.root / "alpha";
    k.other_ca = k.root / "other-ca";
    k.bravo = k.root / "bravo";
    tools::PkiOptions o;
    o.swarm = "alpha";
    o.agents = tools::parse_agent_ranges("1-" + std::to_string(kAgents));
    o.dir = k.alpha.string();
    tools::pki_init(o);
    o.dir = k.other_ca.string();
    tools::pki_init(o);
    o.dir = k.bravo.string();
    o.swarm = "bravo";
    o.ca_from = k.alpha.string();
    tools::pki_init(o);
    return k;
  }();
  return p;
}

// The rogue's arguments for identity `who` of PKI `dir` ("" = no certificate), writers in
// `partition`, its tick reader in `read_partition`.
std::vector<std::string> rogue_args(const fs::path& dir, const Sender& who, const std::string& partition,
                                    const std::string& read_partition, bool blind) {
  std::vector<std::string> a{SWARMNAV_ROGUE,
                             "--peers",
                             std::to_string(kPeerRange),
                             "--profiles",
                             transport::default_profiles_file(),
                             "--leader",
                             std::to_string(kLeader),
                             "--victim",
                             std::to_string(kVictim),
                             "--agents",
                             std::to_string(kAgents),
                             "--duration",
                             std::to_string(kRogueSeconds),
                             "--tick-wait",
                             std::to_string(kTickWait),
                             "--partition",
                             partition};
  if (!read_partition.empty()) a.insert(a.end(), {"--read-partition", read_partition});
  if (blind) a.push_back("--blind");
  if (!dir.empty()) {
    const transport::DdsSecurity s = transport::resolve_pki(dir.string(), who);
    a.insert(a.end(), {"--ca", s.identity_ca, "--cert", s.certificate, "--key", s.private_key, "--governance",
                       s.governance, "--permissions", s.permissions});
    if (who.kind == Sender::Kind::Agent) a.insert(a.end(), {"--spare", std::to_string(who.id)});
  }
  return a;
}

struct Rogue {
  std::vector<std::string> args;
  std::string output;  // filled by the run
  swarmnav::testing::RogueRun run;
};

// Runs the mission (laps: the leader's path repeated, for a rogue to attack) over DDS with PKI
// `run_pki` in `topology`, the rogues one after the other against it, and checks the run folder
// against the in-process run's. Returns summary.json.
nlohmann::json secure_run(const std::string& name, const fs::path& run_pki, scenario::Topology topology, int laps,
                          std::vector<Rogue>& rogues) {
  const fs::path dir = pki().root / "runs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  scenario::Scenario s = swarmnav::testing::lapped_mission(kAgents, laps, "default_secure", topology);
  sim::run_inproc(scenario::mission_config(s), (dir / "inproc").string());

  s.security.pki = run_pki.string();
  LaunchOptions opt;
  opt.bin_dir = SWARMNAV_BIN_DIR;
  opt.progress = false;
  std::thread attacker([&] {
    for (std::size_t i = 0; i < rogues.size(); ++i) {
      const fs::path log = dir / ("rogue-" + std::to_string(i) + ".out");
      rogues[i].run = swarmnav::testing::run_rogue_once(
          dir / "dds", kMinTicksAhead, kStartTimeout, kRogueTimeout, [&](const fs::path&) { return rogues[i].args; },
          log);
      rogues[i].output = slurp(log);
    }
  });
  int code = -1;
  std::string error;
  try {
    code = run_dds(s, (dir / "dds").string(), false, opt);
  } catch (const std::exception& e) {
    error = e.what();
  }
  attacker.join();
  for (const Rogue& r : rogues) {
    EXPECT_TRUE(r.run.error.empty()) << r.run.error << "\n" << r.output;
    EXPECT_EQ(r.run.status, 0) << r.output;
  }
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_EQ(code, 0) << "the mission did not succeed";
  EXPECT_NE(slurp(dir / "dds" / "logs" / "launcher.log").find("secure run"), std::string::npos)
      << "the run was not secure";
  // Nothing forged was taken: the same run as in one process (which the run without security
  // equals).
  EXPECT_TRUE(slurp(dir / "inproc" / "ticks.csv") == slurp(dir / "dds" / "ticks.csv")) << "ticks.csv differs";
  EXPECT_TRUE(slurp(dir / "inproc" / "events.csv") == slurp(dir / "dds" / "events.csv")) << "events.csv differs";
  nlohmann::json summary = nlohmann::json::object();
  if (fs::exists(dir / "dds" / "summary.json")) summary = swarmnav::testing::summary_of(dir / "dds");
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
  return summary;
}

// Total rejections counted by every process (summary.json "rejected"), 0 when none.
long total_rejections(const nlohmann::json& summary) {
  long n = 0;
  if (!summary.contains("rejected")) return 0;
  for (const auto& [process, counts] : summary["rejected"].items())
    if (counts.is_object())
      for (const auto& [cause, k] : counts.items())
        if (k.is_number() && cause != "total") n += k.get<long>();
  return n;
}

TEST(DdsSecurity, DefaultMissionP2pEqualsInprocRun) {
  std::vector<Rogue> none;
  const auto summary = secure_run("p2p", pki().alpha, scenario::Topology::P2p, 1, none);
  EXPECT_EQ(total_rejections(summary), 0) << summary.dump(2);
}

TEST(DdsSecurity, DefaultMissionRelayEqualsInprocRun) {
  std::vector<Rogue> none;
  const auto summary = secure_run("relay", pki().alpha, scenario::Topology::Relay, 1, none);
  EXPECT_EQ(total_rejections(summary), 0) << summary.dump(2);
}

// No certificate: the secure participants never talk to it; not one forged sample reaches a
// validator (no rejection at all), and it never sees a tick.
TEST(DdsSecurity, RogueWithoutCertificateGetsNothingIn) {
  std::vector<Rogue> rogues{
      {rogue_args("", Sender::agent(kLeader), transport::writer_partition("alpha", Sender::agent(kLeader)),
                  transport::reader_partition("alpha"), true),
       "",
       {}}};
  const auto summary = secure_run("no-cert", pki().alpha, scenario::Topology::P2p, kLaps, rogues);
  EXPECT_EQ(total_rejections(summary), 0) << summary.dump(2);
  EXPECT_NE(rogues[0].output.find("tick seen no"), std::string::npos) << rogues[0].output;
}

// A certificate of another CA (same swarm name, same subjects): authentication fails.
TEST(DdsSecurity, RogueWithAnotherCaGetsNothingIn) {
  std::vector<Rogue> rogues{
      {rogue_args(pki().other_ca, Sender::agent(kLeader), transport::writer_partition("alpha", Sender::agent(kLeader)),
                  transport::reader_partition("alpha"), true),
       "",
       {}}};
  const auto summary = secure_run("other-ca", pki().alpha, scenario::Topology::P2p, kLaps, rogues);
  EXPECT_EQ(total_rejections(summary), 0) << summary.dump(2);
  EXPECT_NE(rogues[0].output.find("tick seen no"), std::string::npos) << rogues[0].output;
}

// Swarm alpha's leader identity (same CA as bravo's, so it authenticates) in a bravo run: its
// permissions grant only alpha's partitions, so Access-Permissions refuses every bravo writer and
// reader it asks for, and nothing of it reaches a bravo process.
TEST(DdsSecurity, AlphaIdentityCannotPublishIntoBravo) {
  std::vector<Rogue> rogues{
      {rogue_args(pki().alpha, Sender::agent(kLeader), transport::writer_partition("bravo", Sender::agent(kLeader)),
                  transport::reader_partition("bravo"), true),
       "",
       {}}};
  const auto summary = secure_run("bravo", pki().bravo, scenario::Topology::P2p, kLaps, rogues);
  EXPECT_EQ(total_rejections(summary), 0) << summary.dump(2);
  EXPECT_NE(rogues[0].output.find("denied [swarmnav/entry,swarmnav/command,swarmnav/tick,swarmnav/event,"
                                  "swarmnav/state/5,reader swarmnav/tick]"),
            std::string::npos)
      << rogues[0].output;
}

// Agent 3's own identity: a writer in agent 5's partition is refused; in its own partition its
// forgeries of agent 5's (and everyone else's) entries, commands and events are attributed to
// agent 3 and rejected as wrong_writer; the ticks and the state it tries are refused (the sim's).
TEST(DdsSecurity, Agent3CannotPublishAgent5Entry) {
  std::vector<Rogue> rogues{
      {rogue_args(pki().alpha, Sender::agent(kThief), transport::writer_partition("alpha", Sender::agent(kVictim)),
                  transport::reader_partition("alpha"), true),
       "",
       {}},
      {rogue_args(pki().alpha, Sender::agent(kThief), transport::writer_partition("alpha", Sender::agent(kThief)),
                  transport::reader_partition("alpha"), false),
       "",
       {}}};
  const auto summary = secure_run("thief", pki().alpha, scenario::Topology::P2p, kLaps, rogues);
  EXPECT_NE(rogues[0].output.find("denied [swarmnav/entry,swarmnav/command,swarmnav/tick,swarmnav/event,"
                                  "swarmnav/state/5]"),
            std::string::npos)
      << rogues[0].output;
  EXPECT_NE(rogues[1].output.find("denied [swarmnav/tick,swarmnav/state/5]"), std::string::npos) << rogues[1].output;
  EXPECT_NE(rogues[1].output.find("tick seen yes"), std::string::npos) << rogues[1].output;
  // The forgeries in its own partition arrived and were refused for their writer.
  ASSERT_TRUE(summary.contains("rejected")) << summary.dump(2);
  const std::string wrong = transport::to_string(transport::RejectCause::WrongWriter);
  bool victim_refused = false, sim_refused = false;
  for (const auto& [process, counts] : summary["rejected"].items()) {
    if (!counts.contains(wrong)) continue;
    if (process == "sim") sim_refused = true;
    if (process != "sim") victim_refused = true;
  }
  EXPECT_TRUE(sim_refused) << summary["rejected"].dump(2);
  EXPECT_TRUE(victim_refused) << summary["rejected"].dump(2);
  std::cout << "agent 3's forgeries rejected: " << summary["rejected"].dump() << "\n";
}

}  // namespace
}  // namespace swarmnav::process
