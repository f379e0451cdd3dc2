#pragma once
// Scenario files (YAML): one file describes one run (docs/SCENARIO.md). The loader fills
// every key that is absent with its thesis default (Tables 4.2, 4.3, 5.1), validates the whole
// scenario once and throws ScenarioError on the first problem, so nothing runs on a bad file.
// Every key, its type, unit, default, range and source: docs/SCENARIO.md.
//
// Conventions chosen here (the thesis leaves them open; documented in docs/SCENARIO.md):
// - agent ids are 1..N (agents.first_id = 1);
// - outdoors the leader is the first agent in line (id 1, at the origin of the local frame, 4.5.2);
// - indoors the leader is agent N (thesis 5.2: "the leader, whose index is set as N").
#include "swarmnav/agent/indoor_params.hpp"
#include "swarmnav/agent/params.hpp"
#include "swarmnav/core/channel_params.hpp"
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/estimate_noise.hpp"
#include "swarmnav/sim/perception_noise.hpp"
#include "swarmnav/sim/world3d.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmnav::scenario {

enum class Mode { Outdoor, Indoor };
enum class ClockMode { Lockstep, Realtime };
/// What the rest of the swarm does when an agent (or the leader) is declared failed.
enum class FailurePolicy { Hover, Land };
/// Who carries the swarm-map entries over DDS (docs/TRANSPORT.md): P2p, every agent writes
/// swarmnav/entry and reads its peers' (the sim never touches an entry); Relay, the sim forwards
/// them (outdoors as EntryBatch, indoors attached to the perceptions). In-process runs ignore it.
enum class Topology { P2p, Relay };

const char* to_string(Mode m);                              ///< "outdoor" | "indoor"
const char* to_string(ClockMode c);                         ///< "lockstep" | "realtime"
const char* to_string(FailurePolicy p);                     ///< "hover" | "land"
const char* to_string(sim::Vehicle v);                      ///< "point" | "quadrotor"
const char* to_string(sim::QuadrotorParams::References r);  ///< "exact" | "small_angle"
const char* to_string(Topology t);                          ///< "p2p" | "relay"

/// The scenario's `transport` section: how a DDS run moves the messages (not the channel model,
/// which is `channel` and the same whatever the transport).
struct TransportSpec {
  Topology topology = Topology::P2p;  ///< p2p (default) or relay (swarmnav; docs/TRANSPORT.md)
};

/// The scenario's `security` section: DDS-Security of a DDS run (docs/SECURITY.md).
struct SecuritySpec {
  /// The PKI folder (`swarmnav pki init`), absolute once loaded (a relative path in a file is
  /// relative to the file's folder); "" (default): no security. Must be an existing folder.
  std::string pki;
  /// IPv4 addresses of the hosts whose participants a secure process announces itself to (SIMPLE
  /// unicast discovery; docs/SECURITY.md "Discovery", docs/DEPLOY.md); empty (default): this
  /// process's --interface address, else 127.0.0.1 (one host).
  std::vector<std::string> peers;
};

struct AgentSpec {
  core::AgentId id = 0;
  /// m, home (initial position), world NED. Indoors d = 0 (2D). With random_init.enabled the
  /// homes are placeholders (zero): the world draws the initial states.
  Eigen::Vector3d home_o = Eigen::Vector3d::Zero();
};

struct FaultSpec {
  double t = 0.0;           ///< s, sim time at which the fault is applied, >= 0
  core::AgentId agent = 0;  ///< the agent hit, must be one of `agents`
  /// "kill" = kill -9 of the agent's process (in-process: agent removed); "pause" = the agent stops
  /// computing and sending for `duration` (a frozen companion computer; outdoor, in-process runs
  /// only); "partition" = for `duration` the channel drops every message between `group` and the
  /// other agents (outdoor; in one process and over DDS, receiver-side channel model)
  std::string kind = "kill";
  double duration = 0.0;  ///< s, pause and partition: how long it lasts, > 0
  /// partition only (key `agents`): one side of the partition, distinct ids of `agents`, not all of
  /// them; `agent` is then its first id
  std::vector<core::AgentId> group{};
};

