// pick_period (process/period_clock.hpp): which period a real-time agent runs when it wakes up.
#include "swarmnav/process/period_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>

namespace {

using swarmnav::process::pick_period;
using std::chrono::nanoseconds;

constexpr nanoseconds kPeriod{25'000'000};  // Ts_wall = 0.1 s / speed 4
constexpr std::uint64_t kK0 = 19;           // the tick of the first own state

nanoseconds periods(double n) { return nanoseconds(static_cast<std::int64_t>(n * static_cast<double>(kPeriod.count()))); }

TEST(PickPeriod, OnTimeRunsTheNextPeriod) {
  const auto p = pick_period(kK0, kK0 + 10, periods(10.0), kPeriod);
  EXPECT_EQ(p.k, kK0 + 10);
  EXPECT_EQ(p.skipped, 0u);
}

TEST(PickPeriod, LessThanAWholePeriodLateStillRunsTheNextPeriod) {
  const auto p = pick_period(kK0, kK0 + 10, periods(10.9), kPeriod);
  EXPECT_EQ(p.k, kK0 + 10);
  EXPECT_EQ(p.skipped, 0u);
}

TEST(PickPeriod, WokenEarlyRunsTheNextPeriod) {
  const auto p = pick_period(kK0, kK0 + 10, periods(9.5), kPeriod);
  EXPECT_EQ(p.k, kK0 + 10);
  EXPECT_EQ(p.skipped, 0u);
}

// A 5 s pause at speed 4 stalls the process 1.25 s of wall time, 50 periods: the agent resumes at
// the newest period due, not at the one after its last, and the periods between are skipped.
TEST(PickPeriod, AfterAStallRunsTheNewestPeriodDueAndSkipsTheOthers) {
  constexpr std::uint64_t kLastRun = kK0 + 430;
  constexpr double kStalledPeriods = 50.0;
  const auto p = pick_period(kK0, kLastRun + 1, periods(431.0 + kStalledPeriods + 0.3), kPeriod);
  EXPECT_EQ(p.k, kLastRun + 1 + 50);
  EXPECT_EQ(p.skipped, 50u);
  EXPECT_EQ(p.k - p.skipped, kLastRun + 1);  // the skipped ones are exactly those not run
}

TEST(PickPeriod, ExactlyOneWholePeriodLateSkipsOne) {
  const auto p = pick_period(kK0, kK0 + 10, periods(11.0), kPeriod);
  EXPECT_EQ(p.k, kK0 + 11);
  EXPECT_EQ(p.skipped, 1u);
}

TEST(PickPeriod, NonsenseTimesRunTheNextPeriod) {
  EXPECT_EQ(pick_period(kK0, kK0 + 3, nanoseconds(-1), kPeriod).k, kK0 + 3);
  EXPECT_EQ(pick_period(kK0, kK0 + 3, periods(100.0), nanoseconds(0)).k, kK0 + 3);
}

}  // namespace
