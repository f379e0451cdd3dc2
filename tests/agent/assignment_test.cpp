// Rectangular linear assignment solver and slot assignment (thesis 4.3.2, 4.12-4.14).
#include "swarmnav/agent/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sa = swarmnav::agent;

namespace {

constexpr double kDualTol = 1e-9;  // absolute tolerance of the dual certificate
constexpr double kSpacing = 5.0;   // m, d_r of Table 4.3

// Exact optimum by exhaustive dynamic programming over the subsets of used columns
// (rows taken in order): O(2^m m n), exact for m <= ~16.
double exhaustive_optimum(const sa::CostMatrix& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  const std::size_t subsets = std::size_t{1} << m;
  std::vector<double> best(subsets, std::numeric_limits<double>::infinity());
  best[0] = 0.0;
  for (std::size_t mask = 0; mask < subsets; ++mask) {
    const double here = best[mask];
    if (!std::isfinite(here)) continue;
    const int row = __builtin_popcountll(mask);
    if (row >= n) continue;
    for (int j = 0; j < m; ++j) {
      if (mask & (std::size_t{1} << j)) continue;
      const std::size_t next = mask | (std::size_t{1} << j);
      best[next] = std::min(best[next], here + c(row, j));
    }
  }
  double opt = std::numeric_limits<double>::infinity();
  for (std::size_t mask = 0; mask < subsets; ++mask)
    if (__builtin_popcountll(mask) == n) opt = std::min(opt, best[mask]);
  return opt;
}

// The assignment is a valid injective map and its cost is the sum of its entries.
void expect_valid(const sa::CostMatrix& c, const sa::AssignmentResult& r) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  ASSERT_EQ(static_cast<int>(r.col_of_row.size()), n);
  ASSERT_EQ(static_cast<int>(r.u.size()), n);
  ASSERT_EQ(static_cast<int>(r.v.size()), m);
  std::set<int> used;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j = r.col_of_row[i];
    ASSERT_GE(j, 0);
    ASSERT_LT(j, m);
    ASSERT_TRUE(used.insert(j).second) << "column " << j << " assigned twice";
    sum += c(i, j);
  }
  EXPECT_NEAR(r.cost, sum, 1e-9 * std::max(1.0, std::abs(sum)));
}

// LP duality certificate of optimality for the rectangular problem:
// u_i + v_j <= c_ij, v_j <= 0, v_j = 0 on unassigned columns, sum(u) + sum(v) = cost.
void expect_dual_certificate(const sa::CostMatrix& c, const sa::AssignmentResult& r) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  std::vector<bool> assigned(static_cast<std::size_t>(m), false);
  for (const int j : r.col_of_row) assigned[static_cast<std::size_t>(j)] = true;
  double worst_violation = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) worst_violation = std::max(worst_violation, r.u[i] + r.v[j] - c(i, j));
  EXPECT_LE(worst_violation, kDualTol) << "dual infeasible: u_i + v_j exceeds c_ij";
  double dual = 0.0;
  for (int i = 0; i < n; ++i) dual += r.u[i];
  for (int j = 0; j < m; ++j) {
    EXPECT_LE(r.v[j], kDualTol) << "column " << j;
    if (!assigned[static_cast<std::size_t>(j)]) {
      EXPECT_EQ(r.v[j], 0.0) << "unassigned column " << j;
    }
    dual += r.v[j];
  }
  EXPECT_NEAR(dual, r.cost, kDualTol * std::max(1.0, static_cast<double>(n)) * std::max(1.0, std::abs(r.cost)));
}

sa::CostMatrix random_integer_costs(std::mt19937_64& rng, int n, int m, int max_cost) {
  std::uniform_int_distribution<int> cost(0, max_cost);
  sa::CostMatrix c(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) c(i, j) = cost(rng);
  return c;
}

sa::CostMatrix random_real_costs(std::mt19937_64& rng, int n, int m) {
  std::uniform_real_distribution<double> cost(0.0, 100.0);
  sa::CostMatrix c(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) c(i, j) = cost(rng);
  return c;
}

