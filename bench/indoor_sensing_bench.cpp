// Indoor sensing cost per step (5.2.4) for N = 100, 1,000, 10,000 agents in a big map, one core.
// Agents are spread uniformly at the swarm's typical density (one per 0.8 m^2, about the
// triangular tiling of 5.4 with the Table 5.1 compactness) over a square of the map, so per-agent
// work stays constant and the total shows the O(N) scaling of the grids. Results:
// docs/PERFORMANCE.md "Indoor sensing".
#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

using swarmnav::sim::Map;
using swarmnav::sim::Vec2;

constexpr double kAreaPerAgent = 0.8;  // m^2
constexpr double kMapSide = 100.0;     // m
constexpr double kPillarPitch = 5.0;   // m between wall crosses

// 100 m x 100 m hall with a lattice of 2 m wall crosses every 5 m (~800 walls).
Map big_map() {
  Map m("bench_hall");
  m.add_polygon({{0.0, 0.0}, {kMapSide, 0.0}, {kMapSide, kMapSide}, {0.0, kMapSide}});
  for (double x = kPillarPitch; x < kMapSide; x += kPillarPitch)
    for (double y = kPillarPitch; y < kMapSide; y += kPillarPitch) {
      m.add_segment({x - 1.0, y}, {x + 1.0, y});
      m.add_segment({x, y - 1.0}, {x, y + 1.0});
    }
  return m;
}

struct Scene {
  std::vector<swarmnav::core::AgentId> ids;
  std::vector<Vec2> r;
};

Scene scene(std::size_t n) {
  std::mt19937_64 rng(12345);
  const double side = std::sqrt(kAreaPerAgent * static_cast<double>(n));
  std::uniform_real_distribution<double> u(0.5, 0.5 + side);
  Scene s;
  for (std::size_t i = 0; i < n; ++i) {
    s.ids.push_back(static_cast<swarmnav::core::AgentId>(i + 1));
    s.r.emplace_back(u(rng), u(rng));
  }
  return s;
}

void BM_PerceiveAll(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Map m = big_map();
  const swarmnav::sim::Sensor sensor(m, swarmnav::sim::SensingParams{});
  const Scene s = scene(n);
  std::vector<swarmnav::core::Perception> out;
  std::size_t sensed = 0;
  for (auto _ : state) {
    sensor.perceive_all(s.ids, s.r, nullptr, 0, out);
    benchmark::DoNotOptimize(out.data());
  }
  for (const auto& p : out) sensed += p.agents.size();
  state.counters["agents_sensed_mean"] = static_cast<double>(sensed) / static_cast<double>(n);
  state.counters["time_per_agent"] = benchmark::Counter(static_cast<double>(n) * state.iterations(),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_PerceiveAll)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Complexity();

// The pass as the indoor world makes it: rows cut at the report range d_n (what the agents
// consume, 5.11-5.12), with the summary for the monitor (G_n edges, closest pair within d_s).
void BM_PerceiveAllReportDn(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Map m = big_map();
  swarmnav::sim::SensingParams p;
  p.report_range = swarmnav::agent::IndoorParams{}.d_n;
  const swarmnav::sim::Sensor sensor(m, p);
  const Scene s = scene(n);
  std::vector<swarmnav::core::Perception> out;
  swarmnav::sim::SensingSummary summary;
  summary.edge_radius = p.report_range;
  std::size_t sensed = 0;
  for (auto _ : state) {
    sensor.perceive_all(s.ids, s.r, nullptr, 0, out, &summary, nullptr);
    benchmark::DoNotOptimize(out.data());
  }
  for (const auto& q : out) sensed += q.agents.size();
  state.counters["agents_reported_mean"] = static_cast<double>(sensed) / static_cast<double>(n);
  state.counters["time_per_agent"] = benchmark::Counter(static_cast<double>(n) * state.iterations(),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PerceiveAllReportDn)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_PerceiveAllBruteForce(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Map m = big_map();
  const Scene s = scene(n);
  std::vector<swarmnav::core::Perception> out;
  for (auto _ : state) {
    swarmnav::sim::perceive_all_brute_force(m.walls(), swarmnav::sim::SensingParams{}, s.ids, s.r, nullptr, 0, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PerceiveAllBruteForce)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// One world step: inputs applied (5.1) plus collision and wall-contact checks (5.2-5.3).
void BM_WorldStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scene s = scene(n);
  swarmnav::sim::IndoorWorld w(big_map(), swarmnav::agent::IndoorParams{}, s.ids, s.r);
  std::vector<Vec2> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = Vec2(std::cos(i), std::sin(i)) * 1e-4;
  bool flip = false;
  for (auto _ : state) {
    for (auto& ui : u) ui = -ui;  // back and forth: the density stays the same
    flip = !flip;
    benchmark::DoNotOptimize(w.step(u));
  }
}
BENCHMARK(BM_WorldStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// Per-tick metrics: G_n, components, closest pair, wall distances.
void BM_Measure(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scene s = scene(n);
  const swarmnav::sim::IndoorWorld w(big_map(), swarmnav::agent::IndoorParams{}, s.ids, s.r);
  for (auto _ : state) benchmark::DoNotOptimize(swarmnav::sim::measure(w));
}
BENCHMARK(BM_Measure)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The same metrics from the tick's perception pass (what the runner does): only the measure part is
// timed, the pass itself is the perception the agents need anyway.
void BM_MeasureFromPass(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scene s = scene(n);
  const swarmnav::sim::IndoorWorld w(big_map(), swarmnav::agent::IndoorParams{}, s.ids, s.r);
  std::vector<swarmnav::core::Perception> perc;
  swarmnav::sim::SensingSummary summary;
  summary.edge_radius = w.params().d_n;
  w.perceive_all(perc, &summary, nullptr);
  for (auto _ : state) benchmark::DoNotOptimize(swarmnav::sim::measure(w, perc, summary));
}
BENCHMARK(BM_MeasureFromPass)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
