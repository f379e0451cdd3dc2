// `swarmnav study corridor|building`: the Monte-Carlo studies of thesis 5.4 run in process.
//   corridor: Fig. 5.13, straight and L corridors, widths x runs random initial states, N agents;
//   building: the 100-agent building run, 10 random initial states.
// Runs are spread over --threads worker threads (one run per thread at a time, each run on one
// thread): every run depends only on its scenario and seed, so results do not depend on the thread
// count. Writes DIR/runs.csv (one row per run) and DIR/study.json, prints the success-rate table.
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/out_dir.hpp"
#include "swarmnav/tools/progress.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::tools {
namespace {

struct StudyJob {
  std::string shape;   ///< "straight", "L" or "building"
  double width = 0.0;  ///< m (0 for the building)
  std::uint64_t seed = 1;
  scenario::Scenario scenario;
};

struct StudyRow {
  StudyJob job;
  sim::IndoorResult result;
  std::string error;  ///< the run threw (e.g. no eligible initial state): counted as a failure
};

struct StudyOptions {
  std::vector<std::string> shapes{"straight", "L"};
  std::vector<double> widths{0.5, 0.6, 0.7, 0.8, 0.9};
  int runs = 30;
  int agents = 30;
  std::string out;
  bool force = false;  ///< empty a non-empty --out first
  int threads = 2;
  bool json = false;
  std::uint64_t seed = 1;
  bool record = false;
  bool quiet = false;
  double path_offset = -1.0;    ///< m, corridor leader path right of the centre line; < 0 = the map's default
  bool keep_right = false;      ///< corridor leader path sim::keep_right_offset(w, d_c) right of the centre line
  std::string layout;           ///< building: "" (the map's default), "doors" or "open"
  std::string sigma;            ///< "" (IndoorParams' default), "either" or "own": indoor.sigma_agreement
  std::string leaf;             ///< "" (IndoorParams' default), "attract" or "thesis": indoor.leaf_compactness
  double noise_relative = 0.0;  ///< m, noise.relative.sigma of every run (both axes), >= 0
  double noise_obstacle = 0.0;  ///< m, noise.obstacle.sigma of every run (both axes), >= 0
  double miss = 0.0;            ///< noise.miss of every run, [0, 1)
};

std::string fmt_width(double w) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", w);
  return b;
}

std::vector<StudyRow> run_jobs(std::vector<StudyJob> jobs, const StudyOptions& o, const std::string& label) {
  std::vector<StudyRow> rows(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) rows[i].job = std::move(jobs[i]);
  Progress progress(label, rows.size(), !o.quiet);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> ok{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= rows.size()) return;
      auto& row = rows[i];
      sim::IndoorRunOptions ro;
      ro.threads = 1;
      if (o.record && !o.out.empty()) {
        ro.out_dir = (std::filesystem::path(o.out) / "runs" /
                      (row.job.shape + "_w" + fmt_width(row.job.width) + "_s" + std::to_string(row.job.seed)))
                         .string();
        ro.record_every = 1;
      } else {
        ro.record_every = 0;
      }
      try {
        row.result = sim::run_indoor(scenario::indoor_sim_config(row.job.scenario), ro);
      } catch (const std::exception& e) {
        row.error = e.what();
        row.result.success = false;
        row.result.failure_cause = "error";
        row.result.failure_detail = e.what();
      }
      if (row.result.success) ++ok;
      progress.advance(1, std::to_string(ok.load()) + " ok");
    }
  };
  const int T = std::max(1, o.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  return rows;
}

void write_runs_csv(const std::filesystem::path& file, const std::vector<StudyRow>& rows) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file.string());
  std::fputs(
      "shape,seed,width,agents,success,failure_cause,failure_tick,time,min_pair_distance,min_wall_distance,"
      "max_rank,passed,mean_neighbours,mean_neighbour_distance,ticks,wall_seconds\n",
      f);
  for (const auto& r : rows) {
    const auto& x = r.result;
    std::fprintf(f, "%s,%llu,%.17g,%zu,%d,%s,%lld,%.17g,%.17g,%.17g,%d,%zu,%.17g,%.17g,%llu,%.6g\n",
                 r.job.shape.c_str(), static_cast<unsigned long long>(r.job.seed), r.job.width, x.agents,
                 x.success ? 1 : 0, x.failure_cause.c_str(), static_cast<long long>(x.failure_tick), x.time,
                 x.min_pair_distance, x.min_wall_distance, x.max_rank, x.passed, x.mean_neighbours,
                 x.mean_neighbour_distance, static_cast<unsigned long long>(x.ticks), x.wall_seconds);
  }
  std::fclose(f);
}

