#pragma once
// `swarmnav sweep`: the outdoor mission run in process for every (tau_com, loss) pair of a grid and
// R channel seeds (docs/FIDELITY.md "Delay and loss sweep"). The channel model is the
// one of transport/channel.hpp (thesis 4.2: tau_ij = dist(i, j) tau_com; loss and burst are ours).
//
// What the seed changes: run r of a cell uses scenario seed S + r, the master seed of the run, which
// the channel model hashes to draw losses and jitter (channel.hpp). The initial state, the waypoints
// and the controllers are the scenario's and do not depend on it: with loss = 0 and jitter = 0 every
// seed of a cell gives the same run.
//
// Fault campaigns (SweepOptions::fault, `swarmnav sweep --fault leader|follower|pause`): every
// (tau_com, loss) cell runs `trials` trials instead of `runs` seeds; trial r uses scenario seed S + r
// and, drawn from a generator seeded with S + r, one fault at a time uniform in [t0, t1] of the
// scenario's leader (kill), of a follower drawn uniformly (kill), or of any agent drawn uniformly
// (pause of `duration`), or a partition of `duration` cutting `group` agents drawn uniformly without
// replacement (default N / 2) from the others, added to the scenario's faults. One faults.csv row
// per trial.
//
// Runs are spread over worker threads, one run per thread at a time; every run depends only on its
// scenario, so results (rows, in grid order) do not depend on the thread count.
//
// Over DDS (SweepOptions::dds, `swarmnav sweep --dds`): every run is process::run_dds, real
// processes (N agents, the sim, a discovery server), one run at a time, each into its own run
// folder, kept. The scenario's faults are then real: kill -9, SIGSTOP/SIGCONT of the agent's
// process. In lockstep the rows are the in-process rows (DDS lockstep equals in-process bit for bit,
// docs/TRANSPORT.md); with clock realtime they are what the timing of the machine gives.
#include "swarmnav/scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::tools {

/// What a fault campaign injects in each trial.
enum class FaultKind { Leader, Follower, Pause, Partition };
const char* to_string(FaultKind k);  ///< "leader" | "follower" | "pause" | "partition"
/// Parses "leader" | "follower" | "pause" | "partition"; throws std::invalid_argument naming --fault otherwise.
FaultKind parse_fault_kind(const std::string& text);

struct FaultCampaign {
  FaultKind kind = FaultKind::Leader;
  int trials = 100;       ///< trials per (tau, loss) cell, >= 1
  double t0 = 40.0;       ///< s, window of the fault time, 0 <= t0 <= t1 <= duration (default: FLOW
  double t1 = 90.0;       ///< s  of the default mission, formation 40.2 s, path done 93.4 s)
  double duration = 5.0;  ///< s, pause and partition, > 0
  /// partition only: agents on the cut side, drawn uniformly without replacement per trial,
  /// [1, N - 1]; 0 = N / 2
  int group = 0;
};

/// Runs over DDS processes instead of in process.
struct DdsTrials {
  std::filesystem::path runs_dir;              ///< run folder of row i: runs_dir/<i as 4 digits>, kept
  std::optional<scenario::ClockMode> clock;    ///< overrides the scenario's clock
  std::optional<scenario::Topology> topology;  ///< overrides the scenario's transport.topology
  double speed = 1.0;  ///< clock realtime: each process's wall-clock period is Ts / speed, finite > 0
  std::string bin_dir;  ///< swarmnav-sim/-agent location; empty: as process::LaunchOptions::bin_dir
};

struct SweepOptions {
  std::vector<double> tau{0.0, 0.1, 0.2, 0.3, 0.5};  ///< s, one-hop delays tau_com (4.2), each finite >= 0
  std::vector<double> loss{0.0, 0.1, 0.2, 0.4};      ///< message loss probabilities, each in [0, 1)
  int runs = 3;                                      ///< channel seeds per cell, >= 1
  std::uint64_t seed = 1;                            ///< seed of run 0; run r uses seed + r
  std::optional<double> burst;  ///< mean loss burst length (messages), >= 1; unset: the scenario's channel.burst_length
  std::optional<double> jitter;        ///< s, delay jitter std-dev, >= 0; unset: the scenario's channel.jitter
  int threads = 2;                     ///< runs in parallel, >= 1
  bool progress = false;               ///< progress bar with ETA on stderr
  std::optional<FaultCampaign> fault;  ///< set: a fault campaign (trials replace runs)
  std::optional<DdsTrials> dds;        ///< set: every run over DDS processes, one at a time (threads = 1)
};

/// One run of the grid.
struct SweepRow {
  double tau_com = 0.0;       ///< s
  double loss = 0.0;          ///< probability
  std::uint64_t seed = 1;     ///< scenario (channel) seed of the run
  double burst_length = 1.0;  ///< messages, as run
  double jitter = 0.0;        ///< s, as run
  bool success = false;       ///< summary.json "success" (false if the run threw)
  /// "" on success; else the failed criteria joined by '+', in this order: error, collision,
  /// no_formation, waypoints_missed, not_home, timeout (time limit reached).
  std::string failure_cause;
  std::string error;       ///< what() if the run threw
  nlohmann::json summary;  ///< the run's summary.json (null if it threw)
  std::string run_dir;     ///< over DDS: the run's folder (logs/ included); in process: empty
  // Fault campaigns only.
  std::string fault;                       ///< "" or the FaultKind of the campaign
  core::AgentId fault_agent = 0;           ///< the agent hit (a partition: the first of its group)
  std::vector<core::AgentId> fault_group;  ///< partition: the cut side, ascending
  double fault_t = 0.0;                    ///< s, drawn in [t0, t1]
  double fault_duration = 0.0;             ///< s, pause only
};

