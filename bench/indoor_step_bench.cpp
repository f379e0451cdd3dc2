// Cost of one indoor tick (thesis 5.4 at scale): perception of every agent from one snapshot, every
// agent's step (5.15-5.44), integration (5.1); with and without the per-tick success check.
// N = 100, 1,000, 10,000 agents on a triangular lattice (spacing 0.7 m, inside d_n) in a square hall
// with square pillars every 8 m; 1 and 2 threads stepping the agents.
// Counters: ms_per_step, agent_steps_per_s and realtime_x = Ts / (time of one tick).
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/indoor_run.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using swarmnav::scenario::Scenario;

Scenario lattice_hall(int n) {
  constexpr double kSpacing = 0.7;  // m, < d_n: the lattice is connected
  constexpr double kPillarPitch = 8.0, kPillarHalf = 0.5, kClear = 0.35;
  const int cols = static_cast<int>(std::ceil(std::sqrt(n * 1.25)));
  const double side = cols * kSpacing + 2.0;  // m
  Scenario s;
  s.name = "bench_hall_" + std::to_string(n);
  s.mode = swarmnav::scenario::Mode::Indoor;
  s.duration = 1e6;  // never reached: the benchmark decides how many ticks
  s.random_init.enabled = false;
  s.map.builtin = "";
  s.map.segments = {{0, 0, side, 0}, {side, 0, side, side}, {side, side, 0, side}, {0, side, 0, 0}};
  std::vector<Eigen::Vector2d> pillars;
  for (double x = kPillarPitch; x < side - 1.0; x += kPillarPitch)
    for (double y = kPillarPitch; y < side - 1.0; y += kPillarPitch) {
      pillars.emplace_back(x, y);
      s.map.polygons.push_back({{x - kPillarHalf, y - kPillarHalf}, {x + kPillarHalf, y - kPillarHalf},
                                {x + kPillarHalf, y + kPillarHalf}, {x - kPillarHalf, y + kPillarHalf}});
    }
  const double row = kSpacing * std::sqrt(3.0) / 2.0;
  for (int r = 0; static_cast<int>(s.agents.size()) < n; ++r) {
    for (int c = 0; c < cols && static_cast<int>(s.agents.size()) < n; ++c) {
      const double x = 1.0 + c * kSpacing + (r % 2) * 0.5 * kSpacing, y = 1.0 + r * row;
      bool free = true;
      for (const auto& p : pillars)
        free = free && (std::abs(x - p.x()) > kPillarHalf + kClear || std::abs(y - p.y()) > kPillarHalf + kClear);
      if (!free) continue;
      s.agents.push_back({static_cast<swarmnav::transport::AgentId>(s.agents.size() + 1), {x, y, 0.0}});
    }
  }
  s.leader = static_cast<swarmnav::transport::AgentId>(n);
  s.waypoints = {{side - 1.0, side - 1.0, 0.0}};
  return s;
}

void run_bench(benchmark::State& state, bool metrics, std::int64_t from_tick = 0) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  // from_tick: ticks stepped before the timed ones, to time a later phase of the mission (the swarm
  // compresses as it follows the leader into the hall's far corner).
  const Scenario s = lattice_hall(n);
  swarmnav::tools::IndoorRunOptions o;
  o.record_every = 0;
  o.threads = threads;
  o.metrics_every_tick = metrics;
  o.stop_on_failure = false;
  swarmnav::tools::IndoorRunner runner(s, o);
  runner.step();  // warm-up: buffers grow to their steady size
  for (std::int64_t k = 1; k < from_tick; ++k) runner.step();
  for (auto _ : state) runner.step();
  const double ticks = static_cast<double>(state.iterations());
  state.counters["agent_steps_per_s"] = benchmark::Counter(ticks * n, benchmark::Counter::kIsRate);
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
  // realtime_x = ticks_per_s * Ts: > 1 means faster than real time (Ts = 10 ms, Table 5.1).
  state.counters["realtime_x"] = benchmark::Counter(ticks * s.indoor.Ts, benchmark::Counter::kIsRate);
  if (metrics) {
    // The state the ticks were timed in: mean G_n degree over every tick stepped, and the tick of the
    // first failure of the success criterion (the last tick stepped when there was none).
    const auto r = runner.finish();
    state.counters["mean_degree"] = r.mean_neighbours;
    state.counters["failure_tick"] = static_cast<double>(r.failure_tick);
  }
}

void BM_IndoorTick(benchmark::State& state) { run_bench(state, false); }
void BM_IndoorTickWithChecks(benchmark::State& state) { run_bench(state, true); }
// The same with a fixed phase: 300 timed ticks from tick 0 (the lattice as built), from tick 250
// and from tick 1,500 (15 s into the mission, the swarm jammed in the far corner; this benchmark
// mission fails its success criterion before that, see the failure_tick counter), so that the time
// per tick does not depend on how many ticks --benchmark_min_time lets run.
void BM_IndoorTickWithChecksPhase(benchmark::State& state) { run_bench(state, true, state.range(2)); }

void args(benchmark::internal::Benchmark* b) {
  for (int n : {100, 1000, 10000})
    for (int t : {1, 2}) b->Args({n, t});
  b->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_IndoorTick)->Apply(args);
BENCHMARK(BM_IndoorTickWithChecks)->Apply(args);
BENCHMARK(BM_IndoorTickWithChecksPhase)
    ->ArgsProduct({{10000}, {1, 2}, {0, 250, 1500}})
    ->ArgNames({"N", "threads", "from_tick"})
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
