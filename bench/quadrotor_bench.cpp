// The rigid-body quadrotor (sim/quadrotor.hpp): cost of one sampling period (100 RK4 sub-steps
// with the inner loop) and the step response docs/FIDELITY.md "Vehicle: rigid-body quadrotor"
// quotes, as counters: a step of u on x held for 5 s from hover, compared with (3.21)-(3.22).
#include "swarmnav/sim/quadrotor.hpp"

#include <benchmark/benchmark.h>

namespace {
using namespace swarmnav::sim;

constexpr double kTs = 0.1;  // s, Table 4.3
constexpr int kTicks = 50;   // 5 s

void BM_QuadrotorStepResponse(benchmark::State& state) {
  const double u = static_cast<double>(state.range(0)) / 10.0;  // m/s²
  QuadrotorState x;
  double a_last = 0.0;
  for (auto _ : state) {
    Quadrotor q(QuadrotorParams{}, kTs, Vec3::Zero());
    double v_prev = 0.0;
    for (int k = 0; k < kTicks; ++k) {
      q.step(Vec3(u, 0.0, 0.0));
      a_last = (q.state().v_o.x() - v_prev) / kTs;
      v_prev = q.state().v_o.x();
    }
    x = q.state();
    benchmark::DoNotOptimize(x);
  }
  const double t = kTicks * kTs;
  state.counters["u"] = u;
  state.counters["v_lag_m_per_s"] = u * t - x.v_o.x();  // (3.22): v = u t
  state.counters["lag_s"] = u > 0.0 ? (u * t - x.v_o.x()) / u : 0.0;
  state.counters["a_final"] = a_last;
  state.counters["sink_m"] = x.r_o.z();  // NED down, from the small-angle thrust of (3.20)
  state.counters["s_per_Ts"] =
      benchmark::Counter(kTicks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_QuadrotorStepResponse)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
