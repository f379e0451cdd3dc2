// Receiver-side channel model (transport/channel.hpp): cost per receiver per tick of pushing the N-1
// entries of a tick and delivering, and of the hop count (BFS) alone. Numbers: docs/PERFORMANCE.md.
#include "swarmnav/transport/channel.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using swarmnav::core::ChannelParams;
using swarmnav::core::SwarmEntry;
using swarmnav::core::Vec3;
using swarmnav::transport::ReceiverChannel;

constexpr double kTs = 0.1;
constexpr double kSpacing = 5.0;  // m, d_r of Table 4.3: neighbours of a formation

// N agents on a square lattice of pitch kSpacing, receiver = agent 0 at a corner.
std::vector<Vec3> lattice(int n) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<Vec3> r;
  for (int i = 0; i < n; ++i) r.emplace_back((i / side) * kSpacing, (i % side) * kSpacing, -4.0);
  return r;
}

// Range 1: d_com = 100 m (the default: one hop for the 8-agent test; multi-hop for big lattices).
void run_channel(benchmark::State& state, double d_com) {
  const int n = static_cast<int>(state.range(0));
  const auto r = lattice(n);
  ChannelParams p;
  p.d_com = d_com;
  p.loss = 0.05;
  ReceiverChannel ch(0, p, kTs, 1);
  std::uint64_t k = 0;
  std::size_t delivered = 0;
  SwarmEntry e;
  for (auto _ : state) {
    ch.set_own(k, r[0]);
    for (int j = 1; j < n; ++j) {
      e.agent_id = static_cast<std::uint32_t>(j);
      e.seq = k;
      e.r_o = r[j];
      ch.push(e);
    }
    delivered += ch.deliver(k).size();
    ++k;
  }
  benchmark::DoNotOptimize(delivered);
  state.counters["entries/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * (n - 1), benchmark::Counter::kIsRate);
}

void BM_ChannelTickOneHop(benchmark::State& state) { run_channel(state, 1e6); }
void BM_ChannelTickMultiHop(benchmark::State& state) { run_channel(state, kSpacing * 1.5); }

void BM_HopCounts(benchmark::State& state) {
  const auto r = lattice(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(swarmnav::transport::hop_counts(r, 0, kSpacing * 1.5));
}

}  // namespace

BENCHMARK(BM_ChannelTickOneHop)->Arg(8)->Arg(100)->Arg(1000);
BENCHMARK(BM_ChannelTickMultiHop)->Arg(8)->Arg(100)->Arg(1000);
BENCHMARK(BM_HopCounts)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_MAIN();
