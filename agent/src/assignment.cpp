#include "swarmnav/agent/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest slot cost (dm) used in place of non-finite or absurd entries: 1e9 m, far beyond any
// real distance, and small enough that sums over 1e5 rows stay exact integers in a double.
constexpr double kSentinelDm = 1e10;

// Augmenting row reduction (Jonker-Volgenant). Free rows take the column of least reduced cost
// c_ij - v_j; when it is strictly less than the second least, v of that column is lowered by the
// gap so the row stays tight there while the column becomes as expensive as the second choice
// for it (an auction step). The row displaced from that column is processed next. Invariants
// kept: every assigned row sits on a column minimising c_ij - v_j; v_j <= 0 and only assigned
// columns ever have v_j < 0 (v of a column changes only when it is taken, and columns are never
// released). So the rectangular dual (u_i = c_{i x(i)} - v_{x(i)}, v) stays feasible and any
// stopping point is a valid start for the shortest-path phase. The work is capped (price wars on
// near-ties can be long); rows still free go to the shortest-path phase.
void augmenting_row_reduction(const double* c, int n, int m, std::vector<double>& v, std::vector<int>& x,
                              std::vector<int>& y, std::vector<int>& free_rows) {
  std::vector<int> next_free;
  next_free.reserve(free_rows.size());
  for (int pass = 0; pass < 2 && !free_rows.empty(); ++pass) {
    const long long budget = 4LL * static_cast<long long>(free_rows.size()) + 16;
    long long scans = 0;
    next_free.clear();
    std::size_t k = 0;
    while (k < free_rows.size()) {
      if (++scans > budget) {
        // Out of budget: every row not processed yet stays free.
        next_free.insert(next_free.end(), free_rows.begin() + static_cast<std::ptrdiff_t>(k), free_rows.end());
        break;
      }
      const int i = free_rows[k++];
      const double* row = c + static_cast<std::ptrdiff_t>(i) * m;
      // Least (u1 at j1) and second least (u2 at j2) reduced cost of row i; first index wins ties.
      double u1 = row[0] - v[0], u2 = kInf;
      int j1 = 0, j2 = -1;
      for (int j = 1; j < m; ++j) {
        const double h = row[j] - v[j];
        if (h < u2) {
          if (h >= u1) {
            u2 = h;
            j2 = j;
          } else {
            u2 = u1;
            j2 = j1;
            u1 = h;
            j1 = j;
          }
        }
      }
      int i0 = y[j1];
      const bool strict = u1 < u2;
      if (strict) {
        if (j2 >= 0) v[j1] -= u2 - u1;  // lower the price of j1 by the gap (v stays <= 0)
      } else if (i0 >= 0) {
        // Tie: take the second column instead of displacing the owner of the first.
        j1 = j2;
        i0 = y[j1];
      }
      if (i0 >= 0) x[i0] = -1;
      x[i] = j1;
      y[j1] = i;
      if (i0 >= 0) {
        if (strict)
          free_rows[--k] = i0;  // process the displaced row at once
        else
          next_free.push_back(i0);
      }
    }
    free_rows.swap(next_free);
  }
}

// One shortest augmenting path (Dijkstra on reduced costs, JV style) from the free row f, then
// the dual update and the augmentation. cols holds a permutation of the columns split as
// [0, lo) = ready (distance final, scanned), [lo, hi) = to scan (distance == mind),
// [hi, m) = not reached at the current minimum.
void shortest_augmenting_path(const double* c, int m, int f, std::vector<double>& v, std::vector<int>& x,
                              std::vector<int>& y, std::vector<double>& d, std::vector<int>& pred,
                              std::vector<int>& cols) {
  const double* row_f = c + static_cast<std::ptrdiff_t>(f) * m;
  for (int j = 0; j < m; ++j) {
    d[j] = row_f[j] - v[j];  // distance with u_f = 0 as reference
    pred[j] = f;
    cols[j] = j;
  }
  int lo = 0, hi = 0, sink = -1;
  double mind = 0.0;
  while (sink < 0) {
    if (lo == hi) {
      // Collect every unreached column at the new minimum distance into [lo, hi).
      mind = kInf;
      for (int k = lo; k < m; ++k) {
        const int j = cols[k];
        const double dj = d[j];
        if (dj <= mind) {
          if (dj < mind) {
            hi = lo;
            mind = dj;
          }
          cols[k] = cols[hi];
          cols[hi++] = j;
        }
      }
      // A free column at the minimum ends the search (first one in scan order).
      for (int k = lo; k < hi; ++k) {
        if (y[cols[k]] < 0) {
          sink = cols[k];
          break;
        }
      }
      if (sink >= 0) break;
    }
    // Scan the row owning the next column at distance mind.
    const int j1 = cols[lo++];
    const int i = y[j1];
    const double* row = c + static_cast<std::ptrdiff_t>(i) * m;
    const double h = row[j1] - v[j1] - mind;  // u_i - mind, with u_i = c_{i j1} - v_{j1} (tight)
    for (int k = hi; k < m; ++k) {
      const int j = cols[k];
      const double dj = row[j] - v[j] - h;  // mind + reduced cost of (i, j)
      if (dj < d[j]) {
        d[j] = dj;
        pred[j] = i;
        if (dj == mind) {
          if (y[j] < 0) {
            sink = j;
            break;
          }
          cols[k] = cols[hi];
          cols[hi++] = j;
        }
      }
    }
  }
  // Dual update on the ready columns: v_j += d_j - mind <= 0 keeps every reduced cost >= 0 and
  // every edge of the shortest-path tree tight.
  for (int k = 0; k < lo; ++k) {
    const int j = cols[k];
    v[j] += d[j] - mind;
  }
  // Augment along the predecessors from the sink back to f.
  int j = sink;
  for (;;) {
    const int i = pred[j];
    y[j] = i;
    const int prev = x[i];
    x[i] = j;
    if (i == f) break;
    j = prev;
  }
}

