#pragma once
// What a process of a DDS run accepts from the network (transport::SampleLimits), derived from the
// scenario once at start-up; docs/TRANSPORT.md section 10 gives each bound and why.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/transport/sample_check.hpp"

namespace swarmnav::scenario {

/// m beyond the world's extent (homes, waypoints, indoor map) that a position may still be.
inline constexpr double kPositionMargin = 1000.0;
/// Factor on the physical speed and input bounds (v_max, u_max) before a sample is rejected.
inline constexpr double kBoundFactor = 2.0;
/// m/s, outdoors: the speed of a multirotor of the thesis's class that no genuine state exceeds
/// (the default mission's fastest component is 1.65 m/s); outdoor parameters give no v_max.
inline constexpr double kOutdoorSpeed = 20.0;

/// The limits of every process of scenario s (the same for the sim and the agents).
transport::SampleLimits sample_limits(const Scenario& s);

}  // namespace swarmnav::scenario
