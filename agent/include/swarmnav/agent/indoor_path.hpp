#pragma once
// Path generation for the indoor leader (thesis 5.3.4 leaves it open: "the path has to be
// sufficiently smooth and the way-points sufficiently spaced"). Algorithm 1 switches to p_{m+1}
// as soon as (p_{m+1} - p_m)^T (r_N - p_m) >= 0; at a 90 degree corner that half-plane is the whole
// inner half of the corridor, so the leader would aim at the next way-point from there and cut the
// corner into the wall. Corners are therefore replaced by circular arcs before the path is given
// to the leader. Every runner (in process or over DDS) must give the leader the same path:
// indoor_leader_path(map or scenario path).
#include <Eigen/Core>

#include <vector>

namespace swarmnav::agent {

/// Fillet radius used for the leader's path, m (fits the 0.5-0.9 m corridors of Fig. 5.13: the arc
/// stays 0.19 m or more from the inner corner at w = 0.5 m).
inline constexpr double kPathFilletRadius = 0.4;
/// Largest turn between consecutive way-points after the fillet, degrees.
inline constexpr double kPathMaxTurnDeg = 10.0;

/// Every interior corner turning by more than max_turn_deg is replaced by a circular arc of radius
/// `radius` (shrunk so that its tangent points stay within 45 % of each adjacent leg) sampled every
/// max_turn_deg or less. Repeated points are dropped; endpoints are kept. radius > 0, max_turn_deg
/// in (0, 90] (std::invalid_argument).
std::vector<Eigen::Vector2d> fillet_path(const std::vector<Eigen::Vector2d>& path, double radius,
                                         double max_turn_deg = kPathMaxTurnDeg);

/// The path the leader follows: fillet_path(path, kPathFilletRadius, kPathMaxTurnDeg).
std::vector<Eigen::Vector2d> indoor_leader_path(const std::vector<Eigen::Vector2d>& path);

}  // namespace swarmnav::agent
