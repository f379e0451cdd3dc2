#pragma once
// Closed-loop responses of the thesis controller figures 3.5-3.17, simulated on the ZOH
// double-integrator design model of one axis (3.21)-(3.22) with the controllers of control.hpp:
//
//   r(k+1) = r(k) + Ts v(k) + Ts²/2 u(k),   v(k+1) = v(k) + Ts u(k).
//
// One function per figure, named after it, with the thesis setting of that figure (reference,
// u_sat, limits, delay, noise) built in; the tuning (poles, anti-windup gains, K_lim) comes from a
// ControlTuning so that a study can vary it (e.g. K_W = 0 to show the wind-up). Each returns the
// sampled time series that `swarmnav report --controllers` plots and the tests assert on.
//
// Settling time (used by settling_time() and docs/FIDELITY.md): the first sample time after
// which the response stays within +-5 % of the step amplitude |y_final - y(0)| around y_final.
#include "swarmnav/agent/control.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarmnav::agent {

/// Settings of the thesis figures (3.2.3-3.2.6). All at Ts = 0.1 s.
namespace figure_settings {
inline constexpr double Ts = 0.1;                   ///< s, sampling period of every figure
inline constexpr double velocity_u_sat = 3.4;       ///< m/s², u_sat of Figs 3.5-3.6
inline constexpr double velocity_step = 0.5;        ///< m/s, v_max, Fig 3.5
inline constexpr double excessive_factor = 10.0;    ///< "ten times bigger" steps, Figs 3.6, 3.9, 3.12
inline constexpr double position_u_sat = 2.6;       ///< m/s², u_sat of Figs 3.8-3.9 and 3.15-3.17
inline constexpr double position_step = 50.0;       ///< m, r_max, Figs 3.8 and 3.14
inline constexpr double tracker_u_sat = 3.4;        ///< m/s², u_sat of Figs 3.12-3.14
inline constexpr double tracker_error = 2.5;        ///< m, e_r,max, Figs 3.11 and 3.13
inline constexpr int delay_samples = 3;             ///< tau_max = 0.3 s = 3 Ts, Fig 3.14
inline constexpr double limiter_step = 100.0;       ///< m, position step of Figs 3.15-3.17
inline constexpr double limit_first = 3.0;          ///< m/s, v_lim from t = 0, Fig 3.15
inline constexpr double limit_second = 2.0;         ///< m/s, v_lim from t = 10 s, Fig 3.15
inline constexpr double limit_second_time = 10.0;   ///< s, Fig 3.15
inline constexpr double limit_release_time = 30.0;  ///< s, limit released (kUnbounded), Fig 3.15
inline constexpr double noise_sigma = 0.1;          ///< m/s and m, sigma_n of Figs 3.16-3.17
inline constexpr double stop_time = 1.0;            ///< s, v_lim set to 0, Figs 3.16-3.17
inline constexpr double stop_release_time = 13.0;   ///< s, "released a dozen of seconds later"
inline constexpr std::uint64_t noise_seed = 1;      ///< default seed of Figs 3.16-3.17
}  // namespace figure_settings

enum class ControlLaw { Velocity, Position, Tracker };
const char* to_string(ControlLaw law) noexcept;

/// One simulated figure. Every non-empty vector has one entry per sample k (t = k Ts).
struct ResponseSeries {
  std::string figure;  ///< thesis figure number, e.g. "3.5"
  std::string title;   ///< what the figure shows
  ControlLaw law = ControlLaw::Velocity;
  double Ts = figure_settings::Ts;  ///< s
  double u_sat = kUnbounded;        ///< m/s², kUnbounded when the figure is unsaturated
  double K_lim = 0.0;               ///< 1/s, limiter gain (figures with a limiter)
  double eps_lim = 0.0;             ///< m/s, limiter hold threshold (figures with a limiter)

  std::vector<double> t;      ///< s
  std::vector<double> r;      ///< m, true position of the controlled agent
  std::vector<double> v;      ///< m/s, true velocity
  std::vector<double> u;      ///< m/s², applied command sat(u_lim)
  std::vector<double> u_inf;  ///< m/s², unbounded law output
  std::vector<double> u_lim;  ///< m/s², after the velocity limiter (= u_inf without one)

  std::vector<double> r_ref;  ///< m, position reference (position law) or target offset position
                              ///< seen by the tracker; empty for the velocity law
  std::vector<double> v_ref;  ///< m/s, velocity reference (velocity law) or target velocity seen
                              ///< by the tracker; empty for the position law
  std::vector<double> u_ref;  ///< m/s², target control input seen by the tracker; tracker only

  std::vector<double> r_target;  ///< m, true (undelayed) target position; tracker only
  std::vector<double> v_target;  ///< m/s, true target velocity; tracker only

