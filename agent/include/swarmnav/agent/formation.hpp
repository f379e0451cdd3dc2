#pragma once
// Hexagonal formation pattern (thesis 4.3.2, "Formation Pattern", equations 4.3-4.11).
//
// The formation is a triangular lattice of spacing d_r centred on the leader, described in the
// axial hexagonal frame {h}: an offset has integer coordinates (a, b) and sits at
//   r_o = a x_h + b y_h = T_h^o [a b]^T                                               (4.3-4.5)
// in the world NED frame (north, east), relative to the leader. Its radius rho is the
// topological (hexagonal) distance to the leader's node (4.6-4.7). The pattern keeps every node
// with rho < rho_max (4.8) and the nodes of the rho_max ring with kappa >= chi (4.10-4.11), so
// that M = offsets.size() satisfies 0 <= M - N + 1 <= 11.
//
// Ordering of the offsets (deterministic, the slot index used by the assignment):
//   1. by radius rho ascending (inner rings first);
//   2. within a ring of radius R, along the ring starting at the corner (a, b) = (R, 0), i.e. on
//      the x_h axis, and walking towards the y_h axis: (R,0) -> (0,R) -> (-R,R) -> (-R,0) ->
//      (0,-R) -> (R,-R) -> back to (R,0), one lattice step at a time. With alpha = 0 that is
//      north, then clockwise seen from above (towards east).
// The ordering depends only on (a, b), never on d_r or alpha, so slot k means the same lattice
// node for every agent.
#include <Eigen/Core>

#include <vector>

namespace swarmnav::agent {

/// Axial hexagonal frame {h} attached to the leader (4.3-4.5) and its dual basis (4.7).
class HexFrame {
 public:
  /// d_r: m, formation spacing, > 0 and finite (Table 4.3: 5 m).
  /// alpha_rad: rad, formation yaw, finite (Table 4.3: 0).
  /// Throws std::invalid_argument naming the bad argument.
  HexFrame(double d_r, double alpha_rad);

  double d_r() const { return d_r_; }
  double alpha_rad() const { return alpha_rad_; }
  /// x_h = d_r R_alpha x_o (4.3), world NED (north, east).
  const Eigen::Vector2d& x_h() const { return x_h_; }
  /// y_h = d_r/2 R_alpha (x_o + sqrt(3) y_o) (4.3), world NED.
  const Eigen::Vector2d& y_h() const { return y_h_; }
  /// Dual basis x~_h = S y_h / (x_h^T S y_h) (4.7): x~_h . x_h = 1, x~_h . y_h = 0.
  const Eigen::Vector2d& x_dual() const { return x_dual_; }
  /// Dual basis y~_h = -S x_h / (x_h^T S y_h) (4.7): y~_h . x_h = 0, y~_h . y_h = 1.
  const Eigen::Vector2d& y_dual() const { return y_dual_; }
  /// T_h^o (4.5): r_o = T_h^o r_h.
  const Eigen::Matrix2d& T_h_o() const { return T_h_o_; }
  /// T_o^h (4.5): r_h = T_o^h r_o (rows are the dual basis).
  const Eigen::Matrix2d& T_o_h() const { return T_o_h_; }

  /// World NED (north, east) of the axial node (a, b), relative to the leader (4.4).
  Eigen::Vector2d to_world(int a, int b) const;
  /// World NED of real axial coordinates r_h (4.4).
  Eigen::Vector2d to_world(const Eigen::Vector2d& r_h) const { return T_h_o_ * r_h; }
  /// Real axial coordinates of the world NED vector r_o (4.4).
  Eigen::Vector2d to_hex(const Eigen::Vector2d& r_o) const { return T_o_h_ * r_o; }
  /// Hexagonal distance (4.6) of a world NED difference dr_o = h_j - h_i, through the dual basis.
  /// An integer (up to rounding) when both ends are lattice nodes; real in general.
  double distance(const Eigen::Vector2d& dr_o) const;

 private:
  double d_r_;
  double alpha_rad_;
  Eigen::Vector2d x_h_, y_h_, x_dual_, y_dual_;
  Eigen::Matrix2d T_h_o_, T_o_h_;
};

/// Hexagonal distance (4.6) between lattice nodes whose axial difference is (da, db):
/// (|da| + |db| + |da + db|) / 2, since (h_j - h_i)^T x~_h = da and (h_j - h_i)^T y~_h = db.
int hex_distance(int da, int db);

/// kappa (4.11) of the node (a, b): min(|a|, |b|, |a + b|); 0 at the corners of a ring.
int hex_kappa(int a, int b);

/// rho_max (4.8) = ceil(sqrt(1/4 + (N-1)/3) - 1/2), evaluated exactly: the least R with
/// 3 R (R + 1) >= N - 1. 2 <= n_agents <= 10,000,000, else std::invalid_argument.
int formation_rho_max(int n_agents);

/// M_max (4.9) = 3 rho_max (rho_max + 1).
int formation_m_max(int rho_max);

/// chi (4.11) = floor((M_max - N + 7) / 12).
int formation_chi(int m_max, int n_agents);

/// One formation offset h_j (j >= 1; the leader's node h_0 = (0, 0) is not listed).
struct HexOffset {
  int a = 0;                                      ///< axial coordinate along x_h
  int b = 0;                                      ///< axial coordinate along y_h
  Eigen::Vector2d r_o = Eigen::Vector2d::Zero();  ///< m, world NED (north, east) relative to the leader
  int rho = 0;                                    ///< hexagonal distance to the leader (4.6), 1..rho_max
};

/// The formation pattern for a swarm of n_agents (leader included).
struct Formation {
  int n_agents = 0;                ///< N, leader included
  double d_r = 0.0;                ///< m, spacing
  double alpha_rad = 0.0;          ///< rad, yaw
  int rho_max = 0;                 ///< (4.8)
  int m_max = 0;                   ///< (4.9), nodes with 1 <= rho <= rho_max
  int chi = 0;                     ///< (4.11), pruning threshold on the rho_max ring
  int m = 0;                       ///< M = offsets.size() >= N - 1
  std::vector<HexOffset> offsets;  ///< h_1..h_M in the documented order
};

/// Builds the formation (4.8-4.11) for n_agents (2..10,000,000, leader included) with spacing d_r
/// (m, > 0) and yaw alpha_rad. Throws std::invalid_argument on n_agents out of range, d_r <= 0 or
/// non-finite values.
Formation make_formation(int n_agents, double d_r, double alpha_rad);

}  // namespace swarmnav::agent