// Rows and columns are random points in the unit square (optionally snapped to a coarse grid to
// create many equal distances); cost = Euclidean distance.
sa::CostMatrix euclidean_costs(std::mt19937_64& rng, int n, int m, double grid = 0.0) {
  std::uniform_real_distribution<double> coord(0.0, 1.0);
  auto point = [&] {
    Eigen::Vector2d p(coord(rng), coord(rng));
    if (grid > 0.0) p = (p / grid).array().round().matrix() * grid;
    return p;
  };
  std::vector<Eigen::Vector2d> rows(static_cast<std::size_t>(n)), cols(static_cast<std::size_t>(m));
  for (auto& p : rows) p = point();
  for (auto& p : cols) p = point();
  sa::CostMatrix c(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) c(i, j) = (rows[i] - cols[j]).norm();
  return c;
}

std::string error_of(const sa::CostMatrix& c) {
  try {
    sa::solve_assignment(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Assignment, ThesisExampleGivesTheHungarianResult) {
  // (4.14) without its dummy row: optimum (4.20) is rows -> columns 0, 4, 1, 2, cost 48.
  sa::CostMatrix c(4, 5);
  c << 10, 10, 13, 12, 14, 19, 18, 16, 19, 17, 8, 7, 9, 8, 10, 15, 17, 14, 18, 19;
  const sa::AssignmentResult r = sa::solve_assignment(c);
  EXPECT_EQ(r.col_of_row, (std::vector<int>{0, 4, 1, 2}));
  EXPECT_DOUBLE_EQ(r.cost, 48.0);
  expect_dual_certificate(c, r);
}

TEST(Assignment, MatchesExhaustiveOptimumOnSmallIntegerInstancesWithTies) {
  constexpr int kInstances = 3000;
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> rows(1, 8), extra(0, 2), max_cost(0, 9);
  for (int t = 0; t < kInstances; ++t) {
    const int n = rows(rng), m = n + extra(rng);
    const sa::CostMatrix c = random_integer_costs(rng, n, m, max_cost(rng));  // small range: many ties
    const sa::AssignmentResult r = sa::solve_assignment(c);
    expect_valid(c, r);
    ASSERT_EQ(r.cost, exhaustive_optimum(c)) << "instance " << t << "\n" << c;
    expect_dual_certificate(c, r);
  }
}

TEST(Assignment, MatchesExhaustiveOptimumOnSmallRealInstances) {
  constexpr int kInstances = 3000;
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> rows(1, 8), extra(0, 2);
  for (int t = 0; t < kInstances; ++t) {
    const int n = rows(rng), m = n + extra(rng);
    const sa::CostMatrix c = random_real_costs(rng, n, m);
    const sa::AssignmentResult r = sa::solve_assignment(c);
    expect_valid(c, r);
    ASSERT_NEAR(r.cost, exhaustive_optimum(c), 1e-9) << "instance " << t << "\n" << c;
    expect_dual_certificate(c, r);
  }
}

TEST(Assignment, MatchesExhaustiveOptimumOnWideInstances) {
  // Many more columns than rows (up to 8 x 14).
  constexpr int kInstances = 500;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> rows(1, 8), extra(3, 6);
  for (int t = 0; t < kInstances; ++t) {
    const int n = rows(rng), m = n + extra(rng);
    const sa::CostMatrix c = (t % 2 == 0) ? random_integer_costs(rng, n, m, 5) : euclidean_costs(rng, n, m);
    const sa::AssignmentResult r = sa::solve_assignment(c);
    expect_valid(c, r);
    ASSERT_NEAR(r.cost, exhaustive_optimum(c), 1e-9) << "instance " << t << "\n" << c;
  }
}

TEST(Assignment, MatchesExhaustiveOptimumWithNegativeCosts) {
  constexpr int kInstances = 500;
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> rows(1, 7), extra(0, 3), cost(-20, 20);
  for (int t = 0; t < kInstances; ++t) {
    const int n = rows(rng), m = n + extra(rng);
    sa::CostMatrix c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = cost(rng);
    const sa::AssignmentResult r = sa::solve_assignment(c);
    expect_valid(c, r);
    ASSERT_EQ(r.cost, exhaustive_optimum(c)) << "instance " << t << "\n" << c;
    expect_dual_certificate(c, r);
  }
}

TEST(Assignment, DualCertificateOnLargeEuclideanInstances) {
  const std::vector<std::pair<int, int>> kSizes = {{50, 61}, {111, 111}, {200, 211}, {100, 400}, {500, 511}};
  std::mt19937_64 rng(5);
  for (const auto& [n, m] : kSizes) {
    const sa::CostMatrix c = euclidean_costs(rng, n, m);
    const sa::AssignmentResult r = sa::solve_assignment(c);
    expect_valid(c, r);
    expect_dual_certificate(c, r);
  }
}

TEST(Assignment, DualCertificateOnTieHeavyInstances) {
  std::mt19937_64 rng(6);
  // Points on a coarse grid: many exactly equal distances.
  const sa::CostMatrix grid = euclidean_costs(rng, 300, 311, 0.1);
  const sa::AssignmentResult rg = sa::solve_assignment(grid);
  expect_valid(grid, rg);
  expect_dual_certificate(grid, rg);
  // Integer costs in {0, 1, 2}.
  const sa::CostMatrix ints = random_integer_costs(rng, 250, 260, 2);
  const sa::AssignmentResult ri = sa::solve_assignment(ints);
  expect_valid(ints, ri);
  expect_dual_certificate(ints, ri);
  // All costs equal.
  const sa::CostMatrix flat = sa::CostMatrix::Constant(40, 45, 3.0);
  const sa::AssignmentResult rf = sa::solve_assignment(flat);
  expect_valid(flat, rf);
  EXPECT_DOUBLE_EQ(rf.cost, 40 * 3.0);
  expect_dual_certificate(flat, rf);
}

TEST(Assignment, DualCertificateOnStructuredHardInstance) {
  // c_ij = i * j: a classic hard case for greedy starts; optimum pairs large i with small j.
  constexpr int kRows = 120, kCols = 130;
  sa::CostMatrix c(kRows, kCols);
  for (int i = 0; i < kRows; ++i)
    for (int j = 0; j < kCols; ++j) c(i, j) = static_cast<double>(i) * j;
  const sa::AssignmentResult r = sa::solve_assignment(c);
  expect_valid(c, r);
  expect_dual_certificate(c, r);
}

TEST(Assignment, SingleRowTakesItsCheapestColumn) {
  sa::CostMatrix c(1, 4);
  c << 3.0, 1.0, 2.0, 1.0;
  const sa::AssignmentResult r = sa::solve_assignment(c);
  EXPECT_EQ(r.col_of_row, std::vector<int>{1});  // first of the tied minima
  EXPECT_DOUBLE_EQ(r.cost, 1.0);
}

TEST(Assignment, SingleCellIsSolved) {
  sa::CostMatrix c(1, 1);
  c << 7.5;
  const sa::AssignmentResult r = sa::solve_assignment(c);
  EXPECT_EQ(r.col_of_row, std::vector<int>{0});
  EXPECT_DOUBLE_EQ(r.cost, 7.5);
}

TEST(Assignment, IsDeterministic) {
  std::mt19937_64 rng(8);
  const sa::CostMatrix c = random_integer_costs(rng, 60, 70, 3);
  const sa::AssignmentResult first = sa::solve_assignment(c);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(sa::solve_assignment(c).col_of_row, first.col_of_row);
}

TEST(Assignment, VectorAndScalarSweepsGiveIdenticalResults) {
  // The machine-dependent AVX2 path must not change any bit of the answer (determinism across
  // agents running on different CPUs).
  std::mt19937_64 rng(13);
  const std::vector<std::pair<int, int>> kSizes = {{1, 1}, {3, 7}, {37, 41}, {200, 211}, {150, 150}};
  for (const auto& [n, m] : kSizes) {
    for (const sa::CostMatrix& c : {euclidean_costs(rng, n, m), random_integer_costs(rng, n, m, 4)}) {
      const sa::AssignmentResult a = sa::solve_assignment(c), b = sa::detail::solve_assignment_scalar(c);
      EXPECT_EQ(a.col_of_row, b.col_of_row);
      EXPECT_EQ(a.cost, b.cost);
      EXPECT_EQ(a.u, b.u);
      EXPECT_EQ(a.v, b.v);
    }
  }
}

TEST(Assignment, AddingAConstantToARowKeepsTheOptimum) {
  // Kuhn's first result (4.3.2): adding a number to a line does not change the optimal matching.
  std::mt19937_64 rng(9);
  const sa::CostMatrix c = euclidean_costs(rng, 80, 90);
  sa::CostMatrix shifted = c;
  shifted.row(17).array() += 3.25;
  const sa::AssignmentResult a = sa::solve_assignment(c), b = sa::solve_assignment(shifted);
  EXPECT_NEAR(b.cost, a.cost + 3.25, 1e-9);
}

TEST(Assignment, RejectsMoreRowsThanColumns) {
  const std::string msg = error_of(sa::CostMatrix::Zero(3, 2));
  EXPECT_NE(msg.find("more rows (3) than columns (2)"), std::string::npos) << msg;
}

TEST(Assignment, RejectsEmptyMatrices) {
  EXPECT_NE(error_of(sa::CostMatrix(0, 3)).find("empty"), std::string::npos);
  EXPECT_NE(error_of(sa::CostMatrix(0, 0)).find("empty"), std::string::npos);
}

TEST(Assignment, RejectsNaNNamingRowAndColumn) {
  sa::CostMatrix c = sa::CostMatrix::Ones(3, 4);
  c(1, 2) = std::nan("");
  const std::string msg = error_of(c);
  EXPECT_NE(msg.find("row 1, column 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
}

TEST(Assignment, RejectsInfinityNamingRowAndColumn) {
  sa::CostMatrix c = sa::CostMatrix::Ones(2, 5);
  c(0, 4) = -std::numeric_limits<double>::infinity();
  const std::string msg = error_of(c);
  EXPECT_NE(msg.find("row 0, column 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-inf"), std::string::npos) << msg;
}

TEST(Assignment, RejectsHugeMagnitudesNamingRowAndColumn) {
  sa::CostMatrix c = sa::CostMatrix::Ones(2, 3);
  c(1, 0) = 1e300;
  const std::string msg = error_of(c);
  EXPECT_NE(msg.find("row 1, column 0"), std::string::npos) << msg;
}

// ---------------------------------------------------------------- slot assignment (4.12)

namespace {

std::vector<Eigen::Vector2d> random_followers(std::mt19937_64& rng, int n, double half_width) {
  std::uniform_real_distribution<double> coord(-half_width, half_width);
  std::vector<Eigen::Vector2d> r(static_cast<std::size_t>(n));
  for (auto& p : r) p = Eigen::Vector2d(coord(rng), coord(rng));
  return r;
}

}  // namespace

TEST(SlotAssignment, CostsAreRoundedUpToTheDecimetre) {
  EXPECT_EQ(sa::ceil_decimetres(1.21), 13.0);
  EXPECT_EQ(sa::ceil_decimetres(1.2), 12.0);  // already on a decimetre: unchanged
  EXPECT_EQ(sa::ceil_decimetres(0.0), 0.0);
  EXPECT_EQ(sa::ceil_decimetres(0.3), 3.0);
  EXPECT_EQ(sa::ceil_decimetres(0.30001), 4.0);
}

TEST(SlotAssignment, CostMatrixFollowsEquation412) {
  const sa::Formation f = sa::make_formation(10, kSpacing, 0.3);
  const Eigen::Vector2d leader(12.0, -4.0);
  const std::vector<Eigen::Vector2d> followers = {{0.0, 0.0}, {20.5, 3.3}};
  const sa::CostMatrix c = sa::slot_cost_matrix(followers, leader, f, kSpacing);
  ASSERT_EQ(c.rows(), 2);
  ASSERT_EQ(c.cols(), f.m);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < f.m; ++j) {
      const auto& h = f.offsets[j];
      const double penalty = (h.rho == f.rho_max) ? h.rho * kSpacing : 0.0;
      const double expected = std::ceil(10.0 * ((h.r_o + leader - followers[i]).norm() + penalty) - 1e-9);
      EXPECT_EQ(c(i, j), expected) << i << "," << j;
    }
  }
}

TEST(SlotAssignment, FollowersOnTheirSlotsKeepThem) {
  constexpr int kAgents = 19;  // full hexagon of radius 2
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.4);
  const Eigen::Vector2d leader(100.0, 50.0);
  std::vector<Eigen::Vector2d> followers;
  for (const auto& h : f.offsets) followers.push_back(leader + h.r_o);
  std::vector<int> expected(followers.size());
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(sa::assign_slots(followers, leader, f), expected);
}

TEST(SlotAssignment, PeripheryPenaltyFillsInnerSlotsFirst) {
  // N = 40: 36 inner slots (rho <= 3) and 6 kept on the rho_max = 4 ring; with every follower at
  // the leader, the penalty rho_max d_r makes all 36 inner slots cheaper than any ring slot.
  constexpr int kAgents = 40;
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.0);
  const Eigen::Vector2d leader(0.0, 0.0);
  const std::vector<Eigen::Vector2d> followers(kAgents - 1, leader);
  const std::vector<int> slot = sa::assign_slots(followers, leader, f);
  int inner = 0;
  for (const int s : slot) inner += f.offsets[s].rho < f.rho_max ? 1 : 0;
  EXPECT_EQ(inner, 36);
}

