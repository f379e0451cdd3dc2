// World3D: ZOH double integrator (3.21-3.22) with per-axis clamp, dead agents hover or land.
#include "swarmnav/sim/world3d.hpp"

#include "swarmnav/sim/worker_pool.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace {
using namespace swarmnav::sim;

constexpr double kTs = 0.1;
constexpr double kUmax = 2.0;

TEST(World3D, RejectsBadConstruction) {
  EXPECT_THROW(World3D({1, 2}, {Vec3::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(World3D({1, 1}, {Vec3::Zero(), Vec3::Ones()}, {}), std::invalid_argument);
  World3DParams p;
  p.Ts = 0.0;
  EXPECT_THROW(World3D({1}, {Vec3::Zero()}, p), std::invalid_argument);
}

TEST(World3D, ConstantInputMatchesContinuousDoubleIntegrator) {
  // ZOH is exact for a double integrator: r(t) = r0 + v0 t + u t^2 / 2 at the sampling instants.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 u(d(rng), d(rng), d(rng));
    World3D w({1}, {Vec3(1.0, 2.0, -4.0)}, {kTs, kUmax, 0.5, 0.0});
    constexpr int kSteps = 37;
    for (int k = 0; k < kSteps; ++k) w.step({u});
    const double t = kSteps * kTs;
    const Vec3 expected = Vec3(1.0, 2.0, -4.0) + 0.5 * u * t * t;
    EXPECT_NEAR((w.bodies()[0].r_o - expected).norm(), 0.0, 1e-9);
    EXPECT_NEAR((w.bodies()[0].v_o - u * t).norm(), 0.0, 1e-12);
  }
}

TEST(World3D, ClampsEachAxisToUmax) {
  World3D w({1}, {Vec3::Zero()}, {kTs, kUmax, 0.5, 0.0});
  w.step({Vec3(10.0, -10.0, 0.5)});
  EXPECT_EQ(w.bodies()[0].u_o, Vec3(kUmax, -kUmax, 0.5));
}

TEST(World3D, NonFiniteCommandCountsAsZero) {
  World3D w({1}, {Vec3::Zero()}, {kTs, kUmax, 0.5, 0.0});
  w.step({Vec3(std::nan(""), 1.0, INFINITY)});
  EXPECT_EQ(w.bodies()[0].u_o, Vec3(0.0, 1.0, 0.0));
}

TEST(World3D, DeadAgentHoversInPlace) {
  World3D w({1}, {Vec3::Zero()}, {kTs, kUmax, 0.5, 0.0}, DeadBehaviour::Hover);
  w.step({Vec3(1.0, 0.0, 0.0)});
  w.kill(0);
  const Vec3 r = w.bodies()[0].r_o;
  for (int k = 0; k < 10; ++k) w.step({Vec3(1.0, 1.0, 1.0)});
  EXPECT_EQ(w.bodies()[0].r_o, r);
  EXPECT_EQ(w.bodies()[0].v_o, Vec3::Zero());
}

TEST(World3D, DeadAgentLandsOnTheGround) {
  constexpr double kLand = 0.5;
  World3D w({1}, {Vec3(3.0, 4.0, -4.0)}, {kTs, kUmax, kLand, 0.0}, DeadBehaviour::Land);
  w.kill(0);
  int k = 0;
  for (; k < 1000 && !w.bodies()[0].landed; ++k) w.step({Vec3::Zero()});
  EXPECT_NEAR(double(k) * kTs, 4.0 / kLand, kTs + 1e-9);
  EXPECT_EQ(w.bodies()[0].r_o, Vec3(3.0, 4.0, 0.0));
}

}  // namespace

// The vehicles integrated in chunks on 2 threads give the same bits as one thread: each body is
// integrated on its own (World3D::step with a ParallelFor).
TEST(World3D, QuadrotorsSplitOverThreadsEqualSerialBitForBit) {
  constexpr std::size_t kBodies = 40;  // above the parallel threshold, several chunks per thread
  constexpr int kTicks = 20;
  constexpr int kThreads = 2;
  std::vector<AgentId> ids;
  std::vector<Vec3> homes;
  for (std::size_t i = 0; i < kBodies; ++i) {
    ids.push_back(static_cast<AgentId>(i + 1));
    homes.emplace_back(3.0 * static_cast<double>(i), 0.0, -5.0);
  }
  VehicleParams v;
  v.kind = Vehicle::Quadrotor;
  World3D serial(ids, homes, {}, DeadBehaviour::Hover, v), split(ids, homes, {}, DeadBehaviour::Hover, v);
  WorkerPool pool(kThreads);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> cmd(-kUmax, kUmax);
  for (int k = 0; k < kTicks; ++k) {
    std::vector<Vec3> u(kBodies);
    for (auto& x : u) x = Vec3(cmd(rng), cmd(rng), cmd(rng));
    serial.step(u);
    split.step(u, &pool);
  }
  for (std::size_t i = 0; i < kBodies; ++i) {
    const QuadrotorState& a = serial.quadrotor(i)->state();
    const QuadrotorState& b = split.quadrotor(i)->state();
    EXPECT_EQ(a.r_o, b.r_o) << "body " << i;
    EXPECT_EQ(a.v_o, b.v_o) << "body " << i;
    EXPECT_EQ(a.q_ob.coeffs(), b.q_ob.coeffs()) << "body " << i;
    EXPECT_EQ(a.w_b, b.w_b) << "body " << i;
    EXPECT_EQ(a.rotor, b.rotor) << "body " << i;
    EXPECT_NE(a.r_o, homes[i]) << "body " << i << " did not move";
  }
}
