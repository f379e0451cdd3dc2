// The vehicle (`vehicle`, `quadrotor`) and estimate-noise (`noise`) keys: defaults, parsing,
// round trip, the mission they give, and the errors they raise.
#include "../support/scenario_error.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace sc = swarmnav::scenario;
namespace sim = swarmnav::sim;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {
constexpr const char* kFile = "v.yaml";

sc::ScenarioError load_error(const std::string& yaml) { return swarmnav::testing::load_error(yaml, kFile); }

TEST(ScenarioVehicle, DefaultsAreThePointMassAndTheTrueState) {
  const auto s = sc::load_scenario_text("mode: outdoor\n", kFile);
  EXPECT_EQ(s.vehicle, sim::Vehicle::Point);
  EXPECT_FALSE(s.noise.active());
}

TEST(ScenarioVehicle, DefaultScenarioAsRunHasNoVehicleOrNoiseSection) {
  // Keeps the scenario.yaml of runs with default keys byte for byte as before the keys existed.
  const std::string y = sc::to_yaml(sc::default_outdoor_scenario(8));
  EXPECT_THAT(y, Not(HasSubstr("vehicle:")));
  EXPECT_THAT(y, Not(HasSubstr("noise:")));
}

TEST(ScenarioVehicle, QuadrotorKeysAndNoiseAsNumberOrPerAxis) {
  const auto s = sc::load_scenario_text(
      "mode: outdoor\nvehicle: quadrotor\nquadrotor:\n  mass: 1.2\n  tau_motor: 0\n"
      "noise:\n  position:\n    sigma: 0.1\n    bias: [0.5, 0, -0.5]\n  velocity:\n    scale: [0, 0.01, 0]\n",
      kFile);
  EXPECT_EQ(s.vehicle, sim::Vehicle::Quadrotor);
  EXPECT_EQ(s.quadrotor.mass, 1.2);
  EXPECT_EQ(s.quadrotor.tau_motor, 0.0);
  EXPECT_EQ(s.noise.position.sigma, sim::Vec3::Constant(0.1));
  EXPECT_EQ(s.noise.position.bias, sim::Vec3(0.5, 0.0, -0.5));
  EXPECT_EQ(s.noise.velocity.scale, sim::Vec3(0.0, 0.01, 0.0));
  const auto m = sc::mission_config(s);
  EXPECT_EQ(m.vehicle.kind, sim::Vehicle::Quadrotor);
  EXPECT_EQ(m.vehicle.quadrotor.mass, 1.2);
  EXPECT_EQ(m.noise.position.bias, s.noise.position.bias);
}

TEST(ScenarioVehicle, QuadrotorAndNoiseRoundTrip) {
  auto s = sc::default_outdoor_scenario(8);
  s.vehicle = sim::Vehicle::Quadrotor;
  s.quadrotor.K_att = 7.5;
  s.noise.velocity.sigma = sim::Vec3(0.1, 0.2, 0.3);
  s.noise.position.scale = sim::Vec3(-0.01, 0.0, 0.02);
  const auto back = sc::load_scenario_text(sc::to_yaml(s), "<as run>");
  EXPECT_TRUE(back == s);
  auto other = s;
  other.noise.velocity.sigma.z() = 0.31;
  EXPECT_FALSE(other == s);
}

TEST(ScenarioVehicle, ReferencesDefaultToExactAndSmallAngleRoundTrips) {
  using R = sim::QuadrotorParams::References;
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\nvehicle: quadrotor\n", kFile).quadrotor.references, R::Exact);
  const auto s =
      sc::load_scenario_text("mode: outdoor\nvehicle: quadrotor\nquadrotor: {references: small_angle}\n", kFile);
  EXPECT_EQ(s.quadrotor.references, R::SmallAngle);
  const std::string yaml = sc::to_yaml(s);
  EXPECT_THAT(yaml, HasSubstr("  references: small_angle"));
  EXPECT_EQ(sc::load_scenario_text(yaml, kFile), s);
}

TEST(ScenarioVehicle, BadReferencesNameTheKey) {
  const auto e = load_error("mode: outdoor\nvehicle: quadrotor\nquadrotor:\n  references: tiny\n");
  EXPECT_EQ(e.key(), "quadrotor.references");
  EXPECT_THAT(e.what(), HasSubstr("tiny"));
}

TEST(ScenarioVehicle, UnknownVehicleIsAnErrorNamingTheKey) {
  const auto e = load_error("mode: outdoor\nvehicle: helicopter\n");
  EXPECT_THAT(e.what(), HasSubstr("v.yaml:2: key 'vehicle'"));
  EXPECT_THAT(e.what(), HasSubstr("helicopter"));
}

TEST(ScenarioVehicle, NegativeSigmaIsAnError) {
  const auto e = load_error("mode: outdoor\nnoise:\n  velocity:\n    sigma: [0.1, -0.1, 0]\n");
  EXPECT_THAT(e.what(), HasSubstr("key 'noise.velocity.sigma'"));
}

TEST(ScenarioVehicle, NoiseIndoorsIsAnError) {
  const auto e = load_error("mode: indoor\nnoise:\n  position:\n    sigma: 0.1\n");
  EXPECT_THAT(e.what(), HasSubstr("outdoor only"));
}

TEST(ScenarioVehicle, UsatAboveTheQuadrotorUmaxIsAnError) {
  // tilt_max 5 deg: T_max/m sin(5 deg) = 1.69 m/s² < u_sat = 2 (3.26).
  const auto e = load_error("mode: outdoor\nvehicle: quadrotor\nquadrotor:\n  tilt_max_deg: 5\n");
  EXPECT_THAT(e.what(), HasSubstr("key 'outdoor.u_sat'"));
}

TEST(ScenarioVehicle, SubStepMustDivideTs) {
  const auto e = load_error("mode: outdoor\nvehicle: quadrotor\nquadrotor:\n  h: 0.003\n");
  EXPECT_THAT(e.what(), HasSubstr("key 'quadrotor.h'"));
}

TEST(ScenarioVehicle, RotorMaxBelowHoverIsAnError) {
  const auto e = load_error("mode: outdoor\nvehicle: quadrotor\nquadrotor:\n  rotor_max: 500\n");
  EXPECT_THAT(e.what(), HasSubstr("key 'quadrotor.rotor_max'"));
}

}  // namespace