struct Cell {
  int runs = 0, ok = 0;
  std::map<std::string, int> causes;
  double min_pair = INFINITY, min_wall = INFINITY;  // over successful runs
  double min_pair_all = INFINITY, min_wall_all = INFINITY;
  int max_rank = 0;
  double time_sum = 0.0;
};

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json summarise(const std::vector<StudyRow>& rows, std::map<std::pair<std::string, double>, Cell>& cells) {
  for (const auto& r : rows) {
    Cell& c = cells[{r.job.shape, r.job.width}];
    ++c.runs;
    const auto& x = r.result;
    c.min_pair_all = std::min(c.min_pair_all, x.min_pair_distance);
    c.min_wall_all = std::min(c.min_wall_all, x.min_wall_distance);
    if (x.success) {
      ++c.ok;
      c.min_pair = std::min(c.min_pair, x.min_pair_distance);
      c.min_wall = std::min(c.min_wall, x.min_wall_distance);
      c.max_rank = std::max(c.max_rank, x.max_rank);
      c.time_sum += x.time;
    } else {
      ++c.causes[x.failure_cause.empty() ? "unknown" : x.failure_cause];
    }
  }
  nlohmann::json table = nlohmann::json::array();
  for (const auto& [key, c] : cells) {
    table.push_back({{"shape", key.first},
                     {"width", key.second},
                     {"runs", c.runs},
                     {"successes", c.ok},
                     {"success_rate", static_cast<double>(c.ok) / c.runs},
                     {"failure_causes", c.causes},
                     {"min_pair_distance_success", num(c.min_pair)},
                     {"min_wall_distance_success", num(c.min_wall)},
                     {"min_pair_distance_all", num(c.min_pair_all)},
                     {"min_wall_distance_all", num(c.min_wall_all)},
                     {"max_rank_success", c.max_rank},
                     {"mean_time_success", c.ok ? nlohmann::json(c.time_sum / c.ok) : nlohmann::json(nullptr)}});
  }
  return table;
}

void print_table(const std::map<std::pair<std::string, double>, Cell>& cells, const std::vector<std::string>& shapes,
                 const std::vector<double>& widths, int agents, int runs) {
  std::printf("success rate, %d agents, %d runs per cell (thesis Fig. 5.13: success above 0.7 m, failures below)\n",
              agents, runs);
  std::printf("%-8s", "width");
  for (const auto& s : shapes) std::printf(" %12s", s.c_str());
  std::printf("\n");
  for (double w : widths) {
    std::printf("%-8s", (fmt_width(w) + " m").c_str());
    for (const auto& s : shapes) {
      auto it = cells.find({s, w});
      if (it == cells.end()) {
        std::printf(" %12s", "-");
        continue;
      }
      char b[32];
      std::snprintf(b, sizeof b, "%d/%d %3.0f%%", it->second.ok, it->second.runs,
                    100.0 * it->second.ok / it->second.runs);
      std::printf(" %12s", b);
    }
    std::printf("\n");
  }
  bool any_failure = false;
  for (const auto& kv : cells) any_failure = any_failure || !kv.second.causes.empty();
  std::printf("failure causes:%s\n", any_failure ? "" : " none");
  for (const auto& [key, c] : cells) {
    if (c.causes.empty()) continue;
    std::printf("  %s w=%s:", key.first.c_str(), fmt_width(key.second).c_str());
    for (const auto& [cause, n] : c.causes) std::printf(" %s %d", cause.c_str(), n);
    std::printf("\n");
  }
  std::printf("successful runs: ");
  double mp = INFINITY, mw = INFINITY;
  int mr = 0;
  for (const auto& [key, c] : cells) {
    mp = std::min(mp, c.min_pair);
    mw = std::min(mw, c.min_wall);
    mr = std::max(mr, c.max_rank);
  }
  std::printf("min pair distance %.4f m, min wall distance %.4f m, max rank %d\n", mp, mw, mr);
}