/// Parses a comma-separated list of numbers for option `option` ("--tau"): throws
/// std::invalid_argument naming the option and the bad item (empty list, empty item, not a number,
/// trailing characters, NaN/inf). Does not check ranges.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

/// Checks the options against the scenario (outdoor, tau >= 0, 0 <= loss < 1, runs/threads >= 1,
/// burst >= 1 and >= loss/(1-loss) for every loss when burst > 1 (Gilbert chain), jitter >= 0;
/// over DDS: a runs folder, speed > 0); throws std::invalid_argument
/// naming the option and value. Returns the sorted, de-duplicated grid (threads = 1 over DDS).
SweepOptions validated(const SweepOptions& o, const scenario::Scenario& base);

/// Runs the grid: for tau in o.tau, loss in o.loss, r in [0, runs): the base scenario with
/// channel.tau_com = tau, channel.loss = loss (burst, jitter if given), seed = o.seed + r.
/// Rows in that order. Validates first (throws std::invalid_argument); a run that throws is a
/// failed row with cause "error". Over DDS, SIGINT or SIGTERM during a trial (process::Interrupted)
/// ends the campaign there: the rows of the trials run before it are returned and *interrupted
/// (if given) is set; the interrupted trial's partial run folder stays on disk.
std::vector<SweepRow> run_sweep(const scenario::Scenario& base, const SweepOptions& o, bool* interrupted = nullptr);

/// The sweep.csv columns (docs/REPORT.md "sweep.csv"): tau_com, loss, seed, success, then
/// failure_cause and the numeric metrics.
std::vector<std::string> sweep_csv_header();
/// One CSV line per row (no trailing newline), numbers in shortest round-trip form; empty cell when
/// the metric does not exist (e.g. formation never reached).
std::string sweep_csv_line(const SweepRow& r);
void write_sweep_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows);

/// faults.csv (docs/RELIABILITY.md): tau_com, loss, seed, fault, agent, t, duration, success,
/// failure_cause, failover_s (the first leader change after the fault; empty if none), leaders (how
/// many agents led), two_leaders_s, min_distance, waypoints_visited, mission_time.
std::vector<std::string> fault_csv_header();
std::string fault_csv_line(const SweepRow& r);
void write_fault_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows);

/// One trial of a fault campaign as faults.csv has it (NaN: an empty cell).
struct FaultTrial {
  std::string fault;            ///< leader | follower | pause | partition
  double duration = 0.0;        ///< s, a pause or a partition (0 for a kill)
  double tau_com = 0.0;         ///< s
  double loss = 0.0;            ///< probability
  std::uint64_t seed = 0;       ///< the trial's seed
  std::string agent;            ///< the agent hit, or a partition's group as ids separated by spaces
  double t = 0.0;               ///< s, the fault's time
  bool success = false;         ///< summary.json "success"
  std::string failure_cause;    ///< "none" on success
  double failover_s = NAN;      ///< s, the first leader change after the fault
  double leaders = NAN;         ///< how many agents led
  double two_leaders_s = NAN;   ///< s with more than one leader
  double min_distance = NAN;    ///< m, closest pair (outdoors vs d_q, indoors vs d_c)
  double waypoints_visited = NAN;
  double mission_time = NAN;    ///< s
  std::string run;              ///< over DDS: the run folder (not a faults.csv column)
  std::string error;            ///< what() of a run that threw (not a faults.csv column)
};
FaultTrial fault_trial(const SweepRow& r);
/// The campaign table, one cell per (fault, duration, tau_com, loss), in that order: trials,
/// successes, success_rate, failure_causes, failovers, failover_s median and max, two_leaders_s
/// max, min_distance min, and the failed trials (seed, agent, t, cause, min_distance; run and
/// error when set). The one aggregation behind faults.json, the printed table and the report.
nlohmann::json fault_table(const std::vector<FaultTrial>& trials);
/// faults.json: the campaign's inputs and its table (fault_table).
nlohmann::json fault_json(const scenario::Scenario& base, const SweepOptions& o, const std::vector<SweepRow>& rows,
                          double wall_seconds);
/// The fault campaign's table (one line per cell), as printed.
std::string format_fault_table(const nlohmann::json& faults);

/// sweep.json: inputs, per-cell aggregate table (runs, successes, success_rate, failure causes,
/// mean of every metric over the runs where it exists, min of min_distance) and per-run causes.
nlohmann::json sweep_json(const scenario::Scenario& base, const SweepOptions& o, const std::vector<SweepRow>& rows,
                          double wall_seconds);

/// The success-rate table (tau rows x loss columns) and the mean-metric table, as printed.
std::string format_sweep_tables(const nlohmann::json& sweep);

}  // namespace swarmnav::tools