TEST(SlotAssignment, EverySlotUsedAtMostOnce) {
  std::mt19937_64 rng(10);
  for (int n = 2; n <= 120; n += 7) {
    const sa::Formation f = sa::make_formation(n, kSpacing, 0.1 * n);
    const auto followers = random_followers(rng, n - 1, 60.0);
    const std::vector<int> slot = sa::assign_slots(followers, Eigen::Vector2d(3.0, 4.0), f);
    ASSERT_EQ(static_cast<int>(slot.size()), n - 1);
    std::set<int> used(slot.begin(), slot.end());
    EXPECT_EQ(used.size(), slot.size());
    EXPECT_GE(*std::min_element(slot.begin(), slot.end()), 0);
    EXPECT_LT(*std::max_element(slot.begin(), slot.end()), f.m);
  }
}

TEST(SlotAssignment, IsOptimalForTheRoundedCosts) {
  std::mt19937_64 rng(11);
  const sa::Formation f = sa::make_formation(8, kSpacing, 0.0);  // 7 followers, M = 12 slots
  ASSERT_EQ(f.m, 12);
  for (int t = 0; t < 200; ++t) {
    const auto followers = random_followers(rng, 7, 30.0);
    const Eigen::Vector2d leader(1.0, -2.0);
    const sa::CostMatrix c = sa::slot_cost_matrix(followers, leader, f, kSpacing);
    const std::vector<int> slot = sa::assign_slots(followers, leader, f);
    double cost = 0.0;
    for (int i = 0; i < 7; ++i) cost += c(i, slot[i]);
    ASSERT_EQ(cost, exhaustive_optimum(c));
  }
}

