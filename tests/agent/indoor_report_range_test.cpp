// The indoor agents consume only N_i(G_n), the sensed agents within d_n (5.11-5.12): a step from a
// perception that also lists sensed agents between d_n and d_s (every agent sensed, 5.7-5.8) is
// bit for bit the step from the same perception cut at d_n (what the sim's perceptions report by
// default, sim::IndoorWorld). Property test over random neighbourhoods, follower and leader,
// several ticks (the rank state carries over).
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace swarmnav::agent {
namespace {

const IndoorParams kThesis{};  // Table 5.1
constexpr std::size_t kSwarm = 50;
constexpr int kCases = 400, kTicks = 4, kMaxSensed = 24;

struct Input {
  core::Perception full, cut;
  std::vector<std::int32_t> full_ranks, cut_ranks;
};

// Sensed agents anywhere within d_s (some exactly at d_n, some beyond), ranks known or not.
Input random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> radius(0.0, kThesis.d_s), angle(-3.14159, 3.14159);
  std::uniform_int_distribution<int> count(0, kMaxSensed), rank(-1, static_cast<int>(kSwarm));
  std::bernoulli_distribution on_dn(0.05);
  Input in;
  const int n = count(rng);
  for (int k = 0; k < n; ++k) {
    const double rho = on_dn(rng) ? kThesis.d_n : radius(rng), a = angle(rng);
    const Vec2 r_rel(rho * std::cos(a), rho * std::sin(a));
    const auto id = static_cast<core::AgentId>(k + 1);
    const std::int32_t rk = rank(rng);
    in.full.agents.push_back({id, r_rel});
    in.full_ranks.push_back(rk);
    if (r_rel.squaredNorm() <= kThesis.d_n * kThesis.d_n) {  // the sim's cut at the report range d_n
      in.cut.agents.push_back({id, r_rel});
      in.cut_ranks.push_back(rk);
    }
  }
  std::uniform_real_distribution<double> wall(0.0, 2.5);
  in.full.has_obstacle = in.cut.has_obstacle = true;
  in.full.obstacle_rel = in.cut.obstacle_rel = Vec2(wall(rng), wall(rng) - 1.25);
  return in;
}

void expect_same(const IndoorStep& a, const IndoorStep& b) {
  EXPECT_EQ(a.u, b.u);  // bit for bit
  EXPECT_EQ(a.rank, b.rank);
  EXPECT_EQ(a.has_target, b.has_target);
  EXPECT_EQ(a.target_rel, b.target_rel);
}

TEST(IndoorReportRange, FollowerStepIgnoresSensedAgentsBeyondDn) {
  std::mt19937_64 rng(42);
  std::size_t beyond = 0;
  for (int c = 0; c < kCases; ++c) {
    IndoorFollower full(kThesis, kSwarm), cut(kThesis, kSwarm);
    for (int t = 0; t < kTicks; ++t) {
      const Input in = random_input(rng);
      beyond += in.full.agents.size() - in.cut.agents.size();
      expect_same(full.step(in.full, in.full_ranks), cut.step(in.cut, in.cut_ranks));
      EXPECT_EQ(full.sigma_neighbours(), cut.sigma_neighbours());
    }
  }
  EXPECT_GT(beyond, 0u);
}

TEST(IndoorReportRange, LeaderStepIgnoresSensedAgentsBeyondDn) {
  std::mt19937_64 rng(43);
  const std::vector<Vec2> path{{0.0, 0.0}, {5.0, 0.0}, {5.0, 5.0}};
  std::uniform_real_distribution<double> pos(-1.0, 6.0);
  for (int c = 0; c < kCases; ++c) {
    IndoorLeader full(kThesis, kSwarm, path), cut(kThesis, kSwarm, path);
    for (int t = 0; t < kTicks; ++t) {
      const Input in = random_input(rng);
      const Vec2 r_o(pos(rng), pos(rng));
      expect_same(full.step(in.full, in.full_ranks, r_o), cut.step(in.cut, in.cut_ranks, r_o));
      EXPECT_EQ(full.sigma_neighbours(), cut.sigma_neighbours());
      EXPECT_EQ(full.waypoint_index(), cut.waypoint_index());
    }
  }
}

}  // namespace
}  // namespace swarmnav::agent
