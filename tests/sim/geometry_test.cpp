// Exact 2D geometry used by the collision (5.2-5.3) and sensing (5.4-5.10) models.
#include "swarmnav/sim/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace swarmnav::sim {
namespace {

constexpr double kTol = 1e-12;

TEST(PointSegment, FootInsideIsPerpendicularDistance) {
  const Segment s{{0.0, 0.0}, {4.0, 0.0}};
  constexpr double kOffset = 1.5;
  EXPECT_NEAR(point_segment_distance({2.0, kOffset}, s), kOffset, kTol);
}

TEST(PointSegment, BeyondAnEndpointIsDistanceToThatEndpoint) {
  const Segment s{{0.0, 0.0}, {4.0, 0.0}};
  EXPECT_NEAR(point_segment_distance({7.0, 4.0}, s), 5.0, kTol);  // 3-4-5 from (4, 0)
}

TEST(PointSegment, DegenerateSegmentIsAPoint) {
  const Segment s{{1.0, 1.0}, {1.0, 1.0}};
  EXPECT_NEAR(point_segment_distance({4.0, 5.0}, s), 5.0, kTol);
}

TEST(SegmentsIntersect, ProperCrossing) { EXPECT_TRUE(segments_intersect({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}})); }

TEST(SegmentsIntersect, TouchingAtAnEndpoint) {
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {1, 3}}));  // T junction
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{2, 0}, {3, 5}}));  // shared endpoint
}

TEST(SegmentsIntersect, CollinearOverlapAndCollinearGap) {
  EXPECT_TRUE(segments_intersect({{0, 0}, {2, 0}}, {{1, 0}, {3, 0}}));
  EXPECT_FALSE(segments_intersect({{0, 0}, {1, 0}}, {{2, 0}, {3, 0}}));
}

TEST(SegmentsIntersect, ParallelDisjoint) { EXPECT_FALSE(segments_intersect({{0, 0}, {2, 0}}, {{0, 1}, {2, 1}})); }

TEST(SegmentsIntersect, LinesCrossOutsideTheSegments) {
  EXPECT_FALSE(segments_intersect({{0, 0}, {1, 0}}, {{2, -1}, {2, 1}}));
}

TEST(SegmentDistance, ParallelIsTheOffset) {
  constexpr double kOffset = 0.05;
  EXPECT_NEAR(segment_segment_distance({{0, 0}, {2, 0}}, {{0.5, kOffset}, {3, kOffset}}), kOffset, kTol);
}

TEST(SegmentDistance, TouchingIsZero) { EXPECT_EQ(segment_segment_distance({{0, 0}, {2, 0}}, {{1, 0}, {1, 3}}), 0.0); }

TEST(SegmentDistance, CollinearWithGapIsTheGap) {
  constexpr double kGap = 0.7;
  EXPECT_NEAR(segment_segment_distance({{0, 0}, {1, 0}}, {{1.0 + kGap, 0}, {3, 0}}), kGap, kTol);
}

TEST(SegmentDistance, CrossingIsZero) { EXPECT_EQ(segment_segment_distance({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}), 0.0); }

TEST(SegmentDistance, PointSegmentAgainstSegment) {
  EXPECT_NEAR(segment_segment_distance({{1, 2}, {1, 2}}, {{0, 0}, {2, 0}}), 2.0, kTol);
}

// Property: the exact distance is symmetric, never above the distance of any pair of sampled
// points, and within the sampling resolution of the sampled minimum.
TEST(SegmentDistance, MatchesDenseSamplingOnRandomSegments) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  constexpr int kCases = 300;
  constexpr int kSamples = 400;
  for (int c = 0; c < kCases; ++c) {
    const Segment s{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const Segment t{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const double exact = segment_segment_distance(s, t);
    EXPECT_NEAR(exact, segment_segment_distance(t, s), kTol);
    // Sample one segment densely and use the exact point-segment distance to the other: the
    // sampled minimum is >= exact and exceeds it by at most half a sample step.
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k) {
      const Vec2 p = s.a + (s.b - s.a) * (static_cast<double>(k) / kSamples);
      sampled = std::min(sampled, point_segment_distance(p, t));
    }
    const double step = (s.b - s.a).norm() / kSamples;
    EXPECT_GE(sampled, exact - kTol);
    EXPECT_LE(sampled, exact + step);
  }
}

TEST(RayHit, InFrontReturnsTheParameter) {
  const auto l = ray_segment_hit({0, 0}, {1, 0}, {{3, -1}, {3, 1}});
  ASSERT_TRUE(l);
  EXPECT_NEAR(*l, 3.0, kTol);
}

TEST(RayHit, BehindTheOriginMisses) { EXPECT_FALSE(ray_segment_hit({0, 0}, {1, 0}, {{-3, -1}, {-3, 1}})); }

TEST(RayHit, CollinearReturnsTheEntryOfTheOverlap) {
  const auto l = ray_segment_hit({0, 0}, {2, 0}, {{5, 0}, {3, 0}});
  ASSERT_TRUE(l);
  EXPECT_NEAR(*l, 1.5, kTol);  // x = 3 at lambda = 1.5 with dir (2, 0)
}

TEST(RayHit, ParallelMisses) { EXPECT_FALSE(ray_segment_hit({0, 0}, {1, 0}, {{1, 1}, {3, 1}})); }

TEST(SegmentBox, InsideCrossingAndOutside) {
  const Box b{{0, 0}, {1, 1}};
  EXPECT_TRUE(segment_meets_box({{0.2, 0.2}, {0.3, 0.3}}, b));
  EXPECT_TRUE(segment_meets_box({{-1, 0.5}, {2, 0.5}}, b));
  EXPECT_FALSE(segment_meets_box({{2, 2}, {3, 3}}, b));
}

}  // namespace
}  // namespace swarmnav::sim
