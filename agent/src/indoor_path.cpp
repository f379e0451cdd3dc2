#include "swarmnav/agent/indoor_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {

using Vec2 = Eigen::Vector2d;

std::vector<Vec2> fillet_path(const std::vector<Vec2>& path, double radius, double max_turn_deg) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("fillet_path: radius = " + std::to_string(radius) + " must be > 0");
  if (!(max_turn_deg > 0.0 && max_turn_deg <= 90.0))
    throw std::invalid_argument("fillet_path: max_turn_deg = " + std::to_string(max_turn_deg) + " must be in (0, 90]");
  // Drop repeated points first: a zero-length leg has no direction.
  std::vector<Vec2> p;
  for (const auto& q : path)
    if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
  if (p.size() < 3) return p;
  const double step = max_turn_deg * M_PI / 180.0;
  std::vector<Vec2> out{p.front()};
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    const Vec2 in = p[k] - p[k - 1], outv = p[k + 1] - p[k];
    const Vec2 a = in.normalized(), b = outv.normalized();
    const double cross = a.x() * b.y() - a.y() * b.x();
    const double theta = std::atan2(std::abs(cross), a.dot(b));  // turning angle in [0, pi]
    if (theta <= step || theta > M_PI - 1e-6) {
      out.push_back(p[k]);
      continue;
    }
    // Tangent length t = R tan(theta/2), capped at 45 % of each adjacent leg.
    double t = radius * std::tan(theta / 2.0);
    t = std::min({t, 0.45 * in.norm(), 0.45 * outv.norm()});
    const double R = t / std::tan(theta / 2.0);
    const Vec2 t1 = p[k] - a * t;
    const double side = cross > 0.0 ? 1.0 : -1.0;  // +1: left turn
    const Vec2 n(-a.y() * side, a.x() * side);     // unit normal towards the arc centre
    const Vec2 c = t1 + n * R;
    const Vec2 v0 = t1 - c;
    const int pieces = static_cast<int>(std::ceil(theta / step));
    for (int s = 0; s <= pieces; ++s) {
      const double ang = side * theta * static_cast<double>(s) / pieces;
      const double cs = std::cos(ang), sn = std::sin(ang);
      out.push_back(c + Vec2(cs * v0.x() - sn * v0.y(), sn * v0.x() + cs * v0.y()));
    }
  }
  out.push_back(p.back());
  return out;
}

std::vector<Vec2> indoor_leader_path(const std::vector<Vec2>& path) {
  return fillet_path(path, kPathFilletRadius, kPathMaxTurnDeg);
}

}  // namespace swarmnav::agent
