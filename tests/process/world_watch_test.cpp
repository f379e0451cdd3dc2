// WorldWatch (process/world_watch.hpp): when an agent process gives its world (the sim) up.
#include "swarmnav/process/world_watch.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace {

using swarmnav::process::WorldWatch;
using Clock = WorldWatch::Clock;

constexpr double kTimeout = 10.0;  // s, world_timeout(2 s lockstep timeout)

Clock::time_point at(Clock::time_point t0, double s) {
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

TEST(WorldWatch, NeverStoppedBeforeTheFirstState) {
  const WorldWatch w(kTimeout);
  const auto t0 = Clock::now();
  EXPECT_FALSE(w.stopped(at(t0, 100.0), false));
}

TEST(WorldWatch, SimGoneAndQuietForOneSecondIsStopped) {
  WorldWatch w(kTimeout);
  const auto t0 = Clock::now();
  w.alive(t0);
  EXPECT_FALSE(w.stopped(at(t0, 0.5 * WorldWatch::kQuiet), false));
  EXPECT_TRUE(w.stopped(at(t0, WorldWatch::kQuiet), false));
}

TEST(WorldWatch, SimMatchedButSilentStopsOnlyAtTheTimeout) {
  WorldWatch w(kTimeout);
  const auto t0 = Clock::now();
  w.alive(t0);
  EXPECT_FALSE(w.stopped(at(t0, kTimeout - 0.1), true));
  EXPECT_TRUE(w.stopped(at(t0, kTimeout), true));
}

TEST(WorldWatch, ANewStateRestartsTheCount) {
  WorldWatch w(kTimeout);
  const auto t0 = Clock::now();
  w.alive(t0);
  w.alive(at(t0, 5.0));
  EXPECT_FALSE(w.stopped(at(t0, 5.0 + 0.5 * WorldWatch::kQuiet), false));
}

TEST(WorldWatch, TimeoutIsTheLaunchersHangTimeout) {
  EXPECT_DOUBLE_EQ(swarmnav::process::world_timeout(2.0), 10.0);
  EXPECT_DOUBLE_EQ(swarmnav::process::world_timeout(4.0), 20.0);
}

}  // namespace
