// Indoor over DDS: all-to-all vs neighbourhood fan-out of the swarm-map entries
// (docs/PERFORMANCE.md "Indoor over DDS: neighbourhood fan-out"): "all" = topology p2p, every agent
// reads every peer's entry on swarmnav/entry; "sensed" = topology relay, the sim puts the sensed
// agents' entries on each perception. One iteration = one
// lockstep run of the straight corridor (w = 0.9 m, random initial state seed 1) with N agent
// processes + the sim, through swarmnav::process::run_dds, limited to kDuration of sim time. Counters, parsed from the
// processes' "indoor stats" log lines: entries received per agent per tick, CPU seconds per agent
// process and of the sim during the run, wall ms per tick. Arguments: N, fan-out (0 = all/p2p, 1 = sensed/relay).
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
// s sim time = 300 ticks at Ts = 0.01 s; $SWARMNAV_FANOUT_DURATION overrides it (120: whole run).
constexpr double kDuration = 3.0;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void BM_IndoorFanout(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool sensed = state.range(1) != 0;
  swarmnav::scenario::Scenario s = swarmnav::scenario::default_indoor_corridor("straight", 0.9, n, 1);
  const char* dur = std::getenv("SWARMNAV_FANOUT_DURATION");
  s.duration = dur && *dur ? std::atof(dur) : kDuration;
  s.transport.topology = sensed ? swarmnav::scenario::Topology::Relay : swarmnav::scenario::Topology::P2p;
  swarmnav::process::LaunchOptions o;
  const char* bin = std::getenv("SWARMNAV_BIN_DIR");
  if (bin) o.bin_dir = bin;
  o.progress = false;
  const fs::path dir = fs::temp_directory_path() / ("swarmnav_fanout_bench_" + std::to_string(::getpid()));
  double per_tick = 0.0, cpu_agent = 0.0, cpu_sim = 0.0, ms_tick = 0.0, senders = 0.0;
  int runs = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    swarmnav::process::run_dds(s, dir.string(), true, o);
    const std::regex a("entries_per_tick=([0-9.]+) senders_seen=(\\d+) .* cpu_run=([0-9.]+)");
    double sum_pt = 0.0, sum_cpu = 0.0, sum_snd = 0.0;
    for (int id = 1; id <= n; ++id) {
      const std::string log = slurp(dir / "logs" / ("agent-" + std::to_string(id) + ".log"));
      std::smatch m;
      if (!std::regex_search(log, m, a)) {
        state.SkipWithError(("no stats line for agent " + std::to_string(id)).c_str());
        return;
      }
      sum_pt += std::stod(m[1].str());
      sum_snd += std::stod(m[2].str());
      sum_cpu += std::stod(m[3].str());
    }
    std::smatch m;
    const std::string sim = slurp(dir / "logs" / "sim.log");
    if (std::regex_search(sim, m, std::regex("ms_per_tick=([0-9.]+) cpu_run=([0-9.]+)"))) {
      ms_tick += std::stod(m[1].str());
      cpu_sim += std::stod(m[2].str());
    }
    per_tick += sum_pt / n;
    cpu_agent += sum_cpu / n;
    senders += sum_snd / n;
    ++runs;
  }
  fs::remove_all(dir);
  state.counters["entries_per_agent_tick"] = per_tick / runs;
  state.counters["senders_heard"] = senders / runs;
  state.counters["cpu_s_per_agent"] = cpu_agent / runs;
  state.counters["cpu_s_sim"] = cpu_sim / runs;
  state.counters["ms_per_tick"] = ms_tick / runs;
}

BENCHMARK(BM_IndoorFanout)
    ->ArgsProduct({{30, 60}, {0, 1}})
    ->ArgNames({"N", "sensed"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
