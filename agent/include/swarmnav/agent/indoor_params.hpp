#pragma once
// Parameters of the indoor swarming algorithm (thesis chapter 5, Table 5.1). Every default is the
// thesis value; each field says its unit, valid range and source.
#include "swarmnav/agent/params.hpp"  // Failover, shared with the outdoor agent

namespace swarmnav::agent {

/// How the two ends of a G_n edge agree on sigma (5.13-5.14 require sigma_ij = sigma_ji).
/// - Own: each agent uses the value its own rules (5.18, 5.21) give from its own perception (the
///   thesis' claim that the rules are symmetric makes this enough; near walls it is not, because a
///   witness m seen by i may be hidden from j).
/// - Either: the edge stays in G_sigma when either end's rules keep it: i keeps (i, j) when its own
///   rules do or j's broadcast of the previous tick lists i among the edges j's own rules kept; so it
///   leaves G_sigma only when both ends drop it (a missing broadcast leaves i's own decision). One-hop
///   communication with sensed agents (5.2.1), like the ranks of (5.26). swarmnav's reading; see
///   docs/FIDELITY.md "Sigma agreement".
enum class SigmaAgreement { Own, Either };
const char* to_string(SigmaAgreement a);  ///< "own" | "either"

/// Compactness (5.39)-(5.40) of a follower that is a leaf of G_sigma (one G_sigma neighbour j, which
/// is then also its only surrogate, 5.25).
/// - Thesis: (5.40) as printed for every follower. A leaf settles where the compactness push-back
///   from j (and the tail of the collision term, 5.36) balances the traction K_led z (5.42):
///   z = 0.654 m with Table 5.1, more while it moves and when the closest wall point flips between
///   the walls of a corridor (5.30 shortens the forward step).
/// - Attract: a leaf keeps only the attractive part of (5.40) (z above the set point
///   d_c + alpha_com (d_n - d_c)); the repulsive part is dropped, so it closes to where traction meets
///   the collision term (5.36), 0.467 m. Reason: j is a leaf's last link to the swarm, its loss is
///   permanent (w_led = 0 with no neighbour, 5.41), and a link of length c round a wall corner at
///   distance r from both ends keeps the clearance d_l of (5.8) only while r^2 >= (c/2)^2 + d_l^2:
///   shorter leaf links survive corners. swarmnav's extension; see docs/FIDELITY.md "Leaf compactness".
enum class LeafCompactness { Thesis, Attract };
const char* to_string(LeafCompactness a);  ///< "thesis" | "attract"

struct IndoorParams {
  double Ts = 0.01;          ///< s, sampling period, (0, 1], Table 5.1
  double u_max = 0.025;      ///< m per step, input bound of (5.1), > 0, Table 5.1
  double d_c = 0.3;          ///< m, collision-free distance (5.2), > 0, Table 5.1
  double d_o = 0.1;          ///< m, obstacle-free distance (5.3), > 0, Table 5.1
  double d_s = 2.0;          ///< m, sensing range (5.7, 5.9), > d_n, Table 5.1
  double d_l = 0.05;         ///< m, line-of-sight clearance (5.8), >= 0, Table 5.1
  double d_n = 1.0;          ///< m, neighbour maximum distance (5.12), (d_c, d_s), Table 5.1
  double phi_d = 0.2;        ///< edge deactivation threshold, (0, 1), Table 5.1
  double u_sat = 0.02;       ///< m per step, follower input saturation, (0, u_max], Table 5.1
  double K_obs = 200.0;      ///< m, obstacle avoidance gain, >= 0, Table 5.1
  double eps_obs = 0.0001;   ///< obstacle avoidance slope, > 0, Table 5.1
  double l_o = 0.7;          ///< m, obstacle avoidance range, > d_o, Table 5.1
  double K_col = 200.0;      ///< m, collision avoidance gain, >= 0, Table 5.1
  double eps_col = 0.0001;   ///< collision avoidance slope, > 0, Table 5.1
  double l_c = 0.7;          ///< m, collision avoidance range, > d_c, Table 5.1
  double K_con = 200.0;      ///< m, connectivity maintenance gain, >= 0, Table 5.1
  double eps_con = 0.0001;   ///< connectivity maintenance slope, > 0, Table 5.1
  double l_n = 0.7;          ///< m, connectivity maintenance range, (0, d_n), Table 5.1
  double K_com = 0.1;        ///< m, compactness gain, >= 0, Table 5.1
  double alpha_com = 0.8;    ///< compactness level, (0, 1], Table 5.1
  double K_led = 0.06;       ///< m, leader traction gain, >= 0, Table 5.1
  double alpha_lsat = 0.7;   ///< leader input saturation level (fraction of u_sat), (0, 1], Table 5.1
  double alpha_lcon = 0.95;  ///< leader connectivity level, (0, 1], Table 5.1
  /// sigma agreement between an edge's two ends, own | either; swarmnav (the thesis assumes the
  /// rules symmetric, 5.3.1), default either: docs/FIDELITY.md "Sigma agreement".
  SigmaAgreement sigma_agreement = SigmaAgreement::Either;
  /// compactness of a G_sigma leaf, thesis | attract; swarmnav (not in the thesis), default attract:
  /// docs/FIDELITY.md "Leaf compactness".
  LeafCompactness leaf_compactness = LeafCompactness::Attract;
  /// Leader loss, none | elect; swarmnav (the thesis aborts, 6.2), default elect: agent/indoor_agent.hpp
  /// IndoorAgent and docs/FIDELITY.md "Indoor leader failover". None is the thesis' fixed leader.
  Failover failover = Failover::Elect;
  /// s, own rank held at the cap N (no leader reachable in G_sigma, 5.26) this long before the agent
  /// counts its leader as lost and stands as a candidate, (0, 60]. Longer than the rank transients of
  /// a run with its leader (the start: the ranks settle within the hop diameter, a few ticks).
  /// swarmnav, docs/FIDELITY.md "Indoor leader failover".
  double T_lost = 1.0;
  /// s, a candidate whose own claim was the best it heard for this long takes the lead, (0, 60]:
  /// longer than the hop diameter of the swarm in ticks, so that the best claim has reached every
  /// agent of the group (claims move one hop per tick). swarmnav, same section.
  double T_settle = 0.5;
  /// s, age limit of the lowest rank an agent remembers (the first part of its candidate key),
  /// (0, 600]: longer than the count to the cap after a leader loss (at most N ticks, the lowest rank
  /// of the group grows by at least one per tick). swarmnav, same section.
  double T_mem = 2.0;
};

}  // namespace swarmnav::agent
