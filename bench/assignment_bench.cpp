// Assignment solver benchmarks (thesis 4.3.2): rectangular Euclidean instances and the slot
// assignment (4.12) each follower runs every Ts.
//
//   assignment_bench                      Google Benchmark run (all benchmarks)
//   assignment_bench --solve N M SEED R   solve the seeded N x M Euclidean instance R times and
//                                         print one JSON line {n, m, seed, cost, best_s, median_s,
//                                         best_cpu_s, median_cpu_s} (wall and thread CPU time of
//                                         solve_assignment only, the matrix is built before)
//   assignment_bench --solve-scalar ...   same with the portable scalar sweeps (no AVX2)
//
// Instances (shared with scripts/bench_assignment.py, which rebuilds them bit for bit with numpy):
// splitmix64 seeded with SEED draws u in [0, 1) as (z >> 11) * 2^-53; the N row points then the
// M column points are (1000 u, 1000 u) in metres, (north, east) drawn in that order; the cost is
// sqrt(dn*dn + de*de) between row point and column point.
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/agent/formation.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

namespace sa = swarmnav::agent;

namespace {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

constexpr double kSquare = 1000.0;  // m, side of the square the points are drawn in

sa::CostMatrix euclidean_instance(int n, int m, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<double> pn(static_cast<std::size_t>(n + m)), pe(static_cast<std::size_t>(n + m));
  for (int k = 0; k < n + m; ++k) {
    pn[k] = kSquare * rng.uniform();
    pe[k] = kSquare * rng.uniform();
  }
  sa::CostMatrix c(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double dn = pn[i] - pn[n + j], de = pe[i] - pe[n + j];
      c(i, j) = std::sqrt(dn * dn + de * de);
    }
  }
  return c;
}

constexpr std::uint64_t kBenchSeed = 42;

void BM_SolveEuclidean(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1));
  const sa::CostMatrix c = euclidean_instance(n, m, kBenchSeed);
  for (auto _ : state) {
    sa::AssignmentResult r = sa::solve_assignment(c);
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_SolveEuclidean)->Args({100, 111})->Args({1000, 1011})->Args({2000, 2011})->Unit(benchmark::kMillisecond);

// What a follower does every Ts: build the rounded cost matrix (4.12) for the whole swarm map and
// solve it. Followers scattered over a disc of radius ~ the formation size around the leader.
void BM_AssignSlots(benchmark::State& state) {
  const int n_agents = static_cast<int>(state.range(0));
  constexpr double kSpacing = 5.0;  // m, Table 4.3
  const sa::Formation f = sa::make_formation(n_agents, kSpacing, 0.0);
  SplitMix64 rng(kBenchSeed);
  std::vector<Eigen::Vector2d> followers(static_cast<std::size_t>(n_agents - 1));
  const double half = kSpacing * (f.rho_max + 2);
  for (auto& p : followers) p = Eigen::Vector2d(half * (2 * rng.uniform() - 1), half * (2 * rng.uniform() - 1));
  const Eigen::Vector2d leader(0.0, 0.0);
  for (auto _ : state) {
    std::vector<int> slot = sa::assign_slots(followers, leader, f);
    benchmark::DoNotOptimize(slot.data());
  }
}
BENCHMARK(BM_AssignSlots)->Arg(8)->Arg(40)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_MakeFormation(benchmark::State& state) {
  const int n_agents = static_cast<int>(state.range(0));
  for (auto _ : state) {
    sa::Formation f = sa::make_formation(n_agents, 5.0, 0.3);
    benchmark::DoNotOptimize(f.offsets.data());
  }
}
BENCHMARK(BM_MakeFormation)->Arg(40)->Arg(200)->Unit(benchmark::kMicrosecond);

// CPU time of the calling thread: robust to other processes sharing the cores.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int solve_mode(int argc, char** argv, bool scalar) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s --solve|--solve-scalar N M SEED REPEATS\n", argv[0]);
    return 2;
  }
  const int n = std::atoi(argv[2]), m = std::atoi(argv[3]), repeats = std::max(1, std::atoi(argv[5]));
  const std::uint64_t seed = std::strtoull(argv[4], nullptr, 10);
  const sa::CostMatrix c = euclidean_instance(n, m, seed);
  std::vector<double> wall, cpu;
  double cost = 0.0;
  for (int k = 0; k < repeats; ++k) {
    const double c0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const sa::AssignmentResult r = scalar ? sa::detail::solve_assignment_scalar(c) : sa::solve_assignment(c);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_seconds();
    wall.push_back(std::chrono::duration<double>(t1 - t0).count());
    cpu.push_back(c1 - c0);
    cost = r.cost;
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf(
      "{\"n\": %d, \"m\": %d, \"seed\": %llu, \"cost\": %.17g, \"best_s\": %.9g, \"median_s\": %.9g, "
      "\"best_cpu_s\": %.9g, \"median_cpu_s\": %.9g, \"repeats\": %d}\n",
      n, m, static_cast<unsigned long long>(seed), cost, wall.front(), wall[wall.size() / 2], cpu.front(),
      cpu[cpu.size() / 2], repeats);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--solve") return solve_mode(argc, argv, false);
  if (argc >= 2 && std::string(argv[1]) == "--solve-scalar") return solve_mode(argc, argv, true);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
