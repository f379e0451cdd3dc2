// Hexagonal formation pattern (thesis 4.3.2, 4.3-4.11).
#include "swarmnav/agent/formation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace sa = swarmnav::agent;

namespace {

const double kPi = std::acos(-1.0);
constexpr double kSpacing = 5.0;  // m, Table 4.3
constexpr double kTol = 1e-9;     // m, geometric tolerance
constexpr int kAxialNeighbours[6][2] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};

double deg(double d) { return d * kPi / 180.0; }

}  // namespace

TEST(Formation, FortyAgentsGiveThesisCounts) {
  // Figure 4.8: N = 40 -> M_max = 60, M = 42.
  constexpr int kAgents = 40;
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.0);
  EXPECT_EQ(f.rho_max, 4);
  EXPECT_EQ(f.m_max, 60);
  EXPECT_EQ(f.m, 42);
  EXPECT_EQ(static_cast<int>(f.offsets.size()), f.m);
}

TEST(Formation, SlackBetweenZeroAndElevenForEverySwarmSize) {
  // (4.10-4.11): "this enforces 0 <= M - N + 1 <= 11".
  constexpr int kMaxAgents = 3000;
  for (int n = 2; n <= kMaxAgents; ++n) {
    const sa::Formation f = sa::make_formation(n, kSpacing, 0.0);
    const int slack = f.m - n + 1;
    ASSERT_GE(slack, 0) << "N = " << n;
    ASSERT_LE(slack, 11) << "N = " << n;
    ASSERT_EQ(static_cast<int>(f.offsets.size()), f.m) << "N = " << n;
  }
}

TEST(Formation, RhoMaxIsTheLeastRadiusThatHoldsTheFollowers) {
  // (4.8)-(4.9): rho_max is the least R with 3R(R+1) >= N-1, checked against the real formula.
  constexpr int kMaxAgents = 20000;
  for (int n = 2; n <= kMaxAgents; ++n) {
    const int r = sa::formation_rho_max(n);
    ASSERT_GE(3 * r * (r + 1), n - 1) << "N = " << n;
    ASSERT_LT(3 * (r - 1) * r, n - 1) << "N = " << n;
    const double formula = std::ceil(std::sqrt(0.25 + (n - 1) / 3.0) - 0.5);
    // The floating formula may only differ when its root is an exact integer.
    if (std::abs(std::sqrt(0.25 + (n - 1) / 3.0) - 0.5 - std::round(std::sqrt(0.25 + (n - 1) / 3.0) - 0.5)) > 1e-9) {
      ASSERT_EQ(r, static_cast<int>(formula)) << "N = " << n;
    }
    ASSERT_EQ(sa::formation_m_max(r), 3 * r * (r + 1));
  }
}

TEST(Formation, ExactRingSizesUseTheWholeRing) {
  // N - 1 = 3R(R+1) exactly: the full hexagon, no pruning (chi = 0 or 1 removes nothing kept).
  for (int r = 1; r <= 20; ++r) {
    const int n = 3 * r * (r + 1) + 1;
    const sa::Formation f = sa::make_formation(n, kSpacing, 0.0);
    EXPECT_EQ(f.rho_max, r) << "N = " << n;
    EXPECT_EQ(f.m, n - 1) << "N = " << n;
  }
}

TEST(Formation, PruningRemovesOnlyOuterRingNodesBelowChi) {
  constexpr int kMaxAgents = 400;
  for (int n = 2; n <= kMaxAgents; ++n) {
    const sa::Formation f = sa::make_formation(n, kSpacing, 0.0);
    std::set<std::pair<int, int>> kept;
    for (const auto& h : f.offsets) kept.insert({h.a, h.b});
    ASSERT_EQ(kept.size(), f.offsets.size()) << "duplicate offset, N = " << n;
    ASSERT_EQ(kept.count({0, 0}), 0u) << "leader node listed, N = " << n;
    const int rmax = f.rho_max;
    for (int a = -rmax; a <= rmax; ++a) {
      for (int b = -rmax; b <= rmax; ++b) {
        const int rho = sa::hex_distance(a, b);
        if (rho == 0 || rho > rmax) {
          ASSERT_EQ(kept.count({a, b}), 0u);
          continue;
        }
        const bool expect_kept = rho < rmax || sa::hex_kappa(a, b) >= f.chi;  // (4.10)
        ASSERT_EQ(kept.count({a, b}) == 1, expect_kept) << "N = " << n << " node (" << a << "," << b << ")";
      }
    }
  }
}

