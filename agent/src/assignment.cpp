#include "swarmnav/agent/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace swarmnav::agent {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest slot cost (dm) used in place of non-finite or absurd entries: 1e9 m, far beyond any
// real distance, and small enough that sums over 1e5 rows stay exact integers in a double.
constexpr double kSentinelDm = 1e10;

// Largest accepted |c_ij|: keeps every potential and distance finite (|v_j| <= n * 2e100).
constexpr double kMaxAbsCost = 1e100;

// Workspace of the shortest-path phase, O(m), allocated once per solve.
struct PathWorkspace {
  explicit PathWorkspace(int m)
      : d(static_cast<std::size_t>(m)),
        ready_v(static_cast<std::size_t>(m)),
        ready_d(static_cast<std::size_t>(m)),
        pred(static_cast<std::size_t>(m)),
        ties(static_cast<std::size_t>(m)),
        ready_col(static_cast<std::size_t>(m)) {}
  std::vector<double> d;           // tentative distance of each column (+inf once settled)
  std::vector<double> ready_v;     // v of each settled column, saved while v holds -inf for it
  std::vector<double> ready_d;     // final distance of each settled column
  std::vector<std::int64_t> pred;  // row through which each column was reached (64-bit: same lane width as d)
  std::vector<int> ties;           // unsettled columns at the least distance
  std::vector<int> ready_col;      // settled columns, in the order they were settled
};

// Relaxation sweep of one scanned row i: d_j <- min(d_j, c_ij - v_j - h) (pred_j <- i where it
// improves) for every column, returning the least d_j afterwards. Settled columns carry
// v_j = -inf, so their candidate is +inf and they neither improve nor count in the minimum.
// Branch-free; the AVX2 version computes the same IEEE values as the scalar one (subtractions
// and comparisons only), so the result does not depend on the machine.
double relax_scalar(const double* row, const double* v, double h, std::int64_t i, double* d, std::int64_t* pred,
                    int m) {
  double best = kInf;
  for (int j = 0; j < m; ++j) {
    const double dj = row[j] - v[j] - h;
    const bool better = dj < d[j];
    const double dd = better ? dj : d[j];
    d[j] = dd;
    pred[j] = better ? i : pred[j];
    best = dd < best ? dd : best;
  }
  return best;
}

int collect_ties_scalar(const double* d, double best, int m, int* ties) {
  int n = 0;
  for (int j = 0; j < m; ++j)
    if (d[j] == best) ties[n++] = j;
  return n;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define SWARMNAV_HAVE_AVX2_PATH 1
__attribute__((target("avx2"))) double relax_avx2(const double* row, const double* v, double h, std::int64_t i,
                                                  double* d, std::int64_t* pred, int m) {
  const __m256d vh = _mm256_set1_pd(h);
  const __m256d vi = _mm256_castsi256_pd(_mm256_set1_epi64x(i));
  __m256d vbest = _mm256_set1_pd(kInf);
  int j = 0;
  for (; j + 4 <= m; j += 4) {
    const __m256d dj = _mm256_sub_pd(_mm256_sub_pd(_mm256_loadu_pd(row + j), _mm256_loadu_pd(v + j)), vh);
    const __m256d dold = _mm256_loadu_pd(d + j);
    const __m256d better = _mm256_cmp_pd(dj, dold, _CMP_LT_OQ);
    const __m256d dnew = _mm256_blendv_pd(dold, dj, better);
    _mm256_storeu_pd(d + j, dnew);
    double* const p = reinterpret_cast<double*>(pred + j);
    _mm256_storeu_pd(p, _mm256_blendv_pd(_mm256_loadu_pd(p), vi, better));
    vbest = _mm256_min_pd(vbest, dnew);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, vbest);
  double best = std::min(std::min(lanes[0], lanes[1]), std::min(lanes[2], lanes[3]));
  for (; j < m; ++j) {
    const double dj = row[j] - v[j] - h;
    if (dj < d[j]) {
      d[j] = dj;
      pred[j] = i;
    }
    best = d[j] < best ? d[j] : best;
  }
  return best;
}

__attribute__((target("avx2"))) int collect_ties_avx2(const double* d, double best, int m, int* ties) {
  const __m256d vb = _mm256_set1_pd(best);
  int n = 0, j = 0;
  for (; j + 4 <= m; j += 4) {
    int mask = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(d + j), vb, _CMP_EQ_OQ));
    while (mask != 0) {
      const int lane = __builtin_ctz(static_cast<unsigned>(mask));
      ties[n++] = j + lane;
      mask &= mask - 1;
    }
  }
  for (; j < m; ++j)
    if (d[j] == best) ties[n++] = j;
  return n;
}
#endif

