// `swarmnav run [SCENARIO] --inproc [--out DIR] [--json]`: runs a mission and writes its run folder
// (docs/RUN-FOLDER.md).
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/run_text.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/indoor_runner.hpp"
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/out_dir.hpp"
#include "swarmnav/tools/progress.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace swarmnav::tools {

sim::RunResult run_outdoor_inproc(const scenario::Scenario& s, const RunOptions& opts) {
  const sim::MissionConfig m = scenario::mission_config(s);
  // A bar with ETA over the time limit in ticks (the mission usually ends before it), redrawn on a
  // terminal, every ~10 % in a log.
  std::optional<Progress> bar;
  std::function<void(const sim::Progress&)> progress;
  if (opts.progress) {
    bar.emplace("outdoor " + s.name, static_cast<std::size_t>(std::ceil(m.duration / m.outdoor.Ts)));
    progress = [&bar](const sim::Progress& p) {
      bar->advance(1, std::string("phase ") + sim::to_string(p.phase) + ", " + std::to_string(p.alive) + "/" +
                          std::to_string(p.agents) + " alive");
    };
  }
  sim::RunResult r = sim::run_inproc(m, opts.out_dir, progress);
  if (bar) bar->finish();
  return r;
}

namespace {

// `swarmnav run --inproc SCENARIO` for indoor scenarios: records every tick into out_dir (if not
// empty), prints the summary (text, or JSON with json = true) on stdout. Returns the exit code.
int run_indoor_inproc(const scenario::Scenario& s, const std::string& out_dir, bool json) {
  const sim::IndoorSimConfig c = scenario::indoor_sim_config(s);
  sim::IndoorRunOptions opts;
  opts.out_dir = out_dir;
  opts.record_every = out_dir.empty() ? 0 : 1;
  opts.threads = 1;
  const std::uint64_t max_ticks = static_cast<std::uint64_t>(std::ceil(c.duration / c.params.Ts)) + 1;
  Progress bar("indoor " + s.name, static_cast<std::size_t>(max_ticks), !json);
  opts.progress = [&bar](std::uint64_t, std::uint64_t) { bar.advance(1); };
  const sim::IndoorResult r = sim::run_indoor(c, opts);
  bar.finish();
  if (json) {
    std::cout << sim::indoor_summary_json(r) << "\n";
  } else {
    std::printf("indoor run %s: %s\n", s.name.c_str(), r.success ? "SUCCESS" : "FAILURE");
    if (!r.success)
      std::printf("  cause: %s at tick %lld (%s)\n", r.failure_cause.c_str(), static_cast<long long>(r.failure_tick),
                  r.failure_detail.c_str());
    std::printf("  agents %zu, passed the end %zu, sim time %.2f s, %llu ticks, wall %.2f s\n", r.agents, r.passed,
                r.time, static_cast<unsigned long long>(r.ticks), r.wall_seconds);
    std::printf("  min pair distance %.4f m (d_c %.2f), min wall distance %.4f m (d_o %.2f)\n", r.min_pair_distance,
                s.indoor.d_c, r.min_wall_distance, s.indoor.d_o);
    std::printf("  max rank %d (N = %zu), mean neighbours %.2f, mean neighbour distance %.3f m\n", r.max_rank, r.agents,
                r.mean_neighbours, r.mean_neighbour_distance);
    if (!out_dir.empty()) std::printf("  run folder: %s\n", out_dir.c_str());
  }
  return r.success ? kExitSuccess : kExitMissionFailed;
}

std::string default_out_dir(const scenario::Scenario& s) {
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::gmtime(&now));
  return "runs/" + folder_name(s.name) + "-" + buf;
}

int run_command(const RunOptions& o_in) {
  RunOptions o = o_in;
  scenario::Scenario s =
      o.scenario_path.empty() ? scenario::default_outdoor_scenario(8) : scenario::load_scenario_file(o.scenario_path);
  if (!o.topology.empty())  // CLI checked it is p2p or relay
    s.transport.topology = o.topology == "p2p" ? scenario::Topology::P2p : scenario::Topology::Relay;
  if (o.inproc && o.ready_timeout > 0.0) {
    std::ostringstream m;
    m << "--ready-timeout " << o.ready_timeout << ": applies to DDS runs (discovery), not --inproc";
    throw std::invalid_argument(m.str());
  }
  if (!o.secure.empty()) {
    if (o.inproc)
      throw std::invalid_argument("--secure " + o.secure + ": DDS-Security applies to DDS runs, not --inproc");
    s.security.pki = std::filesystem::absolute(o.secure).lexically_normal().string();
    scenario::validate(s);  // the folder must exist (key security.pki)
  }
  scenario::check_run_folder_size(s);  // before the run folder is made
  if (o.out_dir.empty()) o.out_dir = default_out_dir(s);
  const OutDir out(o.out_dir, o.force);  // an empty folder of its own, held for the whole run
  if (!o.inproc) {
    // One process per agent + the sim + a discovery server on 127.0.0.1 (tools/launcher.hpp).
    process::LaunchOptions lo;
    lo.speed = o.speed;
    lo.ready_timeout = o.ready_timeout;
    return process::run_dds(s, o.out_dir, o.json, lo);
  }
  if (s.mode == scenario::Mode::Indoor) {
    return run_indoor_inproc(s, o.out_dir, o.json);
  }
  o.progress = !o.json;  // a bar on a terminal, a line every ~10 % in a log
  const sim::RunResult r = run_outdoor_inproc(s, o);
  if (o.json) {
    std::cout << r.summary.dump(2) << "\n";
  } else {
    std::cout << "scenario " << s.name << " (" << s.agents_count() << " agents, leader " << s.leader << ")\n"
              << process::format_timeline(r.summary) << "run folder: " << o.out_dir << "\n";
  }
  return r.summary["success"].get<bool>() ? kExitSuccess : kExitMissionFailed;
}

}  // namespace

void setup_run(CLI::App& app, int& code) {
  auto o = std::make_shared<RunOptions>();
  app.add_option("scenario", o->scenario_path,
                 "Scenario file (YAML); none: the built-in default "
                 "outdoor mission (8 agents)");
  app.add_flag("--inproc", o->inproc,
               "Run every agent and the sim in this process (MemoryBus) instead of one process per agent over DDS");
  app.add_option("--out", o->out_dir, "Run folder (default runs/<name>-<UTC time>)");
  app.add_flag("--json", o->json, "Print summary.json instead of the timeline");
  app.add_flag("--force", o->force, "Empty the run folder first if it is not empty (else a non-empty one is refused)");
  app.add_option("--speed", o->speed,
                 "DDS runs with clock: realtime: every process's wall-clock period is Ts/speed (default 1, true real "
                 "time; 4 runs four times faster)")
      ->check(CLI::PositiveNumber);
  app.add_option("--secure", o->secure,
                 "DDS runs: DDS-Security with the PKI folder DIR (swarmnav pki init); overrides the scenario's "
                 "security.pki (docs/SECURITY.md)");
  app.add_option("--topology", o->topology,
                 "DDS topology: p2p (agents exchange entries directly) or relay (through the sim); overrides the "
                 "scenario's transport.topology")
      ->check(CLI::IsMember({"p2p", "relay"}));
  app.add_option("--ready-timeout", o->ready_timeout,
                 "DDS runs: seconds for discovery and every agent's ready handshake (default 30 + 0.5 per agent); an "
                 "agent whose handshake with the sim stalls re-creates its participant after a third of it")
      ->check(CLI::PositiveNumber);
  app.callback([o, &code] { code = run_command(*o); });
}

}  // namespace swarmnav::tools
