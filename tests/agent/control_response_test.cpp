// Closed-loop responses of thesis Figs 3.5-3.17 (control_responses.hpp). Thesis values that do
// not come out exactly are asserted as the code guarantees them; measured vs thesis values are in
// docs/FIDELITY.md, section "Controllers (3.2)".
#include "swarmnav/agent/control_responses.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using namespace swarmnav::agent;
namespace fs = figure_settings;

/// max |x[k]| over samples with t in [t_begin, t_end).
double max_abs(const ResponseSeries& s, const std::vector<double>& x, double t_begin = -1.0,
               double t_end = kUnbounded) {
  double m = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (s.t[k] >= t_begin && s.t[k] < t_end) m = std::max(m, std::abs(x[k]));
  return m;
}

double rms(const ResponseSeries& s, const std::vector<double>& x, double t_begin, double t_end) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (s.t[k] >= t_begin && s.t[k] < t_end) {
      sum += x[k] * x[k];
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

/// The tuning with every anti-windup gain set to zero.
ControlTuning without_anti_windup() {
  ControlTuning t;
  t.K_Wv = 0.0;
  t.K_Wr = 0.0;
  t.K_Wt = 0.0;
  return t;
}

constexpr double kTimeEps = 1e-9;                 // s, sample-time comparisons
constexpr double kNoOvershoot = 0.001;            // "no overshoot": below 0.1 % of the step
constexpr double kNoSignificantOvershoot = 0.01;  // "no significant overshoot": below 1 %
constexpr double kWindupOvershoot = 0.10;         // without anti-windup the excessive steps overshoot > 10 %

// ---- measurements -----------------------------------------------------------------------------

TEST(ResponseMetrics, SettlingTimeIsFirstSampleAfterWhichTheBandHolds) {
  const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.4};
  const std::vector<double> y{0.0, 0.5, 1.2, 0.97, 1.01};  // 1.2 leaves the 5 % band
  EXPECT_NEAR(settling_time(t, y, 1.0), 0.3, kTimeEps);
}

TEST(ResponseMetrics, SettlingTimeIsInfiniteWhenTheLastSampleIsOutside) {
  const std::vector<double> t{0.0, 0.1};
  const std::vector<double> y{0.0, 0.5};
  EXPECT_EQ(settling_time(t, y, 1.0), kUnbounded);
}

TEST(ResponseMetrics, OvershootIsMeasuredInTheDirectionOfTravel) {
  EXPECT_NEAR(overshoot({0.0, 1.1, 1.0}, 1.0), 0.1, 1e-12);
  EXPECT_NEAR(overshoot({2.0, -0.5, 0.0}, 0.0), 0.25, 1e-12);  // error 2 -> 0 dipping to -0.5
  EXPECT_DOUBLE_EQ(overshoot({0.0, 0.9, 1.0}, 1.0), 0.0);
}

// ---- series shape -------------------------------------------------------------------------

TEST(ControlResponses, EverySeriesHasOneEntryPerSample) {
  for (const ResponseSeries& s : controller_figures()) {
    const std::size_t n = s.t.size();
    ASSERT_GT(n, 10u) << s.figure;
    for (const auto* x : {&s.r, &s.v, &s.u, &s.u_inf, &s.u_lim}) EXPECT_EQ(x->size(), n) << s.figure;
    for (const auto* x :
         {&s.r_ref, &s.v_ref, &s.u_ref, &s.r_target, &s.v_target, &s.v_lim, &s.r_measured, &s.v_measured})
      EXPECT_TRUE(x->empty() || x->size() == n) << s.figure;
    EXPECT_TRUE(s.limiter_term.empty() || s.limiter_term.size() == n) << s.figure;
    EXPECT_NEAR(s.t[1] - s.t[0], fs::Ts, kTimeEps) << s.figure;
  }
}

TEST(ControlResponses, NoisyFiguresAreReproducibleForASeed) {
  constexpr std::uint64_t kSeed = 99;
  EXPECT_EQ(fig_3_16_limiter_chattering(kSeed).u, fig_3_16_limiter_chattering(kSeed).u);
  EXPECT_NE(fig_3_16_limiter_chattering(kSeed).u, fig_3_16_limiter_chattering(kSeed + 1).u);
}

// ---- velocity law, Figs 3.5-3.6 ------------------------------------------------------------

TEST(ControlResponses, Fig3_5VelocityStepSettlesIn0_3sWithoutOvershoot) {
  constexpr double kThesisSettling = 0.3;  // s
  const ResponseSeries s = fig_3_5_velocity_step();
  EXPECT_LE(settling_time(s.t, s.v, fs::velocity_step), kThesisSettling + kTimeEps);
  EXPECT_LE(overshoot(s.v, fs::velocity_step), kNoOvershoot);
}