TEST(Formation, RemovedNodesAreTheFarthestOfTheOuterRing) {
  // The pruning removes the ring nodes farthest from the leader (closest to the corners).
  constexpr int kMaxAgents = 400;
  for (int n = 2; n <= kMaxAgents; ++n) {
    const sa::Formation f = sa::make_formation(n, kSpacing, 0.0);
    const sa::HexFrame frame(kSpacing, 0.0);
    double max_kept = 0.0;
    for (const auto& h : f.offsets)
      if (h.rho == f.rho_max) max_kept = std::max(max_kept, h.r_o.norm());
    std::set<std::pair<int, int>> kept;
    for (const auto& h : f.offsets) kept.insert({h.a, h.b});
    for (int a = -f.rho_max; a <= f.rho_max; ++a) {
      for (int b = -f.rho_max; b <= f.rho_max; ++b) {
        if (sa::hex_distance(a, b) == f.rho_max && kept.count({a, b}) == 0) {
          ASSERT_GE(frame.to_world(a, b).norm(), max_kept - kTol) << "N = " << n;
        }
      }
    }
  }
}

TEST(Formation, OffsetsOrderedByRingThenAlongTheRingFromXh) {
  constexpr int kAgents = 40;
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.0);
  ASSERT_FALSE(f.offsets.empty());
  EXPECT_EQ(f.offsets.front().a, 1);
  EXPECT_EQ(f.offsets.front().b, 0);
  for (std::size_t k = 1; k < f.offsets.size(); ++k) {
    ASSERT_LE(f.offsets[k - 1].rho, f.offsets[k].rho);
    // Inside a full ring, consecutive offsets are lattice neighbours.
    if (f.offsets[k - 1].rho == f.offsets[k].rho && f.offsets[k].rho < f.rho_max) {
      EXPECT_EQ(sa::hex_distance(f.offsets[k].a - f.offsets[k - 1].a, f.offsets[k].b - f.offsets[k - 1].b), 1);
    }
  }
  // Ring 1 from (1,0) towards y_h: (1,0), (0,1), (-1,1), (-1,0), (0,-1), (1,-1).
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(f.offsets[k].a, kAxialNeighbours[k][0]);
    EXPECT_EQ(f.offsets[k].b, kAxialNeighbours[k][1]);
  }
}

TEST(Formation, RhoIsTheHexDistanceToTheLeader) {
  const sa::Formation f = sa::make_formation(100, kSpacing, deg(17.0));
  const sa::HexFrame frame(kSpacing, deg(17.0));
  for (const auto& h : f.offsets) {
    EXPECT_EQ(h.rho, sa::hex_distance(h.a, h.b));
    EXPECT_NEAR(frame.distance(h.r_o), h.rho, kTol);
  }
}

TEST(Formation, NeighbouringOffsetsAreExactlyOneSpacingApart) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> yaw(-kPi, kPi), spacing(0.5, 20.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double d_r = spacing(rng), alpha = yaw(rng);
    const sa::Formation f = sa::make_formation(61, d_r, alpha);
    int neighbour_pairs = 0;
    for (std::size_t p = 0; p < f.offsets.size(); ++p) {
      for (std::size_t q = p + 1; q < f.offsets.size(); ++q) {
        const auto& hp = f.offsets[p];
        const auto& hq = f.offsets[q];
        const double dist = (hp.r_o - hq.r_o).norm();
        if (sa::hex_distance(hp.a - hq.a, hp.b - hq.b) == 1) {
          ++neighbour_pairs;
          ASSERT_NEAR(dist, d_r, kTol * d_r);
        } else {
          // Any other pair is at least sqrt(3) d_r apart (next shell of the triangular lattice).
          ASSERT_GE(dist, std::sqrt(3.0) * d_r - kTol * d_r);
        }
      }
    }
    EXPECT_GT(neighbour_pairs, 0);
  }
}

TEST(Formation, YawRotatesEveryOffset) {
  constexpr int kAgents = 40;
  const double alpha = deg(33.0);
  const sa::Formation f0 = sa::make_formation(kAgents, kSpacing, 0.0);
  const sa::Formation fa = sa::make_formation(kAgents, kSpacing, alpha);
  ASSERT_EQ(f0.offsets.size(), fa.offsets.size());
  Eigen::Matrix2d rot;
  rot << std::cos(alpha), -std::sin(alpha), std::sin(alpha), std::cos(alpha);  // R_alpha (4.3)
  for (std::size_t k = 0; k < f0.offsets.size(); ++k) {
    EXPECT_EQ(f0.offsets[k].a, fa.offsets[k].a);
    EXPECT_EQ(f0.offsets[k].b, fa.offsets[k].b);
    EXPECT_NEAR((rot * f0.offsets[k].r_o - fa.offsets[k].r_o).norm(), 0.0, kTol);
  }
}

