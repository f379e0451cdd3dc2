// The default outdoor mission (4.5.2) flown by the rigid-body quadrotor (vehicle: quadrotor) with
// the exact state completes and meets the numbers of Figs 4.21-4.24 the point mass meets: the inner
// loop the thesis assumes (3.2.1-3.2.2) is good enough for the design model's controllers.
// With sigma = 0.1 (scenarios/outdoor_quadrotor_noise.yaml, Fig. 3.16's noise) it completes with the
// default inner loop, which takes its references from (3.19) inverted; with the small-angle
// references of (3.20) it does not (docs/FIDELITY.md "Vehicle: rigid-body quadrotor").
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {
using namespace swarmnav;

constexpr double kDr = 5.0;                // m, formation spacing d_r (Table 4.3)
constexpr double kMeanNeighbourTol = 0.3;  // m, Fig 4.21: "5 m"
constexpr double kNeighbourMin = 4.2;      // m, Fig 4.21
constexpr double kNeighbourMax = 5.8;      // m, Fig 4.21
constexpr double kMaxMeanTracking = 0.8;   // m, Fig 4.24
constexpr double kDq = 0.55;               // m, quadrotor diameter (Table 4.3), Fig 4.22

const nlohmann::json& quadrotor_summary() {
  static const nlohmann::json s = [] {
    auto sc = scenario::default_outdoor_scenario(8);
    sc.vehicle = sim::Vehicle::Quadrotor;
    return tools::run_outdoor_inproc(sc, {}).summary;
  }();
  return s;
}

TEST(QuadrotorMission, Completes) {
  const auto& s = quadrotor_summary();
  EXPECT_TRUE(s["formation_reached"].get<bool>());
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(2);
}

TEST(QuadrotorMission, FlowFiguresMeetTheThesisBands) {
  const auto& f = quadrotor_summary()["flow"];
  EXPECT_NEAR(f["neighbour_distance"]["mean"].get<double>(), kDr, kMeanNeighbourTol);
  EXPECT_GE(f["neighbour_distance"]["min"].get<double>(), kNeighbourMin);
  EXPECT_LE(f["neighbour_distance"]["max"].get<double>(), kNeighbourMax);
  EXPECT_LT(f["tracking_error"]["mean"].get<double>(), kMaxMeanTracking);
}

TEST(QuadrotorMission, NoTwoAgentsEverCloserThanTheirDiameter) {
  EXPECT_GT(quadrotor_summary()["min_distance"]["overall"].get<double>(), kDq);
}

nlohmann::json noisy_summary(sim::QuadrotorParams::References refs) {
  auto sc = scenario::load_scenario_file(std::string(SWARMNAV_SOURCE_DIR) + "/scenarios/outdoor_quadrotor_noise.yaml");
  sc.quadrotor.references = refs;
  return tools::run_outdoor_inproc(sc, {}).summary;
}

TEST(QuadrotorMission, CompletesWithNoisyEstimates) {
  const auto s = noisy_summary(sim::QuadrotorParams::References::Exact);
  EXPECT_TRUE(s["success"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["flow"]["tracking_error"]["mean"].get<double>(), kMaxMeanTracking);
  EXPECT_LE(s["flow"]["neighbour_distance"]["max"].get<double>(), kNeighbourMax);
}

TEST(QuadrotorMission, SmallAngleThrustMissesTheFormationWithNoisyEstimates) {
  // (3.20)'s T = m (g - u_z) loses height at every noisy tilt; follower 8 is not in FLOW within T_for.
  const auto s = noisy_summary(sim::QuadrotorParams::References::SmallAngle);
  EXPECT_FALSE(s["formation_reached"].get<bool>()) << s.dump(2);
}

}  // namespace
