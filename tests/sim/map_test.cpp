// Built-in maps of thesis 5.4 (Figs 5.11-5.12, the building of the 100-agent test) and custom maps.
#include "swarmnav/sim/map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

constexpr double kTol = 1e-12;
constexpr double kThesisLength = 10.0;  // m, Figs 5.11-5.12

double min_wall_distance(const Map& m, const Segment& s) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& w : m.walls()) d = std::min(d, segment_segment_distance(s, w));
  return d;
}

double path_length(const std::vector<Vec2>& p) {
  double l = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) l += (p[k] - p[k - 1]).norm();
  return l;
}

bool has_wall(const Map& m, const Vec2& a, const Vec2& b) {
  for (const auto& w : m.walls())
    if (((w.a - a).norm() < kTol && (w.b - b).norm() < kTol) || ((w.a - b).norm() < kTol && (w.b - a).norm() < kTol))
      return true;
  return false;
}

TEST(CorridorStraight, CorridorWallsAreWidthApartAndLengthLong) {
  constexpr double kWidth = 0.7;
  const Map m = corridor_straight(kWidth, kThesisLength);
  EXPECT_TRUE(has_wall(m, {0.0, -kWidth / 2}, {kThesisLength, -kWidth / 2}));
  EXPECT_TRUE(has_wall(m, {0.0, kWidth / 2}, {kThesisLength, kWidth / 2}));
}

TEST(CorridorStraight, MouthIsASharpCornerOfTheRoomWall) {
  constexpr double kWidth = 0.5;
  const Map m = corridor_straight(kWidth);
  // The start room's wall along x = 0 ends exactly where the corridor walls begin.
  EXPECT_TRUE(has_wall(m, {0.0, -kWidth / 2}, {0.0, -4.0}));
  EXPECT_TRUE(has_wall(m, {0.0, 4.0}, {0.0, kWidth / 2}));
}

TEST(CorridorStraight, CentreLinePathClearsWallsByHalfTheWidth) {
  constexpr double kWidth = 0.6;
  const Map m = corridor_straight(kWidth, kThesisLength, 0.0);
  const auto& p = m.path();
  ASSERT_GE(p.size(), 2u);
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_GE(min_wall_distance(m, {p[k - 1], p[k]}), kWidth / 2 - kTol);
}

TEST(CorridorStraight, StartAreaAndGoalAreOnOppositeEnds) {
  const Map m = corridor_straight(0.9);
  ASSERT_TRUE(m.start_area() && m.goal());
  EXPECT_LT(m.start_area()->max.x(), 0.0);      // before the corridor entry
  EXPECT_GE(m.goal()->min.x(), kThesisLength);  // past the corridor exit
  EXPECT_TRUE(m.passed_end(m.path().back()));
  EXPECT_FALSE(m.passed_end(m.path().front()));
}

TEST(CorridorL, CentreLineTotalLengthIsTheLength) {
  constexpr double kWidth = 0.8;
  const Map m = corridor_L(kWidth, kThesisLength, 0.0);  // centre-line path
  // The path between the corridor entry (0,0) and exit: waypoints 2..4 of the path.
  const auto& p = m.path();
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR(path_length({p[1], p[2], p[3]}), kThesisLength, kTol);
}

TEST(CorridorL, CentreLinePathClearsWallsByHalfTheWidth) {
  constexpr double kWidth = 0.5;
  const Map m = corridor_L(kWidth, kThesisLength, 0.0);
  const auto& p = m.path();
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_GE(min_wall_distance(m, {p[k - 1], p[k]}), kWidth / 2 - kTol);
  EXPECT_TRUE(m.passed_end(p.back()));
  EXPECT_FALSE(m.passed_end(p.front()));
}

TEST(CorridorL, ArrivalRoomDoesNotOverlapTheStartRoom) {
  const Map m = corridor_L(0.9);
  ASSERT_TRUE(m.goal() && m.start_area());
  EXPECT_GT(m.goal()->min.x(), 0.0);  // the start room is x <= 0
}

TEST(Building, PathKeepsAOneMetreWideTubeFreeOfWalls) {
  // Every doorway and corridor on the path is at least 1 m wide: a 1 m wide band centred on
  // the leader's path never touches a wall.
  constexpr double kHalfTube = 0.5;
  const Map m = building();
  const auto& p = m.path();
  ASSERT_GE(p.size(), 3u);
  for (std::size_t k = 1; k < p.size(); ++k)
    EXPECT_GE(min_wall_distance(m, {p[k - 1], p[k]}), kHalfTube) << "path leg " << k;
}

