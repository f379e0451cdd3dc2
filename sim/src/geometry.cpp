#include "swarmnav/sim/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmnav::sim {
namespace {

// Sign of the orientation of (a, b, c): > 0 counter-clockwise, < 0 clockwise, 0 collinear.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

int sign(double v) { return (v > 0.0) - (v < 0.0); }

// c collinear with segment ab lies within its bounding box, hence on the segment.
bool on_segment(const Vec2& a, const Vec2& b, const Vec2& c) {
  return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) && c.y() >= std::min(a.y(), b.y()) &&
         c.y() <= std::max(a.y(), b.y());
}

}  // namespace

Vec2 closest_point_on_segment(const Vec2& p, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double ee = e.squaredNorm();
  if (ee == 0.0) return s.a;
  // Projection parameter of p on the line, clamped to the segment.
  const double t = std::clamp((p - s.a).dot(e) / ee, 0.0, 1.0);
  return s.a + t * e;
}

double point_segment_distance(const Vec2& p, const Segment& s) { return (p - closest_point_on_segment(p, s)).norm(); }

bool segments_intersect(const Segment& s, const Segment& t) {
  const int o1 = sign(orient(s.a, s.b, t.a));
  const int o2 = sign(orient(s.a, s.b, t.b));
  const int o3 = sign(orient(t.a, t.b, s.a));
  const int o4 = sign(orient(t.a, t.b, s.b));
  // Each segment's endpoints on different sides of (or one on) the other's line: the lines meet
  // at a single point inside both segments.
  if (o1 != o2 && o3 != o4) return true;
  // Remaining cases: an endpoint collinear with the other segment (touching, collinear overlap).
  if (o1 == 0 && on_segment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && on_segment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && on_segment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && on_segment(t.a, t.b, s.b)) return true;
  return false;
}

double segment_segment_distance(const Segment& s, const Segment& t) {
  if (segments_intersect(s, t)) return 0.0;
  return std::min({point_segment_distance(s.a, t), point_segment_distance(s.b, t), point_segment_distance(t.a, s),
                   point_segment_distance(t.b, s)});
}

std::optional<double> ray_segment_hit(const Vec2& origin, const Vec2& dir, const Segment& s) {
  const double dd = dir.squaredNorm();
  if (dd == 0.0) return std::nullopt;
  const Vec2 e = s.b - s.a;
  const Vec2 ao = s.a - origin;
  const double denom = cross(dir, e);
  if (denom != 0.0) {
    // origin + lambda*dir = a + mu*e, solved with Cramer's rule.
    const double lambda = cross(ao, e) / denom;
    const double mu = cross(ao, dir) / denom;
    if (mu < 0.0 || mu > 1.0 || lambda < 0.0) return std::nullopt;
    return lambda;
  }
  if (cross(ao, dir) != 0.0) return std::nullopt;  // parallel, not on the ray's line
  // Collinear: the hit is the nearest point of the overlap of the ray with [a, b].
  const double la = ao.dot(dir) / dd;
  const double lb = (s.b - origin).dot(dir) / dd;
  if (std::max(la, lb) < 0.0) return std::nullopt;
  return std::max(0.0, std::min(la, lb));
}

Box bounding_box(const Segment& s) { return Box{s.a.cwiseMin(s.b), s.a.cwiseMax(s.b)}; }

bool segment_meets_box(const Segment& s, const Box& b) {
  if (b.contains(s.a) || b.contains(s.b)) return true;
  const Vec2 c00 = b.min, c11 = b.max, c01{b.min.x(), b.max.y()}, c10{b.max.x(), b.min.y()};
  return segments_intersect(s, {c00, c10}) || segments_intersect(s, {c10, c11}) || segments_intersect(s, {c11, c01}) ||
         segments_intersect(s, {c01, c00});
}

}  // namespace swarmnav::sim
