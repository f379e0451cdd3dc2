// Closed-loop responses of thesis Figs 3.5-3.17 on the design model (3.21)-(3.22). See
// control_responses.hpp for the settings of each figure.
#include "swarmnav/agent/control_responses.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <random>

namespace swarmnav::agent {
namespace {

namespace fs = figure_settings;

/// One axis of the ZOH double integrator.
struct Axis {
  double r = 0.0;  ///< m
  double v = 0.0;  ///< m/s
  void step(double u, double Ts) {
    r += Ts * v + 0.5 * Ts * Ts * u;  // (3.21)
    v += Ts * u;                      // (3.22)
  }
};

std::size_t samples(double duration, double Ts) { return static_cast<std::size_t>(std::lround(duration / Ts)) + 1; }

void record(ResponseSeries& s, double t, const Axis& a, const ControlStep& c) {
  s.t.push_back(t);
  s.r.push_back(a.r);
  s.v.push_back(a.v);
  s.u.push_back(c.u);
  s.u_inf.push_back(c.u_inf);
  s.u_lim.push_back(c.u_lim);
}

ResponseSeries velocity_step(const char* figure, const char* title, double step, double u_sat, double duration,
                             const ControlTuning& tuning) {
  const VelocityGains gains = synthesize_velocity_gains(fs::Ts, tuning.p_v1, tuning.p_v2, tuning.K_Wv);
  VelocityController ctrl(gains);
  ResponseSeries s;
  s.figure = figure;
  s.title = title;
  s.law = ControlLaw::Velocity;
  s.u_sat = u_sat;
  Axis a;
  for (std::size_t k = 0; k < samples(duration, fs::Ts); ++k) {
    const double u = ctrl.step(a.v, step, u_sat);
    record(s, static_cast<double>(k) * fs::Ts, a, ctrl.last());
    s.v_ref.push_back(step);
    a.step(u, fs::Ts);
  }
  return s;
}

/// Position law + limiter on one axis, optional Gaussian measurement noise on r and v.
struct PositionRun {
  double step = 0.0;
  double u_sat = kUnbounded;
  double duration = 0.0;
  std::function<double(double)> v_lim;  ///< limit schedule; empty: no limiter in the figure
  double eps_lim = 0.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 0;
};

ResponseSeries position_response(const char* figure, const char* title, const PositionRun& run,
                                 const ControlTuning& tuning) {
  const PositionGains gains = synthesize_position_gains(fs::Ts, tuning.omega_r, tuning.xi_r, tuning.K_Wr);
  const LimiterParams limiter{tuning.K_lim, run.v_lim ? run.eps_lim : tuning.eps_lim};
  PositionController ctrl(gains, limiter);
  ResponseSeries s;
  s.figure = figure;
  s.title = title;
  s.law = ControlLaw::Position;
  s.u_sat = run.u_sat;
  if (run.v_lim) {
    s.K_lim = limiter.K_lim;
    s.eps_lim = limiter.eps_lim;
  }
  std::mt19937_64 rng(run.seed);
  std::normal_distribution<double> noise(0.0, run.noise_sigma > 0.0 ? run.noise_sigma : 1.0);
  Axis a;
  for (std::size_t k = 0; k < samples(run.duration, fs::Ts); ++k) {
    const double t = static_cast<double>(k) * fs::Ts;
    double r_meas = a.r;
    double v_meas = a.v;
    if (run.noise_sigma > 0.0) {
      r_meas += noise(rng);
      v_meas += noise(rng);
    }
    const double v_lim = run.v_lim ? run.v_lim(t) : kUnbounded;
    const double u = ctrl.step(r_meas, v_meas, run.step, run.u_sat, v_lim);
    record(s, t, a, ctrl.last());
    s.r_ref.push_back(run.step);
    if (run.v_lim) {
      s.v_lim.push_back(v_lim);
      s.limiter_term.push_back(static_cast<int>(ctrl.last().term));
    }
    if (run.noise_sigma > 0.0) {
      s.r_measured.push_back(r_meas);
      s.v_measured.push_back(v_meas);
    }
    a.step(u, fs::Ts);
  }
  return s;
}

/// Tracker starting at e_r(0) = initial_error from a target at rest at the origin (e_v(0) = 0).
ResponseSeries tracker_initial_error(const char* figure, const char* title, double initial_error, double u_sat,
                                     double duration, const ControlTuning& tuning) {
  const TrackerGains gains = synthesize_tracker_gains(fs::Ts, tuning.omega_t, tuning.xi_t, tuning.K_Wt);
  TrackerController ctrl(gains, LimiterParams{tuning.K_lim, tuning.eps_lim});
  ResponseSeries s;
  s.figure = figure;
  s.title = title;
  s.law = ControlLaw::Tracker;
  s.u_sat = u_sat;
  Axis a;
  a.r = initial_error;
  for (std::size_t k = 0; k < samples(duration, fs::Ts); ++k) {
    const double u = ctrl.step(a.r, a.v, 0.0, 0.0, 0.0, u_sat, kUnbounded);
    record(s, static_cast<double>(k) * fs::Ts, a, ctrl.last());
    for (auto* ref : {&s.r_ref, &s.v_ref, &s.u_ref, &s.r_target, &s.v_target}) ref->push_back(0.0);
    a.step(u, fs::Ts);
  }
  return s;
}

}  // namespace

const char* to_string(ControlLaw law) noexcept {
  switch (law) {
    case ControlLaw::Velocity:
      return "velocity";
    case ControlLaw::Position:
      return "position";
    case ControlLaw::Tracker:
      return "tracker";
  }
  return "unknown";
}

ResponseSeries fig_3_5_velocity_step(const ControlTuning& tuning) {
  return velocity_step("3.5", "Maximal velocity step response", fs::velocity_step, fs::velocity_u_sat, 2.0, tuning);
}

ResponseSeries fig_3_6_velocity_step_saturated(const ControlTuning& tuning) {
  return velocity_step("3.6", "Excessive velocity step response with saturation",
                       fs::excessive_factor * fs::velocity_step, fs::velocity_u_sat, 6.0, tuning);
}

ResponseSeries fig_3_8_position_step(const ControlTuning& tuning) {
  PositionRun run;
  run.step = fs::position_step;
  run.u_sat = fs::position_u_sat;
  run.duration = 60.0;
  return position_response("3.8", "Maximal position step response", run, tuning);
}

ResponseSeries fig_3_9_position_step_saturated(const ControlTuning& tuning) {
  PositionRun run;
  run.step = fs::excessive_factor * fs::position_step;
  run.u_sat = fs::position_u_sat;
  run.duration = 120.0;
  return position_response("3.9", "Excessive position step response with saturation", run, tuning);
}

ResponseSeries fig_3_11_tracker_error_unsaturated(const ControlTuning& tuning) {
  return tracker_initial_error("3.11", "Maximal initial position error response without saturation", fs::tracker_error,
                               kUnbounded, 10.0, tuning);
}

ResponseSeries fig_3_12_tracker_error_saturated_excessive(const ControlTuning& tuning) {
  return tracker_initial_error("3.12", "Excessive initial position error response with saturation",
                               fs::excessive_factor * fs::tracker_error, fs::tracker_u_sat, 20.0, tuning);
}

ResponseSeries fig_3_13_tracker_error_saturated(const ControlTuning& tuning) {
  return tracker_initial_error("3.13", "Maximal initial position error response with saturation", fs::tracker_error,
                               fs::tracker_u_sat, 10.0, tuning);
}

ResponseSeries fig_3_14_tracker_following_delayed(const ControlTuning& tuning) {
  const PositionGains target_gains = synthesize_position_gains(fs::Ts, tuning.omega_r, tuning.xi_r, tuning.K_Wr);
  const TrackerGains gains = synthesize_tracker_gains(fs::Ts, tuning.omega_t, tuning.xi_t, tuning.K_Wt);
  const LimiterParams limiter{tuning.K_lim, tuning.eps_lim};
  PositionController target_ctrl(target_gains, limiter);
  TrackerController ctrl(gains, limiter);
  ResponseSeries s;
  s.figure = "3.14";
  s.title = "Tracking error following a position-controlled agent with 0.3 s communication delay";
  s.law = ControlLaw::Tracker;
  s.u_sat = fs::tracker_u_sat;
  struct Broadcast {
    double r, v, u;
  };
  // The tracker receives what the target broadcast delay_samples ago; before the first
  // broadcast arrives it holds the target's initial state (at rest at the origin).
  std::deque<Broadcast> in_flight(static_cast<std::size_t>(fs::delay_samples), Broadcast{0.0, 0.0, 0.0});
  Axis target;
  Axis a;
  const std::size_t n = samples(60.0, fs::Ts);
  for (std::size_t k = 0; k < n; ++k) {
    // Two phases: both laws use the states of sample k, then both axes advance.
    const double u_target = target_ctrl.step(target.r, target.v, fs::position_step, fs::position_u_sat, kUnbounded);
    in_flight.push_back({target.r, target.v, u_target});
    const Broadcast seen = in_flight.front();
    in_flight.pop_front();
    const double u = ctrl.step(a.r, a.v, seen.r, seen.v, seen.u, fs::tracker_u_sat, kUnbounded);
    record(s, static_cast<double>(k) * fs::Ts, a, ctrl.last());
    s.r_ref.push_back(seen.r);
    s.v_ref.push_back(seen.v);
    s.u_ref.push_back(seen.u);
    s.r_target.push_back(target.r);
    s.v_target.push_back(target.v);
    target.step(u_target, fs::Ts);
    a.step(u, fs::Ts);
  }
  return s;
}

ResponseSeries fig_3_15_velocity_limit_steps(const ControlTuning& tuning) {
  PositionRun run;
  run.step = fs::limiter_step;
  run.u_sat = fs::position_u_sat;
  run.duration = 60.0;
  run.v_lim = [](double t) {
    if (t < fs::limit_second_time) return fs::limit_first;
    if (t < fs::limit_release_time) return fs::limit_second;
    return kUnbounded;
  };
  run.eps_lim = tuning.eps_lim;
  return position_response("3.15", "Velocity limit steps response without noise", run, tuning);
}

namespace {
ResponseSeries chattering_run(const char* figure, const char* title, double eps_lim, std::uint64_t seed,
                              const ControlTuning& tuning) {
  PositionRun run;
  run.step = fs::limiter_step;
  run.u_sat = fs::position_u_sat;
  run.duration = 30.0;
  run.v_lim = [](double t) { return (t >= fs::stop_time && t < fs::stop_release_time) ? 0.0 : kUnbounded; };
  run.eps_lim = eps_lim;
  run.noise_sigma = fs::noise_sigma;
  run.seed = seed;
  return position_response(figure, title, run, tuning);
}
}  // namespace

ResponseSeries fig_3_16_limiter_chattering(std::uint64_t seed, const ControlTuning& tuning) {
  return chattering_run("3.16", "Velocity limit steps response with chattering (eps_lim = 0)", 0.0, seed, tuning);
}

ResponseSeries fig_3_17_limiter_no_chattering(std::uint64_t seed, const ControlTuning& tuning) {
  // 3.2.6: eps_lim = 3 sigma_n, noise beyond it occurs in about 3 samples out of 1000.
  return chattering_run("3.17", "Velocity limit steps response without chattering (eps_lim = 3 sigma)",
                        3.0 * fs::noise_sigma, seed, tuning);
}

std::vector<ResponseSeries> controller_figures(std::uint64_t seed) {
  return {fig_3_5_velocity_step(),
          fig_3_6_velocity_step_saturated(),
          fig_3_8_position_step(),
          fig_3_9_position_step_saturated(),
          fig_3_11_tracker_error_unsaturated(),
          fig_3_12_tracker_error_saturated_excessive(),
          fig_3_13_tracker_error_saturated(),
          fig_3_14_tracker_following_delayed(),
          fig_3_15_velocity_limit_steps(),
          fig_3_16_limiter_chattering(seed),
          fig_3_17_limiter_no_chattering(seed)};
}

double settling_time(const std::vector<double>& t, const std::vector<double>& y, double y_final, double band) {
  if (y.empty() || t.size() != y.size()) return 0.0;
  const double tolerance = band * std::abs(y_final - y.front());
  if (tolerance == 0.0) return 0.0;
  for (std::size_t k = y.size(); k-- > 0;) {
    if (!(std::abs(y[k] - y_final) <= tolerance)) return k + 1 < y.size() ? t[k + 1] : kUnbounded;
  }
  return t.front();
}

double overshoot(const std::vector<double>& y, double y_final) {
  if (y.empty()) return 0.0;
  const double amplitude = y_final - y.front();
  if (amplitude == 0.0) return 0.0;
  const double direction = amplitude > 0.0 ? 1.0 : -1.0;
  double worst = 0.0;
  for (const double value : y) worst = std::max(worst, direction * (value - y_final));
  return worst / std::abs(amplitude);
}

std::vector<double> position_error(const ResponseSeries& series) {
  const std::vector<double>& ref = series.r_target.empty() ? series.r_ref : series.r_target;
  std::vector<double> e;
  if (ref.size() != series.r.size()) return e;
  e.reserve(ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) e.push_back(series.r[k] - ref[k]);
  return e;
}

std::size_t count_limiter_switches(const ResponseSeries& series, double t_begin, double t_end) {
  std::size_t switches = 0;
  const std::size_t n = std::min(series.t.size(), series.limiter_term.size());
  for (std::size_t k = 1; k < n; ++k) {
    if (series.t[k] >= t_begin && series.t[k] < t_end && series.limiter_term[k] != series.limiter_term[k - 1])
      ++switches;
  }
  return switches;
}

}  // namespace swarmnav::agent
