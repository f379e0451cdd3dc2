// Gain synthesis (3.28, 3.36-3.40) and the per-axis laws (3.23-3.26, 3.29-3.32, 3.41-3.45).
#include "swarmnav/agent/control.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace swarmnav::agent;

constexpr double kTs = 0.1;  // s, thesis sampling period
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// x rounded to `digits` significant figures.
double round_sig(double x, int digits) {
  if (x == 0.0) return 0.0;
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
  return std::round(x * scale) / scale;
}

// ---- thesis gains ---------------------------------------------------------------------------

TEST(ControlGains, VelocityGainsMatchThesisToTwoSignificantFigures) {
  constexpr double kP1 = 0.30, kP2 = 0.80, kKW = 0.5;
  const VelocityGains g = synthesize_velocity_gains(kTs, kP1, kP2, kKW);
  EXPECT_DOUBLE_EQ(round_sig(g.K_P, 2), 9.0);
  EXPECT_DOUBLE_EQ(round_sig(g.K_I, 2), 1.4);
  EXPECT_DOUBLE_EQ(round_sig(g.K_F, 2), 7.0);
  EXPECT_DOUBLE_EQ(g.K_W, kKW);
}

TEST(ControlGains, PositionGainsMatchThesisToTwoSignificantFigures) {
  constexpr double kOmega = 0.23, kXi = 0.71, kKW = 50.0;
  const PositionGains g = synthesize_position_gains(kTs, kOmega, kXi, kKW);
  EXPECT_DOUBLE_EQ(round_sig(g.K_P, 2), 0.10);
  EXPECT_DOUBLE_EQ(round_sig(g.K_I, 2), 0.00084);
  EXPECT_DOUBLE_EQ(round_sig(g.K_D, 2), 0.48);
  EXPECT_DOUBLE_EQ(round_sig(g.K_F, 2), 0.052);
  EXPECT_DOUBLE_EQ(g.K_W, kKW);
}

TEST(ControlGains, TrackerGainsMatchThesisToTwoSignificantFigures) {
  constexpr double kOmega = 1.5, kXi = 0.71, kKW = 5.0;
  const TrackerGains g = synthesize_tracker_gains(kTs, kOmega, kXi, kKW);
  EXPECT_DOUBLE_EQ(round_sig(g.K_P, 2), 4.1);
  EXPECT_DOUBLE_EQ(round_sig(g.K_I, 2), 0.20);
  EXPECT_DOUBLE_EQ(round_sig(g.K_D, 2), 2.9);
  EXPECT_DOUBLE_EQ(g.K_W, kKW);
}

TEST(ControlGains, DefaultTuningGivesTheThesisGainsAndLimiter) {
  const ControlTuning tuning{};
  const ControlGains g = synthesize_gains(tuning, kTs);
  const VelocityGains v = synthesize_velocity_gains(kTs, tuning.p_v1, tuning.p_v2, tuning.K_Wv);
  const PositionGains p = synthesize_position_gains(kTs, tuning.omega_r, tuning.xi_r, tuning.K_Wr);
  const TrackerGains t = synthesize_tracker_gains(kTs, tuning.omega_t, tuning.xi_t, tuning.K_Wt);
  EXPECT_DOUBLE_EQ(g.Ts, kTs);
  EXPECT_DOUBLE_EQ(g.velocity.K_F, v.K_F);
  EXPECT_DOUBLE_EQ(g.position.K_F, p.K_F);
  EXPECT_DOUBLE_EQ(g.tracker.K_D, t.K_D);
  EXPECT_DOUBLE_EQ(g.tracker.K_W, tuning.K_Wt);
  EXPECT_DOUBLE_EQ(g.limiter.K_lim, tuning.K_lim);
  EXPECT_DOUBLE_EQ(g.limiter.eps_lim, tuning.eps_lim);
}