TEST(Building, StartsInTheStartAreaAndEndsInTheGoal) {
  const Map m = building();
  ASSERT_TRUE(m.start_area() && m.goal());
  EXPECT_TRUE(m.start_area()->contains(m.path().front()));
  EXPECT_TRUE(m.passed_end(m.path().back()));
  // The start area is not in the goal: the swarm has somewhere to go.
  EXPECT_FALSE(m.passed_end(m.start_area()->min));
  EXPECT_FALSE(m.passed_end(m.start_area()->max));
  constexpr double kAreaFor100 = 100 * 0.3 * 0.3 * 4;  // m^2, generous room for 100 agents d_c apart
  EXPECT_GE(m.start_area()->area(), kAreaFor100);
}

// ---- leader path offset (ours, 5.3.4 leaves the path open) ----

TEST(CorridorStraight, PathOffsetMovesEveryWaypointToTheRight) {
  constexpr double kWidth = 0.8, kOffset = 0.1;  // m
  const Map c = corridor_straight(kWidth, kThesisLength, 0.0);
  const Map m = corridor_straight(kWidth, kThesisLength, kOffset);
  ASSERT_EQ(m.path().size(), c.path().size());
  for (std::size_t k = 0; k < m.path().size(); ++k) {
    EXPECT_NEAR(m.path()[k].x(), c.path()[k].x(), kTol);
    EXPECT_NEAR(m.path()[k].y(), c.path()[k].y() + kOffset, kTol);  // heading +x: right is +y
  }
  EXPECT_EQ(m.walls().size(), c.walls().size());  // the walls do not move
}

TEST(CorridorStraight, OffsetPathClearsTheNearWallByHalfWidthMinusOffset) {
  constexpr double kWidth = 0.8, kOffset = 0.1;
  const Map m = corridor_straight(kWidth, kThesisLength, kOffset);
  const auto& p = m.path();
  // The corridor leg (waypoints 1-2) is w/2 - offset from the right wall: 0.3 m = d_c of Table 5.1.
  EXPECT_NEAR(min_wall_distance(m, {p[1], p[2]}), kWidth / 2 - kOffset, 1e-9);
}

TEST(CorridorL, PathOffsetIsTowardsTheInnerWallOnBothLegs) {
  constexpr double kWidth = 0.8, kOffset = 0.1;
  const double leg = kThesisLength / 2;
  const Map m = corridor_L(kWidth, kThesisLength, kOffset);
  const auto& p = m.path();
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR(p[1].y(), kOffset, kTol);  // first leg, heading +x: right = +y
  EXPECT_NEAR(p[2].y(), kOffset, kTol);
  EXPECT_NEAR(p[2].x(), leg - kOffset, kTol);  // second leg, heading +y: right = -x
  EXPECT_NEAR(p[3].x(), leg - kOffset, kTol);
  for (std::size_t k = 1; k < p.size(); ++k)
    EXPECT_GE(min_wall_distance(m, {p[k - 1], p[k]}), kWidth / 2 - kOffset - 1e-9) << "leg " << k;
  EXPECT_TRUE(m.passed_end(p.back()));
}

TEST(CorridorPathOffset, KeepRightPutsTheLeaderDcFromTheRightWall) {
  constexpr double kDc = 0.3;  // m, Table 5.1
  for (double w : {0.7, 0.8, 0.9, 2.5}) {
    const Map m = corridor_straight(w, kThesisLength, keep_right_offset(w, kDc));
    const auto& p = m.path();
    EXPECT_NEAR(min_wall_distance(m, {p[1], p[2]}), kDc, 1e-9) << "w " << w;
  }
}

TEST(CorridorPathOffset, KeepRightIsTheCentreLineWhenBothLanesAreClosed) {
  constexpr double kDc = 0.3;
  EXPECT_EQ(keep_right_offset(0.5, kDc), 0.0);
  EXPECT_EQ(keep_right_offset(2 * kDc, kDc), 0.0);
  EXPECT_EQ(keep_right_offset(NAN, kDc), 0.0);
  EXPECT_NEAR(keep_right_offset(0.8, kDc), 0.1, 1e-12);
}

TEST(CorridorPathOffset, DefaultIsKeepRightWithTableDc) {
  constexpr double kDc = 0.3;  // m, Table 5.1
  for (double w : {0.5, 0.7, 0.8, 0.9}) EXPECT_EQ(default_corridor_path_offset(w), keep_right_offset(w, kDc));
  const auto& p = corridor_straight(0.9).path();
  EXPECT_NEAR(p[1].y(), 0.45 - kDc, 1e-12);  // the default map's path is d_c from the right wall
}

TEST(CorridorPathOffset, NegativeMeansTheDefault) {
  constexpr double kWidth = 0.8;
  EXPECT_EQ(corridor_straight(kWidth, kThesisLength, -1.0).path(),
            corridor_straight(kWidth, kThesisLength, default_corridor_path_offset(kWidth)).path());
  EXPECT_EQ(corridor_L(kWidth, kThesisLength, -1.0).path(),
            corridor_L(kWidth, kThesisLength, default_corridor_path_offset(kWidth)).path());
}