std::string describe(double value) {
  if (std::isnan(value)) return "NaN";
  return value > 0 ? "+inf" : "-inf";
}

}  // namespace

AssignmentResult solve_assignment(const double* c, int n, int m) {
  if (n <= 0 || m <= 0 || c == nullptr) {
    throw std::invalid_argument("assignment: empty cost matrix (" + std::to_string(n) + " rows x " +
                                std::to_string(m) + " columns)");
  }
  if (n > m) {
    throw std::invalid_argument("assignment: more rows (" + std::to_string(n) + ") than columns (" +
                                std::to_string(m) + "); every row needs its own column");
  }
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(n) * m;
  for (std::ptrdiff_t k = 0; k < total; ++k) {
    if (!std::isfinite(c[k])) {
      throw std::invalid_argument("assignment: cost at row " + std::to_string(k / m) + ", column " +
                                  std::to_string(k % m) + " is " + describe(c[k]) + " (0-based)");
    }
  }

  std::vector<double> v(static_cast<std::size_t>(m), 0.0);
  std::vector<int> x(static_cast<std::size_t>(n), -1), y(static_cast<std::size_t>(m), -1);
  std::vector<int> free_rows(static_cast<std::size_t>(n));
  std::iota(free_rows.begin(), free_rows.end(), 0);

  augmenting_row_reduction(c, n, m, v, x, y, free_rows);

  // Rows left free, in increasing index for determinism.
  std::sort(free_rows.begin(), free_rows.end());
  std::vector<double> d(static_cast<std::size_t>(m));
  std::vector<int> pred(static_cast<std::size_t>(m)), cols(static_cast<std::size_t>(m));
  for (const int f : free_rows) shortest_augmenting_path(c, m, f, v, x, y, d, pred, cols);

  AssignmentResult r;
  r.col_of_row = std::move(x);
  r.u.resize(static_cast<std::size_t>(n));
  r.cost = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j = r.col_of_row[i];
    const double cij = c[static_cast<std::ptrdiff_t>(i) * m + j];
    r.u[i] = cij - v[j];  // tight on the assigned edge
    r.cost += cij;
  }
  r.v = std::move(v);
  return r;
}

AssignmentResult solve_assignment(const CostMatrix& cost) {
  return solve_assignment(cost.data(), static_cast<int>(cost.rows()), static_cast<int>(cost.cols()));
}

double ceil_decimetres(double cost_m) {
  return std::ceil(cost_m * 10.0 - 1e-9);
}

CostMatrix slot_cost_matrix(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                            const Formation& f, double d_r) {
  const int n = static_cast<int>(followers_r_o.size());
  const int m = static_cast<int>(f.offsets.size());
  CostMatrix cost(n, m);
  for (int i = 0; i < n; ++i) {
    // r_N - r_i: leader minus follower; the target of slot j is r_N + h_j (h_0 = 0).
    const Eigen::Vector2d rel = leader_r_o - followers_r_o[static_cast<std::size_t>(i)];
    for (int j = 0; j < m; ++j) {
      const HexOffset& h = f.offsets[static_cast<std::size_t>(j)];
      const double gamma = h.rho == f.rho_max ? 1.0 : 0.0;                         // (4.12)
      const double c_m = (h.r_o + rel).norm() + gamma * static_cast<double>(h.rho) * d_r;  // (4.12)
      const double c_dm = ceil_decimetres(c_m);
      // std::min returns the sentinel for NaN too (the comparison is false).
      cost(i, j) = (c_dm < kSentinelDm) ? c_dm : kSentinelDm;
    }
  }
  return cost;
}

std::vector<int> assign_slots(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f, double d_r) {
  const int n = static_cast<int>(followers_r_o.size());
  const int m = static_cast<int>(f.offsets.size());
  std::vector<int> slot(static_cast<std::size_t>(n), -1);
  if (n == 0 || m == 0) return slot;
  const CostMatrix cost = slot_cost_matrix(followers_r_o, leader_r_o, f, d_r);
  if (n <= m) return solve_assignment(cost).col_of_row;
  // More followers than slots: solve the transposed problem (each slot picks a follower).
  const CostMatrix cost_t = cost.transpose();
  const AssignmentResult r = solve_assignment(cost_t);
  for (int j = 0; j < m; ++j) slot[static_cast<std::size_t>(r.col_of_row[j])] = j;
  return slot;
}

std::vector<int> assign_slots(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f) {
  return assign_slots(followers_r_o, leader_r_o, f, f.d_r);
}

std::vector<int> assign_slots(const std::vector<transport::AgentId>& follower_ids,
                              const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f) {
  if (follower_ids.size() != followers_r_o.size()) {
    throw std::invalid_argument("assign_slots: " + std::to_string(follower_ids.size()) + " ids for " +
                                std::to_string(followers_r_o.size()) + " positions");
  }
  // Followers ordered by agent id (4.3.2); stable so duplicated ids keep the given order.
  std::vector<std::size_t> order(follower_ids.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t p, std::size_t q) { return follower_ids[p] < follower_ids[q]; });
  std::vector<Eigen::Vector2d> sorted(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = followers_r_o[order[k]];
  const std::vector<int> slot_sorted = assign_slots(sorted, leader_r_o, f, f.d_r);
  std::vector<int> slot(order.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) slot[order[k]] = slot_sorted[k];
  return slot;
}

}  // namespace swarmnav::agent