TEST(Formation, ZeroYawPutsXhNorthAndYhSixtyDegreesEast) {
  const sa::HexFrame frame(kSpacing, 0.0);
  EXPECT_NEAR((frame.x_h() - Eigen::Vector2d(kSpacing, 0.0)).norm(), 0.0, kTol);
  EXPECT_NEAR((frame.y_h() - kSpacing * Eigen::Vector2d(0.5, std::sqrt(3.0) / 2.0)).norm(), 0.0, kTol);
}

TEST(HexFrame, TransformsAreInverse) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> yaw(-kPi, kPi), spacing(0.1, 50.0), coord(-100.0, 100.0);
  for (int trial = 0; trial < 100; ++trial) {
    const sa::HexFrame frame(spacing(rng), yaw(rng));
    EXPECT_NEAR((frame.T_o_h() * frame.T_h_o() - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-12);
    const Eigen::Vector2d r_o(coord(rng), coord(rng));
    EXPECT_NEAR((frame.to_world(frame.to_hex(r_o)) - r_o).norm(), 0.0, 1e-9);
  }
}

TEST(HexFrame, MatchesClosedFormOfEquation45) {
  const double d_r = 3.0, a = deg(-70.0);
  const sa::HexFrame frame(d_r, a);
  Eigen::Matrix2d t_h_o, t_o_h;
  t_h_o << std::cos(a), std::cos(a + kPi / 3), std::sin(a), std::sin(a + kPi / 3);
  t_h_o *= d_r;
  t_o_h << std::sin(a + kPi / 3), -std::cos(a + kPi / 3), -std::sin(a), std::cos(a);
  t_o_h *= 2.0 / (std::sqrt(3.0) * d_r);
  EXPECT_NEAR((frame.T_h_o() - t_h_o).norm(), 0.0, 1e-12);
  EXPECT_NEAR((frame.T_o_h() - t_o_h).norm(), 0.0, 1e-12);
}

TEST(HexFrame, DualBasisIsBiorthogonal) {
  const sa::HexFrame frame(2.5, deg(123.0));
  EXPECT_NEAR(frame.x_dual().dot(frame.x_h()), 1.0, 1e-12);
  EXPECT_NEAR(frame.x_dual().dot(frame.y_h()), 0.0, 1e-12);
  EXPECT_NEAR(frame.y_dual().dot(frame.x_h()), 0.0, 1e-12);
  EXPECT_NEAR(frame.y_dual().dot(frame.y_h()), 1.0, 1e-12);
}

TEST(HexFrame, HexDistanceEqualsBreadthFirstDistanceOnTheGrid) {
  constexpr int kRadius = 12;
  const sa::HexFrame frame(kSpacing, deg(40.0));
  std::map<std::pair<int, int>, int> bfs;
  std::queue<std::pair<int, int>> todo;
  bfs[{0, 0}] = 0;
  todo.push({0, 0});
  while (!todo.empty()) {
    const auto [a, b] = todo.front();
    todo.pop();
    const int da = bfs[{a, b}];
    if (da == 2 * kRadius) continue;
    for (const auto& step : kAxialNeighbours) {
      const std::pair<int, int> next{a + step[0], b + step[1]};
      if (bfs.count(next) == 0) {
        bfs[next] = da + 1;
        todo.push(next);
      }
    }
  }
  for (int a = -kRadius; a <= kRadius; ++a) {
    for (int b = -kRadius; b <= kRadius; ++b) {
      const int expected = bfs.at({a, b});
      ASSERT_EQ(sa::hex_distance(a, b), expected) << a << "," << b;
      ASSERT_NEAR(frame.distance(frame.to_world(a, b)), expected, 1e-9) << a << "," << b;
    }
  }
}

TEST(HexFrame, KappaIsZeroAtCornersAndHalfRadiusAtEdgeCentres) {
  constexpr int kRing = 6;
  EXPECT_EQ(sa::hex_kappa(kRing, 0), 0);
  EXPECT_EQ(sa::hex_kappa(0, -kRing), 0);
  EXPECT_EQ(sa::hex_kappa(-kRing, kRing), 0);
  EXPECT_EQ(sa::hex_kappa(kRing / 2, kRing / 2), kRing / 2);
  EXPECT_EQ(sa::hex_kappa(-kRing / 2, -kRing / 2), kRing / 2);
}

TEST(Formation, RejectsBadArguments) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sa::make_formation(1, kSpacing, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(0, kSpacing, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10'000'001, kSpacing, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, nan, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, inf, 0.0), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, kSpacing, nan), std::invalid_argument);
  EXPECT_THROW(sa::make_formation(10, kSpacing, inf), std::invalid_argument);
}

TEST(Formation, ErrorNamesTheField) {
  try {
    sa::make_formation(10, -2.0, 0.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d_r"), std::string::npos) << e.what();
  }
}
