// Edge management (5.15-5.22) and the rank estimate (5.26-5.29) on random swarms in open space
// (no wall: every pair within d_s senses each other, so each agent's perception is built here).
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace sa = swarmnav::agent;
using sa::Vec2;
using swarmnav::core::Perception;

namespace {

const sa::IndoorParams kP{};
constexpr int kConfigs = 300;  // random configurations per property

// Uniform positions in a square, no pair closer than d_c (rejection), so sensing is what an
// in-room swarm gives.
std::vector<Vec2> random_swarm(std::mt19937_64& rng, int n, double side) {
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Vec2> r;
  int tries = 0;
  while (static_cast<int>(r.size()) < n && tries < 100000) {
    ++tries;
    const Vec2 c(u(rng), u(rng));
    bool ok = true;
    for (const auto& q : r) ok = ok && (q - c).norm() >= kP.d_c;
    if (ok) r.push_back(c);
  }
  return r;
}

// Agent i's perception without walls: every agent within d_s, sorted by id (= index + 1).
Perception perceive(const std::vector<Vec2>& r, std::size_t i) {
  Perception p;
  p.id = static_cast<std::uint32_t>(i + 1);
  for (std::size_t j = 0; j < r.size(); ++j) {
    if (j == i || (r[j] - r[i]).norm() > kP.d_s) continue;
    p.agents.push_back({static_cast<std::uint32_t>(j + 1), r[j] - r[i]});
  }
  return p;
}

using Adj = std::vector<std::vector<int>>;

// G_sigma as each agent sees it, from its own perception only; directed entry i -> j.
std::vector<std::set<int>> sigma_views(const std::vector<Vec2>& r) {
  std::vector<std::set<int>> views(r.size());
  sa::IndoorLocalGraph g;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Perception p = perceive(r, i);
    g.build(p, std::vector<std::int32_t>(p.agents.size(), 0), kP);
    for (auto id : g.sigma_ids()) views[i].insert(static_cast<int>(id) - 1);
  }
  return views;
}

bool connected(const Adj& adj) {
  if (adj.empty()) return true;
  std::vector<char> seen(adj.size(), 0);
  std::queue<int> q;
  q.push(0);
  seen[0] = 1;
  std::size_t count = 1;
  while (!q.empty()) {
    const int a = q.front();
    q.pop();
    for (int b : adj[a])
      if (!seen[b]) {
        seen[b] = 1;
        ++count;
        q.push(b);
      }
  }
  return count == adj.size();
}

std::vector<int> bfs_dist(const Adj& adj, int src) {
  std::vector<int> d(adj.size(), -1);
  std::queue<int> q;
  d[src] = 0;
  q.push(src);
  while (!q.empty()) {
    const int a = q.front();
    q.pop();
    for (int b : adj[a])
      if (d[b] < 0) {
        d[b] = d[a] + 1;
        q.push(b);
      }
  }
  return d;
}

Adj gn_adjacency(const std::vector<Vec2>& r) {
  Adj adj(r.size());
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = 0; j < r.size(); ++j)
      if (i != j && (r[j] - r[i]).norm() <= kP.d_n) adj[i].push_back(static_cast<int>(j));
  return adj;
}

}  // namespace

TEST(IndoorEdges, DeactivationIsSymmetricOnRandomSwarms) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> n_dist(3, 40);
  std::uniform_real_distribution<double> side(0.8, 5.0);
  int dropped = 0;
  for (int c = 0; c < kConfigs; ++c) {
    const auto r = random_swarm(rng, n_dist(rng), side(rng));
    const auto views = sigma_views(r);
    for (std::size_t i = 0; i < r.size(); ++i) {
      for (std::size_t j = 0; j < r.size(); ++j) {
        if (i == j || (r[j] - r[i]).norm() > kP.d_n) continue;
        const bool ij = views[i].count(static_cast<int>(j)) > 0;
        const bool ji = views[j].count(static_cast<int>(i)) > 0;
        EXPECT_EQ(ij, ji) << "config " << c << " edge (" << i << "," << j << ")";
        dropped += ij ? 0 : 1;
      }
    }
  }
  EXPECT_GT(dropped, 0) << "the property was never exercised";
}

