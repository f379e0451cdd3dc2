// Every way a scenario file can be wrong gives one clear ScenarioError naming the file, the key
// path, the 1-based line and the offending value; nothing is returned.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sc = swarmnav::scenario;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {
constexpr const char* kFile = "bad.yaml";

sc::ScenarioError load_error(const std::string& yaml) { return swarmnav::testing::load_error(yaml, kFile); }
}  // namespace

TEST(ScenarioErrors, MessageHasFileLineKeyAndValue) {
  const auto e = load_error("mode: outdoor\nchannel:\n  loss: 1.5\n");
  EXPECT_STREQ(e.what(), "bad.yaml:3: key 'channel.loss': must be in [0, 1) (got 1.5)");
}

TEST(ScenarioErrors, BadTopologyNamesFileKeyAndValue) {
  const auto e = load_error("mode: outdoor\ntransport:\n  topology: mesh\n");
  EXPECT_EQ(e.key(), "transport.topology");
  EXPECT_EQ(e.line(), 3);
  EXPECT_THAT(e.what(), HasSubstr("bad.yaml"));
  EXPECT_THAT(e.what(), HasSubstr("mesh"));
}

TEST(ScenarioErrors, UnknownTransportKeyIsNamed) {
  const auto e = load_error("mode: outdoor\ntransport:\n  topologie: p2p\n");
  EXPECT_EQ(e.key(), "transport.topologie");
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'topology'?"));
}

TEST(ScenarioErrors, UnknownKeySuggestsTheClosest) {
  const auto e = load_error("mode: outdoor\nchannel:\n  tau_comm: 0.1\n");
  EXPECT_EQ(e.key(), "channel.tau_comm");
  EXPECT_EQ(e.line(), 3);
  EXPECT_THAT(e.what(), HasSubstr("unknown key"));
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'tau_com'?"));
}

TEST(ScenarioErrors, UnknownKeyFarFromAnyGivesNoSuggestion) {
  const auto e = load_error("mode: outdoor\nbanana: 3\n");
  EXPECT_EQ(e.key(), "banana");
  EXPECT_THAT(e.what(), Not(HasSubstr("did you mean")));
}

TEST(ScenarioErrors, UnknownNestedKeyIsNamedWithItsPath) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  control:\n    p_v3: 0.5\n");
  EXPECT_EQ(e.key(), "outdoor.control.p_v3");
  EXPECT_EQ(e.line(), 4);
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'p_v"));
}

TEST(ScenarioErrors, DuplicateKeyIsRejected) {
  const auto e = load_error("mode: outdoor\nseed: 1\nseed: 2\n");
  EXPECT_EQ(e.key(), "seed");
  EXPECT_THAT(e.what(), HasSubstr("duplicate key"));
}

TEST(ScenarioErrors, MissingModeIsRequired) {
  const auto e = load_error("seed: 3\n");
  EXPECT_EQ(e.key(), "mode");
  EXPECT_THAT(e.what(), HasSubstr("missing required key"));
}

TEST(ScenarioErrors, EmptyFileMissesMode) {
  const auto e = load_error("");
  EXPECT_EQ(e.key(), "mode");
}

TEST(ScenarioErrors, MissingAgentHomeIsRequired) {
  const auto e = load_error("mode: outdoor\nagents:\n  list:\n    - {id: 1}\n");
  EXPECT_EQ(e.key(), "agents.list[0].home");
  EXPECT_EQ(e.line(), 4);
}

TEST(ScenarioErrors, MissingFaultTimeIsRequired) {
  const auto e = load_error("mode: outdoor\nfaults:\n  - {agent: 2}\n");
  EXPECT_EQ(e.key(), "faults[0].t");
}

TEST(ScenarioErrors, WrongTypeTextForNumber) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  d_r: five\n");
  EXPECT_EQ(e.key(), "outdoor.d_r");
  EXPECT_EQ(e.value(), "five");
  EXPECT_THAT(e.what(), HasSubstr("expected a number"));
}

TEST(ScenarioErrors, WrongTypeQuotedNumber) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  d_r: \"5\"\n");
  EXPECT_EQ(e.key(), "outdoor.d_r");
  EXPECT_THAT(e.what(), HasSubstr("quoted string"));
}

