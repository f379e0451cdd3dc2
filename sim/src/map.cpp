#include "swarmnav/sim/map.hpp"

#include "swarmnav/agent/indoor_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

std::string str(const Vec2& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ")";
  return os.str();
}

void check_box(const Box& b, const char* field) {
  if (!finite(b.min) || !finite(b.max) || !(b.min.x() < b.max.x()) || !(b.min.y() < b.max.y()))
    throw std::invalid_argument(std::string("map ") + field + ": empty or non-finite box " + str(b.min) + "-" +
                                str(b.max));
}

// Negative = the default; otherwise [0, w/2).
double resolve_path_offset(double offset, double width) {
  if (!std::isfinite(offset) || !(offset < width / 2.0))
    throw std::invalid_argument("map path_offset: must be below width/2 m (got " + std::to_string(offset) + ", width " +
                                std::to_string(width) + "); negative = default");
  return offset < 0.0 ? default_corridor_path_offset(width) : offset;
}

void check_width_length(double width, double length) {
  if (!std::isfinite(width) || !(width > 0.0) || width > 6.0)
    throw std::invalid_argument("map width: must be in (0, 6] m (got " + std::to_string(width) + ")");
  if (!std::isfinite(length) || !(length > 0.0))
    throw std::invalid_argument("map length: must be > 0 m (got " + std::to_string(length) + ")");
}

// Start room x in [-8, 0], y in [-4, 4], open on its north wall for y in [-w/2, w/2].
void add_start_room(Map& m, double w) {
  const double h = w / 2.0;
  m.add_polyline({{0.0, -h}, {0.0, -4.0}, {-8.0, -4.0}, {-8.0, 4.0}, {0.0, 4.0}, {0.0, h}});
  // Start area: 1 m clear of every wall of the room (36 m^2: 30 agents d_c apart fit easily).
  m.set_start_area(Box{{-7.0, -3.0}, {-1.0, 3.0}});
}

}  // namespace

void Map::add_segment(const Vec2& a, const Vec2& b) {
  if (!finite(a) || !finite(b))
    throw std::invalid_argument("map segment: non-finite coordinate " + str(a) + "-" + str(b));
  walls_.push_back({a, b});
}

void Map::add_polygon(const std::vector<Vec2>& v) {
  if (v.size() < 3)
    throw std::invalid_argument("map polygon: needs >= 3 vertices (got " + std::to_string(v.size()) + ")");
  for (std::size_t k = 0; k < v.size(); ++k) add_segment(v[k], v[(k + 1) % v.size()]);
}

void Map::add_polyline(const std::vector<Vec2>& v) {
  if (v.size() < 2)
    throw std::invalid_argument("map polyline: needs >= 2 vertices (got " + std::to_string(v.size()) + ")");
  for (std::size_t k = 0; k + 1 < v.size(); ++k) add_segment(v[k], v[k + 1]);
}

Box Map::bounds() const {
  bool any = false;
  Box b;
  auto grow = [&](const Vec2& p) {
    if (!any) {
      b = Box{p, p};
      any = true;
    } else {
      b.min = b.min.cwiseMin(p);
      b.max = b.max.cwiseMax(p);
    }
  };
  for (const auto& s : walls_) {
    grow(s.a);
    grow(s.b);
  }
  for (const auto& p : path_) grow(p);
  if (start_area_) {
    grow(start_area_->min);
    grow(start_area_->max);
  }
  if (goal_) {
    grow(goal_->min);
    grow(goal_->max);
  }
  return b;
}

void Map::set_start_area(const Box& b) {
  check_box(b, "start_area");
  start_area_ = b;
}

void Map::set_path(std::vector<Vec2> p) {
  for (const auto& q : p)
    if (!finite(q)) throw std::invalid_argument("map path: non-finite waypoint " + str(q));
  path_ = std::move(p);
}

void Map::set_goal(const Box& b) {
  check_box(b, "goal");
  goal_ = b;
}

double keep_right_offset(double width, double d_c) {
  const double o = width / 2.0 - d_c;
  return std::isfinite(o) && o > 0.0 ? o : 0.0;
}

// Table 5.1's d_c: the map is built before (and independently of) a scenario's parameters.
double default_corridor_path_offset(double width) { return keep_right_offset(width, agent::IndoorParams{}.d_c); }

BuildingLayout default_building_layout() { return BuildingLayout::Open; }

Map corridor_straight(double w, double l, double path_offset) {
  check_width_length(w, l);
  const double o = resolve_path_offset(path_offset, w);
  Map m("corridor_straight");
  const double h = w / 2.0;
  add_start_room(m, w);
  // Corridor walls: sharp corners with the room walls at (0, +-h) and (l, +-h).
  m.add_segment({0.0, -h}, {l, -h});
  m.add_segment({0.0, h}, {l, h});
  // Arrival room x in [l, l + 8], y in [-4, 4], open on its south wall for y in [-h, h].
  m.add_polyline({{l, -h}, {l, -4.0}, {l + 8.0, -4.0}, {l + 8.0, 4.0}, {l, 4.0}, {l, h}});
  // Path: start-room centre, corridor entry, corridor exit, 4 m into the arrival room, on the
  // centre line moved o to the right of the direction of travel (+x, so right = +y).
  m.set_path({{-4.0, o}, {0.0, o}, {l, o}, {l + 4.0, o}});
  // Passed the end of the path = past the corridor exit, inside the arrival room.
  m.set_goal(Box{{l, -4.0}, {l + 8.0, 4.0}});
  return m;
}