TEST(ControlGains, PolesFromOmegaXiFollow340) {
  constexpr double kOmega = 0.23, kXi = 0.71;
  const PositionPoles p = poles_from_omega_xi(kTs, kOmega, kXi);
  // |exp(Ts s)| = exp(-Ts omega xi), arg = Ts omega sqrt(1 - xi^2) (sign: s has negative imag part).
  EXPECT_NEAR(std::abs(p.p_12), std::exp(-kTs * kOmega * kXi), 1e-15);
  EXPECT_NEAR(std::abs(std::arg(p.p_12)), kTs * kOmega * std::sqrt(1.0 - kXi * kXi), 1e-15);
  EXPECT_DOUBLE_EQ(p.p_3, std::abs(p.p_12));
}

// ---- closed-loop poles (property tests) ------------------------------------------------------

/// Closed-loop matrix of the velocity law on (3.22), state [x_Iv, v], built by stepping the real
/// controller from each basis state with zero reference and no saturation (the loop is linear).
Eigen::Matrix2d probed_velocity_loop(const VelocityGains& g) {
  Eigen::Matrix2d A;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d x = Eigen::Vector2d::Unit(j);
    VelocityController c(g);
    c.reset(x[0]);
    const double u = c.step(x[1], 0.0, kUnbounded);
    A.col(j) << c.integrator(), x[1] + kTs * u;
  }
  return A;
}

/// (3.24)-(3.25) written from the thesis.
Eigen::Matrix2d thesis_velocity_loop(const VelocityGains& g) {
  Eigen::Matrix2d A;
  A << 1.0, 1.0, -kTs * g.K_I, 1.0 - kTs * g.K_P;
  return A;
}

/// Closed-loop matrix of the position law on (3.21)-(3.22), state [x_Ir, r, v], probed.
Eigen::Matrix3d probed_position_loop(const PositionGains& g) {
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d x = Eigen::Vector3d::Unit(j);
    PositionController c(g, LimiterParams{});
    c.reset(x[0]);
    const double u = c.step(x[1], x[2], 0.0, kUnbounded, kUnbounded);
    A.col(j) << c.integrator(), x[1] + kTs * x[2] + 0.5 * kTs * kTs * u, x[2] + kTs * u;
  }
  return A;
}

/// (3.30)-(3.32) written from the thesis.
Eigen::Matrix3d thesis_position_loop(double K_P, double K_I, double K_D) {
  const double h = 0.5 * kTs * kTs;
  Eigen::Matrix3d A;
  A << 1.0, 1.0, 0.0,                          //
      -h * K_I, 1.0 - h * K_P, kTs - h * K_D,  //
      -kTs * K_I, -kTs * K_P, 1.0 - kTs * K_D;
  return A;
}

/// Closed-loop error matrix of the tracker law (3.42)-(3.44), state [x_It, e_r, e_v], probed with
/// the target at rest at the origin.
Eigen::Matrix3d probed_tracker_loop(const TrackerGains& g) {
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d x = Eigen::Vector3d::Unit(j);
    TrackerController c(g, LimiterParams{});
    c.reset(x[0]);
    const double u = c.step(x[1], x[2], 0.0, 0.0, 0.0, kUnbounded, kUnbounded);
    A.col(j) << c.integrator(), x[1] + kTs * x[2] + 0.5 * kTs * kTs * u, x[2] + kTs * u;
  }
  return A;
}

/// Eigenvalues sorted by (real, imag) for comparison.
template <class M>
std::vector<std::complex<double>> sorted_eigenvalues(const M& A) {
  const auto ev = Eigen::EigenSolver<M>(A).eigenvalues();
  std::vector<std::complex<double>> out(ev.data(), ev.data() + ev.size());
  std::sort(out.begin(), out.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return out;
}

void expect_same_poles(std::vector<std::complex<double>> expected, const std::vector<std::complex<double>>& actual,
                       double tolerance) {
  std::sort(expected.begin(), expected.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  ASSERT_EQ(expected.size(), actual.size());
  // Match greedily: sorting can order a near-real conjugate pair differently.
  std::vector<bool> used(actual.size(), false);
  for (const auto& p : expected) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < actual.size(); ++i) {
      if (!used[i] && std::abs(actual[i] - p) < best) {
        best = std::abs(actual[i] - p);
        best_i = i;
      }
    }
    used[best_i] = true;
    EXPECT_LT(best, tolerance) << "pole " << p << " missing";
  }
}

