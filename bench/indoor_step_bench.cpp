// Cost of one indoor tick (thesis 5.4 at scale): perception of every agent from one snapshot, every
// agent's step (5.15-5.44), integration (5.1); with and without the per-tick success check; and the
// whole benchmark mission (a fixed window of kMissionTicks ticks, checked valid at every tick).
//
// The benchmark mission ("nave"): N = 100, 1,000, 10,000 agents on a triangular lattice (spacing
// 0.7 m = l_n, inside d_n: G_n connected, 6 neighbours per inner agent) in a long hall (x north, y
// east) with a colonnade: square pillars (1 m) every 4 m along both side walls, 1.5 m from them,
// the lattice between the colonnades (3 m from each side wall) in the hall's south end. The leader
// is the front-row agent nearest the hall's centre line; its path runs straight north along its
// line to 1.5 m before the far wall, longer than the leader walks in the window (kMissionTicks at
// its saturated speed alpha_lsat u_sat / Ts = 1.4 m/s is 21 m; the hall gives 25 m ahead of the
// lattice). The map has no goal region, so the mission never "succeeds": it is valid while the
// success criterion holds (G_n connected, no pair closer than d_c, no agent closer than d_o to a
// wall), and every benchmark reports the first failure (failure_tick = -1: none).
// Why this mission (measured with a run folder every 50-100 ticks, perf4, 2026-12-12): the earlier
// one (lattice filling a square hall with pillars every 8 m across it, leader in the last row
// walking to the far corner) failed at tick 569 (5.69 s): agent 550 was cut off (no LOS within d_n)
// just south of the pillar at (72, 8) as the lattice's south rows moved north-east around it.
// Pillars inside the lattice fail the same way whatever the leader: front-centre leader, straight
// path, pillars every 8 m: N = 10,000 disconnected at 12.16 s (an agent behind a pillar), N = 1,000
// at 10.76 s, N = 100 hit a pillar (wall contact 0.68 s); a leader at the lattice centre collides
// with the agents ahead of it (1.66 s). The algorithm (5.3) contracts the lattice towards the
// leader as it moves (mean G_n degree 6 -> ~11 in 15 s), so an agent downstream of a pillar loses
// its neighbours around both sides. With the colonnade the swarm walks down the nave past the
// pillars (they are in the flank agents' sensing range: LOS and obstacle queries near them) and
// all three sizes stay valid for the whole window (N = 10,000: 1,500 ticks, no failure).
// Counters: ms_per_step, agent_steps_per_s, realtime_x = Ts / (time of one tick); with checks also
// mean_degree (mean G_n degree over the ticks stepped) and failure_tick.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

using swarmnav::scenario::Scenario;

constexpr std::int64_t kMissionTicks = 1500;  // 15 s at Ts = 10 ms: the mission's timed window

Scenario nave_mission(int n) {
  constexpr double kSpacing = 0.7;      // m, = l_n < d_n: the lattice is connected
  constexpr double kMargin = 3.0;       // m, side wall to the lattice (the colonnade in between)
  constexpr double kPillarPitch = 4.0;  // m, along the hall
  constexpr double kPillarHalf = 0.5;   // m, half side of a pillar
  constexpr double kPillarInset = 1.5;  // m, side wall to a pillar's centre
  constexpr double kAhead = 25.0;       // m, free hall ahead of the lattice (> 21 m walked)
  const double row = kSpacing * std::sqrt(3.0) / 2.0;
  // About as many columns as rows in metres (a square-ish block), rows advancing north.
  const int cols = static_cast<int>(std::ceil(std::sqrt(n * 1.1 * row / kSpacing)));
  const int rows = (n + cols - 1) / cols;
  const double width = (cols - 1) * kSpacing + 0.5 * kSpacing + 2.0 * kMargin;
  const double depth = (rows - 1) * row;
  const double length = 1.0 + depth + kAhead;
  Scenario s;
  s.name = "bench_nave_" + std::to_string(n);
  s.mode = swarmnav::scenario::Mode::Indoor;
  s.duration = 1e6;  // never reached: the benchmark decides how many ticks
  s.random_init.enabled = false;
  s.map.builtin = "";
  s.map.segments = {{0, 0, length, 0}, {length, 0, length, width}, {length, width, 0, width}, {0, width, 0, 0}};
  for (double x = kPillarPitch; x < length - 1.0; x += kPillarPitch)
    for (const double y : {kPillarInset, width - kPillarInset})
      s.map.polygons.push_back({{x - kPillarHalf, y - kPillarHalf},
                                {x + kPillarHalf, y - kPillarHalf},
                                {x + kPillarHalf, y + kPillarHalf},
                                {x - kPillarHalf, y + kPillarHalf}});
  for (int r = 0; static_cast<int>(s.agents.size()) < n; ++r)
    for (int c = 0; c < cols && static_cast<int>(s.agents.size()) < n; ++c) {
      const double x = 1.0 + r * row, y = kMargin + c * kSpacing + (r % 2) * 0.5 * kSpacing;
      s.agents.push_back({static_cast<swarmnav::core::AgentId>(s.agents.size() + 1), {x, y, 0.0}});
    }
  // Leader: the agent of the front (northmost) row nearest the centre line.
  const double front = s.agents.back().home_o.x();
  std::size_t lead = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto& h = s.agents[i].home_o;
    if (h.x() < front - 1e-9) continue;
    const double d = std::abs(h.y() - 0.5 * width);
    if (d < best) {
      best = d;
      lead = i;
    }
  }
  s.leader = s.agents[lead].id;
  s.waypoints = {{length - 1.5, s.agents[lead].home_o.y(), 0.0}};
  return s;
}

