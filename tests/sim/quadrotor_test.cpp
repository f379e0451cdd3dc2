// Quadrotor: the rigid body of thesis 3.1 (3.4-3.16) with its inner attitude loop, checked
// against what the thesis' design model (3.17-3.22) assumes of it.
#include "swarmnav/sim/quadrotor.hpp"
#include "swarmnav/sim/world3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace {
using namespace swarmnav::sim;

constexpr double kTs = 0.1;    // s, Table 4.3
constexpr double kUsat = 2.0;  // m/s², Table 4.3

Eigen::Matrix3d R_of(const QuadrotorState& x) { return x.q_ob.toRotationMatrix(); }

TEST(Quadrotor, HoverIsAnEquilibrium) {
  // At rest with u = 0: the references ask T = m g, the mixer gives the hover speed, nothing moves.
  constexpr double kDrift = 1e-9;  // m and m/s over 10 s
  const Vec3 home(1.0, 2.0, -4.0);
  Quadrotor q(QuadrotorParams{}, kTs, home);
  for (int k = 0; k < 100; ++k) q.step(Vec3::Zero());
  EXPECT_LT((q.state().r_o - home).norm(), kDrift);
  EXPECT_LT(q.state().v_o.norm(), kDrift);
  EXPECT_NEAR(q.state().rotor[0], q.hover_rotor_speed(), 1e-6);
}

TEST(Quadrotor, SmallAngleStepFollowsTheZohModelWithTheInnerLoopLag) {
  // u = 0.5 m/s² on x (tilt 2.9 deg). (3.21)-(3.22) give v = u t, r = u t^2 / 2. The inner loop
  // delays the response: after kSettle the acceleration equals u within kAccTol, the velocity
  // trails u t by at most u kLag, the position by at most u kLag t; vertically the body moves by
  // less than what the small-angle thrust of (3.20) would lose, g (1 - cos theta) <= u^2 / (2 g)
  // (kVert covers it).
  constexpr double kU = 0.5;
  constexpr double kSettle = 1.0;   // s
  constexpr double kAccTol = 0.02;  // relative
  constexpr double kLag = 0.25;     // s
  constexpr int kTicks = 50;
  Quadrotor q(QuadrotorParams{}, kTs, Vec3::Zero());
  Vec3 v_prev = Vec3::Zero();
  for (int k = 1; k <= kTicks; ++k) {
    q.step(Vec3(kU, 0.0, 0.0));
    const double t = k * kTs;
    const auto& x = q.state();
    const double v_zoh = kU * t, r_zoh = 0.5 * kU * t * t;  // (3.22), (3.21)
    EXPECT_LE(x.v_o.x(), v_zoh + 1e-12);
    EXPECT_GE(x.v_o.x(), v_zoh - kU * kLag) << t;
    EXPECT_GE(x.r_o.x(), r_zoh - kU * kLag * t) << t;
    EXPECT_LT(std::abs(x.r_o.y()), 1e-9) << t;
    const double kVert = 1.2 * 0.5 * (kU * kU / (2.0 * kGravity)) * t * t;
    EXPECT_LE(std::abs(x.r_o.z()), kVert) << t;
    if (t > kSettle) {
      EXPECT_NEAR((x.v_o.x() - v_prev.x()) / kTs, kU, kAccTol * kU) << t;
    }
    v_prev = x.v_o;
  }
}

// A held step of u = u_sat on x for kSteps ticks from hover, with the given inner-loop references.
QuadrotorState step_at_usat(QuadrotorParams::References refs, int ticks, double* a_final) {
  QuadrotorParams p;
  p.references = refs;
  Quadrotor q(p, kTs, Vec3::Zero());
  double v_prev = 0.0;
  for (int k = 0; k < ticks; ++k) {
    q.step(Vec3(kUsat, 0.0, 0.0));
    *a_final = (q.state().v_o.x() - v_prev) / kTs;
    v_prev = q.state().v_o.x();
  }
  return q.state();
}

