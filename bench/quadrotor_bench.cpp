// The rigid-body quadrotor (sim/quadrotor.hpp): cost of one sampling period (100 RK4 sub-steps
// with the inner loop) and the step response docs/FIDELITY.md "Vehicle: rigid-body quadrotor"
// quotes, as counters: a step of u on x held for 5 s from hover, compared with (3.21)-(3.22).
//
// BM_WorldStep: one outdoor world step (world3d.hpp) of N vehicles, as the sim makes it every Ts:
// every vehicle's noisy own-state estimate (estimate_noise.hpp, sigma = 0.1 m and 0.1 m/s per
// axis, Fig. 3.16), a simple command from it in place of the agents' algorithms (hold a velocity
// of 1 m/s on a heading set by the vehicle's index, hold the start altitude), and the integration
// of every vehicle over Ts (quadrotor: 100 RK4 sub-steps of the rigid body and its inner loop; point:
// (3.21)-(3.22)), on 1 or 2 threads (WorkerPool; the same bits for both); h_us: the quadrotor's
// sub-step in µs (1000 = the default QuadrotorParams::h). Counters: realtime_x =
// Ts / (wall time of one step), s_per_vehicle_step = wall time of one step / N.
#include "swarmnav/sim/estimate_noise.hpp"
#include "swarmnav/sim/quadrotor.hpp"
#include "swarmnav/sim/worker_pool.hpp"
#include "swarmnav/sim/world3d.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {
using namespace swarmnav::sim;

constexpr double kTs = 0.1;  // s, Table 4.3
constexpr int kTicks = 50;   // 5 s

void BM_QuadrotorStepResponse(benchmark::State& state) {
  const double u = static_cast<double>(state.range(0)) / 10.0;  // m/s²
  QuadrotorParams p;
  p.references = state.range(1) == 1 ? QuadrotorParams::References::SmallAngle : QuadrotorParams::References::Exact;
  QuadrotorState x;
  double a_last = 0.0;
  for (auto _ : state) {
    Quadrotor q(p, kTs, Vec3::Zero());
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
BENCHMARK(BM_QuadrotorStepResponse)
    ->ArgsProduct({{5, 20}, {0, 1}})
    ->ArgNames({"u_x10", "small_angle"})  // u in 0.1 m/s²; references exact (0) or small_angle (1)
    ->Unit(benchmark::kMillisecond);

void BM_WorldStep(benchmark::State& state) {
  constexpr double kSigma = 0.1;      // m and m/s, Fig. 3.16
  constexpr double kSpeed = 1.0;      // m/s, held horizontal speed
  constexpr double kGainV = 1.0;      // 1/s, velocity hold
  constexpr double kGainZ = 0.5;      // 1/s², altitude hold
  constexpr double kSpacing = 5.0;    // m, start grid (d_r of Table 4.3)
  constexpr double kAltitude = -5.0;  // m, NED down of the start
  constexpr std::uint64_t kSeed = 1;
  const bool quadrotor = state.range(0) == 1;
  const auto n = static_cast<std::size_t>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const double h = static_cast<double>(state.range(3)) * 1e-6;  // s, the quadrotor's sub-step
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<AgentId> ids(n);
  std::vector<Vec3> homes(n), v_ref(n);
  for (std::size_t i = 0; i < n; ++i) {
    ids[i] = static_cast<AgentId>(i + 1);
    homes[i] = Vec3(kSpacing * static_cast<double>(static_cast<int>(i) % side),
                    kSpacing * static_cast<double>(static_cast<int>(i) / side), kAltitude);
    const double heading = 2.0 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n);
    v_ref[i] = Vec3(kSpeed * std::cos(heading), kSpeed * std::sin(heading), 0.0);
  }
  VehicleParams vehicle;
  vehicle.kind = quadrotor ? Vehicle::Quadrotor : Vehicle::Point;
  vehicle.quadrotor.h = h;
  World3D world(ids, homes, World3DParams{}, DeadBehaviour::Hover, vehicle);
  NoiseParams noise_params;
  noise_params.position.sigma = Vec3::Constant(kSigma);
  noise_params.velocity.sigma = Vec3::Constant(kSigma);
  const EstimateNoise noise(noise_params, kSeed);
  WorkerPool pool(threads);
  std::vector<Vec3> u(n);
  std::uint64_t tick = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      const Body& b = world.bodies()[i];
      const Vec3 r = noise.position(b.id, tick, b.r_o), v = noise.velocity(b.id, tick, b.v_o);
      u[i] = kGainV * (v_ref[i] - v);
      u[i].z() = -kGainZ * (r.z() - kAltitude) - kGainV * v.z();
    }
    world.step(u, threads > 1 ? &pool : nullptr);
    ++tick;
    benchmark::DoNotOptimize(world.bodies().data());
  }
  const double Ts = world.params().Ts;
  state.counters["realtime_x"] = benchmark::Counter(Ts, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s_per_vehicle_step"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WorldStep)
    ->ArgsProduct({{0, 1}, {1000}, {1, 2}, {1000}})
    ->Args({1, 1000, 2, 2500})  // a 400 Hz inner loop (h = 2.5 ms, 40 sub-steps): not the default
    ->ArgNames({"quadrotor", "N", "threads", "h_us"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