TEST(ControlResponses, Fig3_5CommandStaysWithinSaturation) {
  const ResponseSeries s = fig_3_5_velocity_step();
  EXPECT_LE(max_abs(s, s.u), fs::velocity_u_sat);
  // The unbounded first sample is K_Fv v_max = 3.5 m/s², 3 % above u_sat (FIDELITY.md).
  constexpr double kFirstSampleMargin = 1.05;
  EXPECT_LE(max_abs(s, s.u_inf), kFirstSampleMargin * fs::velocity_u_sat);
}

TEST(ControlResponses, Fig3_6ExcessiveVelocityStepHasNoSignificantOvershoot) {
  const ResponseSeries s = fig_3_6_velocity_step_saturated();
  const double step = fs::excessive_factor * fs::velocity_step;
  EXPECT_LE(overshoot(s.v, step), kNoSignificantOvershoot);
  EXPECT_DOUBLE_EQ(max_abs(s, s.u), fs::velocity_u_sat);  // the step saturates
  EXPECT_LT(settling_time(s.t, s.v, step), s.t.back());
}

TEST(ControlResponses, Fig3_6WithoutAntiWindupTheVelocityOvershoots) {
  const ResponseSeries s = fig_3_6_velocity_step_saturated(without_anti_windup());
  EXPECT_GT(overshoot(s.v, fs::excessive_factor * fs::velocity_step), kWindupOvershoot);
}

// ---- position law, Figs 3.8-3.9 ------------------------------------------------------------

TEST(ControlResponses, Fig3_8PositionStepSettlesIn13sWithOvershootBelow5Percent) {
  constexpr double kThesisSettling = 13.0;  // s
  constexpr double kThesisOvershoot = 0.05;
  const ResponseSeries s = fig_3_8_position_step();
  EXPECT_LE(settling_time(s.t, s.r, fs::position_step), kThesisSettling + kTimeEps);
  EXPECT_LT(overshoot(s.r, fs::position_step), kThesisOvershoot);
}

TEST(ControlResponses, Fig3_9ExcessivePositionStepHasNoSignificantOvershoot) {
  const ResponseSeries s = fig_3_9_position_step_saturated();
  const double step = fs::excessive_factor * fs::position_step;
  EXPECT_LE(overshoot(s.r, step), kNoSignificantOvershoot);
  EXPECT_DOUBLE_EQ(max_abs(s, s.u), fs::position_u_sat);
  EXPECT_LT(settling_time(s.t, s.r, step), s.t.back());
}

TEST(ControlResponses, Fig3_9WithoutAntiWindupThePositionOvershoots) {
  const ResponseSeries s = fig_3_9_position_step_saturated(without_anti_windup());
  EXPECT_GT(overshoot(s.r, fs::excessive_factor * fs::position_step), kWindupOvershoot);
}

// ---- tracker law, Figs 3.11-3.14 -----------------------------------------------------------

TEST(ControlResponses, Fig3_11UnsaturatedTrackerSettlesWithin5sWithLargeUndershoot) {
  constexpr double kThesisSettling = 5.0;  // s
  // Thesis: "a massive undershoot of 30 %"; measured 34.6 % (FIDELITY.md).
  constexpr double kUndershootMin = 0.25, kUndershootMax = 0.40;
  const ResponseSeries s = fig_3_11_tracker_error_unsaturated();
  const std::vector<double> e = position_error(s);
  EXPECT_LE(settling_time(s.t, e, 0.0), kThesisSettling + kTimeEps);
  EXPECT_GT(overshoot(e, 0.0), kUndershootMin);
  EXPECT_LT(overshoot(e, 0.0), kUndershootMax);
}

TEST(ControlResponses, Fig3_11CommandStaysBelowThreeTimesSaturation) {
  const ResponseSeries s = fig_3_11_tracker_error_unsaturated();
  EXPECT_LT(max_abs(s, s.u), 3.0 * fs::tracker_u_sat);  // tuning goal of 3.2.5
}

TEST(ControlResponses, Fig3_12ExcessiveTrackerErrorHasNoSignificantUndershoot) {
  constexpr double kNoSignificantUndershoot = 0.02;
  const ResponseSeries s = fig_3_12_tracker_error_saturated_excessive();
  EXPECT_LT(overshoot(position_error(s), 0.0), kNoSignificantUndershoot);
}

TEST(ControlResponses, Fig3_12WithoutAntiWindupTheTrackerUndershoots) {
  const ResponseSeries s = fig_3_12_tracker_error_saturated_excessive(without_anti_windup());
  EXPECT_GT(overshoot(position_error(s), 0.0), kWindupOvershoot);
}

TEST(ControlResponses, Fig3_13SaturatedTrackerSettlesWithin3sWithoutUndershoot) {
  constexpr double kThesisSettling = 3.0;  // s
  constexpr double kNoUndershoot = 0.01;
  const ResponseSeries s = fig_3_13_tracker_error_saturated();
  const std::vector<double> e = position_error(s);
  EXPECT_LE(settling_time(s.t, e, 0.0), kThesisSettling + kTimeEps);
  EXPECT_LT(overshoot(e, 0.0), kNoUndershoot);
}

