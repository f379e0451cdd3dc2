#pragma once
// DdsBus: the Bus over eProsima Fast DDS 2.9 (one DomainParticipant per process). QoS, transports
// and discovery come from an XML profile file shipped in transport/profiles/ (loopback.xml by
// default, lan.xml for several hosts); docs/TRANSPORT.md justifies every choice.
//
// Topics (types in idl/swarmnav.idl): swarmnav/entry, swarmnav/relay, swarmnav/state/<id>,
// swarmnav/perception/<id>, swarmnav/command, swarmnav/tick, swarmnav/event. Two topologies
// (DdsConfig::topology, docs/TRANSPORT.md):
// - P2p: every agent writes its entry on swarmnav/entry and reads its peers' there (never its
//   own); the sim has no entry endpoint at all, so the agents hear each other without it.
// - Relay: an agent writes its entry on swarmnav/entry, which only the sim reads; the sim relays
//   what it received (DdsConfig::relay) on swarmnav/relay (EntryBatch), which every agent reads, or
//   on the perceptions, so every participant matches the sim's endpoints only and discovery and
//   fan-out grow with N, not N^2. The relay runs on a thread of its own in the sim's DdsBus: it
//   waits for entries, takes everything available and writes it as ONE batch (adaptive batching:
//   one entry per batch at low load, so the latency is two hops; batches grow by themselves under
//   load). An agent unpacks batches into take_entries() (never its own entry).
// In both, an agent reads its own state and perception topics and ticks; the sim reads commands
// and events. Everyone may publish events.
//
// Lockstep hold (agent role, DdsConfig::lockstep): Fast DDS gives no ordering across topics, so
// tick k could overtake the entries of tick k-1 or the state of tick k. take_ticks() releases tick
// k only when (a) the own state of tick k arrived (and the perception, if expect_perception), and
// (b) every agent in tick.alive (but self) that sent an entry for tick k-2 (every alive agent for
// k = 1; also one whose k-2 was a pause tick, DdsConfig::pauses) has sent its entry for tick k-1,
// unless k-1 is one of its pause ticks — or after hold_timeout. So a caller that, per released
// tick, first calls take_ticks() and then take_states/take_perceptions/take_entries sees the same
// messages as over MemoryBus, which makes lockstep DDS runs equal to in-process runs.
//
// Failure detection (sim role): the agents' command writers use MANUAL_BY_TOPIC liveliness (0.5 s
// lease): a kill -9 shows up in not_alive_agents(grace) about 0.5 s + grace later. An idle agent
// must call assert_liveliness() at least every 0.25 s. (The entry writers' liveliness is AUTOMATIC
// with no lease: in p2p an assertion would cost a heartbeat to each of N - 1 peers.)
//
// Not thread-safe: one thread calls everything (Fast DDS's own threads and the sim's relay thread
// touch only internal queues and the relay's own entry reader and batch writer).
#include "swarmnav/transport/bus.hpp"
#include "swarmnav/transport/channel.hpp"
#include "swarmnav/transport/dds_security.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spdlog {
class logger;
}