TEST(ScenarioErrors, WrongTypeListForNumber) {
  const auto e = load_error("mode: outdoor\nduration: [1, 2]\n");
  EXPECT_EQ(e.key(), "duration");
  EXPECT_THAT(e.what(), HasSubstr("got a list"));
}

TEST(ScenarioErrors, WrongTypeFractionalInteger) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 7.5\n");
  EXPECT_EQ(e.key(), "agents.count");
  EXPECT_EQ(e.value(), "7.5");
}

TEST(ScenarioErrors, WrongTypeNegativeSeed) {
  const auto e = load_error("mode: outdoor\nseed: -1\n");
  EXPECT_EQ(e.key(), "seed");
  EXPECT_THAT(e.what(), HasSubstr("non-negative integer"));
}

TEST(ScenarioErrors, WrongTypeSectionIsScalar) {
  const auto e = load_error("mode: outdoor\nchannel: 3\n");
  EXPECT_EQ(e.key(), "channel");
  EXPECT_THAT(e.what(), HasSubstr("mapping"));
}

TEST(ScenarioErrors, WrongPointLength) {
  const auto e = load_error("mode: outdoor\nwaypoints:\n  - [1, 2]\n");
  EXPECT_EQ(e.key(), "waypoints[0]");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioErrors, UnknownEnumValueSuggests) {
  const auto e = load_error("mode: outdor\n");
  EXPECT_EQ(e.key(), "mode");
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'outdoor'?"));
}

TEST(ScenarioErrors, NanIsRejected) {
  const auto e = load_error("mode: outdoor\nchannel:\n  tau_com: .nan\n");
  EXPECT_EQ(e.key(), "channel.tau_com");
  EXPECT_THAT(e.what(), HasSubstr("finite"));
}

TEST(ScenarioErrors, InfinityIsRejected) {
  const auto e = load_error("mode: outdoor\nduration: .inf\n");
  EXPECT_EQ(e.key(), "duration");
  EXPECT_THAT(e.what(), HasSubstr("finite"));
}

TEST(ScenarioErrors, NanInsideAPointIsRejected) {
  const auto e = load_error("mode: outdoor\nwaypoints:\n  - [1, .nan, -4]\n");
  EXPECT_EQ(e.key(), "waypoints[0][1]");
}

TEST(ScenarioErrors, NegativeDistanceIsRejected) {
  const auto e = load_error("mode: outdoor\nchannel:\n  d_com: -10\n");
  EXPECT_EQ(e.key(), "channel.d_com");
  EXPECT_EQ(e.value(), "-10");
  EXPECT_THAT(e.what(), HasSubstr("must be > 0"));
}

TEST(ScenarioErrors, NegativePeriodIsRejected) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  Ts: -0.1\n");
  EXPECT_EQ(e.key(), "outdoor.Ts");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioErrors, NegativeSpacingIsRejected) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 4\n  spacing: -1.5\n");
  EXPECT_EQ(e.key(), "agents.spacing");
  EXPECT_EQ(e.line(), 4);
}

TEST(ScenarioErrors, LossOfOneIsOutOfRange) {
  const auto e = load_error("mode: outdoor\nchannel:\n  loss: 1\n");
  EXPECT_EQ(e.key(), "channel.loss");
}

TEST(ScenarioErrors, PoleOutsideUnitIntervalIsOutOfRange) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  control:\n    p_v1: 1.2\n");
  EXPECT_EQ(e.key(), "outdoor.control.p_v1");
  EXPECT_EQ(e.line(), 4);
  EXPECT_THAT(e.what(), HasSubstr("in (0, 1)"));
}

TEST(ScenarioErrors, BurstLengthBelowOneIsOutOfRange) {
  const auto e = load_error("mode: outdoor\nchannel:\n  burst_length: 0.5\n");
  EXPECT_EQ(e.key(), "channel.burst_length");
}

TEST(ScenarioErrors, PhiDAboveInverseSqrt2IsOutOfRange) {
  const auto e = load_error("mode: indoor\nindoor:\n  phi_d: 0.75\n");
  EXPECT_EQ(e.key(), "indoor.phi_d");
}

