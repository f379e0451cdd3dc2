// `swarmnav report --controllers`: the controller figures 3.5-3.17 simulated by the real control
// code (agent/control_responses.hpp), with the settling time / overshoot measured on each series.
#include "swarmnav/agent/control_responses.hpp"
#include "swarmnav/tools/report.hpp"

#include <cmath>
#include <sstream>

namespace swarmnav::tools::report {
namespace {

nlohmann::json arr(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v)
    a.push_back(std::isfinite(x) ? nlohmann::json(std::round(x * 1e6) / 1e6) : nlohmann::json(nullptr));
  return a;
}

nlohmann::json ln(const std::string& label, const std::vector<double>& t, const std::vector<double>& y,
                  bool dash = false) {
  nlohmann::json l = {{"label", label}, {"x", arr(t)}, {"y", arr(y)}};
  if (dash) l["dash"] = true;
  return l;
}

std::string fmt(double x, const char* unit) {
  std::ostringstream os;
  if (!std::isfinite(x)) return "not settled";
  os.precision(3);
  os << x << unit;
  return os.str();
}

}  // namespace

nlohmann::json controllers_report_data(std::uint64_t seed) {
  using agent::ControlLaw;
  nlohmann::json data = {{"kind", "controllers"}, {"figures", nlohmann::json::array()}, {"seed", seed}};
  for (const auto& s : agent::controller_figures(seed)) {
    const std::string id = "fig" + s.figure;
    std::string caption;
    auto add = [&](const std::string& suffix, const std::string& what, const char* unit, nlohmann::json lines) {
      data["figures"].push_back({{"id", id + "_" + suffix},
                                 {"group", "Fig " + s.figure + " " + s.title},
                                 {"title", "Fig " + s.figure + " — " + what},
                                 {"type", "xy"},
                                 {"x_label", "t (s)"},
                                 {"unit", unit},
                                 {"lines", std::move(lines)},
                                 {"caption", caption}});
    };
    if (s.law == ControlLaw::Velocity) {
      const double ref = s.v_ref.empty() ? 0.0 : s.v_ref.back();
      caption = "settling time (±5 %) " + fmt(agent::settling_time(s.t, s.v, ref), " s") + ", overshoot " +
                fmt(100.0 * agent::overshoot(s.v, ref), " %");
      add("v", "velocity", "m/s", {ln("v", s.t, s.v), ln("v_ref", s.t, s.v_ref, true)});
    } else if (s.law == ControlLaw::Position) {
      const double ref = s.r_ref.empty() ? 0.0 : s.r_ref.back();
      caption = "settling time (±5 %) " + fmt(agent::settling_time(s.t, s.r, ref), " s") + ", overshoot " +
                fmt(100.0 * agent::overshoot(s.r, ref), " %");
      if (!s.limiter_term.empty()) {
        const auto last = s.t.empty() ? 0.0 : s.t.back();
        caption +=
            ", limiter switches (whole run) " + std::to_string(agent::count_limiter_switches(s, 0.0, last + s.Ts));
      }
      add("r", "position", "m", {ln("r", s.t, s.r), ln("r_ref", s.t, s.r_ref, true)});
      nlohmann::json vl = {ln("v", s.t, s.v)};
      if (!s.v_lim.empty()) vl.push_back(ln("v_lim (gap: released)", s.t, s.v_lim, true));
      add("v", "velocity", "m/s", std::move(vl));
    } else {
      const auto err = agent::position_error(s);
      double worst = 0.0;
      for (double e : err) worst = std::max(worst, std::abs(e));
      // Settling and undershoot mean something for an initial error (Figs 3.11-3.13); a tracker
      // that starts on its target (Fig 3.14) is judged by its largest error.
      if (!err.empty() && std::abs(err.front()) > 0.0)
        caption = "error settling time (±5 %) " + fmt(agent::settling_time(s.t, err, 0.0), " s") + ", undershoot " +
                  fmt(100.0 * agent::overshoot(err, 0.0), " %") + ", ";
      caption += "max |error| " + fmt(worst, " m");
      add("e", "position error", "m", {ln("r - r_target", s.t, err)});
      nlohmann::json rl = {ln("r", s.t, s.r)};
      if (!s.r_target.empty()) rl.push_back(ln("r_target", s.t, s.r_target, true));
      add("r", "position", "m", std::move(rl));
    }
    nlohmann::json ul = {ln("u (applied)", s.t, s.u), ln("u_inf (law)", s.t, s.u_inf, true)};
    add("u", "command input", "m/s²", std::move(ul));
  }
  return data;
}

}  // namespace swarmnav::tools::report
