#pragma once
// Exact 2D geometry for the indoor world (thesis 5.2.3-5.2.4): points, segments, boxes and the
// distances and intersections the collision (5.2-5.3) and sensing (5.4-5.10) models need.
// Frame: every 2D vector is in the world frame, x = north, y = east (m), the horizontal part of
// the NED frame used everywhere else in swarmnav.
#include <Eigen/Core>

#include <optional>

namespace swarmnav::sim {

using Vec2 = Eigen::Vector2d;

/// A wall segment from a to b (m, world frame). a == b is allowed (a point obstacle).
struct Segment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

/// Axis-aligned box [min, max] (m, world frame); used for start areas, goal regions and grids.
struct Box {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
  bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  Vec2 size() const { return max - min; }
  double area() const { return (max - min).prod(); }
};

/// z-component of the 2D cross product a x b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Closest point of segment s to p.
Vec2 closest_point_on_segment(const Vec2& p, const Segment& s);
/// Euclidean distance from p to segment s.
double point_segment_distance(const Vec2& p, const Segment& s);
/// True when the closed segments s and t share at least one point (touching and collinear
/// overlapping included). Exact for the orientation signs computed in double precision.
bool segments_intersect(const Segment& s, const Segment& t);
/// Distance between the closed segments s and t: 0 when they intersect, else the smallest of the
/// four endpoint-to-segment distances (in 2D the minimum of two disjoint segments is always
/// reached at an endpoint of one of them). Used for the LOS clearance (5.8).
double segment_segment_distance(const Segment& s, const Segment& t);
/// First point (smallest lambda >= 0) where the ray origin + lambda*dir meets segment s, as lambda;
/// nullopt if it does not. dir need not be unit; dir == 0 gives nullopt. A ray collinear with s
/// returns the entry point of the overlap. Used for the obstacle visibility (5.5, 5.10).
std::optional<double> ray_segment_hit(const Vec2& origin, const Vec2& dir, const Segment& s);
/// Axis-aligned bounding box of s.
Box bounding_box(const Segment& s);
/// True when segment s meets the closed box b.
bool segment_meets_box(const Segment& s, const Box& b);

}  // namespace swarmnav::sim