TEST(CorridorPathOffset, OutOfRangeThrowsNamingTheField) {
  for (double bad : {0.45, 1.0, static_cast<double>(NAN)}) {
    try {
      corridor_straight(0.9, kThesisLength, bad);
      FAIL() << "expected std::invalid_argument for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("path_offset"), std::string::npos);
    }
    EXPECT_THROW(corridor_L(0.9, kThesisLength, bad), std::invalid_argument);
  }
}

// ---- building layouts ----

TEST(Building, BothLayoutsKeepAOneMetreTubeAlongThePath) {
  constexpr double kHalfTube = 0.5;
  for (BuildingLayout layout : {BuildingLayout::Doors, BuildingLayout::Open}) {
    const Map m = building(layout);
    const auto& p = m.path();
    for (std::size_t k = 1; k < p.size(); ++k)
      EXPECT_GE(min_wall_distance(m, {p[k - 1], p[k]}), kHalfTube) << "leg " << k;
  }
}

TEST(Building, OpenLayoutHasNoPassageOnThePathNarrowerThanTheCorridor) {
  // The corridor is 2.5 m wide with the path on its centre line: in the open layout no wall comes
  // closer to the path than in the corridor itself; the doors layout's 1.5 m doors do.
  constexpr double kHalfCorridor = 1.25;  // m
  const auto narrowest = [](const Map& m) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < m.path().size(); ++k)
      d = std::min(d, min_wall_distance(m, {m.path()[k - 1], m.path()[k]}));
    return d;
  };
  EXPECT_GE(narrowest(building(BuildingLayout::Open)), kHalfCorridor - 1e-9);
  EXPECT_LT(narrowest(building(BuildingLayout::Doors)), kHalfCorridor);
}

TEST(Building, OpenLayoutClosesTheOfficeDoor) {
  // A point in the doorway of the office off the east corridor: on a wall in the open layout only.
  const Segment doorway{{27.5, 9.6}, {27.5, 10.4}};
  EXPECT_LT(min_wall_distance(building(BuildingLayout::Open), doorway), kTol);
  EXPECT_GT(min_wall_distance(building(BuildingLayout::Doors), doorway), 0.05);
}

TEST(BuildMap, DefaultBuildingIsTheOpenLayout) {
  EXPECT_EQ(default_building_layout(), BuildingLayout::Open);
  EXPECT_EQ(build_map("building", 0, 0, {}, {}).walls().size(), building(BuildingLayout::Open).walls().size());
}

TEST(BuildMap, BuildingLayoutsByName) {
  EXPECT_EQ(build_map("building_doors", 0, 0, {}, {}).walls().size(), building(BuildingLayout::Doors).walls().size());
  EXPECT_EQ(build_map("building_open", 0, 0, {}, {}).walls().size(), building(BuildingLayout::Open).walls().size());
  EXPECT_NE(building(BuildingLayout::Doors).walls().size(), building(BuildingLayout::Open).walls().size());
}

TEST(BuildMap, BuiltinPlusExtraWalls) {
  const Map base = corridor_straight(0.9, kThesisLength);
  const Map m =
      build_map("corridor_straight", 0.9, kThesisLength, {{1.0, 2.0, 3.0, 4.0}}, {{{-5, -1}, {-5, 1}, {-4, 0}}});
  EXPECT_EQ(m.walls().size(), base.walls().size() + 1 + 3);
  EXPECT_TRUE(has_wall(m, {1.0, 2.0}, {3.0, 4.0}));
}

TEST(BuildMap, CustomMapHasOnlyItsWallsAndNoMission) {
  const Map m = build_map("", 0.0, 0.0, {{0, 0, 1, 0}}, {});
  EXPECT_EQ(m.walls().size(), 1u);
  EXPECT_FALSE(m.start_area());
  EXPECT_FALSE(m.goal());
  EXPECT_TRUE(m.path().empty());
}

TEST(BuildMap, UnknownBuiltinThrowsNamingIt) {
  try {
    build_map("maze", 1.0, 10.0, {}, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("maze"), std::string::npos);
  }
}

TEST(BuildMap, BadGeometryThrows) {
  EXPECT_THROW(build_map("", 0, 0, {}, {{{0, 0}, {1, 1}}}), std::invalid_argument);  // 2 vertices
  EXPECT_THROW(build_map("", 0, 0, {{0, 0, NAN, 1}}, {}), std::invalid_argument);
  EXPECT_THROW(corridor_straight(0.0), std::invalid_argument);
  EXPECT_THROW(corridor_straight(0.9, -1.0), std::invalid_argument);
  EXPECT_THROW(corridor_L(0.9, 1.5), std::invalid_argument);
}

TEST(MapBounds, CoversEveryWall) {
  const Map m = building();
  const Box b = m.bounds();
  for (const auto& w : m.walls()) {
    EXPECT_TRUE(b.contains(w.a));
    EXPECT_TRUE(b.contains(w.b));
  }
}

}  // namespace
}  // namespace swarmnav::sim
