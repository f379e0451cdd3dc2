// Lockstep over DDS processes (tools/launcher.hpp): one run of the default outdoor mission with N
// agent processes, cut at kSimTime of sim time, in topology relay (p2p:0, the sim's relay) or p2p
// (p2p:1, agents exchange entries directly; dds_bus.hpp). Reports:
// - ready_s: the sim's handshake time (its participant up -> every agent ready and matched);
// - launch_to_ready_s: the launcher's start of the discovery server -> the sim's "ready" line
//   (process start-up included);
// - ms_per_tick / ticks_per_s: wall time of the lockstep loop (sim loop only, discovery excluded);
// - cpu_ms_per_tick: CPU time (user + sys) of every process of the run (server, sim, agents; the
//   launcher's own polling loop excluded) over the whole run, per tick: robust to other load;
// - relay_per_batch / relay_max_batch: entries per batch the relay wrote (adaptive batching);
// - agent_discovered_max: most participants any agent discovered at its stop line (relay: O(N)
//   discovery, 1 = the server; p2p: the peers too);
// - rejoins: participants the agents re-created because their handshake stalled (agent_main.cpp);
// - alive_at_end: agents the sim still integrated at the end (< N: declared failed under load).
// Needs swarmnav-sim and swarmnav-agent next to this executable (build/bin). Heavy: N + 2
// processes on the machine. N = 150 is past the ~101-participants-per-host limit of Fast DDS's
// default port probing (the launcher gives each process its participant id). Numbers:
// docs/PERFORMANCE.md "Lockstep over DDS".
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;
constexpr double kSimTime = 30.0;  // s of sim time: 300 ticks at Ts = 0.1 s

// Seconds since the epoch of a spdlog / launcher.log line "YYYY-mm-dd HH:MM:SS.mmm ..." (local time).
double stamp(const std::string& line) {
  if (line.size() < 23) return -1.0;
  std::tm tm{};
  if (!strptime(line.substr(0, 19).c_str(), "%Y-%m-%d %H:%M:%S", &tm)) return -1.0;
  tm.tm_isdst = -1;
  return static_cast<double>(std::mktime(&tm)) + std::stod(line.substr(20, 3)) / 1000.0;
}

// First line of `file` matching `re`; its captures in m.
std::string find_line(const fs::path& file, const std::regex& re, std::smatch& m) {
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);)
    if (std::regex_search(l, m, re)) return l;
  return "";
}

double cpu_of_children() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

void BM_DdsLockstep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool p2p = state.range(1) != 0;
  swarmnav::scenario::Scenario s = swarmnav::scenario::default_outdoor_scenario(n);
  s.transport.topology = p2p ? swarmnav::scenario::Topology::P2p : swarmnav::scenario::Topology::Relay;
  s.duration = kSimTime;
  swarmnav::process::LaunchOptions o;
  o.progress = false;
  o.log_level = "info";  // the sim logs its ready time and relay statistics at info
  const fs::path out = fs::temp_directory_path() / ("swarmnav-bench-dds-" + std::to_string(getpid()) + "-" +
                                                    std::to_string(n) + (p2p ? "-p2p" : "-relay"));
  double ticks = 0.0, wall = 0.0, ready = -1.0, launch_to_ready = -1.0, cpu = 0.0, per_batch = 0.0, max_batch = 0.0;
  int discovered_max = 0, rejoins = 0, alive_at_end = 0;
  for (auto _ : state) {
    fs::remove_all(out);
    const double cpu0 = cpu_of_children();
    try {
      swarmnav::process::run_dds(s, out.string(), false, o);
    } catch (const std::exception& e) {  // the run folder stays for its logs
      state.SkipWithError((std::string(e.what()) + "\nrun folder kept: " + out.string()).c_str());
      return;
    }
    cpu = cpu_of_children() - cpu0;
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    wall = summary["wall_time"].get<double>();
    ticks = summary["sim_time"].get<double>() / s.outdoor.Ts;
    alive_at_end = summary.value("alive_at_end", 0);
    state.SetIterationTime(wall);

    const fs::path logs = out / "logs";
    std::smatch m;
    const std::string ready_line = find_line(logs / "sim.log", std::regex("ready in ([0-9.]+) s"), m);
    if (!ready_line.empty()) ready = std::stod(m[1]);
    const std::string first = find_line(logs / "launcher.log", std::regex("discovery server [0-9]+ pid"), m);
    if (!ready_line.empty() && !first.empty()) launch_to_ready = stamp(ready_line) - stamp(first);
    if (!find_line(logs / "sim.log", std::regex("relay: ([0-9]+) entries in ([0-9]+) batches .*largest ([0-9]+)"), m)
             .empty()) {
      per_batch = std::stod(m[1]) / std::max(1.0, std::stod(m[2]));
      max_batch = std::stod(m[3]);
    }
    for (int id = 1; id <= n; ++id) {
      const fs::path log = logs / ("agent-" + std::to_string(id) + ".log");
      if (!find_line(log, std::regex("participants discovered ([0-9]+)$"), m).empty())
        discovered_max = std::max(discovered_max, std::stoi(m[1]));
      if (!find_line(log, std::regex("discovered, ([0-9]+) rejoins"), m).empty()) rejoins += std::stoi(m[1]);
    }
  }
  if (alive_at_end == n) fs::remove_all(out);  // agents declared failed: keep the logs, say where
  else state.SetLabel("agents failed, run folder kept: " + out.string());
  state.counters["ms_per_tick"] = 1e3 * wall / ticks;
  state.counters["ticks_per_s"] = ticks / wall;
  state.counters["cpu_ms_per_tick"] = 1e3 * cpu / ticks;
  state.counters["ready_s"] = ready;
  state.counters["launch_to_ready_s"] = launch_to_ready;
  state.counters["ticks"] = ticks;
  state.counters["relay_per_batch"] = per_batch;
  state.counters["relay_max_batch"] = max_batch;
  state.counters["agent_discovered_max"] = discovered_max;
  state.counters["rejoins"] = rejoins;
  state.counters["alive_at_end"] = alive_at_end;
}

}  // namespace

BENCHMARK(BM_DdsLockstep)
    ->ArgsProduct({{8, 10, 30, 50, 100, 150}, {0, 1}})
    ->ArgNames({"", "p2p"})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
