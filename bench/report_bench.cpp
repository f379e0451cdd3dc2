// `swarmnav report` on a large run: 200 agents x 2000 ticks (synthetic, the documented run-folder
// format). Measures reading ticks.csv, computing the per-tick swarm metrics, and building and
// rendering the page (downsampled animation, embedded JSON). Numbers: docs/PERFORMANCE.md.
#include "swarmnav/tools/report.hpp"

#include "../tests/tools/report_fixture.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>
#include <map>

namespace fs = std::filesystem;
namespace rp = swarmnav::tools::report;

namespace {

const fs::path& big_run(int agents, int ticks, const char* mode) {
  static std::map<std::string, fs::path> cache;
  const std::string key = std::string(mode) + std::to_string(agents) + "x" + std::to_string(ticks);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const fs::path dir = fs::temp_directory_path() / ("swarmnav_report_bench_" + std::to_string(::getpid())) / key;
  swarmnav::testing::SyntheticRun s;
  s.mode = mode, s.agents = agents, s.ticks = ticks;
  if (s.mode == "indoor") s.spacing = 0.5, s.Ts = 0.01;
  swarmnav::testing::write_synthetic_run(dir, s);
  return cache.emplace(key, dir).first->second;
}

void BM_LoadRun(benchmark::State& state) {
  const auto& dir = big_run(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), "outdoor");
  for (auto _ : state) benchmark::DoNotOptimize(rp::load_run(dir));
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));  // rows
}

void BM_Metrics(benchmark::State& state, const char* mode) {
  const auto run = rp::load_run(big_run(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), mode));
  for (auto _ : state) benchmark::DoNotOptimize(rp::run_metrics(run));
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}

void BM_RenderPage(benchmark::State& state) {
  const auto run = rp::load_run(big_run(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), "outdoor"));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string html = rp::render_html(rp::run_report_data(run));
    bytes = html.size();
    benchmark::DoNotOptimize(html.data());
  }
  state.counters["html_MiB"] = static_cast<double>(bytes) / (1024.0 * 1024.0);
}

}  // namespace

BENCHMARK(BM_LoadRun)->Args({200, 2000})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Metrics, outdoor, "outdoor")->Args({200, 2000})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Metrics, indoor, "indoor")->Args({200, 2000})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderPage)->Args({200, 2000})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
