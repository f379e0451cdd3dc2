// edge_activation (5.15-5.22) against a literal transcription of the definitions: A_ij, B_ij,
// C_ij, D_ij as sets, then (5.18) or (5.21). The squared distances are formed with the same
// expressions as the definitions ((r_mi - r_ji) for r_mj, (r_n - r_m) for r_nm), so the decisions
// must agree exactly, ties included (lattice neighbourhoods put many distances exactly equal).
// Neighbourhoods above 64 agents exercise the implementation's second path.
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sa = swarmnav::agent;
using sa::Vec2;

namespace {

const sa::IndoorParams kP{};  // Table 5.1

std::vector<std::uint8_t> by_definition(const std::vector<Vec2>& r, double phi_d) {
  const std::size_t n = r.size();
  std::vector<std::uint8_t> sigma(n, 1);
  for (std::size_t j = 0; j < n; ++j) {
    const double d_ji2 = r[j].squaredNorm();  // |r_ji|^2
    std::vector<std::size_t> ab, c, d;
    for (std::size_t m = 0; m < n; ++m) {
      if (m == j) continue;
      const bool in_a = r[m].squaredNorm() < d_ji2;           // (5.15)
      const bool in_b = (r[m] - r[j]).squaredNorm() < d_ji2;  // (5.16)
      if (in_a && in_b) ab.push_back(m);
    }
    bool rule1 = false;
    for (std::size_t m : ab) {
      const double f = sa::phi(r[m], r[j]);
      rule1 = rule1 || std::abs(f) < phi_d;  // (5.18)
      if (f < 0.0) c.push_back(m);           // (5.19)
      if (f > 0.0) d.push_back(m);           // (5.20)
    }
    bool rule2 = false;
    for (std::size_t m : c)
      for (std::size_t q : d) rule2 = rule2 || (r[q] - r[m]).squaredNorm() < d_ji2;  // (5.21)
    sigma[j] = (rule1 || rule2) ? 0 : 1;                                             // (5.22)
  }
  return sigma;
}

std::vector<std::uint8_t> fast(const std::vector<Vec2>& r, double phi_d) {
  std::vector<std::uint8_t> sigma(r.size(), 7);
  if (!r.empty()) sa::edge_activation(r.data(), r.size(), phi_d, sigma.data());
  return sigma;
}

TEST(IndoorEdgeActivation, EqualsTheDefinitionOnRandomNeighbourhoods) {
  constexpr int kCases = 3000, kMaxN = 40;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kP.d_n, kP.d_n);
  std::uniform_int_distribution<int> count(1, kMaxN);
  std::size_t off = 0, on = 0;
  for (int c = 0; c < kCases; ++c) {
    std::vector<Vec2> r;
    const int n = count(rng);
    while (static_cast<int>(r.size()) < n) {
      const Vec2 p(u(rng), u(rng));
      if (p.norm() <= kP.d_n) r.push_back(p);
    }
    const auto want = by_definition(r, kP.phi_d);
    ASSERT_EQ(fast(r, kP.phi_d), want) << "case " << c;
    for (auto s : want) (s ? on : off) += 1;
  }
  EXPECT_GT(off, 0u);  // both outcomes occur
  EXPECT_GT(on, 0u);
}

TEST(IndoorEdgeActivation, EqualsTheDefinitionOnLatticesWithTies) {
  // Triangular and square lattices around the agent (many equal distances), slightly jittered or not.
  constexpr int kCases = 400;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> spacing(0.3, 0.9), jitter(-1e-3, 1e-3);
  std::bernoulli_distribution jittered(0.5), square(0.5);
  for (int c = 0; c < kCases; ++c) {
    const double s = spacing(rng);
    const bool jit = jittered(rng), sq = square(rng);
    std::vector<Vec2> r;
    for (int a = -4; a <= 4; ++a)
      for (int b = -4; b <= 4; ++b) {
        if (a == 0 && b == 0) continue;
        Vec2 p = sq ? Vec2(a * s, b * s) : Vec2((a + 0.5 * b) * s, b * s * std::sqrt(3.0) / 2.0);
        if (jit) p += Vec2(jitter(rng), jitter(rng));
        if (p.norm() <= kP.d_n) r.push_back(p);
      }
    ASSERT_EQ(fast(r, kP.phi_d), by_definition(r, kP.phi_d)) << "case " << c << " spacing " << s;
  }
}

TEST(IndoorEdgeActivation, EqualsTheDefinitionAboveSixtyFourNeighbours) {
  constexpr int kCases = 20, kN = 90;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-kP.d_n, kP.d_n);
  for (int c = 0; c < kCases; ++c) {
    std::vector<Vec2> r;
    while (static_cast<int>(r.size()) < kN) {
      const Vec2 p(u(rng), u(rng));
      if (p.norm() <= kP.d_n) r.push_back(p);
    }
    ASSERT_EQ(fast(r, kP.phi_d), by_definition(r, kP.phi_d)) << "case " << c;
  }
}

}  // namespace