void finish_study(const std::string& kind, const std::vector<StudyRow>& rows, const StudyOptions& o, double wall,
                  const std::vector<std::string>& shapes, const std::vector<double>& widths) {
  std::map<std::pair<std::string, double>, Cell> cells;
  nlohmann::json table = summarise(rows, cells);
  nlohmann::json j;
  j["study"] = kind;
  j["agents"] = o.agents;
  j["runs_per_cell"] = o.runs;
  j["seeds"] = {o.seed, o.seed + static_cast<std::uint64_t>(o.runs) - 1};
  j["threads"] = o.threads;
  j["sigma_agreement"] = o.sigma.empty() ? agent::to_string(agent::IndoorParams{}.sigma_agreement) : o.sigma;
  j["leaf_compactness"] = o.leaf.empty() ? agent::to_string(agent::IndoorParams{}.leaf_compactness) : o.leaf;
  if (o.noise_relative > 0.0 || o.noise_obstacle > 0.0 || o.miss > 0.0)
    j["noise"] = {{"relative_sigma", o.noise_relative}, {"obstacle_sigma", o.noise_obstacle}, {"miss", o.miss}};
  j["wall_seconds"] = wall;
  j["total_runs"] = rows.size();
  j["table"] = table;
  if (kind == "corridor")
    j["thesis"] = "Fig. 5.13: success for widths above 0.7 m, failures below (30 runs per width, N = 30)";
  else j["thesis"] = "5.4: 100 agents, 10 random initial states, all succeed";
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    write_runs_csv(std::filesystem::path(o.out) / "runs.csv", rows);
    std::ofstream(std::filesystem::path(o.out) / "study.json") << j.dump(2) << "\n";
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_table(cells, shapes, widths, o.agents, o.runs);
    std::printf("%zu runs in %.1f s wall on %d thread(s)%s\n", rows.size(), wall, o.threads,
                o.out.empty() ? "" : (", written to " + o.out).c_str());
  }
}

// --sigma-agreement, --leaf-compactness: every run of the study with that indoor.sigma_agreement /
// indoor.leaf_compactness (checked in check_common).
void apply_indoor_options(const StudyOptions& o, scenario::Scenario& s) {
  if (o.sigma == "own") s.indoor.sigma_agreement = agent::SigmaAgreement::Own;
  if (o.sigma == "either") s.indoor.sigma_agreement = agent::SigmaAgreement::Either;
  if (o.leaf == "thesis") s.indoor.leaf_compactness = agent::LeafCompactness::Thesis;
  if (o.leaf == "attract") s.indoor.leaf_compactness = agent::LeafCompactness::Attract;
  s.perception_noise.relative.sigma = Eigen::Vector3d(o.noise_relative, o.noise_relative, 0.0);
  s.perception_noise.obstacle.sigma = Eigen::Vector3d(o.noise_obstacle, o.noise_obstacle, 0.0);
  s.perception_noise.miss = o.miss;
  scenario::validate(s);  // the noise options, named as their scenario keys
}

void check_common(const StudyOptions& o) {
  if (o.runs < 1) throw std::invalid_argument("--runs = " + std::to_string(o.runs) + " must be >= 1");
  if (o.agents < 2) throw std::invalid_argument("--agents = " + std::to_string(o.agents) + " must be >= 2");
  if (o.threads < 1) throw std::invalid_argument("--threads = " + std::to_string(o.threads) + " must be >= 1");
  if (!o.sigma.empty() && o.sigma != "either" && o.sigma != "own")
    throw std::invalid_argument("--sigma-agreement '" + o.sigma + "': expected either or own");
  if (!o.leaf.empty() && o.leaf != "attract" && o.leaf != "thesis")
    throw std::invalid_argument("--leaf-compactness '" + o.leaf + "': expected attract or thesis");
}

void study_corridor(const StudyOptions& o) {
  check_common(o);
  std::vector<std::string> shapes;
  for (const auto& s : o.shapes) {
    if (s != "straight" && s != "L" && s != "both")
      throw std::invalid_argument("--shape '" + s + "': expected straight, L or both");
    for (const std::string& t : s == "both" ? std::vector<std::string>{"straight", "L"} : std::vector<std::string>{s})
      if (std::find(shapes.begin(), shapes.end(), t) == shapes.end()) shapes.push_back(t);
  }
  std::vector<double> widths = o.widths;
  for (double w : widths) {
    if (!(w > 0.0) || !std::isfinite(w)) throw std::invalid_argument("--widths: " + std::to_string(w) + " must be > 0");
    if (o.path_offset >= 0.0 && !(o.path_offset < w / 2.0))
      throw std::invalid_argument("--path-offset " + std::to_string(o.path_offset) + " must be below half the width " +
                                  std::to_string(w));
  }
  if (!std::isfinite(o.path_offset)) throw std::invalid_argument("--path-offset must be finite");
  if (o.keep_right && o.path_offset >= 0.0) throw std::invalid_argument("--keep-right and --path-offset are exclusive");
  std::sort(widths.begin(), widths.end());
  widths.erase(std::unique(widths.begin(), widths.end()), widths.end());
  std::vector<StudyJob> jobs;
  for (const auto& shape : shapes)
    for (double w : widths)
      for (int r = 0; r < o.runs; ++r) {
        StudyJob j;
        j.shape = shape;
        j.width = w;
        j.seed = o.seed + static_cast<std::uint64_t>(r);
        j.scenario = scenario::default_indoor_corridor(shape, w, o.agents, j.seed);
        apply_indoor_options(o, j.scenario);
        if (o.path_offset >= 0.0 || o.keep_right) {
          // The built-in map's path with another lateral offset, given to the leader as waypoints.
          const double off = o.keep_right ? sim::keep_right_offset(w, j.scenario.indoor.d_c) : o.path_offset;
          const sim::Map m = shape == "straight" ? sim::corridor_straight(w, j.scenario.map.length, off)
                                                 : sim::corridor_L(w, j.scenario.map.length, off);
          for (const auto& p : m.path()) j.scenario.waypoints.emplace_back(p.x(), p.y(), 0.0);
        }
        jobs.push_back(std::move(j));
      }
  const auto t0 = std::chrono::steady_clock::now();
  const auto rows = run_jobs(std::move(jobs), o, "study corridor");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finish_study("corridor", rows, o, wall, shapes, widths);
}