struct MapSpec {
  /// "" (no built-in map: only `segments`/`polygons`), "corridor_straight", "corridor_L",
  /// "building" (the 100-agent map of thesis 5.4). Built-in geometry belongs to the sim/world.
  std::string builtin;
  double width = 0.9;    ///< m, corridor width (built-in corridors), > 0; thesis Fig. 5.13 uses 0.5..0.9
  double length = 10.0;  ///< m, corridor length (built-in corridors), > 0; thesis 5.4: 10 m
  /// Extra walls as segments {n1, e1, n2, e2}, m, world NED (added to the built-in map, if any).
  std::vector<std::array<double, 4>> segments;
  /// Extra obstacles as closed polygons of (n, e) vertices, m, world NED, >= 3 vertices each.
  std::vector<std::vector<Eigen::Vector2d>> polygons;
};

struct RandomInit {
  bool enabled = false;  ///< true: the world draws the initial states (connected, eligible, 5.4)
  /// Number of agents whose initial state is drawn; equals agents_count() when enabled
  /// (the loader generates ids first_id..first_id+count-1).
  int count = 30;
  std::uint64_t seed = 1;  ///< seed of the initial-state draw (trial k of a study uses seed + k)
  /// Start area {n_min, e_min, n_max, e_max}, m, world NED; empty = the built-in map's start area.
  std::optional<std::array<double, 4>> area;
  int trials = 1;  ///< number of random initial states a study runs (thesis: 30 per width, 10 for the building), >= 1
};

struct Scenario {
  std::string name;    ///< free text; defaults to the file stem
  std::string source;  ///< file it came from, or "<built-in default>" / the name given to load_scenario_text
  Mode mode = Mode::Outdoor;
  ClockMode clock = ClockMode::Lockstep;
  std::uint64_t seed = 1;         ///< master seed of the run (channel model, noise)
  double duration = 600.0;        ///< s sim time, time limit: a swarm still flying then is a failure, > 0
  std::uint32_t swarm_id = 1;     ///< swarm id carried in every swarm-map entry (4.3.1)
  std::vector<AgentSpec> agents;  ///< in id order
  core::AgentId leader = 1;
  /// Leader path, m, world NED frame of the run. Table 4.2 gives them in the leader's initial local
  /// frame; the default scenario makes the two frames equal (leader home at n = e = 0, origin on
  /// the ground below it, homes at the 4 m mission altitude). Outdoors: the waypoints to visit.
  /// Indoors: the leader path P (5.3.4, Algorithm 1), d = 0; empty = the built-in map's path.
  std::vector<Eigen::Vector3d> waypoints;
  agent::OutdoorParams outdoor;  ///< Table 4.3 + chapter 3 tuning
  agent::IndoorParams indoor;    ///< Table 5.1
  core::ChannelParams channel;   ///< injected channel model
  TransportSpec transport;       ///< DDS topology (DDS runs only)
  SecuritySpec security;         ///< DDS-Security (DDS runs only)
  MapSpec map;
  RandomInit random_init;
  std::vector<FaultSpec> faults;  ///< sorted by t
  FailurePolicy on_failure = FailurePolicy::Hover;
  /// Outdoor world model: point = the double integrator (3.17-3.22), quadrotor = the rigid body
  /// (3.4-3.16) with its inner attitude loop (sim/quadrotor.hpp).
  sim::Vehicle vehicle = sim::Vehicle::Point;
  sim::QuadrotorParams quadrotor;  ///< used with vehicle = quadrotor
  sim::NoiseParams noise;          ///< outdoor: what each agent is told of its own state (default: exact)
  /// Indoor: measurement errors of the perceptions (keys noise.relative, noise.obstacle,
  /// noise.miss; default: exact, the thesis' sensing).
  sim::PerceptionNoiseParams perception_noise;
  double lockstep_timeout = 2.0;  ///< s wall clock an agent has to answer a tick before it is declared failed, > 0