TEST(SlotAssignment, SameAnswerWhateverTheOrderOfTheMap) {
  constexpr int kAgents = 60;
  std::mt19937_64 rng(12);
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.2);
  const Eigen::Vector2d leader(-7.0, 9.0);
  std::vector<swarmnav::core::AgentId> ids(kAgents - 1);
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<swarmnav::core::AgentId>(3 * k + 2);
  const auto positions = random_followers(rng, kAgents - 1, 40.0);
  const std::vector<int> reference = sa::assign_slots(ids, positions, leader, f);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<std::size_t> perm(ids.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<swarmnav::core::AgentId> ids_p;
    std::vector<Eigen::Vector2d> pos_p;
    for (const std::size_t k : perm) {
      ids_p.push_back(ids[k]);
      pos_p.push_back(positions[k]);
    }
    const std::vector<int> slot_p = sa::assign_slots(ids_p, pos_p, leader, f);
    for (std::size_t q = 0; q < perm.size(); ++q) ASSERT_EQ(slot_p[q], reference[perm[q]]) << "id " << ids_p[q];
  }
}

TEST(SlotAssignment, DeterministicUnderTies) {
  // Followers on a symmetric square pattern around the leader: many equal rounded costs (the
  // discrepancy case of 4.3.2). Every computation with the same map must give the same slots, also
  // when the map is listed in another order.
  constexpr int kAgents = 9;
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.0);
  const Eigen::Vector2d leader(0.0, 0.0);
  const std::vector<Eigen::Vector2d> positions = {{2, 2}, {-2, 2}, {2, -2}, {-2, -2}, {4, 0}, {-4, 0}, {0, 4}, {0, -4}};
  const std::vector<swarmnav::core::AgentId> ids = {1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<int> reference = sa::assign_slots(ids, positions, leader, f);
  std::vector<swarmnav::core::AgentId> ids_r(ids.rbegin(), ids.rend());
  std::vector<Eigen::Vector2d> pos_r(positions.rbegin(), positions.rend());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(sa::assign_slots(ids, positions, leader, f), reference);
    const std::vector<int> rev = sa::assign_slots(ids_r, pos_r, leader, f);
    EXPECT_EQ(std::vector<int>(rev.rbegin(), rev.rend()), reference);
  }
}

