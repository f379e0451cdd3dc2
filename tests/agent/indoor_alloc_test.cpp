// The indoor algorithm's step allocates nothing once its scratch buffers have grown to the
// neighbourhood size (what lets the in-process runner step 10,000 agents per tick without heap
// traffic). Counts every operator new in this test executable.
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace sa = swarmnav::agent;
using swarmnav::core::Perception;

TEST(IndoorHotLoop, StepsAllocateNothingAfterTheFirst) {
  constexpr int kAgents = 60, kTicks = 100;
  const sa::IndoorParams p{};
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  std::vector<sa::Vec2> r;
  for (int i = 0; i < kAgents; ++i) r.emplace_back(u(rng), u(rng));
  std::vector<Perception> per(kAgents);
  std::vector<std::vector<std::int32_t>> ranks(kAgents);
  for (int i = 0; i < kAgents; ++i) {
    per[i].has_obstacle = true;
    per[i].obstacle_rel = sa::Vec2(0.0, -r[i].y());  // a wall along y = 0
    for (int j = 0; j < kAgents; ++j)
      if (j != i && (r[j] - r[i]).norm() <= p.d_s) {
        per[i].agents.push_back({static_cast<std::uint32_t>(j + 1), r[j] - r[i]});
        ranks[i].push_back(j % 7);
      }
  }
  std::vector<sa::IndoorFollower> followers;
  for (int i = 0; i < kAgents - 1; ++i) followers.emplace_back(p, kAgents);
  sa::IndoorLeader leader(p, kAgents, {sa::Vec2(10, 0), sa::Vec2(10, 10)});
  auto tick = [&] {
    double sink = 0.0;
    for (int i = 0; i < kAgents - 1; ++i) sink += followers[i].step(per[i], ranks[i]).u.x();
    sink += leader.step(per[kAgents - 1], ranks[kAgents - 1], r[kAgents - 1]).u.x();
    return sink;
  };
  const long start = g_allocations.load();
  tick();  // first step: the buffers grow
  const long before = g_allocations.load();
  EXPECT_GT(before - start, 0) << "the counter sees the buffers grow";
  double sink = 0.0;
  for (int k = 0; k < kTicks; ++k) sink += tick();
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}