using RelaxFn = double (*)(const double*, const double*, double, std::int64_t, double*, std::int64_t*, int);
using TiesFn = int (*)(const double*, double, int, int*);

struct Kernels {
  RelaxFn relax = relax_scalar;
  TiesFn ties = collect_ties_scalar;
};

// Chosen once: the AVX2 sweep where the CPU has it, else the scalar one (same results).
const Kernels& kernels() {
  static const Kernels k = [] {
    Kernels kk;
#ifdef SWARMNAV_HAVE_AVX2_PATH
    if (__builtin_cpu_supports("avx2")) {
      kk.relax = relax_avx2;
      kk.ties = collect_ties_avx2;
    }
#endif
    return kk;
  }();
  return k;
}

// One shortest augmenting path from the free row f (Dijkstra on the reduced costs
// c_ij - u_i - v_j >= 0, Jonker-Volgenant style: all columns at the current least distance are
// settled together and a free one among them ends the search), then the dual update and the
// augmentation. Distances are kept with u_f = 0 as reference. A settled column gets v_j = -inf for
// the rest of the search (its real v is saved) so that the sweeps need no branch to skip it; v is
// restored in the dual update.
void shortest_augmenting_path(const double* c, int m, int f, std::vector<double>& v_vec, std::vector<int>& x,
                              std::vector<int>& y, PathWorkspace& ws, const Kernels& kern) {
  double* const v = v_vec.data();
  double* const d = ws.d.data();
  std::int64_t* const pred = ws.pred.data();
  int* const ties = ws.ties.data();
  std::fill(d, d + m, kInf);
  double best = kern.relax(c + static_cast<std::ptrdiff_t>(f) * m, v, 0.0, f, d, pred, m);
  int n_ready = 0, next_scan = 0, sink = -1;
  double mind = best;
  // Settles every unsettled column at distance mind; a free one among them is the sink (the
  // first in column order).
  auto settle_ties = [&] {
    const int n_ties = kern.ties(d, mind, m, ties);
    for (int t = 0; t < n_ties; ++t) {
      const int j = ties[t];
      ws.ready_col[n_ready] = j;
      ws.ready_v[n_ready] = v[j];
      ws.ready_d[n_ready] = mind;
      ++n_ready;
      d[j] = kInf;
      v[j] = -kInf;
      if (sink < 0 && y[j] < 0) sink = j;
    }
  };
  settle_ties();
  while (sink < 0) {
    // Scan the row owning the next settled column j1: the distance through it to column j is
    // mind + reduced cost (i, j) = c_ij - v_j - (u_i - mind), with u_i = c_{i j1} - v_{j1} (tight).
    const int k = next_scan++;
    const int j1 = ws.ready_col[k];
    const int i = y[j1];
    const double* row = c + static_cast<std::ptrdiff_t>(i) * m;
    const double h = row[j1] - ws.ready_v[k] - mind;
    best = kern.relax(row, v, h, i, d, pred, m);
    // Columns reached at distance mind are settled at once; otherwise the next least distance is
    // taken when every settled column has been scanned.
    if (best == mind || next_scan == n_ready) {
      mind = best;
      settle_ties();
    }
  }
  // Dual update on the settled columns: v_j += d_j - mind <= 0 keeps every reduced cost >= 0 and
  // every edge of the shortest-path tree tight (the sink and the last ties change by 0).
  for (int r = 0; r < n_ready; ++r) v[ws.ready_col[r]] = ws.ready_v[r] + ws.ready_d[r] - mind;
  // Augment along the predecessors from the sink back to f.
  int j = sink;
  for (;;) {
    const int i = static_cast<int>(pred[j]);
    y[j] = i;
    const int prev = x[i];
    x[i] = j;
    if (i == f) break;
    j = prev;
  }
}

