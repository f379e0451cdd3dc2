// The JSON embedded in the report of a study folder: success rate against corridor width per
// shape (thesis Fig 5.13) from runs.csv, delay/loss heat maps from sweep.csv, and the fault
// campaign's table from faults.csv (docs/REPORT.md).
#include "swarmnav/tools/report.hpp"
#include "swarmnav/tools/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace swarmnav::tools::report {
namespace fs = std::filesystem;
namespace {

// Column names are matched loosely ("failure cause", "failure_cause", "Failure-Cause").
std::string norm(const std::string& s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

int find_column(const CsvTable& t, std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (std::size_t i = 0; i < t.header.size(); ++i)
      if (norm(t.header[i]) == norm(name)) return static_cast<int>(i);
  return -1;
}

bool parse_number(const std::string& s, double& x) {
  if (s.empty()) return false;
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

// success column: 1/0, true/false, yes/no.
double parse_success(const CsvTable& t, std::size_t r, int col) {
  const std::string v = norm(t.rows[r][col]);
  if (v == "1" || v == "true" || v == "yes" || v == "success") return 1.0;
  if (v == "0" || v == "false" || v == "no" || v == "failure" || v == "fail") return 0.0;
  throw std::runtime_error(t.file.string() + ":" + std::to_string(t.lines[r]) + ": column '" + t.header[col] +
                           "': not a success flag: '" + t.rows[r][col] + "'");
}

double number_at(const CsvTable& t, std::size_t r, int col) {
  double x;
  if (!parse_number(t.rows[r][col], x))
    throw std::runtime_error(t.file.string() + ":" + std::to_string(t.lines[r]) + ": column '" + t.header[col] +
                             "': not a number: '" + t.rows[r][col] + "'");
  return x;
}

nlohmann::json nan_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

void add_runs(const CsvTable& t, nlohmann::json& data) {
  const int c_shape = find_column(t, {"shape"}), c_width = find_column(t, {"width", "w"}),
            c_success = find_column(t, {"success"}), c_cause = find_column(t, {"failure cause", "cause", "failure"});
  if (c_width < 0 || c_success < 0)
    throw std::runtime_error(t.file.string() + ": expected columns 'width' and 'success' (have: " + [&] {
      std::string s;
      for (auto& h : t.header) s += (s.empty() ? "" : ",") + h;
      return s;
    }() + ")");
  const int c_pair = find_column(t, {"min pair distance", "min_pair", "min_pair_distance"}),
            c_wall = find_column(t, {"min wall distance", "min_wall", "min_wall_distance"}),
            c_rank = find_column(t, {"max rank", "max_rank"}), c_time = find_column(t, {"time", "t"});
  struct Cell {
    int n = 0;
    double ok = 0;
    std::map<std::string, int> causes;
    double pair = INFINITY, wall = INFINITY, rank = -INFINITY, time = 0;
    int n_time = 0;
  };
  std::map<std::string, std::map<double, Cell>> cells;
  // Runs without a corridor width (width <= 0 or not a number, e.g. the building of 5.4) are not
  // part of Fig 5.13; they are plotted run by run.
  const int c_seed = find_column(t, {"seed"}), c_agents = find_column(t, {"agents", "N"});
  struct Single {
    double seed, pair, wall, rank, agents;
  };
  std::map<std::string, std::vector<Single>> singles;
  auto num_or_nan = [&](std::size_t r, int col) {
    double x;
    return col >= 0 && parse_number(t.rows[r][col], x) ? x : NAN;
  };
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string shape = c_shape >= 0 ? t.rows[r][c_shape] : "all";
    const double width = number_at(t, r, c_width);
    if (!(std::isfinite(width) && width > 0.0)) {
      singles[shape].push_back({c_seed >= 0 ? num_or_nan(r, c_seed) : static_cast<double>(r), num_or_nan(r, c_pair),
                                num_or_nan(r, c_wall), num_or_nan(r, c_rank), num_or_nan(r, c_agents)});
    }
    Cell& c = cells[shape][std::isfinite(width) && width > 0.0 ? width : 0.0];
    const double s = parse_success(t, r, c_success);
    ++c.n, c.ok += s;
    if (s < 0.5 && c_cause >= 0) ++c.causes[t.rows[r][c_cause].empty() ? "unknown" : t.rows[r][c_cause]];
    double x;
    if (c_pair >= 0 && parse_number(t.rows[r][c_pair], x)) c.pair = std::min(c.pair, x);
    if (c_wall >= 0 && parse_number(t.rows[r][c_wall], x)) c.wall = std::min(c.wall, x);
    if (c_rank >= 0 && parse_number(t.rows[r][c_rank], x)) c.rank = std::max(c.rank, x);
    if (c_time >= 0 && parse_number(t.rows[r][c_time], x)) c.time += x, ++c.n_time;
  }
  nlohmann::json lines = nlohmann::json::array(), table = nlohmann::json::array();
  for (const auto& [shape, by_width] : cells) {
    nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
    for (const auto& [w, c] : by_width) {
      if (w > 0.0) xs.push_back(w), ys.push_back(100.0 * c.ok / c.n);
      nlohmann::json causes = nlohmann::json::object();
      for (const auto& [k, v] : c.causes) causes[k] = v;
      table.push_back({{"shape", shape},
                       {"width", w > 0.0 ? nlohmann::json(w) : nlohmann::json(nullptr)},
                       {"runs", c.n},
                       {"success_rate", 100.0 * c.ok / c.n},
                       {"failure_causes", causes},
                       {"min_pair_distance", nan_null(c.pair)},
                       {"min_wall_distance", nan_null(c.wall)},
                       {"max_rank", nan_null(c.rank)},
                       {"mean_time", c.n_time ? nlohmann::json(c.time / c.n_time) : nlohmann::json(nullptr)}});
    }
    if (!xs.empty()) lines.push_back({{"label", shape}, {"x", xs}, {"y", ys}});
  }
  data["runs_table"] = table;
  data["runs_count"] = t.rows.size();
  if (!lines.empty())
    data["figures"].push_back({{"id", "success_width"},
                               {"title", "Fig 5.13 Rate of mission success for different corridor widths"},
                               {"type", "xy"},
                               {"x_label", "corridor width (m)"},
                               {"unit", "%"},
                               {"y_min", 0},
                               {"y_max", 100},
                               {"markers", true},
                               {"lines", lines}});
  for (auto& [shape, runs] : singles) {
    std::sort(runs.begin(), runs.end(), [](auto& a, auto& b) { return a.seed < b.seed; });
    nlohmann::json seeds = nlohmann::json::array(), pair = nlohmann::json::array(), wall = nlohmann::json::array(),
                   rank = nlohmann::json::array(), agents = nlohmann::json::array();
    for (const auto& x : runs)
      seeds.push_back(x.seed), pair.push_back(nan_null(x.pair)), wall.push_back(nan_null(x.wall)),
          rank.push_back(nan_null(x.rank)), agents.push_back(nan_null(x.agents));
    data["figures"].push_back({{"id", "runs_" + norm(shape) + "_distances"},
                               {"title", shape + ": closest pair and closest wall, per run (Figs 5.14-5.15)"},
                               {"type", "xy"},
                               {"x_label", "seed"},
                               {"unit", "m"},
                               {"markers", true},
                               {"lines",
                                {{{"label", "min pair distance"}, {"x", seeds}, {"y", pair}},
                                 {{"label", "min wall distance"}, {"x", seeds}, {"y", wall}}}}});
    data["figures"].push_back({{"id", "runs_" + norm(shape) + "_rank"},
                               {"title", shape + ": maximum rank per run, and N (Fig 5.16)"},
                               {"type", "xy"},
                               {"x_label", "seed"},
                               {"unit", ""},
                               {"markers", true},
                               {"lines",
                                {{{"label", "max rank"}, {"x", seeds}, {"y", rank}},
                                 {{"label", "N"}, {"x", seeds}, {"y", agents}, {"dash", true}}}}});
  }
}

void add_sweep(const CsvTable& t, nlohmann::json& data) {
  const int c_tau = find_column(t, {"tau_com", "tau"}), c_loss = find_column(t, {"loss"}),
            c_success = find_column(t, {"success"});
  if (c_tau < 0 || c_loss < 0 || c_success < 0)
    throw std::runtime_error(t.file.string() + ": expected columns tau_com, loss, success");
  const int c_seed = find_column(t, {"seed"});
  // Channel inputs held constant over a sweep (swarmnav sweep writes them per row) are not metrics.
  const int c_burst = find_column(t, {"burst_length"}), c_jitter = find_column(t, {"jitter"});
  // Every other column whose every non-empty cell is a number is a metric averaged per cell.
  std::vector<int> metric_cols;
  for (int c = 0; c < static_cast<int>(t.header.size()); ++c) {
    if (c == c_tau || c == c_loss || c == c_success || c == c_seed || c == c_burst || c == c_jitter) continue;
    bool numeric = !t.rows.empty();
    for (std::size_t r = 0; r < t.rows.size() && numeric; ++r) {
      double x;
      numeric = t.rows[r][c].empty() || parse_number(t.rows[r][c], x);
    }
    if (numeric) metric_cols.push_back(c);
  }
  std::set<double> taus, losses;
  struct Acc {
    double sum = 0;
    int n = 0;
  };
  std::map<std::pair<double, double>, std::vector<Acc>> cells;  // [0] success, then metric_cols
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double tau = number_at(t, r, c_tau), loss = number_at(t, r, c_loss);
    taus.insert(tau), losses.insert(loss);
    auto& acc = cells[{tau, loss}];
    acc.resize(1 + metric_cols.size());
    acc[0].sum += parse_success(t, r, c_success), ++acc[0].n;
    for (std::size_t m = 0; m < metric_cols.size(); ++m) {
      double x;
      if (parse_number(t.rows[r][metric_cols[m]], x) && std::isfinite(x)) acc[1 + m].sum += x, ++acc[1 + m].n;
    }
  }
  const std::vector<double> xs(taus.begin(), taus.end()), ys(losses.begin(), losses.end());
  auto grid = [&](std::size_t m, double scale) {
    nlohmann::json z = nlohmann::json::array();
    for (double loss : ys) {
      nlohmann::json row = nlohmann::json::array();
      for (double tau : xs) {
        auto it = cells.find({tau, loss});
        row.push_back(it == cells.end() || !it->second[m].n
                          ? nlohmann::json(nullptr)
                          : nlohmann::json(scale * it->second[m].sum / it->second[m].n));
      }
      z.push_back(std::move(row));
    }
    return z;
  };
  data["figures"].push_back({{"id", "sweep_success"},
                             {"title", "Success rate against delay and loss"},
                             {"type", "heatmap"},
                             {"x", xs},
                             {"y", ys},
                             {"z", grid(0, 100.0)},
                             {"x_label", "tau_com (s)"},
                             {"y_label", "loss"},
                             {"z_label", "success (%)"},
                             {"z_min", 0},
                             {"z_max", 100}});
  for (std::size_t m = 0; m < metric_cols.size(); ++m)
    data["figures"].push_back({{"id", "sweep_" + norm(t.header[metric_cols[m]])},
                               {"title", "Mean " + t.header[metric_cols[m]] + " against delay and loss"},
                               {"type", "heatmap"},
                               {"x", xs},
                               {"y", ys},
                               {"z", grid(1 + m, 1.0)},
                               {"x_label", "tau_com (s)"},
                               {"y_label", "loss"},
                               {"z_label", t.header[metric_cols[m]]}});
  data["sweep_count"] = t.rows.size();
}

// faults.csv (swarmnav sweep --fault, docs/RELIABILITY.md): one row per trial. The campaign table
// (tools::fault_table, as faults.json has it) and, per cell, the closest pair and the failover time
// against the fault time.
void add_faults(const CsvTable& t, nlohmann::json& data) {
  const int c_tau = find_column(t, {"tau_com"}), c_loss = find_column(t, {"loss"}), c_seed = find_column(t, {"seed"}),
            c_fault = find_column(t, {"fault"}), c_agent = find_column(t, {"agent"}), c_t = find_column(t, {"t"}),
            c_dur = find_column(t, {"duration"}), c_success = find_column(t, {"success"}),
            c_cause = find_column(t, {"failure_cause"}), c_fo = find_column(t, {"failover_s"}),
            c_leaders = find_column(t, {"leaders"}), c_two = find_column(t, {"two_leaders_s"}),
            c_dmin = find_column(t, {"min_distance"}), c_wp = find_column(t, {"waypoints_visited"}),
            c_time = find_column(t, {"mission_time"});
  for (auto [c, name] : {std::pair{c_tau, "tau_com"}, {c_loss, "loss"}, {c_seed, "seed"}, {c_fault, "fault"},
                         {c_t, "t"}, {c_success, "success"}, {c_dmin, "min_distance"}})
    if (c < 0) throw std::runtime_error(t.file.string() + ": expected a column '" + name + "' (faults.csv)");
  auto num_or_nan = [&](std::size_t r, int col) {
    double x;
    return col >= 0 && parse_number(t.rows[r][col], x) ? x : NAN;
  };
  std::vector<FaultTrial> trials;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    FaultTrial f;
    f.fault = t.rows[r][c_fault];
    const double dur = num_or_nan(r, c_dur);
    f.duration = std::isfinite(dur) ? dur : 0.0;
    f.tau_com = number_at(t, r, c_tau);
    f.loss = number_at(t, r, c_loss);
    f.seed = static_cast<std::uint64_t>(number_at(t, r, c_seed));
    f.agent = c_agent >= 0 ? t.rows[r][c_agent] : "";
    f.t = number_at(t, r, c_t);
    f.success = parse_success(t, r, c_success) > 0.5;
    f.failure_cause = f.success ? "none" : c_cause >= 0 && !t.rows[r][c_cause].empty() ? t.rows[r][c_cause] : "unknown";
    f.failover_s = num_or_nan(r, c_fo);
    f.leaders = num_or_nan(r, c_leaders);
    f.two_leaders_s = num_or_nan(r, c_two);
    f.min_distance = num_or_nan(r, c_dmin);
    f.waypoints_visited = num_or_nan(r, c_wp);
    f.mission_time = num_or_nan(r, c_time);
    trials.push_back(std::move(f));
  }
  const nlohmann::json table = fault_table(trials);
  // One line per cell of the table, its trials in fault-time order.
  nlohmann::json dmin_lines = nlohmann::json::array(), fo_lines = nlohmann::json::array();
  for (const auto& c : table) {
    std::vector<const FaultTrial*> in;
    for (const auto& f : trials)
      if (f.fault == c["fault"] && f.tau_com == c["tau_com"].get<double>() && f.loss == c["loss"].get<double>() &&
          f.duration == (c["duration"].is_null() ? 0.0 : c["duration"].get<double>()))
        in.push_back(&f);
    std::sort(in.begin(), in.end(), [](const FaultTrial* a, const FaultTrial* b) { return a->t < b->t; });
    char label[128];
    std::snprintf(label, sizeof label, "%s%s, tau_com %g s, loss %g", c["fault"].get<std::string>().c_str(),
                  c["duration"].is_null() ? "" : (" " + fmt::format("{:g}", c["duration"].get<double>()) + " s").c_str(),
                  c["tau_com"].get<double>(), c["loss"].get<double>());
    nlohmann::json xs = nlohmann::json::array(), ds = nlohmann::json::array(), fx = nlohmann::json::array(),
                   fy = nlohmann::json::array();
    for (const FaultTrial* f : in) {
      xs.push_back(f->t), ds.push_back(nan_null(f->min_distance));
      if (std::isfinite(f->failover_s)) fx.push_back(f->t), fy.push_back(f->failover_s);
    }
    dmin_lines.push_back({{"label", label}, {"x", xs}, {"y", ds}});
    if (!fx.empty()) fo_lines.push_back({{"label", label}, {"x", fx}, {"y", fy}});
  }
  data["faults_table"] = table;
  data["faults_count"] = t.rows.size();
  data["figures"].push_back({{"id", "faults_min_distance"},
                             {"title", "Closest pair of each trial against its fault time"},
                             {"type", "xy"},
                             {"x_label", "fault time (s)"},
                             {"unit", "m"},
                             {"y_min", 0},
                             {"markers", true},
                             {"lines", dmin_lines}});
  if (!fo_lines.empty())
    data["figures"].push_back({{"id", "faults_failover"},
                               {"title", "Failover time (kill to every live follower's map) against fault time"},
                               {"type", "xy"},
                               {"x_label", "fault time (s)"},
                               {"unit", "s"},
                               {"y_min", 0},
                               {"markers", true},
                               {"lines", fo_lines}});
}

}  // namespace