// The benchmark's configuration: run on after a failure (the window is timed whole).
swarmnav::sim::IndoorSimConfig config(const swarmnav::scenario::Scenario& s) {
  auto c = swarmnav::scenario::indoor_sim_config(s);
  c.stop_on_failure = false;
  return c;
}

swarmnav::sim::IndoorRunOptions options(int threads, bool metrics) {
  swarmnav::sim::IndoorRunOptions o;
  o.record_every = 0;
  o.threads = threads;
  o.metrics_every_tick = metrics;
  return o;
}

void rate_counters(benchmark::State& state, double ticks, int n, double Ts) {
  state.counters["agent_steps_per_s"] = benchmark::Counter(ticks * n, benchmark::Counter::kIsRate);
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
  // realtime_x = ticks_per_s * Ts: > 1 means faster than real time (Ts = 10 ms, Table 5.1).
  state.counters["realtime_x"] = benchmark::Counter(ticks * Ts, benchmark::Counter::kIsRate);
}

// The state the ticks were timed in: mean G_n degree over every tick stepped, and the tick of the
// first failure of the success criterion (-1: none in the ticks stepped).
void validity_counters(benchmark::State& state, const swarmnav::sim::IndoorResult& r) {
  state.counters["mean_degree"] = r.mean_neighbours;
  const bool failed = r.failure_cause != "time_limit" && r.failure_cause != "not_checked" && !r.success;
  state.counters["failure_tick"] = failed ? static_cast<double>(r.failure_tick) : -1.0;
}

void run_bench(benchmark::State& state, bool metrics, std::int64_t from_tick = 0) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  // from_tick: ticks stepped before the timed ones, to time a later phase of the mission (the swarm
  // contracts as it follows the leader, so later ticks have more neighbours per agent).
  const Scenario s = nave_mission(n);
  swarmnav::sim::IndoorRunner runner(config(s), options(threads, metrics));
  runner.step();  // warm-up: buffers grow to their steady size
  for (std::int64_t k = 1; k < from_tick; ++k) runner.step();
  for (auto _ : state) runner.step();
  rate_counters(state, static_cast<double>(state.iterations()), n, s.indoor.Ts);
  if (metrics) validity_counters(state, runner.finish());
}

void BM_IndoorTick(benchmark::State& state) { run_bench(state, false); }
void BM_IndoorTickWithChecks(benchmark::State& state) { run_bench(state, true); }
// The same with a fixed phase: 300 timed ticks from tick 0 (the lattice as built), 600 and 1,200,
// so that the time per tick does not depend on how many ticks --benchmark_min_time lets run.
void BM_IndoorTickWithChecksPhase(benchmark::State& state) { run_bench(state, true, state.range(2)); }

// The whole mission window: one iteration = ticks 0 .. kMissionTicks of a fresh run with the success
// check at every tick (building the runner is not timed). ms_per_tick is the mean over the window.
void BM_IndoorMission(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Scenario s = nave_mission(n);
  double seconds = 0.0, ticks = 0.0;
  swarmnav::sim::IndoorResult last;
  for (auto _ : state) {
    swarmnav::sim::IndoorRunner runner(config(s), options(threads, true));
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t k = 0; k < kMissionTicks; ++k) runner.step();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    seconds += dt;
    ticks += static_cast<double>(kMissionTicks);
    last = runner.finish();
  }
  state.counters["ms_per_tick"] = 1e3 * seconds / ticks;
  state.counters["realtime_x"] = ticks * s.indoor.Ts / seconds;
  state.counters["agent_steps_per_s"] = ticks * n / seconds;
  validity_counters(state, last);
}

void args(benchmark::internal::Benchmark* b) {
  for (int n : {100, 1000, 10000})
    for (int t : {1, 2}) b->Args({n, t});
  b->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_IndoorTick)->Apply(args);
BENCHMARK(BM_IndoorTickWithChecks)->Apply(args);
BENCHMARK(BM_IndoorTickWithChecksPhase)
    ->ArgsProduct({{10000}, {1, 2}, {0, 600, 1200}})
    ->ArgNames({"N", "threads", "from_tick"})
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_IndoorMission)
    ->ArgsProduct({{100, 1000, 10000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