TEST(ControlGains, VelocityClosedLoopHasTheRequestedPolesForRandomPoles) {
  constexpr int kTrials = 500;
  constexpr double kTolerance = 1e-9;
  constexpr double kMinSeparation = 1e-3;  // distinct poles: eigenvalues are well conditioned
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pole(0.01, 0.99);
  for (int trial = 0; trial < kTrials; ++trial) {
    double p1 = pole(rng), p2 = pole(rng);
    if (p1 > p2) std::swap(p1, p2);
    if (p2 - p1 < kMinSeparation) continue;
    const VelocityGains g = synthesize_velocity_gains(kTs, p1, p2, 0.5);
    const Eigen::Matrix2d A = probed_velocity_loop(g);
    ASSERT_TRUE(A.isApprox(thesis_velocity_loop(g), 1e-12)) << "controller does not implement (3.24)-(3.25)";
    expect_same_poles({p1, p2}, sorted_eigenvalues(A), kTolerance);
    // (3.28): the zero 1 - K_I/K_F of (3.27) sits on the slow pole.
    EXPECT_NEAR(1.0 - g.K_I / g.K_F, p2, kTolerance);
  }
}

TEST(ControlGains, VelocityStepIsFirstOrderBecauseTheZeroCancelsTheSlowPole) {
  // (3.27)-(3.28): with the zero on p_2 the unsaturated step response is v(k) = v_ref (1 - p_1^k).
  constexpr int kTrials = 200;
  constexpr int kSamples = 40;
  constexpr double kVRef = 0.5;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pole(0.01, 0.99);
  for (int trial = 0; trial < kTrials; ++trial) {
    double p1 = pole(rng), p2 = pole(rng);
    if (p1 > p2) std::swap(p1, p2);
    VelocityController c(synthesize_velocity_gains(kTs, p1, p2, 0.5));
    double v = 0.0;
    for (int k = 0; k < kSamples; ++k) {
      ASSERT_NEAR(v, kVRef * (1.0 - std::pow(p1, k)), 1e-9) << "p1 " << p1 << " p2 " << p2 << " k " << k;
      v += kTs * c.step(v, kVRef, kUnbounded);  // (3.22)
    }
  }
}

TEST(ControlGains, PositionClosedLoopHasTheRequestedPolesForRandomOmegaXi) {
  constexpr int kTrials = 500;
  constexpr double kTolerance = 1e-7;
  std::mt19937_64 rng(7);
  // Away from xi -> 1 and omega -> pi/Ts, where poles merge and eigenvalues become ill conditioned.
  std::uniform_real_distribution<double> omega(0.05, 0.8 * kPi / kTs);
  std::uniform_real_distribution<double> xi(0.05, 0.9);
  for (int trial = 0; trial < kTrials; ++trial) {
    const double w = omega(rng), z = xi(rng);
    const PositionPoles p = poles_from_omega_xi(kTs, w, z);
    const PositionGains g = synthesize_position_gains(kTs, w, z, 50.0);
    const Eigen::Matrix3d A = probed_position_loop(g);
    ASSERT_TRUE(A.isApprox(thesis_position_loop(g.K_P, g.K_I, g.K_D), 1e-12))
        << "controller does not implement (3.30)-(3.32)";
    expect_same_poles({p.p_12, std::conj(p.p_12), p.p_3}, sorted_eigenvalues(A), kTolerance);
    // (3.37): the zero b_r0 = 1 - K_I/K_F of (3.33) sits on the real pole.
    EXPECT_NEAR(1.0 - g.K_I / g.K_F, p.p_3, 1e-9);
  }
}

