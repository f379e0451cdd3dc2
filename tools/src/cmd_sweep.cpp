// `swarmnav sweep [SCENARIO] --tau LIST --loss LIST [--runs R] [--seed S] [--burst L] [--jitter J]
//  [--threads T] [--out DIR] [--json] [--quiet]`: the outdoor mission (default: the built-in default
// mission) run in process for every (tau_com, loss) pair and R channel seeds (tools/sweep.hpp).
// Writes DIR/sweep.csv (docs/REPORT.md format; `swarmnav report DIR` draws the heat maps) and
// DIR/sweep.json, prints the success-rate and mean-metric tables (or sweep.json with --json).
// With `--fault leader|follower|pause|partition --trials N --at T0,T1 [--duration D] [--group K]`: a fault campaign, N
// trials per cell with one fault each (tools/sweep.hpp), the channel the scenario's unless --tau /
// --loss are given; writes DIR/faults.csv and DIR/faults.json, prints the campaign table. Indoor
// scenarios (corridor, building) take leader and follower campaigns, trial r drawing its random
// initial state with seed + r too. With `--dds [--clock C] [--topology T] [--speed X]`: every run
// over DDS processes (process::run_dds), one at a time, run folders kept in DIR/runs/.
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/out_dir.hpp"
#include "swarmnav/tools/sweep.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

namespace swarmnav::tools {
namespace {

struct CmdOptions {
  std::string scenario_path;
  std::string tau = "0,0.1,0.2,0.3,0.5";
  std::string loss = "0,0.1,0.2,0.4";
  int runs = 3;
  std::uint64_t seed = 1;
  double burst = 1.0;
  double jitter = 0.0;
  int threads = 2;
  std::string out;
  bool force = false;  ///< empty a non-empty --out first
  bool json = false;
  bool quiet = false;
  std::string fault;  ///< "" or leader | follower | pause | partition
  int trials = 100;
  std::string at = "40,90";
  double duration = 5.0;
  int group = 0;
  bool dds = false;
  std::string clock;     ///< "" or lockstep | realtime (with --dds)
  std::string topology;  ///< "" or p2p | relay (with --dds)
  double speed = 1.0;
};

// Exit code of a campaign that SIGINT or SIGTERM ended (128 + SIGINT, as a shell reports it).
constexpr int kExitInterrupted = 130;

// Returns the exit code: 0, or kExitInterrupted (the rows run until then are written).
int sweep_command(const CmdOptions& c, bool burst_given, bool jitter_given, bool tau_given, bool loss_given) {
  const scenario::Scenario base =
      c.scenario_path.empty() ? scenario::default_outdoor_scenario(8) : scenario::load_scenario_file(c.scenario_path);
  SweepOptions o;
  o.tau = parse_number_list(c.tau, "--tau");
  o.loss = parse_number_list(c.loss, "--loss");
  if (!c.fault.empty()) {
    FaultCampaign f;
    f.kind = parse_fault_kind(c.fault);
    f.trials = c.trials;
    const auto at = parse_number_list(c.at, "--at");
    if (at.size() != 2) throw std::invalid_argument("--at = " + c.at + ": expected T0,T1 (two times in s)");
    f.t0 = at[0];
    f.t1 = at[1];
    f.duration = c.duration;
    f.group = c.group;
    o.fault = f;
    if (!tau_given) o.tau = {base.channel.tau_com};  // a campaign runs on the scenario's channel
    if (!loss_given) o.loss = {base.channel.loss};
  }
  if (c.dds) {
    DdsTrials d;
    d.runs_dir = c.out.empty() ? std::filesystem::path() : std::filesystem::absolute(c.out) / "runs";
    if (!c.clock.empty())
      d.clock = c.clock == "lockstep" ? scenario::ClockMode::Lockstep : scenario::ClockMode::Realtime;
    if (!c.topology.empty()) d.topology = c.topology == "p2p" ? scenario::Topology::P2p : scenario::Topology::Relay;
    d.speed = c.speed;
    o.dds = d;
  } else if (!c.clock.empty() || !c.topology.empty()) {
    throw std::invalid_argument(std::string(c.clock.empty() ? "--topology " + c.topology : "--clock " + c.clock) +
                                ": applies to runs over DDS processes (--dds)");
  }
  o.runs = c.runs;
  o.seed = c.seed;
  if (burst_given) o.burst = c.burst;
  if (jitter_given) o.jitter = c.jitter;
  o.threads = c.threads;
  o.progress = !c.quiet;
  o = validated(o, base);  // before any run: bad options fail at once
  const auto t0 = std::chrono::steady_clock::now();
  bool interrupted = false;
  const auto rows = run_sweep(base, o, &interrupted);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // What an interrupted campaign says about itself, in its JSON and on stderr.
  const std::size_t planned =
      (o.fault ? static_cast<std::size_t>(o.fault->trials) : static_cast<std::size_t>(o.runs)) * o.tau.size() *
      o.loss.size();
  auto mark = [&](nlohmann::json& j) {
    if (!interrupted) return;
    j["interrupted"] = {{"runs_done", rows.size()}, {"runs_planned", planned}};
    std::cerr << "swarmnav sweep: interrupted (Ctrl-C / SIGTERM) after " << rows.size() << " of " << planned
              << " runs; the interrupted run's partial folder is kept; written: the runs done\n";
  };
  const int code = interrupted ? kExitInterrupted : 0;
  if (o.fault) {
    nlohmann::json j = fault_json(base, o, rows, wall);
    mark(j);
    if (!c.out.empty()) {
      std::filesystem::create_directories(c.out);
      write_fault_csv(std::filesystem::path(c.out) / "faults.csv", rows);
      std::ofstream f(std::filesystem::path(c.out) / "faults.json");
      f << j.dump(2) << "\n";
      if (!f) throw std::runtime_error("cannot write " + (std::filesystem::path(c.out) / "faults.json").string());
    }
    if (c.json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << format_fault_table(j);
      std::printf("%zu runs in %.1f s wall on %d thread(s)%s\n", rows.size(), wall, o.threads,
                  c.out.empty() ? "" : (", written to " + c.out).c_str());
    }
    return code;
  }
  nlohmann::json j = sweep_json(base, o, rows, wall);
  mark(j);
  if (!c.out.empty()) {
    std::filesystem::create_directories(c.out);
    write_sweep_csv(std::filesystem::path(c.out) / "sweep.csv", rows);
    std::ofstream f(std::filesystem::path(c.out) / "sweep.json");
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + (std::filesystem::path(c.out) / "sweep.json").string());
  }
  if (c.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << format_sweep_tables(j);
    std::printf("%zu runs in %.1f s wall on %d thread(s)%s\n", rows.size(), wall, o.threads,
                c.out.empty() ? "" : (", written to " + c.out).c_str());
  }
  return code;
}

}  // namespace

