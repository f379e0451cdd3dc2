// Lockstep over DDS processes (tools/launcher.hpp): one run of the default outdoor mission with N
// agent processes, cut at kSimTime of sim time. Reports the wall time per tick of the lockstep loop
// (sim loop only, discovery excluded) and the discovery + ready handshake time. Needs swarmnav-sim
// and swarmnav-agent next to this executable (build/bin). Heavy: N + 2 processes on the machine.
// Numbers: docs/PERFORMANCE.md.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/launcher.hpp"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;
constexpr double kSimTime = 30.0;  // s of sim time: 300 ticks at Ts = 0.1 s

double ready_time(const fs::path& sim_log) {
  std::ifstream in(sim_log);
  const std::regex re("ready in ([0-9.]+) s");
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_search(l, m, re)) return std::stod(m[1]);
  return -1.0;
}

void BM_DdsLockstep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  swarmnav::scenario::Scenario s = swarmnav::scenario::default_outdoor_scenario(n);
  s.duration = kSimTime;
  swarmnav::tools::LaunchOptions o;
  o.progress = false;
  o.log_level = "info";  // the sim logs its ready time at info
  const fs::path out = fs::temp_directory_path() / ("swarmnav-bench-dds-" + std::to_string(getpid()) + "-" + std::to_string(n));
  double ticks = 0.0, wall = 0.0, ready = 0.0;
  for (auto _ : state) {
    fs::remove_all(out);
    try {
      swarmnav::tools::run_dds(s, out.string(), false, o);
    } catch (const std::exception& e) {  // e.g. discovery incomplete at N = 100 (docs/PERFORMANCE.md)
      state.SkipWithError(e.what());
      fs::remove_all(out);
      return;
    }
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    wall = summary["wall_time"].get<double>();
    ticks = summary["sim_time"].get<double>() / s.outdoor.Ts;
    ready = ready_time(out / "logs" / "sim.log");
    state.SetIterationTime(wall);
  }
  fs::remove_all(out);
  state.counters["ms_per_tick"] = 1e3 * wall / ticks;
  state.counters["ready_s"] = ready;
  state.counters["ticks"] = ticks;
}

}  // namespace

BENCHMARK(BM_DdsLockstep)->Arg(8)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
