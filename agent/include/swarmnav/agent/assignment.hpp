#pragma once
// Optimal assignment (thesis 4.3.2, "Assignment Algorithm", equations 4.12-4.13).
//
// solve_assignment() solves the rectangular linear assignment problem
//   min sum_i c_{i,x(i)}  over injective x : rows -> columns,   n rows <= m columns,
// directly on the n x m matrix (no dummy rows as in 4.13). It is a shortest-augmenting-path
// solver of the Jonker-Volgenant family: rows are added one at a time, each by a Dijkstra-like
// shortest augmenting path on the reduced costs c_ij - u_i - v_j (JV augmentation: all columns
// at the least distance settled together, a free one ends the search), with the dual update
// after each path. Worst case O(n^2 m) time; O(m) workspace besides the input. The row sweeps
// use AVX2 when the CPU has it (chosen at run time); the scalar path computes the same IEEE
// values, so results never depend on the machine.
//
// The dual potentials returned certify optimality (LP duality of the rectangular problem):
//   u_i + v_j <= c_ij for every (i, j),   v_j <= 0,   v_j = 0 for every unassigned column,
//   sum_i u_i + sum_j v_j = total cost.
//
// Tie-breaking is deterministic: the result depends only on the matrix (rows are added in
// increasing index; among columns at equal distance a free one ends the search, the one of
// lowest index if several; predecessors change only on a strict improvement). With costs that
// are exact in binary (e.g. whole decimetres as in assign_slots) every agent that builds the
// same matrix gets the same assignment.
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/core/messages.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace swarmnav::agent {

/// Row-major cost matrix: rows are agents, columns are tasks/slots.
using CostMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Solution of a rectangular assignment problem.
struct AssignmentResult {
  std::vector<int> col_of_row;  ///< 0-based column assigned to each row (size n, all distinct)
  double cost = 0.0;            ///< sum_i c_{i, col_of_row[i]}
  std::vector<double> u;        ///< dual potential of each row (size n)
  std::vector<double> v;        ///< dual potential of each column (size m), <= 0, 0 if unassigned
};

/// Solves the n x m problem with n <= m. Throws std::invalid_argument when the matrix is empty,
/// has more rows than columns, or holds a NaN, an infinite value or a value of magnitude above
/// 1e100 (the message names its row and column, 0-based).
AssignmentResult solve_assignment(const CostMatrix& cost);

/// Same on a raw row-major array of n_rows * n_cols values.
AssignmentResult solve_assignment(const double* cost_row_major, int n_rows, int n_cols);

namespace detail {
/// The same solver on the portable scalar sweeps only (tests check it matches the dispatched one).
AssignmentResult solve_assignment_scalar(const CostMatrix& cost);
}  // namespace detail

/// Rounds a cost (m) up to the decimetre and returns it in whole decimetres, as the thesis asks so
/// that every follower computes the same matrix (4.3.2): ceil(10 c) with a 1e-9 dm tolerance so
/// that a value already on a decimetre is not pushed to the next one by rounding noise.
double ceil_decimetres(double cost_m);

/// Slot cost matrix (4.12) in whole decimetres, rows = followers (in the given order), columns =
/// the formation's offsets: ceil_dm(||h_j - h_0 + r_N - r_i|| + gamma_j rho_j d_r) with h_0 = 0,
/// r_N the leader's position, gamma_j = 1 on the rho_max ring and 0 inside (periphery penalty).
/// A non-finite entry (e.g. a follower with a non-finite position) becomes a finite cost larger
/// than any other, so the solver never throws in the control loop.
CostMatrix slot_cost_matrix(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                            const Formation& f, double d_r);

/// Slot of each follower (index into f.offsets), followers given ordered by agent id (4.3.2).
/// The target of follower i is leader_r_o + f.offsets[slot].r_o. d_r (m) is the spacing used in
/// the periphery penalty of (4.12), normally f.d_r. If there are more followers than slots, the
/// slots go to the followers of an optimal choice and the others get -1. Never throws.
std::vector<int> assign_slots(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f, double d_r);

/// Same with d_r = f.d_r.
std::vector<int> assign_slots(const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f);

/// Same for followers given in any order with their ids: sorts them by id (ascending) before
/// building (4.12), so every agent gets the same answer whatever the order of its map; returns the
/// slot of each follower in the order given. Ids should be distinct (duplicates keep the order in
/// which they are given). Throws std::invalid_argument only when the two vectors differ in size
/// (a programming error, not a run-time condition).
std::vector<int> assign_slots(const std::vector<core::AgentId>& follower_ids,
                              const std::vector<Eigen::Vector2d>& followers_r_o, const Eigen::Vector2d& leader_r_o,
                              const Formation& f);

/// A memo of assign_slots(followers, leader, f, d_r) for whoever runs many agents in one process
/// (sim::run_inproc owns one and hands it to every agent it runs): in a lockstep run every follower
/// builds the same snapshot of the swarm (4.3.2), so one solve per period serves all of them. A hit
/// returns exactly what the solve returns (the key is every input, compared exactly), so results
/// never depend on the cache: an agent without one (one agent per process) computes the same slots.
/// Not thread-safe: one cache per thread of agents.
class SlotCache {
 public:
  /// assign_slots(followers, leader, f, d_r); slot_ids names f's slots in the key (the formation's
  /// free slots are a subset of the full one, so its size alone does not identify it).
  const std::vector<int>& get(const std::vector<Eigen::Vector2d>& followers, const Eigen::Vector2d& leader,
                              const Formation& f, const std::vector<int>& slot_ids, double d_r);
  std::size_t hits() const { return hits_; }
  std::size_t solves() const { return solves_; }

 private:
  struct Entry {
    std::vector<double> key;
    std::vector<int> slots;
  };
  std::array<Entry, 4> entries_;  // the last four distinct problems (several swarms, FORM and FLOW)
  std::size_t next_ = 0;
  std::vector<double> key_;
  std::size_t hits_ = 0, solves_ = 0;
};

}  // namespace swarmnav::agent