void setup_sweep(CLI::App& app, int& code) {
  auto c = std::make_shared<CmdOptions>();
  app.add_option("scenario", c->scenario_path,
                 "scenario file (default: the built-in default mission); indoor scenarios (corridor, building) "
                 "with --fault leader|follower only");
  auto* tau = app.add_option("--tau", c->tau,
                             "one-hop delays tau_com in s, comma-separated, each >= 0 (a fault "
                             "campaign: default the scenario's)")
                  ->capture_default_str();
  auto* loss = app.add_option("--loss", c->loss,
                              "loss probabilities, comma-separated, each in [0, 1) (a fault "
                              "campaign: default the scenario's)")
                   ->capture_default_str();
  app.add_option("--fault", c->fault,
                 "fault campaign: leader (kill of the leader), follower (kill of a follower drawn per trial), "
                 "pause (of any agent drawn per trial) or partition (of --group agents drawn per trial from the "
                 "others, for --duration); writes faults.csv and faults.json")
      ->check(CLI::IsMember({"leader", "follower", "pause", "partition"}));
  app.add_option("--trials", c->trials, "fault campaign: trials per (tau, loss) cell, trial r uses seed + r")
      ->capture_default_str();
  app.add_option("--at", c->at, "fault campaign: T0,T1 in s, fault time drawn uniformly in [T0, T1] per trial")
      ->capture_default_str();
  app.add_option("--duration", c->duration, "fault campaign: pause or partition duration in s")->capture_default_str();
  app.add_option("--group", c->group,
                 "fault campaign: agents cut off by a partition, drawn per trial (default 0: half the swarm)");
  app.add_option("--runs", c->runs, "channel seeds per (tau, loss) cell")->capture_default_str();
  app.add_option("--seed", c->seed, "seed of run 0; run r uses seed + r (changes the loss/jitter draws only)")
      ->capture_default_str();
  auto* burst = app.add_option("--burst", c->burst,
                               "mean loss burst length in messages, >= 1 (default: the scenario's; 1 = independent)");
  auto* jitter = app.add_option("--jitter", c->jitter, "delay jitter std-dev in s, >= 0 (default: the scenario's)");
  auto* threads = app.add_option("--threads", c->threads, "runs in parallel (in process)")->capture_default_str();
  app.add_flag("--dds", c->dds,
               "every run over DDS processes (N agents, the sim, a discovery server; faults as real kill -9 and "
               "SIGSTOP/SIGCONT), one run at a time, each run folder kept in DIR/runs/<row>; needs --out");
  app.add_option("--clock", c->clock, "with --dds: lockstep or realtime (default: the scenario's clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--topology", c->topology, "with --dds: p2p or relay (default: the scenario's)")
      ->check(CLI::IsMember({"p2p", "relay"}));
  auto* speed = app.add_option("--speed", c->speed, "with --dds and clock realtime: wall-clock period Ts / speed")
                    ->capture_default_str();
  app.add_option("--out", c->out, "sweep folder: sweep.csv, sweep.json (none: print only)");
  app.add_flag("--json", c->json, "print sweep.json instead of the tables");
  app.add_flag("--quiet", c->quiet, "no progress bar");
  app.add_flag("--force", c->force, "empty the sweep folder first if it is not empty");
  app.callback([c, burst, jitter, tau, loss, threads, speed, &code] {
    if (c->dds && threads->count() > 0 && c->threads != 1)
      throw std::invalid_argument("--threads = " + std::to_string(c->threads) +
                                  ": with --dds the runs go one at a time (each is N + 2 processes)");
    if (speed->count() > 0 && !c->dds) throw std::invalid_argument("--speed: applies to runs over DDS (--dds)");
    std::optional<OutDir> out;
    if (!c->out.empty()) out.emplace(c->out, c->force);
    code = sweep_command(*c, burst->count() > 0, jitter->count() > 0, tau->count() > 0, loss->count() > 0);
  });
}

}  // namespace swarmnav::tools
