// `swarmnav assign`: optimal assignment (thesis 4.3.2).
//   swarmnav assign --costs FILE.csv [--json]
//       any rectangular cost matrix (rows = agents <= columns = tasks), solved exactly.
//   swarmnav assign --positions FILE.csv --spacing D [--yaw DEG] [--json]
//       followers to formation slots around the leader with the cost (4.12).
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/agent/formation.hpp"
#include "swarmnav/tools/command.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace sa = swarmnav::agent;

struct CsvField {
  std::string text;
  int column = 0;  // 1-based
};

struct CsvLine {
  int number = 0;  // 1-based line number in the file
  std::vector<CsvField> fields;
};

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Reads the non-blank, non-comment ('#') lines of a comma-separated file.
std::vector<CsvLine> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::vector<CsvLine> lines;
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    CsvLine parsed;
    parsed.number = number;
    std::size_t start = 0;
    int column = 1;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      parsed.fields.push_back(
          {trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)), column});
      if (comma == std::string::npos) break;
      start = comma + 1;
      ++column;
    }
    lines.push_back(std::move(parsed));
  }
  return lines;
}

[[noreturn]] void fail_at(const std::string& path, int line, int column, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: line {}, column {}: {}", path, line, column, what));
}

double parse_number(const std::string& path, int line, const CsvField& f, const char* what) {
  if (f.text.empty()) fail_at(path, line, f.column, fmt::format("empty field, expected {}", what));
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(f.text.c_str(), &end);
  if (end != f.text.c_str() + f.text.size() || errno == ERANGE)
    fail_at(path, line, f.column, fmt::format("'{}' is not {}", f.text, what));
  if (!std::isfinite(x)) fail_at(path, line, f.column, fmt::format("'{}' is not finite, expected {}", f.text, what));
  return x;
}

bool looks_numeric(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// --costs: every line is one row of the matrix; all rows have the same number of values.
sa::CostMatrix read_costs(const std::string& path) {
  const std::vector<CsvLine> lines = read_csv(path);
  if (lines.empty()) throw std::runtime_error(path + ": no cost rows (empty file)");
  const std::size_t cols = lines.front().fields.size();
  sa::CostMatrix c(static_cast<Eigen::Index>(lines.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const CsvLine& l = lines[i];
    if (l.fields.size() != cols) {
      fail_at(path, l.number, static_cast<int>(std::min(l.fields.size(), cols)) + 1,
              fmt::format("{} values, expected {} as on line {}", l.fields.size(), cols, lines.front().number));
    }
    for (std::size_t j = 0; j < cols; ++j)
      c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          parse_number(path, l.number, l.fields[j], "a cost");
  }
  if (c.rows() > c.cols()) {
    throw std::runtime_error(
        fmt::format("{}: {} rows (agents) but only {} columns (tasks); every row needs its own "
                    "column",
                    path, c.rows(), c.cols()));
  }
  return c;
}

struct AgentRow {
  swarmnav::core::AgentId id = 0;
  Eigen::Vector2d r_o = Eigen::Vector2d::Zero();
  int line = 0;
};

// --positions: optional header "id,north,east"; then one agent per line, the leader first.
std::vector<AgentRow> read_positions(const std::string& path) {
  std::vector<CsvLine> lines = read_csv(path);
  if (!lines.empty() && !looks_numeric(lines.front().fields.front().text)) {
    const CsvLine& h = lines.front();
    static const char* kHeader[3] = {"id", "north", "east"};
    for (int k = 0; k < 3; ++k) {
      std::string got = k < static_cast<int>(h.fields.size()) ? h.fields[k].text : "";
      std::transform(got.begin(), got.end(), got.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (got != kHeader[k]) fail_at(path, h.number, k + 1, fmt::format("header must be id,north,east, got '{}'", got));
    }
    if (h.fields.size() != 3) fail_at(path, h.number, 4, "header must be id,north,east");
    lines.erase(lines.begin());
  }
  std::vector<AgentRow> agents;
  std::map<swarmnav::core::AgentId, int> seen;  // id -> line
  for (const CsvLine& l : lines) {
    if (l.fields.size() != 3) {
      fail_at(path, l.number, static_cast<int>(std::min<std::size_t>(l.fields.size(), 3)) + 1,
              fmt::format("{} values, expected 3 (id,north,east)", l.fields.size()));
    }
    const CsvField& id_field = l.fields[0];
    errno = 0;
    char* end = nullptr;
    const unsigned long long id = std::strtoull(id_field.text.c_str(), &end, 10);
    if (id_field.text.empty() || !std::isdigit(static_cast<unsigned char>(id_field.text[0])) ||
        end != id_field.text.c_str() + id_field.text.size() || errno == ERANGE || id > 0xFFFFFFFFULL) {
      fail_at(path, l.number, id_field.column,
              fmt::format("'{}' is not an agent id (integer 0..4294967295)", id_field.text));
    }
    AgentRow a;
    a.id = static_cast<swarmnav::core::AgentId>(id);
    a.line = l.number;
    a.r_o = Eigen::Vector2d(parse_number(path, l.number, l.fields[1], "a north position in m"),
                            parse_number(path, l.number, l.fields[2], "an east position in m"));
    const auto [it, inserted] = seen.emplace(a.id, l.number);
    if (!inserted) fail_at(path, l.number, 1, fmt::format("agent id {} already given on line {}", a.id, it->second));
    agents.push_back(a);
  }
  if (agents.size() < 2) throw std::runtime_error(path + ": need the leader and at least one follower");
  return agents;
}

struct AssignOptions {
  std::string costs;
  std::string positions;
  double spacing = 0.0;
  double yaw_deg = 0.0;
  bool json = false;
};

void run_costs(const AssignOptions& o) {
  const sa::CostMatrix c = read_costs(o.costs);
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
  const std::vector<AgentRow> agents = read_positions(o.positions);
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