TEST(SlotAssignment, TinyPositionNoiseBelowADecimetreKeepsTheAnswer) {
  // The rounding to the decimetre absorbs sub-decimetre differences between agents' maps as long
  // as no cost crosses a decimetre boundary; choose positions whose costs sit mid-decimetre.
  const sa::Formation f = sa::make_formation(7, kSpacing, 0.0);
  const Eigen::Vector2d leader(0.0, 0.0);
  std::vector<Eigen::Vector2d> positions;
  const Eigen::Vector2d shift(0.0137, 0.0291);  // off the lattice so that no cost is a whole dm
  for (const auto& h : f.offsets) positions.push_back(h.r_o * 1.5 + shift);  // radially outwards
  const sa::CostMatrix c0 = sa::slot_cost_matrix(positions, leader, f, kSpacing);
  std::vector<Eigen::Vector2d> nudged = positions;
  for (auto& p : nudged) p += Eigen::Vector2d(1e-6, -1e-6);
  const sa::CostMatrix c1 = sa::slot_cost_matrix(nudged, leader, f, kSpacing);
  ASSERT_EQ(c0, c1) << "test positions sit on a decimetre boundary";
  EXPECT_EQ(sa::assign_slots(positions, leader, f), sa::assign_slots(nudged, leader, f));
}