TEST(ControlResponses, Fig3_14DelayedTrackingErrorStaysBelow1_6m) {
  constexpr double kThesisBound = 1.6;  // m
  const ResponseSeries s = fig_3_14_tracker_following_delayed();
  EXPECT_LT(max_abs(s, position_error(s)), kThesisBound);
}

TEST(ControlResponses, Fig3_14TrackerSeesTheTargetThreeSamplesLate) {
  const ResponseSeries s = fig_3_14_tracker_following_delayed();
  for (std::size_t k = fs::delay_samples; k < s.t.size(); ++k)
    ASSERT_DOUBLE_EQ(s.r_ref[k], s.r_target[k - fs::delay_samples]) << "k = " << k;
}

TEST(ControlResponses, Fig3_14TrackerEndsOnTheTarget) {
  constexpr double kFinalError = 0.01;  // m, after the target settled
  const ResponseSeries s = fig_3_14_tracker_following_delayed();
  EXPECT_LT(std::abs(position_error(s).back()), kFinalError);
}

// ---- velocity limiter, Figs 3.15-3.17 ------------------------------------------------------

TEST(ControlResponses, Fig3_15VelocityRespectsEachLimitAfterItsTransient) {
  constexpr double kTransient = 3.0;   // s after a limit step down (decay (1 - Ts K_lim)^k)
  constexpr double kTolerance = 1e-3;  // m/s
  const ResponseSeries s = fig_3_15_velocity_limit_steps();
  // From rest the limiter approaches v_lim from below: never above it.
  EXPECT_LE(max_abs(s, s.v, 0.0, fs::limit_second_time), fs::limit_first + 1e-9);
  EXPECT_LE(max_abs(s, s.v, fs::limit_second_time + kTransient, fs::limit_release_time), fs::limit_second + kTolerance);
}

TEST(ControlResponses, Fig3_15LimitStepPeakStaysBelowSaturation) {
  constexpr double kAroundStep = 0.5;  // s
  const ResponseSeries s = fig_3_15_velocity_limit_steps();
  const double peak = max_abs(s, s.u_lim, fs::limit_second_time - kTimeEps, fs::limit_second_time + kAroundStep);
  EXPECT_LT(peak, fs::position_u_sat);
  // The peak is K_lim (3 - 2) m/s: the limiter acts alone at the step.
  EXPECT_NEAR(peak, s.K_lim * (fs::limit_first - fs::limit_second), 1e-9);
}

TEST(ControlResponses, Fig3_15ReleasedAgentReachesTheReference) {
  constexpr double kFinalTolerance = 0.01;  // of the step
  const ResponseSeries s = fig_3_15_velocity_limit_steps();
  EXPECT_NEAR(s.r.back(), fs::limiter_step, kFinalTolerance * fs::limiter_step);
}

TEST(ControlResponses, Fig3_16Vs3_17EpsilonLimitRemovesLimiterChattering) {
  constexpr int kSeeds = 5;
  constexpr std::size_t kMinChatterSwitches = 20;  // eps_lim = 0 switches u+ <-> u_inf on noise
  constexpr std::size_t kMaxCleanSwitches = 2;     // eps_lim = 3 sigma: into hold and out of it
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const ResponseSeries chatter = fig_3_16_limiter_chattering(seed);
    const ResponseSeries clean = fig_3_17_limiter_no_chattering(seed);
    const std::size_t n_chatter = count_limiter_switches(chatter, 0.0, kUnbounded);
    const std::size_t n_clean = count_limiter_switches(clean, 0.0, kUnbounded);
    EXPECT_GE(n_chatter, kMinChatterSwitches) << "seed " << seed;
    EXPECT_LE(n_clean, kMaxCleanSwitches) << "seed " << seed;
  }
}

TEST(ControlResponses, Fig3_17HeldCommandIsOnlyAmplifiedNoise) {
  // Between t = 5 s and the release the agent is stopped; with eps_lim = 3 sigma the command is
  // u~ = -K_lim v_measured (RMS about K_lim sigma), with eps_lim = 0 it jumps towards u_sat.
  constexpr double kHeldFrom = 5.0;  // s
  constexpr double kRmsRatio = 2.0;
  const ResponseSeries chatter = fig_3_16_limiter_chattering();
  const ResponseSeries clean = fig_3_17_limiter_no_chattering();
  const double rms_clean = rms(clean, clean.u, kHeldFrom, fs::stop_release_time);
  EXPECT_GT(rms(chatter, chatter.u, kHeldFrom, fs::stop_release_time), kRmsRatio * rms_clean);
  EXPECT_LT(rms_clean, 2.0 * clean.K_lim * fs::noise_sigma);
}

TEST(ControlResponses, Fig3_17LimitZeroStopsTheAgent) {
  constexpr double kHeldFrom = 5.0;                // s
  constexpr double kStillSpeed = fs::noise_sigma;  // m/s, true speed while held
  const ResponseSeries s = fig_3_17_limiter_no_chattering();
  EXPECT_LT(max_abs(s, s.v, kHeldFrom, fs::stop_release_time), kStillSpeed);
}

}  // namespace