namespace swarmnav::transport {

struct DdsConfig {
  std::string profiles_file;  ///< XML profiles; empty: $SWARMNAV_DDS_PROFILES, else default_profiles_file()
  /// Discovery servers, "ipv4:port" or several comma-separated ("10.0.0.1:11811,10.0.0.2:11811"):
  /// the i-th (from 0) is the server of id i (GUID prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41, the
  /// prefix `swarmnav-discovery --id i` gives its server). A client registers with every listed
  /// server and discovers through whichever answers (redundancy: docs/DEPLOY.md). Empty:
  /// $SWARMNAV_DISCOVERY, else the XML's list. At most kMaxDiscoveryServers entries.
  std::string discovery_server;
  /// IPv4 address of this host's interface that carries the traffic: the UDP transport's
  /// interface allow-list and the participant's unicast locators (metatraffic and user data) are
  /// set to it, so no socket binds elsewhere. Empty: the profile's (loopback.xml: 127.0.0.1;
  /// lan.xml: every interface). docs/DEPLOY.md.
  std::string interface_address;
  /// false: the profile's shared-memory transport is removed, everything goes over UDP (hosts
  /// emulated with network namespaces share /dev/shm, where SHM would bypass the emulated network).
  bool shared_memory = true;
  std::uint32_t domain_id = 0;  ///< DDS domain, [0, 232]
  /// RTPS participant id: it fixes the participant's UDP/SHM ports (7410 + 250 domain + 2 id and
  /// +1), so the launcher gives every process its own (sim 0, agent i-th 1 + i) instead of 150
  /// processes probing for free ports from id 0. -1: Fast DDS picks (probing). A taken port is
  /// still probed onwards (mutation_tries in the XML). Range [-1, max_participant_id(domain_id)].
  int participant_id = -1;
  bool lockstep = true;  ///< lockstep QoS (reliable, deep history) and tick hold; false: the *_rt profiles
  bool expect_perception =
      false;  ///< lockstep indoor, or outdoor with proximity sensing: also hold tick k until its perception arrived
  /// Who carries the entries (set the same in every process of a run): P2p, agent to agent on
  /// swarmnav/entry (the sim has no entry endpoint); Relay, through the sim as `relay` says.
  enum class Topology { P2p, Relay } topology = Topology::P2p;
  /// Topology Relay: how the sim relays the swarm-map entries (set the same in every process of a run).
  /// All: every entry to every agent as EntryBatch on swarmnav/relay. Sensed (indoor; communication follows
  /// sensing, 5.2.1, docs/DESIGN.md "What the thesis leaves open"): no batches; the sim attaches to the perception of
  /// agent i for tick k the entries of tick k-1 of the agents i senses (idl Perception.heard),
  /// waiting up to hold_timeout for an entry that is due (its sender sent the one of k-2), and the
  /// agent takes them through take_entries(). The fan-out follows the neighbourhood exactly: N
  /// perception samples per tick whatever N. Requires expect_perception in lockstep.
  enum class Relay { All, Sensed } relay = Relay::All;
  double hold_timeout = 1.0;  ///< s, lockstep: longest wait for the messages a tick needs, > 0
  /// Lockstep, agent role: the scheduled pauses of every agent (sim::pause_windows): a paused agent
  /// sends no entry in its pause ticks, so tick k does not wait for its entry of k-1 then, and
  /// waits again for the entry of its first tick after the pause.
  std::vector<Pause> pauses;
  std::string name;  ///< participant name (shows in logs and tools); empty: "swarmnav-<role>"
  /// Sim role: the agents it publishes states/perceptions to. Each agent has its own state and
  /// perception topic ("swarmnav/state/<id>"), so an agent receives only its own samples (N, not
  /// N^2, per tick); the sim creates their writers up front (a writer created at the first publish
  /// would not be matched yet). A state for an id not listed here is dropped.
  std::vector<core::AgentId> agents;
  /// Check every received sample against `limits` before take_*() hands it out (sample_check.hpp,
  /// docs/TRANSPORT.md section 10); a rejected one is dropped and counted (rejections()). false:
  /// every sample passes as it arrives (the buses of the unit and DDS tests).
  bool validate = false;
  SampleLimits limits;  ///< what `validate` accepts (scenario::sample_limits() for a run)
  /// Attribute each sample to the identity its writer's participant is bound to (identity_book.hpp)
  /// and accept a command, event or entry of agent i only from agent i's participant, a tick, state,
  /// perception or entry batch only from the sim's. false: samples are not attributed.
  bool bind_identities = false;
  /// Where rejections are logged (at a bounded rate, RejectCounter); null: spdlog's default logger.
  std::shared_ptr<spdlog::logger> log;
  /// DDS-Security (dds_security.hpp, docs/SECURITY.md); empty (the default): none. When set, the
  /// participant authenticates with these files, every writer is in the partition of this
  /// participant's identity and every reader in the swarm's, samples are attributed to the identity
  /// of their writer's partition (bind_identities), and discovery is SIMPLE over unicast to
  /// `initial_peers` (Fast DDS 2.9 cannot authenticate participants through a discovery server:
  /// docs/SECURITY.md "Discovery"), so discovery_server is not used.
  DdsSecurity security;
  /// With `security`: the IPv4 addresses ("127.0.0.1" or "10.0.0.1,10.0.0.2") whose participant ids
  /// 0 .. peer_range - 1 are sent discovery announcements. Empty: interface_address, else 127.0.0.1.
  std::string initial_peers;
  /// With `security`: participant ids announced to on each initial peer (Fast DDS
  /// maxInitialPeersRange), >= 1; must cover the ids of the run (the launcher: sim 0, agents 1..N). 0:
  /// Fast DDS's default (4).
  int peer_range = 0;
};

/// Most discovery servers DdsConfig::discovery_server may list (server ids 0..9).
constexpr int kMaxDiscoveryServers = 10;

/// Largest DdsConfig::participant_id in `domain`: its user unicast port 7411 + 250 domain + 2 id
/// stays <= 65535 (RTPS port mapping, Fast DDS defaults PB 7400, DG 250, PG 2, d3 11).
constexpr int max_participant_id(std::uint32_t domain) { return (65535 - 7411 - 250 * static_cast<int>(domain)) / 2; }

/// The folder of the shipped QoS profiles: <prefix>/share/swarmnav/profiles beside an installed
/// executable (<prefix>/bin), else the source tree's transport/profiles.
std::string profiles_dir();
/// profiles_dir() + "/loopback.xml".
std::string default_profiles_file();
/// profiles_dir() + "/lan.xml".
std::string lan_profiles_file();

class DdsBus final : public Bus {
 public:
  /// Creates the participant, topics and endpoints. Throws std::runtime_error (with the profile file
  /// and the failing entity) if anything cannot be created, std::invalid_argument on a bad config.
  DdsBus(BusRole role, DdsConfig cfg);
  ~DdsBus() override;
  DdsBus(const DdsBus&) = delete;
  /// The XML profiles file this bus loaded (DdsConfig::profiles_file once resolved).
  const std::string& profiles_file() const;
  DdsBus& operator=(const DdsBus&) = delete;