Map corridor_L(double w, double l, double path_offset) {
  check_width_length(w, l);
  const double o = resolve_path_offset(path_offset, w);
  if (!(l > w + 1.0))
    throw std::invalid_argument("map length: corridor_L needs length > width + 1 m (got " + std::to_string(l) + ")");
  Map m("corridor_L");
  const double h = w / 2.0;
  const double leg = l / 2.0;  // centre line (0,0)-(leg,0)-(leg,leg): total length l
  add_start_room(m, w);
  // Outer wall (south-east side of the turn) and inner wall (north-west side, the sharp corner).
  m.add_polyline({{0.0, -h}, {leg + h, -h}, {leg + h, leg}});
  m.add_polyline({{0.0, h}, {leg - h, h}, {leg - h, leg}});
  // Arrival room y in [leg, leg + 8], x in [xa, leg + 4], open on its west wall (y = leg) for
  // x in [leg - h, leg + h]. xa keeps it clear of the start room (x <= 0).
  const double xa = std::max(0.5, leg - 4.0);
  const double xb = leg + 4.0;
  m.add_polyline({{leg - h, leg}, {xa, leg}, {xa, leg + 8.0}, {xb, leg + 8.0}, {xb, leg}, {leg + h, leg}});
  // Centre line (-4,0)-(0,0)-(leg,0)-(leg,leg)-(leg,leg+4) moved o to the right of the direction of
  // travel: +y on the first leg (heading +x), -x on the second (heading +y), i.e. towards the inner
  // wall of the right turn.
  m.set_path({{-4.0, o}, {0.0, o}, {leg - o, o}, {leg - o, leg}, {leg - o, leg + 4.0}});
  m.set_goal(Box{{xa, leg}, {xb, leg + 8.0}});
  return m;
}

Map building(BuildingLayout layout) {
  const bool doors = layout == BuildingLayout::Doors;
  Map m("building");
  // Outer walls of the 30 m (north) x 20 m (east) floor.
  m.add_polygon({{0.0, 0.0}, {30.0, 0.0}, {30.0, 20.0}, {0.0, 20.0}});
  if (doors) {
    // North wall of rooms S (y in [0, 10]) and F (y in [10, 20]) with a 1.5 m door each.
    m.add_segment({10.0, 0.0}, {10.0, 0.5});
    m.add_segment({10.0, 2.0}, {10.0, 18.0});
    m.add_segment({10.0, 19.5}, {10.0, 20.0});
  } else {
    // North wall of S and F; each room open onto the corridor over its full width (y in [0, 2.5],
    // resp. [17.5, 20]), so the wall's ends are the corners of the central block's south face.
    m.add_segment({10.0, 2.5}, {10.0, 17.5});
  }
  // Wall between S and F.
  m.add_segment({0.0, 10.0}, {10.0, 10.0});
  // Central block x in [10, 27.5], y in [2.5, 17.5] (its south side is the rooms' wall): leaves a
  // 2.5 m corridor along y in [0, 2.5], x in [27.5, 30] and y in [17.5, 20]. Its north face has a
  // 1 m door (y in [9.5, 10.5]) into an office x in [22, 27.5], y in [7, 13].
  m.add_segment({10.0, 2.5}, {27.5, 2.5});
  if (doors) {
    m.add_segment({27.5, 2.5}, {27.5, 9.5});
    m.add_segment({27.5, 10.5}, {27.5, 17.5});
  } else {
    m.add_segment({27.5, 2.5}, {27.5, 17.5});  // the office's door closed
  }
  m.add_segment({27.5, 17.5}, {10.0, 17.5});
  m.add_polyline({{27.5, 7.0}, {22.0, 7.0}, {22.0, 13.0}, {27.5, 13.0}});
  // Offices inside the block (closed, not on the path).
  m.add_segment({16.0, 2.5}, {16.0, 17.5});
  m.add_segment({10.0, 10.0}, {16.0, 10.0});
  // Start area in S, 1 m clear of its walls: 64 m^2 for 100 agents.
  m.set_start_area(Box{{1.0, 1.0}, {9.0, 9.0}});
  m.set_path(
      {{5.0, 5.0}, {8.5, 1.25}, {11.5, 1.25}, {28.75, 1.25}, {28.75, 18.75}, {11.5, 18.75}, {8.5, 18.75}, {5.0, 15.0}});
  m.set_goal(Box{{0.0, 10.0}, {10.0, 20.0}});
  return m;
}

Map build_map(const std::string& builtin, double width, double length,
              const std::vector<std::array<double, 4>>& segments, const std::vector<std::vector<Vec2>>& polygons) {
  Map m;
  if (builtin.empty()) {
    m = Map("custom");
  } else if (builtin == "corridor_straight") {
    m = corridor_straight(width, length);
  } else if (builtin == "corridor_L") {
    m = corridor_L(width, length);
  } else if (builtin == "building") {
    m = building();
  } else if (builtin == "building_doors") {
    m = building(BuildingLayout::Doors);
  } else if (builtin == "building_open") {
    m = building(BuildingLayout::Open);
  } else {
    throw std::invalid_argument(
        "map builtin: unknown map '" + builtin +
        "' (expected \"\", corridor_straight, corridor_L, building, building_doors or building_open)");
  }
  for (const auto& s : segments) m.add_segment({s[0], s[1]}, {s[2], s[3]});
  for (const auto& p : polygons) m.add_polygon(p);
  return m;
}

}  // namespace swarmnav::sim
