// `swarmnav assign`: optimal assignment (thesis 4.3.2).
//   swarmnav assign --costs FILE.csv [--json]
//       any rectangular cost matrix (rows = agents <= columns = tasks), solved exactly.
//   swarmnav assign --positions FILE.csv --spacing D [--yaw DEG] [--json]
//       followers to formation slots around the leader with the cost (4.12).
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/tools/assign_csv.hpp"
#include "swarmnav/tools/command.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace sa = swarmnav::agent;

using swarmnav::tools::AgentRow;

struct AssignOptions {
  std::string costs;
  std::string positions;
  double spacing = 0.0;
  double yaw_deg = 0.0;
  bool json = false;
};

void run_costs(const AssignOptions& o) {
  const sa::CostMatrix c = swarmnav::tools::read_costs(o.costs);
  const sa::AssignmentResult r = sa::solve_assignment(c);
  if (o.json) {
    std::cout
        << nlohmann::json{{"rows", c.rows()}, {"cols", c.cols()}, {"assignment", r.col_of_row}, {"cost", r.cost}}.dump()
        << "\n";
    return;
  }
  std::cout << fmt::format("{} rows x {} columns, optimal cost {}\n", c.rows(), c.cols(), r.cost);
  std::cout << fmt::format("{:>6} {:>7} {:>14}\n", "row", "column", "cost");
  for (std::size_t i = 0; i < r.col_of_row.size(); ++i) {
    std::cout << fmt::format("{:>6} {:>7} {:>14}\n", i, r.col_of_row[i],
                             c(static_cast<Eigen::Index>(i), r.col_of_row[i]));
  }
}

void run_positions(const AssignOptions& o) {
  const std::vector<AgentRow> agents = swarmnav::tools::read_positions(o.positions);
  const AgentRow& leader = agents.front();
  std::vector<AgentRow> followers(agents.begin() + 1, agents.end());
  // Followers ordered by agent id (4.3.2).
  std::sort(followers.begin(), followers.end(), [](const AgentRow& a, const AgentRow& b) { return a.id < b.id; });
  const double alpha = o.yaw_deg * std::acos(-1.0) / 180.0;
  const sa::Formation f = sa::make_formation(static_cast<int>(agents.size()), o.spacing, alpha);
  std::vector<Eigen::Vector2d> r_o;
  for (const auto& a : followers) r_o.push_back(a.r_o);
  const sa::CostMatrix c_dm = sa::slot_cost_matrix(r_o, leader.r_o, f, f.d_r);
  const std::vector<int> slot = sa::assign_slots(r_o, leader.r_o, f);
  double total_dm = 0.0;
  for (std::size_t i = 0; i < slot.size(); ++i) total_dm += c_dm(static_cast<Eigen::Index>(i), slot[i]);
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    std::vector<swarmnav::core::AgentId> ids;
    for (std::size_t i = 0; i < followers.size(); ++i) {
      const auto& h = f.offsets[static_cast<std::size_t>(slot[i])];
      const Eigen::Vector2d target = leader.r_o + h.r_o;
      rows.push_back({{"id", followers[i].id},
                      {"north", followers[i].r_o.x()},
                      {"east", followers[i].r_o.y()},
                      {"slot", slot[i]},
                      {"a", h.a},
                      {"b", h.b},
                      {"rho", h.rho},
                      {"target_north", target.x()},
                      {"target_east", target.y()},
                      {"cost", c_dm(static_cast<Eigen::Index>(i), slot[i]) / 10.0}});
      ids.push_back(followers[i].id);
    }
    const nlohmann::json out{{"leader", {{"id", leader.id}, {"north", leader.r_o.x()}, {"east", leader.r_o.y()}}},
                             {"rho_max", f.rho_max},
                             {"m_max", f.m_max},
                             {"m", f.m},
                             {"ids", ids},
                             {"assignment", slot},
                             {"cost", total_dm / 10.0},
                             {"followers", rows}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format(
      "leader {} at ({}, {}) m; N = {}, rho_max = {}, M = {} slots; total cost {:.1f} m "
      "(4.12, rounded up to the decimetre)\n",
      leader.id, leader.r_o.x(), leader.r_o.y(), agents.size(), f.rho_max, f.m, total_dm / 10.0);
  std::cout << fmt::format("{:>10} {:>5} {:>4} {:>4} {:>10} {:>10} {:>8}\n", "follower", "slot", "a", "b", "north",
                           "east", "cost");
  for (std::size_t i = 0; i < followers.size(); ++i) {
    const auto& h = f.offsets[static_cast<std::size_t>(slot[i])];
    const Eigen::Vector2d target = leader.r_o + h.r_o;
    std::cout << fmt::format("{:>10} {:>5} {:>4} {:>4} {:>10.3f} {:>10.3f} {:>8.1f}\n", followers[i].id, slot[i], h.a,
                             h.b, target.x(), target.y(), c_dm(static_cast<Eigen::Index>(i), slot[i]) / 10.0);
  }
}

}  // namespace

namespace swarmnav::tools {

void setup_assign(CLI::App& app, int& code) {
  auto opts = std::make_shared<AssignOptions>();
  auto* costs = app.add_option("--costs", opts->costs,
                               "CSV cost matrix: one row per agent, one column per task, rows <= columns; "
                               "'#' lines and blank lines ignored");
  auto* positions = app.add_option("--positions", opts->positions,
                                   "CSV of agents 'id,north,east' (m, NED; optional header line id,north,east; "
                                   "'#' lines ignored); the FIRST agent is the leader, the others are followers");
  costs->excludes(positions);
  auto* spacing = app.add_option("--spacing", opts->spacing, "formation spacing d_r in m (with --positions)");
  spacing->needs(positions);
  app.add_option("--yaw", opts->yaw_deg, "formation yaw alpha in degrees (with --positions)")
      ->capture_default_str()
      ->needs(positions);
  app.add_flag("--json", opts->json,
               "print JSON: assignment (0-based column of each row; with --positions the slot of each follower "
               "in id order, see ids) and cost (with --positions in m after rounding each cost up to the dm)");
  app.footer(
      "--positions: the formation is built for N = number of agents in the file (4.8-4.11); followers are "
      "ordered by id and each gets a slot (index into `swarmnav formation` offsets) minimising the sum of "
      "(4.12) costs: distance from the follower to leader position + slot offset, plus rho_max * d_r for "
      "a slot on the outer ring, rounded up to the decimetre.");
  app.callback([opts] {
    if (opts->costs.empty() == opts->positions.empty())
      throw std::invalid_argument("give exactly one of --costs FILE or --positions FILE");
    if (!opts->positions.empty()) {
      if (!(opts->spacing > 0.0) || !std::isfinite(opts->spacing))
        throw std::invalid_argument("--positions needs --spacing D with D > 0 m");
      run_positions(*opts);
    } else {
      run_costs(*opts);
    }
  });
}

}  // namespace swarmnav::tools