std::string describe(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+inf" : "-inf";
  std::ostringstream out;
  out << value << ", beyond the accepted magnitude 1e100";
  return out.str();
}

}  // namespace

namespace {

AssignmentResult solve_with(const double* c, int n, int m, const Kernels& kern) {
  if (n <= 0 || m <= 0 || c == nullptr) {
    throw std::invalid_argument("assignment: empty cost matrix (" + std::to_string(n) + " rows x " + std::to_string(m) +
                                " columns)");
  }
  if (n > m) {
    throw std::invalid_argument("assignment: more rows (" + std::to_string(n) + ") than columns (" + std::to_string(m) +
                                "); every row needs its own column");
  }
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(n) * m;
  for (std::ptrdiff_t k = 0; k < total; ++k) {
    if (!(std::abs(c[k]) <= kMaxAbsCost)) {  // also true for NaN
      throw std::invalid_argument("assignment: cost at row " + std::to_string(k / m) + ", column " +
                                  std::to_string(k % m) + " is " + describe(c[k]) + " (0-based)");
    }
  }

  // Start from v = 0 with no row assigned (u_i is implicit: c_{i x(i)} - v_{x(i)} once assigned);
  // add the rows one at a time, in increasing index, each by a shortest augmenting path. Every
  // step keeps: reduced costs >= 0, assigned edges tight, v_j <= 0, v_j = 0 on unassigned columns
  // (the optimality conditions of the rectangular problem restricted to the rows added so far).
  // A JV-style augmenting row reduction before this phase was measured and dropped: on Euclidean
  // and slot (4.12) instances it cost more than it saved (docs/PERFORMANCE.md).
  std::vector<double> v(static_cast<std::size_t>(m), 0.0);
  std::vector<int> x(static_cast<std::size_t>(n), -1), y(static_cast<std::size_t>(m), -1);
  PathWorkspace ws(m);
  for (int f = 0; f < n; ++f) shortest_augmenting_path(c, m, f, v, x, y, ws, kern);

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

}  // namespace

AssignmentResult solve_assignment(const double* c, int n, int m) { return solve_with(c, n, m, kernels()); }

namespace detail {
AssignmentResult solve_assignment_scalar(const CostMatrix& cost) {
  return solve_with(cost.data(), static_cast<int>(cost.rows()), static_cast<int>(cost.cols()), Kernels{});
}
}  // namespace detail

AssignmentResult solve_assignment(const CostMatrix& cost) {
  return solve_assignment(cost.data(), static_cast<int>(cost.rows()), static_cast<int>(cost.cols()));
}

double ceil_decimetres(double cost_m) { return std::ceil(cost_m * 10.0 - 1e-9); }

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
      const double gamma = h.rho == f.rho_max ? 1.0 : 0.0;                                 // (4.12)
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

std::vector<int> assign_slots(const std::vector<core::AgentId>& follower_ids,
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

const std::vector<int>& SlotCache::get(const std::vector<Eigen::Vector2d>& followers, const Eigen::Vector2d& leader,
                                       const Formation& f, const std::vector<int>& slot_ids, double d_r) {
  key_.clear();
  key_.reserve(2 * followers.size() + slot_ids.size() + 6);
  key_.push_back(double(f.n_agents));
  key_.push_back(double(slot_ids.size()));
  for (int j : slot_ids) key_.push_back(double(j));
  key_.push_back(f.alpha_rad);
  key_.push_back(d_r);
  key_.push_back(leader.x());
  key_.push_back(leader.y());
  for (const auto& r : followers) {
    key_.push_back(r.x());
    key_.push_back(r.y());
  }
  for (auto& e : entries_)
    if (e.key == key_) {
      ++hits_;
      return e.slots;
    }
  Entry& e = entries_[next_];
  next_ = (next_ + 1) % entries_.size();
  e.key = key_;
  e.slots = assign_slots(followers, leader, f, d_r);
  ++solves_;
  return e.slots;
}

}  // namespace swarmnav::agent