TEST(ControlGains, PositionClosedLoopHasTheRequestedPolesForArbitraryPoles) {
  constexpr int kTrials = 500;
  constexpr double kTolerance = 1e-7;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> modulus(0.05, 0.95), angle(0.05, kPi - 0.05), real(0.05, 0.95);
  for (int trial = 0; trial < kTrials; ++trial) {
    PositionPoles p;
    p.p_12 = std::polar(modulus(rng), angle(rng));
    p.p_3 = real(rng);
    const PositionGains g = synthesize_position_gains(kTs, p, 0.0);
    expect_same_poles({p.p_12, std::conj(p.p_12), p.p_3}, sorted_eigenvalues(probed_position_loop(g)), kTolerance);
  }
}

TEST(ControlGains, TrackerErrorLoopHasTheRequestedPolesForRandomOmegaXi) {
  constexpr int kTrials = 500;
  constexpr double kTolerance = 1e-7;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> omega(0.05, 0.8 * kPi / kTs);
  std::uniform_real_distribution<double> xi(0.05, 0.9);
  for (int trial = 0; trial < kTrials; ++trial) {
    const double w = omega(rng), z = xi(rng);
    const PositionPoles p = poles_from_omega_xi(kTs, w, z);
    const TrackerGains g = synthesize_tracker_gains(kTs, w, z, 5.0);
    const Eigen::Matrix3d A = probed_tracker_loop(g);
    ASSERT_TRUE(A.isApprox(thesis_position_loop(g.K_P, g.K_I, g.K_D), 1e-12))
        << "tracker error dynamics differ from (3.42)-(3.44)";
    expect_same_poles({p.p_12, std::conj(p.p_12), p.p_3}, sorted_eigenvalues(A), kTolerance);
  }
}

// ---- validation -----------------------------------------------------------------------------

