#pragma once
// What an agent process does when its world (the sim) stops during a lockstep run
// (docs/TRANSPORT.md "The sim dies"): the world has stopped when no own state came for
// world_timeout seconds, or for kQuiet seconds while the sim's state writer is no longer matched
// (its participant is gone: clean exit at once, kill -9 after the 2 s participant lease). The agent
// then logs it, holds (zero command) and exits with kExitWorldStopped. No clock is hidden here: the
// caller passes the times.
#include <algorithm>
#include <chrono>

namespace swarmnav::process {

/// Exit code of an agent process that stopped because its world stopped.
constexpr int kExitWorldStopped = 4;

/// s without an own state before an agent gives its world up: the launcher's hang timeout,
/// max(10 s, 5 lockstep_timeout), longer than any pause of a live sim (it waits up to its answer
/// timeout, max(lockstep_timeout, hold + 2 s) = 7 s, for a silent agent).
inline double world_timeout(double lockstep_timeout) { return std::max(10.0, 5.0 * lockstep_timeout); }

class WorldWatch {
 public:
  using Clock = std::chrono::steady_clock;
  /// s without an own state, with the sim's state writer unmatched, before the world counts as stopped.
  static constexpr double kQuiet = 1.0;

  explicit WorldWatch(double timeout_s) : timeout_s_(timeout_s) {}

  /// A state of the world arrived (a tick was stepped) at `now`.
  void alive(Clock::time_point now) {
    last_ = now;
    started_ = true;
  }
  /// Seconds since the last state (0 before the first one).
  double silent_for(Clock::time_point now) const {
    return started_ ? std::chrono::duration<double>(now - last_).count() : 0.0;
  }
  /// Whether it is worth asking the bus whether the sim is still matched (cheap test first).
  bool quiet(Clock::time_point now) const { return silent_for(now) >= kQuiet; }
  /// The world has stopped: silent for the timeout, or quiet with the sim's writer gone.
  bool stopped(Clock::time_point now, bool sim_matched) const {
    const double s = silent_for(now);
    return started_ && (s >= timeout_s_ || (s >= kQuiet && !sim_matched));
  }
  double timeout() const { return timeout_s_; }

 private:
  double timeout_s_;
  bool started_ = false;
  Clock::time_point last_{};
};

}  // namespace swarmnav::process