  std::vector<double> v_lim;       ///< m/s, velocity limit (kUnbounded = released); limiter figures
  std::vector<int> limiter_term;   ///< LimiterTerm of each sample; limiter figures
  std::vector<double> r_measured;  ///< m, noisy position the law used; noisy figures only
  std::vector<double> v_measured;  ///< m/s, noisy velocity the law used; noisy figures only
};

// ---- the figures (thesis 3.2.3-3.2.6) ------------------------------------------------------

/// Fig 3.5: velocity step v_max = 0.5 m/s, u_sat = 3.4 m/s² (thesis: settling 0.3 s, no overshoot).
ResponseSeries fig_3_5_velocity_step(const ControlTuning& tuning = {});
/// Fig 3.6: velocity step 10 v_max with saturation and anti-windup K_Wv (no significant overshoot).
ResponseSeries fig_3_6_velocity_step_saturated(const ControlTuning& tuning = {});
/// Fig 3.8: position step r_max = 50 m, u_sat = 2.6 m/s² (thesis: settling 13 s, overshoot < 5 %).
ResponseSeries fig_3_8_position_step(const ControlTuning& tuning = {});
/// Fig 3.9: position step 10 r_max with saturation and anti-windup K_Wr (no significant overshoot).
ResponseSeries fig_3_9_position_step_saturated(const ControlTuning& tuning = {});
/// Fig 3.11: tracker, initial error e_r,max = 2.5 m, target at rest, no saturation
/// (thesis: settling 5 s, undershoot about 30 %).
ResponseSeries fig_3_11_tracker_error_unsaturated(const ControlTuning& tuning = {});
/// Fig 3.12: tracker, initial error 10 e_r,max, u_sat = 3.4 m/s², anti-windup K_Wt
/// (no significant undershoot).
ResponseSeries fig_3_12_tracker_error_saturated_excessive(const ControlTuning& tuning = {});
/// Fig 3.13: tracker, initial error e_r,max, u_sat = 3.4 m/s² (thesis: settling 3 s, no undershoot).
ResponseSeries fig_3_13_tracker_error_saturated(const ControlTuning& tuning = {});
/// Fig 3.14: tracker (u_sat 3.4, zero offset) following a position-controlled agent (u_sat 2.6)
/// through a 50 m step; the tracker sees the target's r, v, u three samples (0.3 s) late
/// (thesis: tracking error below 1.6 m).
ResponseSeries fig_3_14_tracker_following_delayed(const ControlTuning& tuning = {});
/// Fig 3.15: position law + limiter, step 100 m, v_lim = 3 m/s, 2 m/s from t = 10 s, released at
/// 30 s, u_sat = 2.6 m/s², no noise.
ResponseSeries fig_3_15_velocity_limit_steps(const ControlTuning& tuning = {});
/// Fig 3.16: position law + limiter, step 100 m, v_lim = 0 for 1 s <= t < 13 s, Gaussian noise
/// sigma_n = 0.1 on the measured r and v (seeded), eps_lim = 0: chattering.
ResponseSeries fig_3_16_limiter_chattering(std::uint64_t seed = figure_settings::noise_seed,
                                           const ControlTuning& tuning = {});
/// Fig 3.17: as Fig 3.16 with eps_lim = 3 sigma_n: no chattering.
ResponseSeries fig_3_17_limiter_no_chattering(std::uint64_t seed = figure_settings::noise_seed,
                                              const ControlTuning& tuning = {});

/// Every figure above in thesis order, with the thesis tuning.
std::vector<ResponseSeries> controller_figures(std::uint64_t seed = figure_settings::noise_seed);

// ---- measurements on a series ------------------------------------------------------------

inline constexpr double kSettlingBand = 0.05;  ///< +-5 % of the step amplitude

/// First t[k] after which |y - y_final| <= band |y_final - y[0]| for every later sample;
/// kUnbounded when the last sample is outside the band, 0 for an empty or zero-amplitude series.
double settling_time(const std::vector<double>& t, const std::vector<double>& y, double y_final,
                     double band = kSettlingBand);

/// Largest excursion of y beyond y_final, in the direction of travel from y[0], as a fraction of
/// |y_final - y[0]| (>= 0). For the tracker error (from e_r(0) towards 0) this is the undershoot.
double overshoot(const std::vector<double>& y, double y_final);

/// r - r_target (tracker) or r - r_ref (position law), per sample; empty for the velocity law.
std::vector<double> position_error(const ResponseSeries& series);

/// Number of samples k in [t_begin, t_end) whose limiter term differs from sample k - 1.
std::size_t count_limiter_switches(const ResponseSeries& series, double t_begin, double t_end);

}  // namespace swarmnav::agent