TEST(Quadrotor, ExactReferencesKeepTheAltitudeAndGiveU) {
  // (3.19) inverted: T = m |g z_o - u|, so the vertical thrust stays m g at any tilt; only the
  // inner loop's lag (the thrust rises before the body has tilted) moves the body, by < kRise.
  constexpr int kTicks = 50;        // 5 s
  constexpr double kRise = 0.2;     // m
  constexpr double kAccTol = 1e-3;  // relative
  double a = 0.0;
  const auto x = step_at_usat(QuadrotorParams::References::Exact, kTicks, &a);
  EXPECT_LT(std::abs(x.r_o.z()), kRise);
  EXPECT_NEAR(a, kUsat, kAccTol * kUsat);
}

TEST(Quadrotor, SmallAngleReferencesSinkByTheTiltLoss) {
  // (3.20): T = m g at theta = u / g, so the body loses g (1 - cos theta) vertically and gains
  // g sin theta < u horizontally; the sink after t is that times t^2 / 2, less the inner loop's lag.
  constexpr int kTicks = 50;
  constexpr double kLagShare = 0.8;  // the lag keeps at least this share of the sink
  const double t = kTicks * kTs, theta = kUsat / kGravity;
  const double sink = kGravity * (1.0 - std::cos(theta)) * t * t / 2.0;
  double a = 0.0;
  const auto x = step_at_usat(QuadrotorParams::References::SmallAngle, kTicks, &a);
  EXPECT_GT(x.r_o.z(), kLagShare * sink);  // NED: down is +z
  EXPECT_LE(x.r_o.z(), sink);
  EXPECT_NEAR(a, kGravity * std::sin(theta), 1e-3 * kUsat);
}

TEST(Quadrotor, TiltAndThrustSaturationKeepTheAccelerationBelowUmax) {
  // (3.22) assumes |u| <= u_max: a command far beyond it on every axis gives at most
  // T_max/m sin(acos(cos² tilt_max)) horizontally (both tilts at their limit) and T_max/m - g
  // upward, and u_sat < u_max (3.26).
  constexpr double kHuge = 50.0;  // m/s²
  constexpr int kTicks = 40;
  Quadrotor q(QuadrotorParams{}, kTs, Vec3::Zero());
  EXPECT_GT(q.u_max_horizontal(), kUsat);
  EXPECT_GT(q.u_max_up(), kUsat);
  Vec3 v_prev = Vec3::Zero();
  for (int k = 0; k < kTicks; ++k) {
    q.step(Vec3(kHuge, -kHuge, -kHuge));
    const Vec3 a = (q.state().v_o - v_prev) / kTs;
    v_prev = q.state().v_o;
    EXPECT_LE(a.head<2>().norm(), q.u_max_horizontal()) << k;
    EXPECT_LE(-a.z(), q.u_max_up()) << k;
  }
}

TEST(Quadrotor, DownwardSaturationIsFreeFallAtMost) {
  // u_z far down: the thrust reference clamps at T_min = 0, so the body falls at most at g.
  constexpr int kTicks = 10;
  Quadrotor q(QuadrotorParams{}, kTs, Vec3::Zero());
  Vec3 v_prev = Vec3::Zero();
  for (int k = 0; k < kTicks; ++k) {
    q.step(Vec3(0.0, 0.0, 50.0));
    const Vec3 a = (q.state().v_o - v_prev) / kTs;
    v_prev = q.state().v_o;
    EXPECT_LE(a.z(), kGravity + 1e-9) << k;
  }
}

TEST(Quadrotor, RotationStaysOnSO3) {
  // A minute of commands switching every second between saturated directions: R^T R = I and
  // det R = 1 to rounding (the quaternion is renormalised at every sub-step).
  constexpr double kTol = 1e-13;
  Quadrotor q(QuadrotorParams{}, kTs, Vec3::Zero());
  for (int k = 0; k < 600; ++k) {
    const double s = (k / 10) % 2 == 0 ? 1.0 : -1.0;
    q.step(Vec3(3.0 * s, -2.0 * s, 1.0 * s));
    const Eigen::Matrix3d R = R_of(q.state());
    ASSERT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kTol) << k;
    ASSERT_NEAR(R.determinant(), 1.0, kTol) << k;
  }
}

