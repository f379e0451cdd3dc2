// Outdoor missions in one process (docs/PERFORMANCE.md "Outdoor in-process runs"):
//   BM_DefaultMission   the default mission (8 agents, thesis 4.5.2), no run folder;
//   BM_DefaultMissionWithRunFolder  the same, writing the run folder;
//   BM_LargeMission/N   N agents (formation, flight along Table 4.2, return), homes on a square grid
//                       around the leader, no run folder.
// Counters: sim_s (simulated seconds), rt_factor (simulated / wall seconds), success (1/0).
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

namespace {
using namespace swarmnav;

void report(benchmark::State& state, const nlohmann::json& s, double wall) {
  state.counters["sim_s"] = s["sim_time"].get<double>();
  state.counters["rt_factor"] = s["sim_time"].get<double>() / wall;
  state.counters["success"] = s["success"].get<bool>() ? 1.0 : 0.0;
  state.counters["formation_s"] =
      s["times"]["formation_reached"].is_null() ? -1.0 : s["times"]["formation_reached"].get<double>();
  state.counters["wall_s"] = wall;
}

void BM_DefaultMission(benchmark::State& state) {
  const scenario::Scenario sc = scenario::default_outdoor_scenario(8);
  for (auto _ : state) {
    const auto r = tools::run_outdoor_inproc(sc, {});
    report(state, r.summary, r.wall_time);
  }
}
BENCHMARK(BM_DefaultMission)->Unit(benchmark::kMillisecond);

void BM_DefaultMissionWithRunFolder(benchmark::State& state) {
  const scenario::Scenario sc = scenario::default_outdoor_scenario(8);
  tools::RunOptions o;
  o.out_dir = (std::filesystem::temp_directory_path() / "swarmnav_mission_bench_run").string();
  for (auto _ : state) {
    const auto r = tools::run_outdoor_inproc(sc, o);
    report(state, r.summary, r.wall_time);
  }
}
BENCHMARK(BM_DefaultMissionWithRunFolder)->Unit(benchmark::kMillisecond);

/// N agents on a square grid of spacing 2 d_c around the leader (id 1 at the origin), Table 4.2 path.
/// T_for is raised to 300 s and the time limit to 2000 s: the swarm spreads over a hexagon of radius
/// rho_max d_r (40 m for N = 200) at v_sat = 0.5 m/s, which takes longer than the 40 s of Table 4.3.
scenario::Scenario large_scenario(int n) {
  scenario::Scenario sc = scenario::default_outdoor_scenario(n);
  const int side = static_cast<int>(std::ceil(std::sqrt(double(n))));
  const double spacing = 2.0 * sc.outdoor.d_c;
  for (int k = 0; k < n; ++k) {
    const int row = k / side - side / 2, col = k % side - side / 2;
    sc.agents[static_cast<std::size_t>(k)].home_o = Eigen::Vector3d(spacing * row, spacing * col, -4.0);
  }
  // The leader (agent 1) swaps homes with the agent at the grid centre, so it starts at the origin.
  for (auto& a : sc.agents)
    if (a.home_o.head<2>().norm() < 1e-9) a.home_o = sc.agents[0].home_o;
  sc.agents[0].home_o = Eigen::Vector3d(0.0, 0.0, -4.0);
  sc.outdoor.T_for = 300.0;
  sc.duration = 2000.0;
  sc.name = "large_" + std::to_string(n);
  return sc;
}

void BM_LargeMission(benchmark::State& state) {
  const scenario::Scenario sc = large_scenario(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto r = tools::run_outdoor_inproc(sc, {});
    report(state, r.summary, r.wall_time);
  }
}
BENCHMARK(BM_LargeMission)->Arg(50)->Arg(200)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
