// `swarmnav gains`: controller gains by pole placement (thesis 3.2).
//
//   swarmnav gains --law velocity --ts 0.1 --poles 0.3,0.8     (3.28)
//   swarmnav gains --law position --omega 0.23 --xi 0.71       (3.36)-(3.40)
//   swarmnav gains --law tracker --omega 1.5 --xi 0.71         (3.36)-(3.40), no K_F
//
// --kw K adds the anti-windup gain K_W to the output; --json prints one object with the gains
// that apply to the law (K_P, K_I, K_D, K_F, K_W), plus law, Ts and the closed-loop poles.
#include "swarmnav/agent/control.hpp"
#include "swarmnav/tools/command.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <complex>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace swarmnav::agent;

constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::string law;
  double Ts = 0.1;
  std::vector<double> poles;
  double omega = 0.0;
  double xi = 0.0;
  double K_W = 0.0;
  bool json = false;
  CLI::Option* poles_opt = nullptr;
  CLI::Option* omega_opt = nullptr;
  CLI::Option* xi_opt = nullptr;
  CLI::Option* kw_opt = nullptr;
};

[[noreturn]] void bad(const std::string& option, const std::string& message) {
  throw std::invalid_argument(option + ": " + message);
}

std::string num(double x) { return fmt::format("{:g}", x); }

struct Gain {
  const char* name;
  double value;
  const char* unit;
};

void validate(const Options& o) {
  if (!(std::isfinite(o.Ts) && o.Ts > 0.0)) bad("--ts", num(o.Ts) + " must be a finite sampling period > 0 s");
  const bool velocity = o.law == "velocity";
  if (velocity) {
    if (o.poles_opt->count() == 0) bad("--poles", "--law velocity needs --poles P1,P2");
    if (o.omega_opt->count() > 0) bad("--omega", "does not apply to --law velocity (use --poles)");
    if (o.xi_opt->count() > 0) bad("--xi", "does not apply to --law velocity (use --poles)");
    if (o.poles.size() != 2) bad("--poles", fmt::format("needs exactly two poles P1,P2, got {}", o.poles.size()));
    for (const double p : o.poles)
      if (!(p > 0.0 && p < 1.0)) bad("--poles", "pole " + num(p) + " is outside (0, 1)");
    if (!(o.poles[0] <= o.poles[1]))
      bad("--poles", fmt::format("P1 = {:g} must be <= P2 = {:g} (the zero compensates the slow pole P2)", o.poles[0],
                                 o.poles[1]));
  } else {
    if (o.poles_opt->count() > 0) bad("--poles", "does not apply to --law " + o.law + " (use --omega and --xi)");
    if (o.omega_opt->count() == 0) bad("--omega", "--law " + o.law + " needs --omega");
    if (o.xi_opt->count() == 0) bad("--xi", "--law " + o.law + " needs --xi");
    const double omega_max = 2.0 * kPi / o.Ts;
    if (!(o.omega > 0.0 && o.omega < omega_max))
      bad("--omega", fmt::format("{:g} is outside (0, 2*pi/Ts) = (0, {:g}) rad/s", o.omega, omega_max));
    if (!(o.xi > 0.0 && o.xi < 1.0)) bad("--xi", num(o.xi) + " is outside (0, 1)");
  }
  if (o.kw_opt->count() > 0 && !(std::isfinite(o.K_W) && o.K_W >= 0.0))
    bad("--kw", num(o.K_W) + " must be finite and >= 0");
}

void run(const Options& o) {
  validate(o);
  const bool with_kw = o.kw_opt->count() > 0;
  std::vector<Gain> gains;
  std::vector<std::complex<double>> poles;
  std::string setting;
  if (o.law == "velocity") {
    const VelocityGains g = synthesize_velocity_gains(o.Ts, o.poles[0], o.poles[1], o.K_W);
    gains.push_back({"K_P", g.K_P, "1/s"});
    gains.push_back({"K_I", g.K_I, "1/s"});
    gains.push_back({"K_F", g.K_F, "1/s"});
    if (with_kw) gains.push_back({"K_W", g.K_W, "s"});
    poles = {o.poles[0], o.poles[1]};
    setting = fmt::format("poles {:g}, {:g}  (3.28)", o.poles[0], o.poles[1]);
  } else {
    const PositionPoles p = poles_from_omega_xi(o.Ts, o.omega, o.xi);
    poles = {p.p_12, std::conj(p.p_12), p.p_3};
    setting = fmt::format("omega {:g} rad/s, xi {:g}  (3.36)-(3.40)", o.omega, o.xi);
    if (o.law == "position") {
      const PositionGains g = synthesize_position_gains(o.Ts, p, o.K_W);
      gains.push_back({"K_P", g.K_P, "1/s^2"});
      gains.push_back({"K_I", g.K_I, "1/s^2"});
      gains.push_back({"K_D", g.K_D, "1/s"});
      gains.push_back({"K_F", g.K_F, "1/s^2"});
    } else {
      const TrackerGains g = synthesize_tracker_gains(o.Ts, p, o.K_W);
      gains.push_back({"K_P", g.K_P, "1/s^2"});
      gains.push_back({"K_I", g.K_I, "1/s^2"});
      gains.push_back({"K_D", g.K_D, "1/s"});
    }
    if (with_kw) gains.push_back({"K_W", o.K_W, "s^2"});
  }

  if (o.json) {
    nlohmann::json out{{"law", o.law}, {"Ts", o.Ts}};
    for (const Gain& g : gains) out[g.name] = g.value;
    nlohmann::json pole_list = nlohmann::json::array();
    for (const auto& p : poles) pole_list.push_back({p.real(), p.imag()});
    out["poles"] = pole_list;
    std::cout << out.dump() << "\n";
    return;
  }
  std::cout << fmt::format("{} law, Ts = {:g} s, {}\n", o.law, o.Ts, setting);
  std::cout << fmt::format("  {:<5}{:>14}  {}\n", "gain", "value", "unit");
  for (const Gain& g : gains) std::cout << fmt::format("  {:<5}{:>14.6g}  {}\n", g.name, g.value, g.unit);
  std::cout << "  closed-loop poles:";
  for (const auto& p : poles) {
    if (p.imag() == 0.0) std::cout << fmt::format(" {:.6g}", p.real());
    else std::cout << fmt::format(" {:.6g}{:+.6g}j", p.real(), p.imag());
  }
  std::cout << "\n";
}

}  // namespace

namespace swarmnav::tools {

void setup_gains(CLI::App& app, int& code) {
  auto opts = std::make_shared<Options>();
  app.add_option("--law", opts->law, "control law: velocity (3.28), position or tracker (3.36-3.40)")
      ->required()
      ->check(CLI::IsMember({"velocity", "position", "tracker"}));
  app.add_option("--ts", opts->Ts, "sampling period Ts in s")->capture_default_str();
  opts->poles_opt =
      app.add_option("--poles", opts->poles, "velocity law: two real poles P1,P2 in (0,1), P1 <= P2")->delimiter(',');
  opts->omega_opt =
      app.add_option("--omega", opts->omega, "position/tracker: natural pulsation in rad/s, (0, 2*pi/Ts)");
  opts->xi_opt = app.add_option("--xi", opts->xi, "position/tracker: damping in (0, 1)");
  opts->kw_opt = app.add_option("--kw", opts->K_W, "anti-windup gain K_W to include (s for velocity, s^2 otherwise)");
  app.add_flag("--json", opts->json, "print the gains as one JSON object");
  app.callback([opts] { run(*opts); });
}

}  // namespace swarmnav::tools
