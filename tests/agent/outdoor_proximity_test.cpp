// Proximity sensing by the outdoor agent (OutdoorParams::proximity_range, swarmnav's extension,
// docs/FIDELITY.md "Proximity sensing"): a sensed vehicle without a swarm-map entry is a lost-vehicle
// obstacle at its sensed position, one with an entry is not, and a lost vehicle that is not sensed
// where it would be sensed is forgotten. Synthetic entries and perceptions.
#include "../support/outdoor_inputs.hpp"
#include "swarmnav/agent/outdoor_agent.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace {
using namespace swarmnav::agent;
using swarmnav::core::SensedAgent;
using swarmnav::core::SwarmEntry;
using swarmnav::testing::entry;
using swarmnav::testing::own;

constexpr double kTs = swarmnav::testing::kInputTs;
constexpr AgentId kLeader = 1;
constexpr AgentId kSelf = 2;
constexpr AgentId kOther = 9;    // a vehicle the agent senses
constexpr double kRange = 10.0;  // m, proximity range of these tests
const Vec3 kLeaderAt(0.0, 0.0, -4.0);
const Vec3 kSelfAt(0.0, 1.5, -4.0);
const std::vector<Vec3> kPath = {Vec3(30.0, 0.0, -4.0)};

OutdoorAgentConfig config(double range) {
  OutdoorAgentConfig c;
  c.id = kSelf;
  c.swarm_id = swarmnav::testing::kInputSwarm;
  c.waypoints_o = kPath;
  c.params.proximity_range = range;
  return c;
}

SensedAgent sensed(AgentId id, const Vec3& rel) { return {id, rel.head<2>(), rel.z()}; }

std::uint64_t periods(double seconds) { return static_cast<std::uint64_t>(seconds / kTs + 0.5); }

// Steps the agent for `seconds` hearing only the leader and sensing `what` every period.
void hear_leader_sense(OutdoorAgent& a, double seconds, const std::vector<SensedAgent>& what) {
  for (std::uint64_t k = 0; k < periods(seconds); ++k)
    a.step(own(kSelf, kSelfAt, k), {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)}, what, double(k) * kTs);
}

TEST(OutdoorProximity, ASensedVehicleWithoutAnEntryIsAnObstacleAtItsSensedPosition) {
  OutdoorAgent a(config(kRange));
  const Vec3 rel(3.0, -2.0, 0.5);
  hear_leader_sense(a, 1.0, {sensed(kOther, rel)});
  ASSERT_EQ(a.lost().count(kOther), 1u);
  EXPECT_EQ(a.lost().at(kOther).r_o, kSelfAt + rel);
}

TEST(OutdoorProximity, TheObstacleMovesWithTheSensedVehicle) {
  OutdoorAgent a(config(kRange));
  const Vec3 first(3.0, -2.0, 0.0), then(4.0, -1.0, -0.5);
  hear_leader_sense(a, 1.0, {sensed(kOther, first)});
  hear_leader_sense(a, 0.1, {sensed(kOther, then)});
  ASSERT_EQ(a.lost().count(kOther), 1u);
  EXPECT_EQ(a.lost().at(kOther).r_o, kSelfAt + then);
}

TEST(OutdoorProximity, ASensedVehicleInTheMapIsNoObstacle) {
  OutdoorAgent a(config(kRange));
  const Vec3 at(3.0, 4.0, -4.0);
  for (std::uint64_t k = 0; k < periods(1.0); ++k)
    a.step(own(kSelf, kSelfAt, k),
           {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0), entry(kOther, TaskState::Init, at, k)},
           {sensed(kOther, at - kSelfAt)}, double(k) * kTs);
  EXPECT_NE(a.map().find(kOther), nullptr);
  EXPECT_TRUE(a.lost().empty());
}

TEST(OutdoorProximity, ALostVehicleNotSensedWithinTheRangeIsForgotten) {
  OutdoorAgent a(config(kRange));
  hear_leader_sense(a, 1.0, {sensed(kOther, Vec3(3.0, 0.0, 0.0))});
  ASSERT_EQ(a.lost().count(kOther), 1u);
  hear_leader_sense(a, 0.1, {});  // its position is 3 m away, within the range: it is not there
  EXPECT_TRUE(a.lost().empty());
}

TEST(OutdoorProximity, ALostVehicleBeyondTheRangeIsKeptAtItsLastPosition) {
  OutdoorAgent a(config(kRange));
  const Vec3 far(2.0 * kRange, 0.0, -4.0);  // heard once, then silent: expires after T_msg
  a.step(own(kSelf, kSelfAt, 0),
         {entry(kLeader, TaskState::Lead, kLeaderAt, 0, 0), entry(kOther, TaskState::Flow, far, 0)}, {}, 0.0);
  for (std::uint64_t k = 1; k < periods(2.0 * a.config().params.T_msg); ++k)
    a.step(own(kSelf, kSelfAt, k), {entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)}, {}, double(k) * kTs);
  ASSERT_EQ(a.lost().count(kOther), 1u);  // out of the sensor's reach: the last known position stays
  EXPECT_EQ(a.lost().at(kOther).r_o, far);
}

TEST(OutdoorProximity, RangeZeroIgnoresWhatIsSensed) {
  OutdoorAgent with(config(0.0)), without(config(0.0));
  AgentOutput o1, o2;
  for (std::uint64_t k = 0; k < periods(12.0); ++k) {  // through INIT into FORM
    const std::vector<SwarmEntry> in{entry(kLeader, TaskState::Lead, kLeaderAt, k, 0)};
    o1 = with.step(own(kSelf, kSelfAt, k), in, {sensed(kOther, Vec3(1.0, 0.0, 0.0))}, double(k) * kTs);
    o2 = without.step(own(kSelf, kSelfAt, k), in, double(k) * kTs);
  }
  EXPECT_TRUE(with.lost().empty());
  EXPECT_EQ(o1.u_o, o2.u_o);
  EXPECT_EQ(o1.state, o2.state);
}

TEST(OutdoorProximity, ANegativeRangeIsRefusedByName) {
  try {
    OutdoorAgent a(config(-1.0));
    FAIL() << "a negative proximity_range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("proximity_range"), std::string::npos) << e.what();
  }
}

}  // namespace