  int agents_count() const { return static_cast<int>(agents.size()); }
  /// Sampling period of the active mode (outdoor.Ts or indoor.Ts), s.
  double Ts() const { return mode == Mode::Outdoor ? outdoor.Ts : indoor.Ts; }
  std::vector<core::AgentId> ids() const;
  /// The agent with this id, or nullptr.
  const AgentSpec* find_agent(core::AgentId id) const;
};

/// A problem in a scenario. what() = "FILE:LINE: key 'a.b.c': <what> (got <value>)"; LINE is
/// 1-based and omitted (as "FILE: key ...") when unknown, "(got ...)" omitted when there is no value.
/// Limits checked at load (docs/SCENARIO.md "Limits"), so that a careless value is an error naming
/// its key instead of a run that fills the memory or the disk.
inline constexpr std::size_t kMinAgents = 2;      ///< a leader and at least one follower
inline constexpr std::size_t kMaxAgents = 10000;  ///< the largest swarm measured in one process (docs/PERFORMANCE.md)
inline constexpr double kMaxTicks = 1e6;          ///< duration / Ts: ticks of one run
/// Rows of ticks.csv in one run folder, (ticks + 1) x agents: about 150 bytes a row, so ~7.5 GB.
inline constexpr double kMaxRunFolderRows = 5e7;
inline constexpr double kMaxChannelDelay = 3600.0;  ///< s, tau_com and jitter (delays are counted in ticks)

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string what, std::string value);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based, 0 = unknown
  const std::string& key() const { return key_; }
  const std::string& problem() const { return what_; }
  const std::string& value() const { return value_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string what_;
  std::string value_;
};

/// Reads, fills defaults, validates. Throws ScenarioError (also if the file cannot be read).
Scenario load_scenario_file(const std::string& path);
/// Same from text; `name` is used as the file name in errors and as `source`.
Scenario load_scenario_text(const std::string& yaml, const std::string& name);

/// Thesis test 4.5.2: n_agents (default 8; Table 4.3 says 7) along East d_i = 1.5 m apart at 4 m
/// altitude, leader id 1 at the origin, the 5 waypoints of Table 4.2, Table 4.3, tau_com = 0.2 s.
Scenario default_outdoor_scenario(int n_agents = 8);
/// Thesis 5.4, Fig. 5.13: built-in corridor `shape` ("straight" | "L"), length 10 m, the given
/// width, n_agents random initial states drawn with `seed`, Table 5.1, leader id N.
Scenario default_indoor_corridor(const std::string& shape, double width, int n_agents, std::uint64_t seed);
/// Thesis 5.4: built-in "building" map, n_agents random initial states, 10 trials, leader id N.
Scenario default_indoor_building(int n_agents = 100, std::uint64_t seed = 1);

/// The scenario as run: every key, defaults filled in. load_scenario_text(to_yaml(s), ...) == s.
std::string to_yaml(const Scenario& s);

/// Every range and cross-field check; throws ScenarioError (file = s.source, line unknown).
void validate(const Scenario& s);

/// For a run that writes a run folder with every tick (swarmnav run, in one process and over DDS):
/// throws ScenarioError (key `duration`) when ticks.csv would hold more than kMaxRunFolderRows
/// rows, (ceil(duration / Ts) + 1) x agents. Studies that record nothing are not limited by it.
void check_run_folder_size(const Scenario& s);

/// One row of the key reference (docs/SCENARIO.md lists every key).
struct KeyInfo {
  std::string key;            ///< path, e.g. "outdoor.d_c", "agents.list[].home"
  std::string type;           ///< "number", "integer", "string", "bool", "[n, e, d]", ...
  std::string unit;           ///< "m", "s", "-" ...
  std::string default_value;  ///< as text (outdoor default scenario)
  std::string range;          ///< e.g. "> 0", "in (0, 1)"
  std::string source;         ///< thesis table/section or "swarmnav"
};
/// Every key the loader accepts.
std::vector<KeyInfo> key_reference();

/// Field-by-field equality (every key of the file; `source` ignored).
bool operator==(const Scenario& a, const Scenario& b);
inline bool operator!=(const Scenario& a, const Scenario& b) { return !(a == b); }

}  // namespace swarmnav::scenario