  void publish_entry(const core::SwarmEntry& e) override;
  void publish_command(const core::Command& c) override;
  void publish_state(const core::AgentState& s) override;
  void publish_perception(const core::Perception& p) override;
  void publish_tick(const core::Tick& t) override;
  void publish_event(const core::RunEvent& e) override;

  void take_entries(std::vector<core::SwarmEntry>& out) override;
  void take_commands(std::vector<core::Command>& out) override;
  void take_states(std::vector<core::AgentState>& out) override;
  void take_perceptions(std::vector<core::Perception>& out) override;
  void take_ticks(std::vector<core::Tick>& out) override;
  void take_events(std::vector<core::RunEvent>& out) override;

  /// Blocks until a reader of this role has data, or timeout_s elapsed. True if data is there.
  bool wait(double timeout_s);
  /// Blocks until every matched reader acknowledged every event published so far, or timeout_s
  /// elapsed; true if acknowledged. An agent checks with it that the sim really got its "ready":
  /// a reader that never matched this writer on its side never acknowledges.
  bool events_acknowledged(double timeout_s);
  /// Agent role: assert the liveliness of the command writer (call when idle).
  void assert_liveliness();
  /// Agent role, topology P2p, before the run: writes a hello on swarmnav/entry (an entry with
  /// seq = kHelloSeq, never passed to take_entries()). A peer that received it has a working
  /// entry path from this agent: the data-level check of the readiness (peers_heard()).
  void publish_hello();
  /// Agent role: the peers whose hello (or entry) this agent received, sorted.
  std::vector<core::AgentId> peers_heard() const;
  static constexpr std::uint64_t kHelloSeq = ~std::uint64_t{0};

  /// Discovery progress (current matches). Agent: entry_readers = readers its entry writer matched
  /// (relay: the sim's; p2p: the peers', its own reader included if Fast DDS matched it),
  /// entry_writers (p2p) = entry writers its entry reader matched, relay_writers = relay writers its batch reader
  /// matched (the sim's), and the sim's tick/state writers and command/event readers. Sim: entry_writers = agents'
  /// entry writers its relay matched, relay_readers = agents' batch readers its relay writer matched, command writers,
  /// and state/tick readers (states: summed over the per-agent writers). Ready for lockstep: agent all >= 1; sim all >=
  /// N.
  struct Matched {
    int entry_writers = 0;
    int entry_readers = 0;
    int relay_writers = 0;
    int relay_readers = 0;
    int command_writers = 0;
    int command_readers = 0;
    int state_readers = 0;
    int state_writers = 0;
    int tick_readers = 0;
    int tick_writers = 0;
    int event_readers = 0;
  };
  Matched matched() const;

  /// Sim role: ids of agents whose command writer has been not alive (liveliness lease expired,
  /// not asserted again) for at least for_s seconds, sorted (only agents that sent at least one
  /// command, so that the id is known). Under heavy CPU load a live agent can miss its lease for a
  /// moment: the caller should also require that the agent is late (SimNode::waiting_for()).
  std::vector<core::AgentId> not_alive_agents(double for_s);
  /// How many other participants this one has discovered (alive now): with the relay an agent
  /// needs only the sim, and the discovery server sends a client only the participants it shares
  /// matching endpoints with (measured: docs/TRANSPORT.md "Relay").
  int discovered_participants() const;
  /// Names (DdsConfig::name) of the participants discovered and not gone, sorted: the sim names
  /// with it the agents it has not discovered when the handshake times out.
  std::vector<std::string> discovered_names() const;
  /// Ids of the discovery servers this participant knows now (discovered and its lease not
  /// expired), sorted: a server that dies leaves the list ~2 s later (the participant lease of
  /// the server's profile). docs/TRANSPORT.md section 11.
  std::vector<int> discovery_servers_known() const;

  /// Sim role: what the relay forwarded so far (all zero for an agent).
  struct RelayStats {
    std::uint64_t entries = 0;    ///< entries forwarded
    std::uint64_t batches = 0;    ///< batches written (one per wake-up with data)
    std::uint64_t max_batch = 0;  ///< most entries in one batch
    std::uint64_t failed = 0;     ///< batches write() refused (never expected: KEEP_ALL, unlimited)
  };
  RelayStats relay_stats() const;

  /// Agent role, lockstep: how many ticks were released by hold_timeout rather than complete. Sim
  /// role, relay mode Sensed: how many due entries a perception went out without (hold_timeout).
  std::uint64_t hold_timeouts() const;

  /// Samples rejected so far, per cause (DdsConfig::validate, bind_identities); the sim's relay's too.
  RejectCounter::Counts rejections() const;

  const BusRole& role() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmnav::transport