TEST(Quadrotor, RotorsOffConserveEnergyAndAngularMomentum) {
  // No rotor force or moment: free fall (E = m v^2/2 - m g z constant, NED z down) and a
  // torque-free tumbling body (J w^2/2 and the world-frame momentum R J w constant) (3.4-3.7).
  constexpr double kRelTol = 1e-9;
  constexpr double kDt = 1e-3;
  constexpr int kSteps = 3000;
  QuadrotorParams p;
  p.tau_motor = 0.0;
  p.J_yy = 0.0095;  // three distinct moments: the intermediate axis tumbles
  QuadrotorState x;
  x.v_o = Vec3(1.0, 2.0, -3.0);
  x.w_b = Vec3(0.3, 4.0, 0.2);
  const Vec3 Jd(p.J_xx, p.J_yy, p.J_zz);
  const auto energy = [&](const QuadrotorState& s) {
    return 0.5 * p.mass * s.v_o.squaredNorm() - p.mass * kGravity * s.r_o.z();
  };
  const auto spin = [&](const QuadrotorState& s) { return 0.5 * s.w_b.dot(Jd.cwiseProduct(s.w_b)); };
  const auto momentum = [&](const QuadrotorState& s) -> Vec3 { return R_of(s) * Jd.cwiseProduct(s.w_b); };
  const double E0 = energy(x), K0 = spin(x);
  const Vec3 L0 = momentum(x);
  for (int k = 0; k < kSteps; ++k) x = Quadrotor::rk4(p, x, Eigen::Vector4d::Zero(), kDt);
  EXPECT_NEAR(energy(x), E0, kRelTol * std::abs(E0));
  EXPECT_NEAR(spin(x), K0, kRelTol * K0);
  EXPECT_LT((momentum(x) - L0).norm(), kRelTol * L0.norm());
  EXPECT_GT((x.w_b - Vec3(0.3, 4.0, 0.2)).norm(), 0.1);  // it did tumble: the test is not vacuous
}

TEST(Quadrotor, InstantRotorsWhenTheMotorLagIsZero) {
  // tau_motor = 0 is the thesis' assumption (3.1.5): the rotor state is the command itself.
  QuadrotorParams p;
  p.tau_motor = 0.0;
  const Eigen::Vector4d cmd(600.0, 610.0, 620.0, 630.0);
  const QuadrotorState y = Quadrotor::rk4(p, QuadrotorState{}, cmd, 1e-3);
  EXPECT_EQ(y.rotor, cmd);
}

TEST(Quadrotor, RejectsBadParametersNamingTheField) {
  QuadrotorParams p;
  p.mass = 0.0;
  try {
    Quadrotor q(p, kTs, Vec3::Zero());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  QuadrotorParams h;
  h.h = 0.003;  // 0.1 / 0.003 is not an integer
  EXPECT_THROW(Quadrotor(h, kTs, Vec3::Zero()), std::invalid_argument);
}

TEST(World3DQuadrotor, HoversAtTheHomesAndMovesWithTheCommand) {
  VehicleParams v;
  v.kind = Vehicle::Quadrotor;
  World3D w({1, 2}, {Vec3(0.0, 0.0, -4.0), Vec3(0.0, 1.5, -4.0)}, {kTs, kUsat, 0.5, 0.0}, DeadBehaviour::Hover, v);
  ASSERT_NE(w.quadrotor(0), nullptr);
  for (int k = 0; k < 20; ++k) w.step({Vec3(1.0, 0.0, 0.0), Vec3::Zero()});
  EXPECT_GT(w.bodies()[0].r_o.x(), 0.5);
  EXPECT_LT((w.bodies()[1].r_o - Vec3(0.0, 1.5, -4.0)).norm(), 1e-9);
  EXPECT_EQ(w.bodies()[0].r_o, w.quadrotor(0)->state().r_o);
}

TEST(World3DQuadrotor, PointVehicleHasNoRigidBody) {
  World3D w({1}, {Vec3::Zero()}, {kTs, kUsat, 0.5, 0.0});
  EXPECT_EQ(w.quadrotor(0), nullptr);
  EXPECT_EQ(w.vehicle(), Vehicle::Point);
}

}  // namespace