TEST(ScenarioErrors, DuplicateAgentIdNamesTheSecondEntry) {
  const auto e =
      load_error("mode: outdoor\nagents:\n  list:\n    - {id: 1, home: [0, 0, -4]}\n    - {id: 1, home: [0, 3, -4]}\n");
  EXPECT_EQ(e.key(), "agents.list[1].id");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.value(), "1");
}

TEST(ScenarioErrors, AgentIdZeroIsReservedForTheSim) {
  const auto e = load_error("mode: outdoor\nagents:\n  list:\n    - {id: 0, home: [0, 0, -4]}\n");
  EXPECT_EQ(e.key(), "agents.list[0].id");
}

TEST(ScenarioErrors, LeaderNotAmongAgents) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 3\nleader: 9\n");
  EXPECT_EQ(e.key(), "leader");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.value(), "9");
}

TEST(ScenarioErrors, FaultNamingUnknownAgent) {
  const auto e = load_error("mode: outdoor\nfaults:\n  - {t: 10, agent: 42}\n");
  EXPECT_EQ(e.key(), "faults[0].agent");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.value(), "42");
}

TEST(ScenarioErrors, FaultAfterTheTimeLimit) {
  const auto e = load_error("mode: outdoor\nduration: 100\nfaults:\n  - {t: 200, agent: 2}\n");
  EXPECT_EQ(e.key(), "faults[0].t");
}

TEST(ScenarioErrors, UnknownFaultKind) {
  const auto e = load_error("mode: outdoor\nfaults:\n  - {t: 1, agent: 2, kind: explode}\n");
  EXPECT_EQ(e.key(), "faults[0].kind");
}

TEST(ScenarioErrors, OutdoorCollisionDistanceMustExceedDiameter) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  d_c: 0.5\n");
  EXPECT_EQ(e.key(), "outdoor.d_c");
  EXPECT_THAT(e.what(), HasSubstr("outdoor.d_q"));
  EXPECT_THAT(e.what(), HasSubstr("d_q < d_c < d_r"));
}

TEST(ScenarioErrors, OutdoorFormationSpacingMustExceedCollisionDistance) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  d_r: 1.0\n");
  EXPECT_EQ(e.key(), "outdoor.d_r");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioErrors, SlowVelocityPoleBelowFastPole) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  control:\n    p_v1: 0.8\n    p_v2: 0.3\n");
  EXPECT_EQ(e.key(), "outdoor.control.p_v2");
}

TEST(ScenarioErrors, LimiterGainAboveStabilityBound) {
  const auto e = load_error("mode: outdoor\noutdoor:\n  control:\n    K_lim: 25\n");
  EXPECT_EQ(e.key(), "outdoor.control.K_lim");
}

TEST(ScenarioErrors, IndoorNeighbourDistanceAboveSensingRange) {
  const auto e = load_error("mode: indoor\nindoor:\n  d_n: 2.5\n");
  EXPECT_EQ(e.key(), "indoor.d_n");
  EXPECT_THAT(e.what(), HasSubstr("d_c < d_n < d_s"));
}

TEST(ScenarioErrors, IndoorNeighbourDistanceBelowCollisionDistance) {
  const auto e = load_error("mode: indoor\nindoor:\n  d_n: 0.2\n  l_n: 0.1\n");
  EXPECT_EQ(e.key(), "indoor.d_n");
}

TEST(ScenarioErrors, IndoorSaturationMustStayBelowMaximumInput) {
  const auto e = load_error("mode: indoor\nindoor:\n  u_sat: 0.03\n");
  EXPECT_EQ(e.key(), "indoor.u_sat");
}

TEST(ScenarioErrors, CrossFieldErrorOnDefaultKeyFallsBackToSectionLine) {
  // d_s is not in the file: the error is about d_n, which is.
  const auto e = load_error("mode: indoor\nseed: 4\nindoor:\n  d_s: 0.9\n");
  EXPECT_EQ(e.key(), "indoor.d_n");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioErrors, ExplicitHomesConflictWithRandomInit) {
  const auto e =
      load_error("mode: indoor\nrandom_init:\n  enabled: true\nagents:\n  list:\n    - {id: 1, home: [0, 0]}\n");
  EXPECT_EQ(e.key(), "agents.list");
}

