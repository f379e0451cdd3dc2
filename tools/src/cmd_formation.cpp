// `swarmnav formation --agents N [--spacing D] [--yaw DEG] [--json]`: the hexagonal formation
// pattern of thesis 4.3.2 (4.3-4.11) - rho_max, M_max, M and every offset.
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/tools/command.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>

namespace {

// Prints lattice coordinates without rounding noise (-0.000, 3e-16).
double clean(double x, double scale) { return std::abs(x) < 1e-9 * scale ? 0.0 : x; }

struct FormationOptions {
  int agents = 0;
  double spacing = 5.0;  // m, d_r of Table 4.3
  double yaw_deg = 0.0;  // deg, alpha of Table 4.3
  bool json = false;
};

}  // namespace

namespace swarmnav::tools {

void setup_formation(CLI::App& app, int& code) {
  auto opts = std::make_shared<FormationOptions>();
  app.add_option("--agents", opts->agents, "swarm size N, leader included (>= 2)")->required();
  app.add_option("--spacing", opts->spacing, "formation spacing d_r in m (> 0)")->capture_default_str();
  app.add_option("--yaw", opts->yaw_deg, "formation yaw alpha in degrees")->capture_default_str();
  app.add_flag("--json", opts->json,
               "print JSON: rho_max, m_max, m, chi, agents, spacing, yaw_deg and offsets "
               "[{index, a, b, north, east, rho}]");
  app.footer(
      "Offsets are h_1..h_M relative to the leader: axial coordinates (a, b) in the hexagonal frame (4.3-4.5), "
      "north/east in m (NED), rho = hexagonal distance to the leader (4.6). Order: by rho, then along each "
      "ring from the corner (rho, 0) on x_h towards y_h.");
  app.callback([opts] {
    const double alpha = opts->yaw_deg * std::acos(-1.0) / 180.0;
    const swarmnav::agent::Formation f = swarmnav::agent::make_formation(opts->agents, opts->spacing, alpha);
    if (opts->json) {
      nlohmann::json offsets = nlohmann::json::array();
      for (std::size_t k = 0; k < f.offsets.size(); ++k) {
        const auto& h = f.offsets[k];
        offsets.push_back({{"index", k},
                           {"a", h.a},
                           {"b", h.b},
                           {"north", clean(h.r_o.x(), f.d_r)},
                           {"east", clean(h.r_o.y(), f.d_r)},
                           {"rho", h.rho}});
      }
      const nlohmann::json out{{"agents", f.n_agents},
                               {"spacing", f.d_r},
                               {"yaw_deg", opts->yaw_deg},
                               {"rho_max", f.rho_max},
                               {"m_max", f.m_max},
                               {"chi", f.chi},
                               {"m", f.m},
                               {"offsets", offsets}};
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("N = {}, d_r = {} m, alpha = {} deg\n", f.n_agents, f.d_r, opts->yaw_deg);
    std::cout << fmt::format("rho_max = {}, M_max = {}, chi = {}, M = {} (M - N + 1 = {})\n", f.rho_max, f.m_max, f.chi,
                             f.m, f.m - f.n_agents + 1);
    std::cout << fmt::format("{:>5} {:>4} {:>4} {:>10} {:>10} {:>4}\n", "slot", "a", "b", "north", "east", "rho");
    for (std::size_t k = 0; k < f.offsets.size(); ++k) {
      const auto& h = f.offsets[k];
      std::cout << fmt::format("{:>5} {:>4} {:>4} {:>10.3f} {:>10.3f} {:>4}\n", k, h.a, h.b, clean(h.r_o.x(), f.d_r),
                               clean(h.r_o.y(), f.d_r), h.rho);
    }
  });
}

}  // namespace swarmnav::tools