nlohmann::json study_report_data(const fs::path& study_dir) {
  const bool runs = fs::exists(study_dir / "runs.csv"), sweep = fs::exists(study_dir / "sweep.csv"),
             faults = fs::exists(study_dir / "faults.csv");
  if (!runs && !sweep && !faults)
    throw std::runtime_error(study_dir.string() + ": no runs.csv, sweep.csv or faults.csv (not a study folder)");
  nlohmann::json data = {{"kind", "study"}, {"figures", nlohmann::json::array()}};
  if (fs::exists(study_dir / "study.json")) {
    std::ifstream in(study_dir / "study.json");
    try {
      data["study"] = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error((study_dir / "study.json").string() + ": invalid JSON: " + e.what());
    }
  }
  if (runs) add_runs(read_csv(study_dir / "runs.csv"), data);
  if (sweep) add_sweep(read_csv(study_dir / "sweep.csv"), data);
  if (faults) add_faults(read_csv(study_dir / "faults.csv"), data);
  return data;
}

FolderKind detect_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
  if (fs::exists(dir / "ticks.csv") && fs::exists(dir / "meta.json")) return FolderKind::Run;
  if (fs::exists(dir / "runs.csv") || fs::exists(dir / "sweep.csv") || fs::exists(dir / "faults.csv"))
    return FolderKind::Study;
  throw std::runtime_error(dir.string() +
                           ": neither a run folder (ticks.csv + meta.json) nor a study folder "
                           "(runs.csv, sweep.csv or faults.csv)");
}

}  // namespace swarmnav::tools::report