TEST(ScenarioErrors, RandomInitIsIndoorOnly) {
  const auto e = load_error("mode: outdoor\nrandom_init:\n  enabled: true\n");
  EXPECT_EQ(e.key(), "random_init.enabled");
}

TEST(ScenarioErrors, AgentCountDisagreesWithRandomInitCount) {
  const auto e = load_error("mode: indoor\nagents:\n  count: 10\nrandom_init:\n  count: 12\n");
  EXPECT_EQ(e.key(), "agents.count");
}

TEST(ScenarioErrors, OutdoorMapIsRejected) {
  const auto e = load_error("mode: outdoor\nmap:\n  segments: [[0, 0, 1, 1]]\n");
  EXPECT_EQ(e.key(), "map.segments");
}

TEST(ScenarioErrors, PolygonNeedsThreeVertices) {
  const auto e = load_error("mode: indoor\nmap:\n  builtin: corridor_straight\n  polygons:\n    - [[0, 0], [1, 1]]\n");
  EXPECT_EQ(e.key(), "map.polygons[0]");
  EXPECT_EQ(e.line(), 5);
}

TEST(ScenarioErrors, IndoorWithoutMapOrPathIsRejected) {
  const auto e = load_error("mode: indoor\nmap:\n  segments: [[0, 0, 1, 0]]\nrandom_init:\n  area: [0, 0, 1, 1]\n");
  EXPECT_EQ(e.key(), "waypoints");
}

TEST(ScenarioErrors, IndoorHomeWithAltitudeIsRejected) {
  const auto e =
      load_error("mode: indoor\nagents:\n  list:\n    - {id: 1, home: [0, 0]}\n    - {id: 2, home: [0, 1, -1]}\n");
  EXPECT_EQ(e.key(), "agents.list[1].home");
}

TEST(ScenarioErrors, OverlappingOutdoorHomesAreRejected) {
  const auto e = load_error("mode: outdoor\nagents:\n  count: 3\n  spacing: 0.2\n");
  EXPECT_EQ(e.key(), "agents.spacing");
}

TEST(ScenarioErrors, YamlSyntaxErrorHasItsLine) {
  const auto e = load_error("mode: outdoor\nchannel:\n  loss: [0.1\n");
  EXPECT_GT(e.line(), 0);
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
}

TEST(ScenarioErrors, MissingFileIsReported) {
  try {
    sc::load_scenario_file("/nonexistent/dir/none.yaml");
    FAIL() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/none.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("cannot read"));
  }
}

TEST(ScenarioValidate, BuiltScenarioErrorNamesKeyWithoutLine) {
  auto s = sc::default_outdoor_scenario();
  s.channel.loss = std::numeric_limits<double>::quiet_NaN();
  try {
    sc::validate(s);
    FAIL() << "no error";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(e.key(), "channel.loss");
    EXPECT_EQ(e.line(), 0);
    EXPECT_THAT(e.what(), HasSubstr("<built-in default>: key 'channel.loss'"));
  }
}

TEST(ScenarioValidate, BuiltScenarioDuplicateIdIsRejected) {
  auto s = sc::default_outdoor_scenario();
  s.agents[3].id = s.agents[2].id;
  EXPECT_THROW(sc::validate(s), sc::ScenarioError);
}

TEST(ScenarioValidate, DefaultsAreValid) {
  EXPECT_NO_THROW(sc::validate(sc::default_outdoor_scenario()));
  EXPECT_NO_THROW(sc::validate(sc::default_indoor_corridor("L", 0.5, 30, 3)));
}

TEST(ScenarioErrors, MapTheWorldCannotBuildIsRejected) {
  // corridor_L needs length > width + 1 m (sim::corridor_L).
  const auto e = load_error("mode: indoor\nmap:\n  builtin: corridor_L\n  width: 0.9\n  length: 1.5\n");
  EXPECT_EQ(e.key(), "map.length");
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(e.what(), HasSubstr("cannot be built"));
}

TEST(ScenarioErrors, IndoorSwarmNeedsAFollower) {
  const auto e = load_error("mode: indoor\nagents:\n  count: 1\n");
  EXPECT_EQ(e.key(), "agents.count");
}
