#pragma once
// Which period a real-time agent runs when it wakes up (docs/TRANSPORT.md section 6, "Missed
// periods"). Period k >= k0 is due at T0 + (k - k0) Ts_wall. An agent woken at `now` runs the next
// period k if its due time has not passed by a whole period; otherwise it runs the newest period
// already due, and the ones between are skipped (missed): a process that was stalled (a frozen
// computer, a pause fault in real time) does not replay the periods it slept through on inputs that
// are that old. The period counter, and the agent's clock t = k Ts, thus jump over the stall, as
// in lockstep, where a paused agent skips the pause's ticks, and the agent sees the gap
// (OutdoorAgent: more than T_msg since its previous step is a freeze). No clock is hidden here: the
// caller passes the times.
#include <chrono>
#include <cstdint>

namespace swarmnav::process {

struct PeriodPick {
  std::uint64_t k = 0;        ///< the period to run now
  std::uint64_t skipped = 0;  ///< periods before it that are not run (k - skipped ... k - 1)
};

/// `next`: the period after the last one run (k0 at the start); `elapsed`: now - T0 (>= 0);
/// `period`: Ts_wall (> 0).
inline PeriodPick pick_period(std::uint64_t k0, std::uint64_t next, std::chrono::nanoseconds elapsed,
                              std::chrono::nanoseconds period) {
  if (elapsed.count() < 0 || period.count() <= 0) return {next, 0};
  const std::uint64_t newest_due = k0 + static_cast<std::uint64_t>(elapsed / period);
  if (newest_due <= next) return {next, 0};
  return {newest_due, newest_due - next};
}

}  // namespace swarmnav::process