TEST(IndoorEdges, GsigmaIsConnectedWheneverGnIs) {
  // Every deactivated edge (i,j) has a witness m with |r_mi|, |r_mj| < |r_ji|, so by induction on
  // edge length G_sigma keeps a path wherever G_n had an edge (open space).
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> n_dist(3, 40);
  std::uniform_real_distribution<double> side(0.8, 4.0);
  int checked = 0;
  for (int c = 0; c < kConfigs; ++c) {
    const auto r = random_swarm(rng, n_dist(rng), side(rng));
    const Adj gn = gn_adjacency(r);
    if (!connected(gn)) continue;
    const auto views = sigma_views(r);
    Adj gs(r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      for (int j : views[i]) gs[i].push_back(j);
    EXPECT_TRUE(connected(gs)) << "config " << c;
    ++checked;
  }
  EXPECT_GT(checked, kConfigs / 4);
}

TEST(IndoorEdges, GsigmaIsASubgraphOfGn) {
  std::mt19937_64 rng(23);
  for (int c = 0; c < kConfigs / 3; ++c) {
    const auto r = random_swarm(rng, 25, 3.0);
    const auto views = sigma_views(r);
    for (std::size_t i = 0; i < r.size(); ++i)
      for (int j : views[i]) EXPECT_LE((r[j] - r[i]).norm(), kP.d_n);
  }
}

TEST(IndoorEdges, FlatTriangleDropsItsLongestEdgeOnly) {
  // (5.18): m sits 0.1 |r_ji| off the edge (i,j): |phi| = 0.1 < phi_d.
  const std::vector<Vec2> rel = {Vec2(0.9, 0.0), Vec2(0.45, 0.09)};  // j, m relative to i
  std::uint8_t sigma[2];
  sa::edge_activation(rel.data(), rel.size(), kP.phi_d, sigma);
  EXPECT_EQ(sigma[0], 0);  // (i,j) off
  EXPECT_EQ(sigma[1], 1);  // (i,m) kept
}

TEST(IndoorEdges, EquilateralTriangleKeepsEveryEdge) {
  const double s = 0.8;
  const std::vector<Vec2> rel = {Vec2(s, 0.0), Vec2(0.5 * s, 0.5 * std::sqrt(3.0) * s)};
  std::uint8_t sigma[2];
  sa::edge_activation(rel.data(), rel.size(), kP.phi_d, sigma);
  EXPECT_EQ(sigma[0], 1);
  EXPECT_EQ(sigma[1], 1);
}

TEST(IndoorEdges, RhombusDropsTheLongerCrossingEdge) {
  // (5.21): i at the origin, j across the long diagonal, m and n on either side: |r_nm| < |r_ji|.
  const std::vector<Vec2> rel = {Vec2(0.9, 0.0), Vec2(0.45, 0.3), Vec2(0.45, -0.3)};  // j, m, n
  std::uint8_t sigma[3];
  sa::edge_activation(rel.data(), rel.size(), kP.phi_d, sigma);
  EXPECT_EQ(sigma[0], 0);
  EXPECT_EQ(sigma[1], 1);
  EXPECT_EQ(sigma[2], 1);
  // Seen from m the short diagonal (m,n) has no witness pair closer than 0.6 on both sides.
  const std::vector<Vec2> from_m = {Vec2(-0.45, -0.3), Vec2(0.45, -0.3), Vec2(0.0, -0.6)};  // i, j, n
  std::uint8_t sigma_m[3];
  sa::edge_activation(from_m.data(), from_m.size(), kP.phi_d, sigma_m);
  EXPECT_EQ(sigma_m[2], 1);
}

TEST(IndoorEdges, SquareKeepsBothDiagonals) {
  // Equal diagonals: |r_nm| < |r_ji| is strict, neither is deactivated.
  const std::vector<Vec2> rel = {Vec2(0.6, 0.6), Vec2(0.6, 0.0), Vec2(0.0, 0.6)};
  std::uint8_t sigma[3];
  sa::edge_activation(rel.data(), rel.size(), kP.phi_d, sigma);
  EXPECT_EQ(sigma[0], 1);
}

// ---- ranks (5.26)-(5.29) ----

TEST(IndoorRank, UpdateIsMinPlusOne) {
  const std::int32_t ranks[] = {5, 3, 7};
  EXPECT_EQ(sa::rank_update(ranks, 3, 30), 4);
}
TEST(IndoorRank, EmptyNeighbourhoodGivesN) { EXPECT_EQ(sa::rank_update(nullptr, 0, 30), 30); }
TEST(IndoorRank, CappedAtN) {
  const std::int32_t ranks[] = {30, 29};
  EXPECT_EQ(sa::rank_update(ranks, 2, 30), 30);
}
TEST(IndoorRank, UnknownRanksAreSkipped) {
  const std::int32_t ranks[] = {sa::kRankUnknown, 2};
  EXPECT_EQ(sa::rank_update(ranks, 2, 30), 3);
}

TEST(IndoorRank, EstimateObeys527To529OnStaticSwarms) {
  // A static connected swarm, leader = last index, followers start at N - 1, ranks travel one hop per
  // tick through the followers' own steps. True rank = hop distance to the leader in G_sigma.
  std::mt19937_64 rng(24);
  int swarms = 0;
  for (int c = 0; c < 100 && swarms < 40; ++c) {
    const auto r = random_swarm(rng, 30, 3.5);
    const int n = static_cast<int>(r.size());
    if (!connected(gn_adjacency(r))) continue;
    ++swarms;
    const auto views = sigma_views(r);
    Adj gs(n);
    for (int i = 0; i < n; ++i)
      for (int j : views[i]) gs[i].push_back(j);
    const int leader = n - 1;
    const auto rho = bfs_dist(gs, leader);

    std::vector<sa::IndoorFollower> followers;
    for (int i = 0; i < n - 1; ++i) followers.emplace_back(kP, n);
    std::vector<Perception> per(n);
    for (int i = 0; i < n; ++i) per[i] = perceive(r, i);
    std::vector<std::int32_t> est(n, n - 1);  // rho_bar(0)
    est[leader] = 0;
    const int diameter = *std::max_element(rho.begin(), rho.end());
    for (int k = 0; k <= diameter + 2; ++k) {
      for (int i = 0; i < n; ++i) {
        // (rho = N-1 is a chain, where (5.27) fails at k = 0 in the thesis itself.)
        if (i != leader && k < rho[i] && rho[i] < n - 1) {
          EXPECT_GT(est[i], rho[i]) << "(5.27) k=" << k << " i=" << i;
        }
        if (k >= rho[i]) {
          EXPECT_EQ(est[i], rho[i]) << "(5.28) k=" << k << " i=" << i;
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (est[i] < est[j]) {
            EXPECT_LT(rho[i], rho[j]) << "(5.29) k=" << k;
          }
        }
      }
      // Next tick from this tick's broadcasts (two phases: all compute, then all apply).
      std::vector<std::int32_t> next = est;
      for (int i = 0; i < n - 1; ++i) {
        std::vector<std::int32_t> nr;
        for (const auto& a : per[i].agents) nr.push_back(est[a.id - 1]);
        next[i] = followers[i].step(per[i], nr).rank;
      }
      est = std::move(next);
    }
  }
  EXPECT_GE(swarms, 10);
}

TEST(IndoorRank, CutOffGroupReachesNAndStays) {
  // Two followers alone together: their estimates climb to N (not connected) within two ticks.
  constexpr int kN = 30;
  sa::IndoorFollower a(kP, kN), b(kP, kN);
  const std::vector<Vec2> r = {Vec2(0, 0), Vec2(0.8, 0)};
  std::int32_t ra = a.rank(), rb = b.rank();
  for (int k = 0; k < 5; ++k) {
    const auto sa_ = a.step(perceive(r, 0), {rb});
    const auto sb_ = b.step(perceive(r, 1), {ra});
    ra = sa_.rank;
    rb = sb_.rank;
  }
  EXPECT_EQ(ra, kN);
  EXPECT_EQ(rb, kN);
}