/// Runs f, expects std::invalid_argument whose message names `name`.
template <class F>
void expect_invalid(F f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(ControlGainsValidation, VelocityPolesOutsideUnitIntervalAreRejected) {
  expect_invalid([] { synthesize_velocity_gains(kTs, 0.0, 0.8, 0.5); }, "p_v1");
  expect_invalid([] { synthesize_velocity_gains(kTs, 0.3, 1.0, 0.5); }, "p_v2");
  expect_invalid([] { synthesize_velocity_gains(kTs, kNaN, 0.8, 0.5); }, "p_v1");
}

TEST(ControlGainsValidation, VelocityPolesOutOfOrderAreRejected) {
  expect_invalid([] { synthesize_velocity_gains(kTs, 0.8, 0.3, 0.5); }, "p_v2");
}

TEST(ControlGainsValidation, NonPositiveSamplingPeriodIsRejected) {
  expect_invalid([] { synthesize_velocity_gains(0.0, 0.3, 0.8, 0.5); }, "Ts");
  expect_invalid([] { synthesize_position_gains(-0.1, 0.23, 0.71, 50.0); }, "Ts");
}

TEST(ControlGainsValidation, OmegaOutsideNyquistRangeIsRejected) {
  const double omega_max = 2.0 * kPi / kTs;
  expect_invalid([] { synthesize_position_gains(kTs, 0.0, 0.71, 50.0); }, "omega_r");
  expect_invalid([&] { synthesize_tracker_gains(kTs, omega_max, 0.71, 5.0); }, "omega_t");
}

TEST(ControlGainsValidation, DampingOutsideUnitIntervalIsRejected) {
  expect_invalid([] { synthesize_position_gains(kTs, 0.23, 1.0, 50.0); }, "xi_r");
  expect_invalid([] { synthesize_tracker_gains(kTs, 1.5, 0.0, 5.0); }, "xi_t");
}

TEST(ControlGainsValidation, NegativeAntiWindupGainIsRejected) {
  expect_invalid([] { synthesize_velocity_gains(kTs, 0.3, 0.8, -0.5); }, "K_Wv");
  expect_invalid([] { synthesize_position_gains(kTs, 0.23, 0.71, -1.0); }, "K_Wr");
  expect_invalid([] { synthesize_tracker_gains(kTs, 1.5, 0.71, kNaN); }, "K_Wt");
}

TEST(ControlGainsValidation, UnstableExplicitPolesAreRejected) {
  expect_invalid([] { synthesize_position_gains(kTs, PositionPoles{{0.9, 0.9}, 0.5}, 0.0); }, "p_12");
  expect_invalid([] { synthesize_position_gains(kTs, PositionPoles{{0.5, 0.1}, 1.0}, 0.0); }, "p_3");
}

TEST(ControlGainsValidation, TuningFieldsAreNamed) {
  ControlTuning limiter_too_fast;
  limiter_too_fast.K_lim = 2.0 / kTs;  // (0, 2/Ts) is open
  expect_invalid([&] { synthesize_gains(limiter_too_fast, kTs); }, "K_lim");
  ControlTuning negative_eps;
  negative_eps.eps_lim = -0.1;
  expect_invalid([&] { synthesize_gains(negative_eps, kTs); }, "eps_lim");
  ControlTuning bad_xi;
  bad_xi.xi_t = 1.5;
  expect_invalid([&] { synthesize_gains(bad_xi, kTs); }, "xi_t");
}

TEST(ControlGainsValidation, ControllersRejectNonFiniteGains) {
  VelocityGains v{9.0, 1.4, kNaN, 0.5};
  expect_invalid([&] { VelocityController c(v); }, "K_Fv");
  PositionGains p{0.1, 0.00084, 0.48, 0.052, -1.0};
  expect_invalid([&] { PositionController c(p, LimiterParams{}); }, "K_Wr");
  TrackerGains t{4.1, 0.2, 2.9, 5.0};
  expect_invalid([&] { TrackerController c(t, LimiterParams{0.0, 0.0}); }, "K_lim");
}

// ---- saturation and limiter (3.26, 3.45) ----------------------------------------------------

TEST(ControlLaw, SaturationIsSymmetric) {
  constexpr double kUSat = 2.6;
  EXPECT_DOUBLE_EQ(saturate(10.0, kUSat), kUSat);
  EXPECT_DOUBLE_EQ(saturate(-10.0, kUSat), -kUSat);
  EXPECT_DOUBLE_EQ(saturate(1.0, kUSat), 1.0);
  EXPECT_DOUBLE_EQ(saturate(1e300, kUnbounded), 1e300);
}

TEST(ControlLaw, SaturationOfInvalidInputIsZero) {
  EXPECT_DOUBLE_EQ(saturate(kNaN, 2.6), 0.0);
  EXPECT_DOUBLE_EQ(saturate(1.0, kNaN), 0.0);
  EXPECT_DOUBLE_EQ(saturate(1.0, -1.0), 0.0);
}

constexpr LimiterParams kLimiter{2.5, 0.3};

TEST(VelocityLimiter, AboveTheLimitTheCommandIsCappedByUPlus) {
  constexpr double kV = 2.5, kVLim = 2.0, kUInf = 3.0;
  const LimiterOutput out = limit_velocity(kUInf, kV, kVLim, kLimiter);
  EXPECT_EQ(out.term, LimiterTerm::Plus);
  EXPECT_DOUBLE_EQ(out.u_lim, -kLimiter.K_lim * (kV - kVLim));
}

TEST(VelocityLimiter, BelowTheNegativeLimitTheCommandIsBoundedByUMinus) {
  constexpr double kV = -2.5, kVLim = 2.0, kUInf = -3.0;
  const LimiterOutput out = limit_velocity(kUInf, kV, kVLim, kLimiter);
  EXPECT_EQ(out.term, LimiterTerm::Minus);
  EXPECT_DOUBLE_EQ(out.u_lim, -kLimiter.K_lim * (kV + kVLim));
}

TEST(VelocityLimiter, NonBindingLimitPassesTheLawThrough) {
  constexpr double kV = 0.5, kVLim = 2.0, kUInf = 1.0;  // u_+ = 3.75 > u_inf
  const LimiterOutput out = limit_velocity(kUInf, kV, kVLim, kLimiter);
  EXPECT_EQ(out.term, LimiterTerm::Unbounded);
  EXPECT_DOUBLE_EQ(out.u_lim, kUInf);
}

TEST(VelocityLimiter, LimitBelowEpsilonHoldsTheAgent) {
  constexpr double kV = 0.4, kUInf = 2.0;
  const LimiterOutput out = limit_velocity(kUInf, kV, 0.0, kLimiter);
  EXPECT_EQ(out.term, LimiterTerm::Hold);
  EXPECT_DOUBLE_EQ(out.u_lim, -kLimiter.K_lim * kV);
}

TEST(VelocityLimiter, LimitEqualToEpsilonUsesTheSwitchingCases) {
  // Boundary choice documented in control.hpp and FIDELITY.md: eps_lim = 0 disables u~.
  constexpr LimiterParams kNoPrecaution{2.5, 0.0};
  constexpr double kV = -0.01, kUInf = 2.0;
  const LimiterOutput out = limit_velocity(kUInf, kV, 0.0, kNoPrecaution);
  EXPECT_EQ(out.term, LimiterTerm::Unbounded);  // case v <= 0: max(u_inf, u_-) = u_inf
  EXPECT_DOUBLE_EQ(out.u_lim, kUInf);
}

TEST(VelocityLimiter, UnboundedLimitNeverBinds) {
  for (const double v : {-100.0, 0.0, 100.0}) {
    const LimiterOutput out = limit_velocity(-7.0, v, kUnbounded, kLimiter);
    EXPECT_EQ(out.term, LimiterTerm::Unbounded);
    EXPECT_DOUBLE_EQ(out.u_lim, -7.0);
  }
}

TEST(VelocityLimiter, NaNOrNegativeLimitStopsTheAgent) {
  EXPECT_EQ(limit_velocity(1.0, 0.5, kNaN, kLimiter).term, LimiterTerm::Hold);
  EXPECT_EQ(limit_velocity(1.0, 0.5, -3.0, kLimiter).term, LimiterTerm::Hold);
}

TEST(VelocityLimiter, VelocityInsideTheLimitStaysInsideForRandomStates) {
  // With 0 < Ts K_lim <= 1 and v in [0, v_lim], v + Ts sat(u_lim) <= v_lim (3.45 first case);
  // symmetric for v in [-v_lim, 0]: the limit is an invariant of the design model (3.22).
  constexpr int kTrials = 10000;
  constexpr double kUSat = 2.6;
  constexpr LimiterParams kThesisLimiter{2.5, 0.0};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u_inf(-50.0, 50.0), limit(0.0, 5.0), fraction(-1.0, 1.0);
  for (int i = 0; i < kTrials; ++i) {
    const double v_lim = limit(rng);
    const double v = fraction(rng) * v_lim;
    const double u = saturate(limit_velocity(u_inf(rng), v, v_lim, kThesisLimiter).u_lim, kUSat);
    const double v_next = v + kTs * u;
    if (v > 0.0) {
      EXPECT_LE(v_next, v_lim + 1e-12);
    } else {
      EXPECT_GE(v_next, -v_lim - 1e-12);
    }
  }
}

// ---- controllers -----------------------------------------------------------------------------

const VelocityGains kVelocityGains = synthesize_velocity_gains(kTs, 0.3, 0.8, 0.5);
const PositionGains kPositionGains = synthesize_position_gains(kTs, 0.23, 0.71, 50.0);
const TrackerGains kTrackerGains = synthesize_tracker_gains(kTs, 1.5, 0.71, 5.0);

TEST(ControlLaw, VelocityStepImplements323) {
  constexpr double kXI = 0.2, kV = 0.3, kVRef = 0.5;
  VelocityController c(kVelocityGains);
  c.reset(kXI);
  const double u = c.step(kV, kVRef, kUnbounded);
  EXPECT_DOUBLE_EQ(u, -kVelocityGains.K_I * kXI - kVelocityGains.K_P * kV + kVelocityGains.K_F * kVRef);
  EXPECT_DOUBLE_EQ(c.integrator(), kXI + kV - kVRef);  // (3.24), unsaturated
}

TEST(ControlLaw, SaturatedVelocityStepUnwindsTheIntegral) {
  constexpr double kUSat = 3.4, kVRef = 5.0;
  VelocityController c(kVelocityGains);
  const double u = c.step(0.0, kVRef, kUSat);
  const double u_inf = kVelocityGains.K_F * kVRef;
  EXPECT_DOUBLE_EQ(u, kUSat);
  // (3.24): K_W (u_inf - u) > 0 raises x_I, which lowers the next u_inf.
  EXPECT_DOUBLE_EQ(c.integrator(), -kVRef + kVelocityGains.K_W * (u_inf - kUSat));
}

TEST(ControlLaw, PositionStepImplements329) {
  constexpr double kR = 1.0, kV = 0.5, kRRef = 50.0;
  PositionController c(kPositionGains, LimiterParams{});
  const double u = c.step(kR, kV, kRRef, kUnbounded, kUnbounded);
  EXPECT_DOUBLE_EQ(u, -kPositionGains.K_P * kR - kPositionGains.K_D * kV + kPositionGains.K_F * kRRef);
  EXPECT_DOUBLE_EQ(c.integrator(), kR - kRRef);
}

TEST(ControlLaw, PositionLimiterActsBeforeSaturation) {
  constexpr double kUSat = 2.6, kV = 3.5, kVLim = 3.0;
  PositionController c(kPositionGains, LimiterParams{2.5, 0.0});
  const double u = c.step(0.0, kV, 100.0, kUSat, kVLim);
  EXPECT_EQ(c.last().term, LimiterTerm::Plus);
  EXPECT_DOUBLE_EQ(u, saturate(-2.5 * (kV - kVLim), kUSat));
}

TEST(ControlLaw, TrackerFeedsTheTargetInputForward) {
  constexpr double kUTarget = 1.2;
  TrackerController c(kTrackerGains, LimiterParams{});
  // Zero error, zero integral: u = u_ref (3.41).
  EXPECT_DOUBLE_EQ(c.step(10.0, 2.0, 10.0, 2.0, kUTarget, kUnbounded, kUnbounded), kUTarget);
}

TEST(ControlLaw, TrackerStepImplements341) {
  constexpr double kR = 3.0, kV = 1.0, kRRef = 1.0, kVRef = 0.5, kURef = 0.2, kXI = 0.4;
  TrackerController c(kTrackerGains, LimiterParams{});
  c.reset(kXI);
  const double u = c.step(kR, kV, kRRef, kVRef, kURef, kUnbounded, kUnbounded);
  EXPECT_DOUBLE_EQ(
      u, -kTrackerGains.K_I * kXI - kTrackerGains.K_P * (kR - kRRef) - kTrackerGains.K_D * (kV - kVRef) + kURef);
  EXPECT_DOUBLE_EQ(c.integrator(), kXI + (kR - kRRef));
}

TEST(ControlLaw, NonFiniteInputGivesZeroAndHoldsTheIntegral) {
  constexpr double kXI = 0.7;
  VelocityController vc(kVelocityGains);
  vc.reset(kXI);
  EXPECT_DOUBLE_EQ(vc.step(kNaN, 0.5, 3.4), 0.0);
  EXPECT_FALSE(vc.last().valid);
  EXPECT_DOUBLE_EQ(vc.integrator(), kXI);

  PositionController pc(kPositionGains, LimiterParams{});
  pc.reset(kXI);
  EXPECT_DOUBLE_EQ(pc.step(0.0, 0.0, std::numeric_limits<double>::infinity(), 2.6, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(pc.integrator(), kXI);

  TrackerController tc(kTrackerGains, LimiterParams{});
  tc.reset(kXI);
  EXPECT_DOUBLE_EQ(tc.step(0.0, 0.0, 0.0, 0.0, kNaN, 3.4, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(tc.integrator(), kXI);
}

TEST(ControlLaw, InvalidSaturationGivesZeroAndHoldsTheIntegral) {
  PositionController c(kPositionGains, LimiterParams{});
  EXPECT_DOUBLE_EQ(c.step(0.0, 0.0, 50.0, kNaN, kUnbounded), 0.0);
  EXPECT_DOUBLE_EQ(c.step(0.0, 0.0, 50.0, 0.0, kUnbounded), 0.0);
  EXPECT_DOUBLE_EQ(c.integrator(), 0.0);
}

TEST(ControlLaw, OutputNeverExceedsSaturation) {
  constexpr double kUSat = 2.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-1e6, 1e6);
  PositionController pc(kPositionGains, LimiterParams{});
  TrackerController tc(kTrackerGains, LimiterParams{});
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LE(std::abs(pc.step(x(rng), x(rng), x(rng), kUSat, std::abs(x(rng)))), kUSat);
    EXPECT_LE(std::abs(tc.step(x(rng), x(rng), x(rng), x(rng), x(rng), kUSat, std::abs(x(rng)))), kUSat);
    EXPECT_TRUE(std::isfinite(pc.integrator()));
    EXPECT_TRUE(std::isfinite(tc.integrator()));
  }
}

TEST(ControlLaw, ResetClearsTheIntegral) {
  VelocityController c(kVelocityGains);
  c.step(0.0, 1.0, 3.4);
  ASSERT_NE(c.integrator(), 0.0);
  c.reset();
  EXPECT_DOUBLE_EQ(c.integrator(), 0.0);
}

TEST(ControlLaw3d, AxesAreIndependentScalarLaws) {
  const Eigen::Vector3d r(1.0, -2.0, 3.0), v(0.5, 0.0, -0.5), r_ref(10.0, 20.0, -30.0);
  constexpr double kUSat = 2.6, kVLim = 1.0;
  PositionController3d c3(kPositionGains, LimiterParams{});
  std::array<PositionController, 3> scalar{PositionController(kPositionGains, LimiterParams{}),
                                           PositionController(kPositionGains, LimiterParams{}),
                                           PositionController(kPositionGains, LimiterParams{})};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = c3.step(r, v, r_ref, kUSat, kVLim);
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(u[i], scalar[static_cast<std::size_t>(i)].step(r[i], v[i], r_ref[i], kUSat, kVLim));
      EXPECT_DOUBLE_EQ(c3.axis(i).integrator(), scalar[static_cast<std::size_t>(i)].integrator());
    }
  }
}

TEST(ControlLaw3d, VelocityAndTrackerWrappersApplyPerAxis) {
  const Eigen::Vector3d v(1.0, 0.0, -1.0), v_ref(0.5, 0.5, 0.5);
  VelocityController3d vc(kVelocityGains);
  VelocityController one(kVelocityGains);
  const Eigen::Vector3d u = vc.step(v, v_ref, 3.4);
  EXPECT_DOUBLE_EQ(u[2], one.step(v[2], v_ref[2], 3.4));

  TrackerController3d tc(kTrackerGains, LimiterParams{});
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d u_ref(0.1, 0.2, 0.3);
  EXPECT_TRUE(tc.step(zero, zero, zero, zero, u_ref, 3.4, kUnbounded).isApprox(u_ref));
  tc.reset();
  EXPECT_DOUBLE_EQ(tc.axis(0).integrator(), 0.0);
}

}  // namespace
