#pragma once
// 2D indoor maps (thesis 5.2.3, 5.4): walls as segments, polygons as their closed chains of
// segments, plus the mission geometry a built-in map provides (start area, leader path P of
// Algorithm 1, goal region). Frame: x = north, y = east (m), the horizontal part of world NED.
//
// Built-in maps (the thesis gives only the corridor length and widths, Figs 5.11-5.13; the rest is
// our choice, documented in docs/FIDELITY.md "Indoor world and sensing (5.2)"):
// - corridor_straight(w, l): an 8 m x 8 m start room x in [-8, 0], y in [-4, 4]; a corridor of
//   width w from x = 0 to x = l, y in [-w/2, w/2]; an 8 m x 8 m arrival room x in [l, l + 8].
//   The corridor mouths are sharp 90 degree wall corners (the room wall at x = 0 meets the
//   corridor walls), as in the thesis, which is what makes narrow corridors fail (5.4).
// - corridor_L(w, l): the same start room; a first leg along +x of centre-line length l/2, a
//   90 degree turn towards +y (east) and a second leg of centre-line length l/2 (total l); an
//   8 m x 8 m arrival room beyond y = l/2.
// - building(): a 30 m x 20 m floor: start room S (10 m x 10 m), arrival room F (10 m x 10 m),
//   a 2.5 m wide U-shaped corridor that runs around a central block of offices. Layout Doors:
//   1.5 m doors from S and F into the corridor, one office opens onto the corridor through a 1 m
//   door. Layout Open: S and F open onto the corridor over its full width, the offices are
//   closed. The leader's path leaves S, follows the corridor around the block and enters F.
//   100 agents fit in S's start area.
// - Corridor paths: on the centre line shifted by a lateral offset to the right of the direction
//   of travel (default_corridor_path_offset()).
// In every built-in map the goal region is the room past the end of the path: an agent inside it
// has "passed the end of the path" (docs/DESIGN.md "What the thesis leaves open").
#include "swarmnav/sim/geometry.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::sim {

class Map {
 public:
  Map() = default;
  explicit Map(std::string name) : name_(std::move(name)) {}

  /// Adds the wall a-b. Throws std::invalid_argument on a non-finite coordinate.
  void add_segment(const Vec2& a, const Vec2& b);
  /// Adds a closed polygon: the segments v0-v1, ..., v(n-1)-v0. Throws std::invalid_argument if it
  /// has fewer than 3 vertices or a non-finite coordinate.
  void add_polygon(const std::vector<Vec2>& vertices);
  /// Adds an open chain of walls v0-v1-...-v(n-1) (n >= 2).
  void add_polyline(const std::vector<Vec2>& vertices);

  const std::string& name() const { return name_; }
  const std::vector<Segment>& walls() const { return walls_; }
  /// Bounding box of every wall (and of the start area, goal and path when set); zero box if empty.
  Box bounds() const;

  /// Where random initial states are drawn (built-in maps set it); empty for custom maps.
  const std::optional<Box>& start_area() const { return start_area_; }
  void set_start_area(const Box& b);  ///< throws std::invalid_argument if empty or non-finite
  /// The leader's path P = {p_1, ..., p_n} of Algorithm 1 (5.3.4), m, world frame.
  const std::vector<Vec2>& path() const { return path_; }
  void set_path(std::vector<Vec2> p);  ///< throws std::invalid_argument on a non-finite point
  /// The goal region: an agent inside it has passed the end of the path.
  const std::optional<Box>& goal() const { return goal_; }
  void set_goal(const Box& b);  ///< throws std::invalid_argument if empty or non-finite
  /// True when p is in the goal region (false if the map has none).
  bool passed_end(const Vec2& p) const { return goal_ && goal_->contains(p); }

 private:
  std::string name_;
  std::vector<Segment> walls_;
  std::optional<Box> start_area_;
  std::vector<Vec2> path_;
  std::optional<Box> goal_;
};

/// Keep-right offset of the leader's path in a corridor of width `width`, m: max(0, w/2 - d_c).
/// The leader has no collision or obstacle term (5.43-5.44), so a follower that has to pass it (5.4:
/// the leader "is not necessarily at the front") needs a lane beside it at least d_c from the
/// leader and d_o from the wall. On the centre line each side has w/2 - d_c - d_o of slack: 0 m at
/// w = 0.8 m with Table 5.1, a lane that is neither open nor closed (the pinch of docs/FIDELITY.md
/// "Indoor studies"). This offset is the smallest that closes the right-hand lane by the margin
/// d_o (the leader is d_c from the right wall), which leaves the left lane w - 2 d_c - d_o of
/// slack. Non-finite or negative inputs give 0.
double keep_right_offset(double width, double d_c);

/// Lateral offset of the leader's path in the built-in corridors, m, to the right of the direction
/// of travel (+y on the first leg, -x on the L's second leg), in [0, w/2). The thesis leaves the
/// path open (5.3.4). Default: keep_right_offset(width, Table 5.1 d_c) (docs/FIDELITY.md "Indoor
/// studies"); 0 gives the centre line.
double default_corridor_path_offset(double width);

/// Straight corridor of width `width` and length `length` between two rooms (Fig. 5.11), leader
/// path `path_offset` m right of the centre line (< 0: default_corridor_path_offset(width)).
/// Throws std::invalid_argument unless 0 < width <= 6, length > 0 and path_offset < width / 2
/// (finite).
Map corridor_straight(double width, double length = 10.0, double path_offset = -1.0);
/// L-shaped corridor, total centre-line length `length`, width `width` (Fig. 5.12), leader path
/// `path_offset` m right of the centre line, towards the inner wall of the right turn (< 0: the
/// default). Throws std::invalid_argument unless 0 < width <= 6, length > width + 1 and
/// path_offset < width / 2 (finite).
Map corridor_L(double width, double length = 10.0, double path_offset = -1.0);

/// Door layout of the building map (ours; the thesis reproduces a building we do not have).
enum class BuildingLayout {
  /// 1.5 m doors from S and F into the corridor, and one office open onto the corridor by a 1 m
  /// door: the map of session 1 (builtin "building_doors").
  Doors,
  /// S and F open onto the corridor over its full 2.5 m width, every office closed (builtin
  /// "building_open"): no passage on the path narrower than the corridor, no opening off it.
  Open,
};
/// Layout of builtin "building": Open (docs/FIDELITY.md "Indoor studies").
BuildingLayout default_building_layout();
/// Building-scale map for the 100-agent test of 5.4 (fixed geometry, see the header comment).
Map building(BuildingLayout layout = default_building_layout());

/// Map from the plain fields of scenario::MapSpec: `builtin` is "" (custom: walls only),
/// "corridor_straight", "corridor_L", "building" (default layout), "building_doors" or
/// "building_open" (width/length ignored for the three buildings); `segments`
/// {x1, y1, x2, y2} and `polygons` are added on top. Throws std::invalid_argument on an unknown
/// builtin name or bad geometry, naming the field.
Map build_map(const std::string& builtin, double width, double length,
              const std::vector<std::array<double, 4>>& segments, const std::vector<std::vector<Vec2>>& polygons);

}  // namespace swarmnav::sim