TEST(SlotAssignment, NonFinitePositionDoesNotThrow) {
  const sa::Formation f = sa::make_formation(5, kSpacing, 0.0);
  std::vector<Eigen::Vector2d> positions = {{1, 1}, {std::nan(""), 0}, {-3, 2}, {0, 8}};
  std::vector<int> slot;
  EXPECT_NO_THROW(slot = sa::assign_slots(positions, Eigen::Vector2d::Zero(), f));
  ASSERT_EQ(slot.size(), positions.size());
  EXPECT_EQ(std::set<int>(slot.begin(), slot.end()).size(), slot.size());
}

TEST(SlotAssignment, MoreFollowersThanSlotsLeavesTheFarthestOut) {
  const sa::Formation f = sa::make_formation(3, kSpacing, 0.0);  // 6 slots (ring 1)
  const Eigen::Vector2d leader(0.0, 0.0);
  std::vector<Eigen::Vector2d> positions;
  for (const auto& h : f.offsets) positions.push_back(h.r_o);
  positions.emplace_back(500.0, 500.0);  // one more, far away
  const std::vector<int> slot = sa::assign_slots(positions, leader, f);
  ASSERT_EQ(slot.size(), positions.size());
  EXPECT_EQ(slot.back(), -1);
  for (std::size_t k = 0; k + 1 < slot.size(); ++k) EXPECT_EQ(slot[k], static_cast<int>(k));
}

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Proper crossing of the segments pq and rs (points in general position).
bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                    const Eigen::Vector2d& s) {
  return cross(p, q, r) * cross(p, q, s) < 0.0 && cross(r, s, p) * cross(r, s, q) < 0.0;
}

}  // namespace

TEST(SlotAssignment, OptimalPathsToSlotsNeverCross) {
  // 4.3.2 / Fig. 4.9: with the distance costs of (4.12) (before rounding) the optimal paths from the
  // followers to their slots do not intersect (swapping two crossing targets would shorten both,
  // and the periphery penalty depends only on the set of slots used).
  constexpr int kAgents = 40;
  std::mt19937_64 rng(14);
  const sa::Formation f = sa::make_formation(kAgents, kSpacing, 0.25);
  const Eigen::Vector2d leader(10.0, -20.0);
  for (int trial = 0; trial < 20; ++trial) {
    auto followers = random_followers(rng, kAgents - 1, 60.0);
    sa::CostMatrix c(kAgents - 1, f.m);
    for (int i = 0; i < kAgents - 1; ++i) {
      for (int j = 0; j < f.m; ++j) {
        const auto& h = f.offsets[j];
        c(i, j) = (leader + h.r_o - followers[i]).norm() + (h.rho == f.rho_max ? h.rho * kSpacing : 0.0);
      }
    }
    const sa::AssignmentResult r = sa::solve_assignment(c);
    for (int p = 0; p < kAgents - 1; ++p) {
      for (int q = p + 1; q < kAgents - 1; ++q) {
        const Eigen::Vector2d tp = leader + f.offsets[r.col_of_row[p]].r_o;
        const Eigen::Vector2d tq = leader + f.offsets[r.col_of_row[q]].r_o;
        ASSERT_FALSE(segments_cross(followers[p], tp, followers[q], tq))
            << "trial " << trial << " rows " << p << ", " << q;
      }
    }
  }
}

TEST(SlotAssignment, NoFollowersGivesEmptyAnswer) {
  const sa::Formation f = sa::make_formation(2, kSpacing, 0.0);
  EXPECT_TRUE(sa::assign_slots(std::vector<Eigen::Vector2d>{}, Eigen::Vector2d::Zero(), f).empty());
}
