// edge_activation (5.15-5.22) where its shortcuts could go wrong: the flatness test (5.18) is
// decided without the division of (5.17) when |phi|'s numerator is clearly away from the threshold
// (agent/src/indoor_agent.cpp), so these neighbourhoods put phi within 1e-16 .. 1e-11 of +-phi_d;
// and coincident, collinear (phi = 0) and mirrored neighbours for the exact ties of (5.15)-(5.16).
// The oracle is the definitions written out as sets, with the expressions of the thesis
// (r_mj = r_mi - r_ji, r_nm = r_n - r_m), so the decisions must agree exactly.
#include "swarmnav/agent/indoor_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sa = swarmnav::agent;
using sa::Vec2;

namespace {

const sa::IndoorParams kP{};  // Table 5.1

// sigma_ij by (5.15)-(5.22) literally, for every neighbour j of the agent at the origin.
std::vector<std::uint8_t> oracle(const std::vector<Vec2>& r, double phi_d) {
  std::vector<std::uint8_t> sigma;
  for (std::size_t j = 0; j < r.size(); ++j) {
    const double len2 = r[j].squaredNorm();  // |r_ji|^2
    std::vector<Vec2> c_set, d_set;
    bool flat = false;
    for (std::size_t m = 0; m < r.size(); ++m) {
      if (m == j) continue;
      if (!(r[m].squaredNorm() < len2)) continue;           // (5.15) A_ij
      if (!((r[m] - r[j]).squaredNorm() < len2)) continue;  // (5.16) B_ij
      const double f = sa::phi(r[m], r[j]);                 // (5.17)
      if (std::abs(f) < phi_d) flat = true;                 // (5.18)
      if (f < 0.0) c_set.push_back(r[m]);                   // (5.19) C_ij
      if (f > 0.0) d_set.push_back(r[m]);                   // (5.20) D_ij
    }
    bool pair = false;
    for (const Vec2& a : c_set)
      for (const Vec2& b : d_set) pair = pair || (b - a).squaredNorm() < len2;  // (5.21)
    sigma.push_back((flat || pair) ? 0 : 1);                                    // (5.22)
  }
  return sigma;
}

std::vector<std::uint8_t> implementation(const std::vector<Vec2>& r, double phi_d) {
  std::vector<std::uint8_t> sigma(r.size(), 7);
  if (!r.empty()) sa::edge_activation(r.data(), r.size(), phi_d, sigma.data());
  return sigma;
}

TEST(IndoorEdgeActivationEdgeCases, EqualsTheDefinitionAtTheFlatnessThreshold) {
  // Witnesses m = t r_j + s H r_j have phi(r_m, r_j) = s exactly in real arithmetic (H the +90 deg
  // rotation); s within a few 1e-16 .. 1e-11 (relative) of +-phi_d puts the computed phi on both
  // sides of the threshold of (5.18) and inside the band where the implementation divides.
  constexpr int kCases = 4000;
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> len(0.3, kP.d_n), angle(-M_PI, M_PI), along(0.35, 0.65);
  std::uniform_int_distribution<int> witnesses(1, 6), others(0, 8), ulps(-40, 40), scale(11, 16);
  std::bernoulli_distribution side(0.5);
  std::uniform_real_distribution<double> u(-kP.d_n, kP.d_n);
  std::size_t flat = 0, kept_near = 0;
  for (int c = 0; c < kCases; ++c) {
    const double l = len(rng), a = angle(rng);
    const Vec2 r_j(l * std::cos(a), l * std::sin(a)), h_j(-r_j.y(), r_j.x());
    std::vector<Vec2> r{r_j};
    const int k = witnesses(rng);
    for (int w = 0; w < k; ++w) {
      const double rel = ulps(rng) * std::pow(10.0, -scale(rng));
      const double s = (side(rng) ? 1.0 : -1.0) * kP.phi_d * (1.0 + rel);
      r.push_back(along(rng) * r_j + s * h_j);
    }
    for (int o = others(rng); o > 0; --o) {
      const Vec2 p(u(rng), u(rng));
      if (p.norm() <= kP.d_n) r.push_back(p);
    }
    const auto want = oracle(r, kP.phi_d);
    ASSERT_EQ(implementation(r, kP.phi_d), want) << "case " << c;
    (want[0] ? kept_near : flat) += 1;
  }
  EXPECT_GT(flat, 0u);  // both outcomes occur for the edge to r_j
  EXPECT_GT(kept_near, 0u);
}

TEST(IndoorEdgeActivationEdgeCases, EqualsTheDefinitionWithCoincidentAndCollinearNeighbours) {
  // Exact ties and phi = 0: a neighbour on the segment to another, two at the same point, a
  // neighbour mirrored through the agent.
  constexpr int kCases = 1000;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-kP.d_n, kP.d_n), t(0.0, 1.0);
  std::uniform_int_distribution<int> count(2, 20), pick(0, 2);
  for (int c = 0; c < kCases; ++c) {
    std::vector<Vec2> r;
    const int n = count(rng);
    while (static_cast<int>(r.size()) < n) {
      if (r.empty() || pick(rng) == 0) {
        const Vec2 p(u(rng), u(rng));
        if (p.norm() <= kP.d_n) r.push_back(p);
        continue;
      }
      const Vec2 q = r[std::uniform_int_distribution<std::size_t>(0, r.size() - 1)(rng)];
      switch (pick(rng)) {
        case 0:
          r.push_back(q);
          break;  // coincident
        case 1:
          r.push_back(t(rng) * q);
          break;  // on the segment i-q (phi = 0 or nearly)
        default:
          r.push_back(-q);
          break;  // mirrored
      }
    }
    ASSERT_EQ(implementation(r, kP.phi_d), oracle(r, kP.phi_d)) << "case " << c;
  }
}

}  // namespace