void study_building(const StudyOptions& o) {
  check_common(o);
  if (!o.layout.empty() && o.layout != "doors" && o.layout != "open")
    throw std::invalid_argument("--layout '" + o.layout + "': expected doors or open");
  std::vector<StudyJob> jobs;
  for (int r = 0; r < o.runs; ++r) {
    StudyJob j;
    j.shape = "building";
    j.width = 0.0;
    j.seed = o.seed + static_cast<std::uint64_t>(r);
    j.scenario = scenario::default_indoor_building(o.agents, j.seed);
    apply_indoor_options(o, j.scenario);
    if (!o.layout.empty()) j.scenario.map.builtin = "building_" + o.layout;
    jobs.push_back(std::move(j));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto rows = run_jobs(std::move(jobs), o, "study building");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finish_study("building", rows, o, wall, {"building"}, {0.0});
}

}  // namespace

namespace {

// The options both studies take, and the callback that runs `study` in its own output folder.
void add_common_options(CLI::App* c, const std::shared_ptr<StudyOptions>& o, const std::string& runs_help,
                        const std::string& agents_help, void (*study)(const StudyOptions&)) {
  c->add_option("--runs", o->runs, runs_help);
  c->add_option("--agents", o->agents, agents_help);
  c->add_option("--seed", o->seed, "seed of the first run; run r uses seed + r");
  c->add_option("--out", o->out, "study folder: runs.csv, study.json (and runs/ with --record)");
  c->add_option("--threads", o->threads, "runs in parallel");
  c->add_option("--sigma-agreement", o->sigma,
                "indoor.sigma_agreement of every run: either (default) or own (each agent's own rules)");
  c->add_option(
      "--noise-relative", o->noise_relative,
      "m, noise.relative.sigma of every run: white noise on each sensed agent's relative position (default 0)");
  c->add_option("--noise-obstacle", o->noise_obstacle,
                "m, noise.obstacle.sigma of every run: white noise on the closest obstacle point (default 0)");
  c->add_option("--miss", o->miss, "noise.miss of every run: probability a sensed agent is left out (default 0)");
  c->add_option("--leaf-compactness", o->leaf,
                "indoor.leaf_compactness of every run: attract (default; a G_sigma leaf keeps only the "
                "attractive part of 5.40) or thesis (5.40 as printed)");
  c->add_flag("--record", o->record, "also write every run's folder under DIR/runs/");
  c->add_flag("--json", o->json, "print study.json instead of the table");
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->add_flag("--force", o->force, "empty the study folder first if it is not empty");
  c->callback([o, study] {
    std::optional<OutDir> out;
    if (!o->out.empty()) out.emplace(o->out, o->force);
    study(*o);
  });
}

}  // namespace

void setup_study(CLI::App& app, int& code) {
  app.require_subcommand(1);
  {
    auto o = std::make_shared<StudyOptions>();
    auto* c = app.add_subcommand("corridor", "Fig. 5.13: success rate against corridor width, straight and L");
    c->add_option("--shape", o->shapes, "straight, L or both (repeat or comma-separate)")->delimiter(',');
    c->add_option("--widths", o->widths, "corridor widths in m, comma-separated")->delimiter(',');
    c->add_option("--path-offset", o->path_offset,
                  "leader path this many m right of the corridor centre line (default: the map's)");
    c->add_flag("--keep-right", o->keep_right, "leader path max(0, w/2 - d_c) right of the centre line");
    add_common_options(c, o, "random initial states per width and shape (thesis: 30)", "agents per run (thesis: 30)",
                       study_corridor);
  }
  {
    auto o = std::make_shared<StudyOptions>();
    o->agents = 100;
    o->runs = 10;
    auto* b = app.add_subcommand("building", "5.4: N agents around the building, several random initial states");
    b->add_option("--layout", o->layout, "building door layout: doors or open (default: the map's)");
    add_common_options(b, o, "random initial states (thesis: 10)", "agents per run (thesis: 100)", study_building);
  }
}

}  // namespace swarmnav::tools
