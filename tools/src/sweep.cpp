// `swarmnav sweep` library part: grid validation, parallel runs, sweep.csv / sweep.json, tables.
#include "swarmnav/tools/sweep.hpp"

#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/sim/indoor_runner.hpp"
#include "swarmnav/tools/progress.hpp"
#include "swarmnav/tools/run_options.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace swarmnav::tools {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// Shortest text that reads back as the same double (0.1 -> "0.1", not "0.10000000000000001").
std::string num_text(double v) {
  char b[40];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string fmt_opt_value(double v) { return std::isfinite(v) ? num_text(v) : (std::isnan(v) ? "nan" : "inf"); }

[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& what) {
  throw std::invalid_argument(option + " = " + value + ": " + what);
}

/// Run folder of row i of a DDS sweep: DIR/0000, DIR/0001, ...
std::filesystem::path run_dir_of(const std::filesystem::path& dir, std::size_t i) {
  char b[24];
  std::snprintf(b, sizeof b, "%04zu", i);
  return dir / b;
}

/// How the runs of a DDS sweep ran (sweep.json / faults.json "dds").
nlohmann::json dds_json(const scenario::Scenario& base, const DdsTrials& d) {
  const scenario::ClockMode clock = d.clock.value_or(base.clock);
  nlohmann::json j{{"runs_dir", d.runs_dir.string()},
                   {"clock", clock == scenario::ClockMode::Lockstep ? "lockstep" : "realtime"},
                   {"topology", scenario::to_string(d.topology.value_or(base.transport.topology))}};
  if (clock == scenario::ClockMode::Realtime) j["speed"] = d.speed;
  return j;
}

/// A number of the summary, NaN when null or absent.
double jnum(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

// The metric columns of sweep.csv, read from summary.json (sim/outdoor_metrics.cpp).
struct Metric {
  const char* column;
  const char* doc;  ///< unit and meaning (sweep.json "metrics")
  double (*get)(const nlohmann::json&);
};
const std::vector<Metric>& metrics() {
  static const std::vector<Metric> m{
      {"mission_time", "s, all agents home (times.all_home); empty if never",
       [](const nlohmann::json& s) {
         return jnum(s, {"times", "all_home"});
       }},
      {"formation_time", "s, every follower in FLOW (times.formation_reached); empty if never",
       [](const nlohmann::json& s) {
         return jnum(s, {"times", "formation_reached"});
       }},
      {"end_time", "s, sim time at the end of the run (time limit when timed out)",
       [](const nlohmann::json& s) { return jnum(s, {"sim_time"}); }},
      {"waypoints_visited", "leader waypoints reached (Table 4.2: 5)",
       [](const nlohmann::json& s) { return jnum(s, {"waypoints_visited"}); }},
      {"min_distance", "m, closest pair over the whole run (Fig 4.22, > d_q)",
       [](const nlohmann::json& s) {
         return jnum(s, {"min_distance", "overall"});
       }},
      {"min_distance_form", "m, closest pair in FORM",
       [](const nlohmann::json& s) {
         return jnum(s, {"min_distance", "form"});
       }},
      {"min_distance_flow", "m, closest pair in FLOW",
       [](const nlohmann::json& s) {
         return jnum(s, {"min_distance", "flow"});
       }},
      {"nbr_mean", "m, FLOW neighbour distance, mean (Fig 4.21: 5 m)",
       [](const nlohmann::json& s) {
         return jnum(s, {"flow", "neighbour_distance", "mean"});
       }},
      {"nbr_min", "m, FLOW neighbour distance, min (Fig 4.21: > 4.2 m)",
       [](const nlohmann::json& s) {
         return jnum(s, {"flow", "neighbour_distance", "min"});
       }},
      {"nbr_max", "m, FLOW neighbour distance, max (Fig 4.21: < 5.8 m)",
       [](const nlohmann::json& s) {
         return jnum(s, {"flow", "neighbour_distance", "max"});
       }},
      {"track_mean", "m, FLOW tracking error, mean (Fig 4.24: < 0.8 m)",
       [](const nlohmann::json& s) {
         return jnum(s, {"flow", "tracking_error", "mean"});
       }},
      {"track_max", "m, FLOW tracking error, max",
       [](const nlohmann::json& s) {
         return jnum(s, {"flow", "tracking_error", "max"});
       }},
      {"alive_at_end", "agents alive at the end", [](const nlohmann::json& s) { return jnum(s, {"alive_at_end"}); }},
      {"ticks", "sim ticks run", [](const nlohmann::json& s) { return jnum(s, {"ticks"}); }},
  };
  return m;
}

std::string failure_cause(const nlohmann::json& s) {
  std::string c;
  auto add = [&](const char* what) { c += (c.empty() ? "" : "+") + std::string(what); };
  if (!s.value("no_collision", false)) add("collision");
  if (!s.value("formation_reached", false)) add("no_formation");
  if (!s.value("all_waypoints", false)) add("waypoints_missed");
  if (!s.value("all_home", false)) add("not_home");
  if (s.value("timed_out", false)) add("timeout");
  if (c.empty()) c = "unknown";
  return c;
}

/// A uniform draw in [0, 1) from the 53 high bits (std::mt19937_64 is the same on every platform,
/// std::uniform_real_distribution is not).
double unit_draw(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

/// The fault of trial `r` of a campaign (seeded with the trial's scenario seed).
scenario::FaultSpec draw_fault(const FaultCampaign& f, const scenario::Scenario& s, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  scenario::FaultSpec spec;
  spec.t = f.t0 + (f.t1 - f.t0) * unit_draw(g);
  std::vector<core::AgentId> pool;
  if (f.kind == FaultKind::Partition) {
    // group agents without replacement (a partial Fisher-Yates shuffle of the ids), ascending.
    for (const auto& a : s.agents) pool.push_back(a.id);
    const std::size_t k = f.group > 0 ? static_cast<std::size_t>(f.group) : pool.size() / 2;
    for (std::size_t q = 0; q < k; ++q) std::swap(pool[q], pool[q + static_cast<std::size_t>(g() % (pool.size() - q))]);
    spec.group.assign(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(k));
    std::sort(spec.group.begin(), spec.group.end());
    spec.agent = spec.group.front();
    spec.kind = "partition";
    spec.duration = f.duration;
    return spec;
  }
  for (const auto& a : s.agents)
    if (f.kind == FaultKind::Pause || (f.kind == FaultKind::Leader) == (a.id == s.leader)) pool.push_back(a.id);
  spec.agent = pool[static_cast<std::size_t>(g() % pool.size())];
  spec.kind = f.kind == FaultKind::Pause ? "pause" : "kill";
  spec.duration = f.kind == FaultKind::Pause ? f.duration : 0.0;
  return spec;
}

}  // namespace

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::Leader:
      return "leader";
    case FaultKind::Follower:
      return "follower";
    case FaultKind::Pause:
      return "pause";
    case FaultKind::Partition:
      return "partition";
  }
  return "?";
}

FaultKind parse_fault_kind(const std::string& text) {
  if (text == "leader") return FaultKind::Leader;
  if (text == "follower") return FaultKind::Follower;
  if (text == "pause") return FaultKind::Pause;
  if (text == "partition") return FaultKind::Partition;
  bad("--fault", "'" + text + "'", "expected leader, follower, pause or partition");
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  if (trim(text).empty()) bad(option, "''", "empty list (expected comma-separated numbers, e.g. 0,0.1,0.2)");
  std::stringstream ss(text);
  std::string item;
  std::size_t n_items = 0;
  while (std::getline(ss, item, ',')) {
    ++n_items;
    const std::string t = trim(item);
    if (t.empty()) bad(option, "'" + text + "'", "empty item " + std::to_string(n_items));
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') bad(option, "'" + t + "'", "not a number");
    if (!std::isfinite(v)) bad(option, "'" + t + "'", "must be a finite number");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',') bad(option, "'" + text + "'", "empty item after the last comma");
  return out;
}

SweepOptions validated(const SweepOptions& o_in, const scenario::Scenario& base) {
  SweepOptions o = o_in;
  if (base.mode != scenario::Mode::Outdoor && !o.fault)
    throw std::invalid_argument("sweep: scenario '" + base.name +
                                "' is not outdoor (the delay and loss sweep runs the outdoor mission; indoor "
                                "scenarios take a fault campaign, --fault)");
  if (base.mode == scenario::Mode::Indoor && o.fault && o.fault->kind == FaultKind::Pause)
    bad("--fault", "pause", "pause faults are outdoor only (scenario '" + base.name + "' is indoor)");
  if (o.tau.empty()) bad("--tau", "''", "empty list");
  if (o.loss.empty()) bad("--loss", "''", "empty list");
  for (double t : o.tau)
    if (!(std::isfinite(t) && t >= 0.0)) bad("--tau", fmt_opt_value(t), "tau_com must be finite and >= 0 s");
  for (double p : o.loss)
    if (!(std::isfinite(p) && p >= 0.0 && p < 1.0)) bad("--loss", fmt_opt_value(p), "loss must be in [0, 1)");
  if (o.runs < 1) bad("--runs", std::to_string(o.runs), "must be >= 1");
  if (o.threads < 1) bad("--threads", std::to_string(o.threads), "must be >= 1");
  if (o.burst && !(std::isfinite(*o.burst) && *o.burst >= 1.0))
    bad("--burst", fmt_opt_value(*o.burst), "mean loss burst length must be finite and >= 1 (1 = independent losses)");
  if (o.jitter && !(std::isfinite(*o.jitter) && *o.jitter >= 0.0))
    bad("--jitter", fmt_opt_value(*o.jitter), "jitter must be finite and >= 0 s");
  if (o.fault) {
    const FaultCampaign& f = *o.fault;
    const std::string window = num_text(f.t0) + "," + num_text(f.t1);
    if (f.trials < 1) bad("--trials", std::to_string(f.trials), "must be >= 1");
    if (!(std::isfinite(f.t0) && std::isfinite(f.t1) && 0.0 <= f.t0 && f.t0 <= f.t1 && f.t1 <= base.duration))
      bad("--at", window, "must be T0,T1 with 0 <= T0 <= T1 <= duration = " + num_text(base.duration) + " s");
    if ((f.kind == FaultKind::Pause || f.kind == FaultKind::Partition) &&
        !(std::isfinite(f.duration) && f.duration > 0.0))
      bad("--duration", fmt_opt_value(f.duration), "a pause or a partition lasts a finite time > 0 s");
    if (f.kind == FaultKind::Partition && base.mode == scenario::Mode::Indoor)
      bad("--fault", "partition", "partition faults are outdoor only (scenario '" + base.name + "' is indoor)");
    if (f.kind == FaultKind::Partition &&
        (f.group < 0 || f.group >= base.agents_count() || (f.group == 0 && base.agents_count() < 2)))
      bad("--group", std::to_string(f.group),
          "must be in [1, N - 1] = [1, " + std::to_string(base.agents_count() - 1) + "] (0: N / 2)");
    if (f.kind == FaultKind::Follower && base.agents_count() < 2)
      bad("--fault", "follower", "the scenario has no follower");
  }
  if (o.dds) {
    if (o.dds->runs_dir.empty()) bad("--out", "''", "--dds keeps every run's folder: give the sweep a folder");
    if (!(std::isfinite(o.dds->speed) && o.dds->speed > 0.0))
      bad("--speed", fmt_opt_value(o.dds->speed), "must be finite and > 0");
    o.threads = 1;  // a DDS run is N + 2 processes: one at a time
  }
  const double burst = o.burst.value_or(base.channel.burst_length);
  std::sort(o.tau.begin(), o.tau.end());
  o.tau.erase(std::unique(o.tau.begin(), o.tau.end()), o.tau.end());
  std::sort(o.loss.begin(), o.loss.end());
  o.loss.erase(std::unique(o.loss.begin(), o.loss.end()), o.loss.end());
  // Gilbert chain (channel.hpp LinkLoss): a burst length L > 1 needs 1 - 1/L >= q, i.e. L >= p/(1-p).
  if (burst > 1.0)
    for (double p : o.loss)
      if (p > 0.0 && burst < p / (1.0 - p))
        bad("--burst", num_text(burst),
            "must be >= loss/(1-loss) = " + num_text(p / (1.0 - p)) + " for --loss " + num_text(p) +
                " (Gilbert chain), or 1 for independent losses");
  return o;
}

std::vector<SweepRow> run_sweep(const scenario::Scenario& base, const SweepOptions& o_in, bool* interrupted) {
  const SweepOptions o = validated(o_in, base);
  std::vector<SweepRow> rows;
  std::vector<scenario::Scenario> jobs;
  for (double tau : o.tau)
    for (double loss : o.loss)
      for (int r = 0; r < (o.fault ? o.fault->trials : o.runs); ++r) {
        scenario::Scenario s = base;
        s.channel.tau_com = tau;
        s.channel.loss = loss;
        if (o.burst) s.channel.burst_length = *o.burst;
        if (o.jitter) s.channel.jitter = *o.jitter;
        s.seed = o.seed + static_cast<std::uint64_t>(r);
        // Indoors the trial also draws its random initial state (5.4) with its seed.
        if (s.mode == scenario::Mode::Indoor && s.random_init.enabled) s.random_init.seed = s.seed;
        if (o.dds && o.dds->clock) s.clock = *o.dds->clock;
        if (o.dds && o.dds->topology) s.transport.topology = *o.dds->topology;
        SweepRow row;
        if (o.fault) {
          const scenario::FaultSpec f = draw_fault(*o.fault, s, s.seed);
          s.faults.push_back(f);
          std::stable_sort(s.faults.begin(), s.faults.end(),
                           [](const scenario::FaultSpec& a, const scenario::FaultSpec& b) { return a.t < b.t; });
          row.fault = to_string(o.fault->kind);
          row.fault_agent = f.agent;
          row.fault_group = f.group;
          row.fault_t = f.t;
          row.fault_duration = f.duration;
        }
        row.tau_com = tau;
        row.loss = loss;
        row.seed = s.seed;
        row.burst_length = s.channel.burst_length;
        row.jitter = s.channel.jitter;
        rows.push_back(std::move(row));
        jobs.push_back(std::move(s));
      }
  Progress progress("sweep", rows.size(), o.progress);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> ok{0};
  std::atomic<std::size_t> cut{rows.size()};  // the first trial interrupted (process::Interrupted)
  auto worker = [&] {
    for (;;) {
      if (cut.load() < rows.size()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= rows.size()) return;
      SweepRow& row = rows[i];
      try {
        scenario::validate(jobs[i]);
        if (o.dds) {
          row.run_dir = run_dir_of(o.dds->runs_dir, i).string();
          process::LaunchOptions lo;
          lo.progress = false;
          lo.narrate = false;
          lo.speed = o.dds->speed;
          lo.bin_dir = o.dds->bin_dir;
          process::run_dds(jobs[i], row.run_dir, false, lo);
          const std::filesystem::path file = std::filesystem::path(row.run_dir) / "summary.json";
          std::ifstream in(file);
          if (!in) throw std::runtime_error("cannot read " + file.string());
          row.summary = nlohmann::json::parse(in);
          for (const char* k : {"wall_time", "real_time_factor", "wall_seconds"}) row.summary.erase(k);
          row.success = row.summary.value("success", false);
          if (!row.success)
            row.failure_cause = jobs[i].mode == scenario::Mode::Indoor
                                    ? row.summary.value("failure_cause", std::string("unknown"))
                                    : failure_cause(row.summary);
        } else if (jobs[i].mode == scenario::Mode::Indoor) {
          sim::IndoorRunOptions io;  // no run folder, one thread per run
          const sim::IndoorResult res = sim::run_indoor(scenario::indoor_sim_config(jobs[i]), io);
          row.summary = nlohmann::json::parse(sim::indoor_summary_json(res));
          row.summary.erase("wall_seconds");  // not a result of the run
          row.success = res.success;
          if (!row.success) row.failure_cause = res.failure_cause;
        } else {
          RunOptions ro;  // no run folder, no progress line
          row.summary = run_outdoor_inproc(jobs[i], ro).summary;
          row.summary.erase("wall_time");  // not a result of the run: keeps rows thread-count independent
          row.summary.erase("real_time_factor");
          row.success = row.summary.value("success", false);
          if (!row.success) row.failure_cause = failure_cause(row.summary);
        }
      } catch (const process::Interrupted&) {
        std::size_t c = cut.load();
        while (i < c && !cut.compare_exchange_weak(c, i)) {
        }
        return;
      } catch (const std::exception& e) {
        row.success = false;
        row.failure_cause = "error";
        row.error = e.what();
        row.summary = nullptr;
      }
      if (row.success) ++ok;
      progress.advance(1, std::to_string(ok.load()) + " ok");
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < o.threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  if (interrupted) *interrupted = cut.load() < rows.size();
  rows.resize(std::min(cut.load(), rows.size()));
  return rows;
}

std::vector<std::string> sweep_csv_header() {
  std::vector<std::string> h{"tau_com", "loss", "seed", "success", "failure_cause", "burst_length", "jitter"};
  for (const auto& m : metrics()) h.push_back(m.column);
  return h;
}

std::string sweep_csv_line(const SweepRow& r) {
  std::string line = num_text(r.tau_com) + "," + num_text(r.loss) + "," + std::to_string(r.seed) + "," +
                     (r.success ? "1" : "0") + "," + (r.success ? "none" : r.failure_cause) + "," +
                     num_text(r.burst_length) + "," + num_text(r.jitter);
  for (const auto& m : metrics()) {
    const double v = r.summary.is_object() ? m.get(r.summary) : NAN;
    line += ",";
    if (std::isfinite(v)) line += num_text(v);
  }
  return line;
}

namespace {
// One CSV file of a sweep: the header, then one line per row (sweep.csv and faults.csv alike).
template <class Line>
void write_rows_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
                    const std::vector<SweepRow>& rows, Line line) {
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t i = 0; i < header.size(); ++i) f << (i ? "," : "") << header[i];
  f << "\n";
  for (const auto& r : rows) f << line(r) << "\n";
  if (!f) throw std::runtime_error("cannot write " + file.string());
}
}  // namespace

void write_sweep_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows) {
  write_rows_csv(file, sweep_csv_header(), rows, sweep_csv_line);
}

nlohmann::json sweep_json(const scenario::Scenario& base, const SweepOptions& o_in, const std::vector<SweepRow>& rows,
                          double wall_seconds) {
  const SweepOptions o = validated(o_in, base);
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["scenario"] = base.name;
  j["source"] = base.source;
  j["agents"] = base.agents_count();
  j["Ts"] = base.outdoor.Ts;
  j["tau"] = o.tau;
  j["loss"] = o.loss;
  j["runs_per_cell"] = o.runs;
  j["seeds"] = {o.seed, o.seed + static_cast<std::uint64_t>(o.runs) - 1};
  j["seed_changes"] = "the channel model's loss and jitter draws only (run r: scenario seed = seed + r)";
  j["burst_length"] = o.burst.value_or(base.channel.burst_length);
  j["jitter"] = o.jitter.value_or(base.channel.jitter);
  j["d_com"] = base.channel.d_com;
  j["duration"] = base.duration;
  j["threads"] = o.threads;
  if (o.dds) j["dds"] = dds_json(base, *o.dds);
  j["wall_seconds"] = wall_seconds;
  j["total_runs"] = rows.size();
  j["thesis"] =
      "4.2: tau_ij = dist(i,j) tau_com, observed tau_com <= 3 Ts; 4.5.3: tau_com ~ 0.2 s; Fig 3.14: tracker "
      "designed for tau_max = 0.3 s. Loss and bursts are not in the thesis.";
  nlohmann::json mdoc = nlohmann::json::object();
  for (const auto& m : metrics()) mdoc[m.column] = m.doc;
  j["metrics"] = mdoc;

  struct Cell {
    int runs = 0, ok = 0;
    std::map<std::string, int> causes;
    std::vector<double> sum, min;
    std::vector<int> n;
  };
  const auto& M = metrics();
  std::map<std::pair<double, double>, Cell> cells;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : rows) {
    Cell& c = cells[{r.tau_com, r.loss}];
    if (c.sum.empty()) c.sum.assign(M.size(), 0.0), c.min.assign(M.size(), INFINITY), c.n.assign(M.size(), 0);
    ++c.runs;
    if (r.success) ++c.ok;
    else ++c.causes[r.failure_cause];
    for (std::size_t m = 0; m < M.size(); ++m) {
      const double v = r.summary.is_object() ? M[m].get(r.summary) : NAN;
      if (!std::isfinite(v)) continue;
      c.sum[m] += v, ++c.n[m], c.min[m] = std::min(c.min[m], v);
    }
    nlohmann::json jr{{"tau_com", r.tau_com}, {"loss", r.loss}, {"seed", r.seed}, {"success", r.success}};
    if (!r.success) jr["failure_cause"] = r.failure_cause;
    if (!r.error.empty()) jr["error"] = r.error;
    if (!r.run_dir.empty()) jr["run"] = r.run_dir;
    if (r.summary.is_object() && !r.summary["incidents"].empty()) jr["incidents"] = r.summary["incidents"];
    runs.push_back(std::move(jr));
  }
  nlohmann::json table = nlohmann::json::array();
  for (const auto& [key, c] : cells) {
    nlohmann::json mean = nlohmann::json::object();
    for (std::size_t m = 0; m < M.size(); ++m)
      mean[M[m].column] = c.n[m] ? num(c.sum[m] / c.n[m]) : nlohmann::json(nullptr);
    std::size_t md = 0;
    while (std::string(M[md].column) != "min_distance") ++md;
    table.push_back({{"tau_com", key.first},
                     {"loss", key.second},
                     {"runs", c.runs},
                     {"successes", c.ok},
                     {"success_rate", static_cast<double>(c.ok) / c.runs},
                     {"failure_causes", c.causes},
                     {"min_distance_min", c.n[md] ? num(c.min[md]) : nlohmann::json(nullptr)},
                     {"mean", mean}});
  }
  j["table"] = table;
  j["runs"] = runs;
  return j;
}

namespace {
// The "failure causes:" lines of a sweep's table (sweep and fault campaigns alike), per cell.
void print_failure_causes(std::ostream& os, const nlohmann::json& table) {
  bool any = false;
  for (const auto& c : table) any = any || !c["failure_causes"].empty();
  os << "failure causes:" << (any ? "" : " none") << "\n";
  for (const auto& c : table) {
    if (c["failure_causes"].empty()) continue;
    os << "  tau " << num_text(c["tau_com"].get<double>()) << " s, loss " << num_text(c["loss"].get<double>()) << ":";
    for (const auto& [cause, n] : c["failure_causes"].items()) os << " " << cause << " x" << n.get<int>();
    os << "\n";
  }
}
}  // namespace

std::string format_sweep_tables(const nlohmann::json& j) {
  const auto taus = j["tau"].get<std::vector<double>>();
  const auto losses = j["loss"].get<std::vector<double>>();
  std::map<std::pair<double, double>, const nlohmann::json*> cell;
  for (const auto& c : j["table"]) cell[{c["tau_com"].get<double>(), c["loss"].get<double>()}] = &c;
  std::ostringstream os;
  char b[96];
  auto header = [&](const char* corner) {
    std::snprintf(b, sizeof b, "%-10s", corner);
    os << b;
    for (double p : losses) {
      std::snprintf(b, sizeof b, " %13s", ("loss " + num_text(p)).c_str());
      os << b;
    }
    os << "\n";
  };
  os << "success rate, " << j["agents"].get<int>() << " agents, " << j["runs_per_cell"].get<int>()
     << " run(s) per cell (rows tau_com, columns loss; thesis 4.2: tau_com <= 3 Ts = "
     << fmt_g(3.0 * j["Ts"].get<double>()) << " s)\n";
  header("tau_com");
  for (double t : taus) {
    std::snprintf(b, sizeof b, "%-10s", (num_text(t) + " s").c_str());
    os << b;
    for (double p : losses) {
      auto it = cell.find({t, p});
      if (it == cell.end()) {
        std::snprintf(b, sizeof b, " %13s", "-");
      } else {
        const auto& c = *it->second;
        std::snprintf(b, sizeof b, " %6d/%-2d%3.0f%%", c["successes"].get<int>(), c["runs"].get<int>(),
                      100.0 * c["success_rate"].get<double>());
      }
      os << b;
    }
    os << "\n";
  }
  struct Shown {
    const char* key;
    const char* title;
  };
  const Shown shown[] = {{"mission_time", "mean mission time (s, all home)"},
                         {"formation_time", "mean formation time (s)"},
                         {"min_distance", "mean min distance overall (m, d_q = 0.55)"},
                         {"nbr_mean", "mean FLOW neighbour distance, mean (m, Fig 4.21: 5)"},
                         {"nbr_max", "mean FLOW neighbour distance, max (m, Fig 4.21: < 5.8)"},
                         {"track_mean", "mean FLOW tracking error, mean (m, Fig 4.24: < 0.8)"},
                         {"track_max", "mean FLOW tracking error, max (m)"}};
  for (const auto& s : shown) {
    os << s.title << "\n";
    header("tau_com");
    for (double t : taus) {
      std::snprintf(b, sizeof b, "%-10s", (num_text(t) + " s").c_str());
      os << b;
      for (double p : losses) {
        auto it = cell.find({t, p});
        const nlohmann::json* v = it == cell.end() ? nullptr : &(*it->second)["mean"][s.key];
        if (!v || v->is_null()) std::snprintf(b, sizeof b, " %13s", "-");
        else std::snprintf(b, sizeof b, " %13.3f", v->get<double>());
        os << b;
      }
      os << "\n";
    }
  }
  print_failure_causes(os, j["table"]);
  return os.str();
}

namespace {
/// failover_s of the first leader change in the run (null, or not closed: NaN).
double first_failover(const nlohmann::json& s) {
  if (!s.is_object() || !s.contains("failover_s") || s["failover_s"].empty()) return NAN;
  const auto& v = s["failover_s"][0];
  return v.is_number() ? v.get<double>() : NAN;
}
double leaders_count(const nlohmann::json& s) {
  return s.is_object() && s.contains("leaders") ? static_cast<double>(s["leaders"].size()) : NAN;
}
std::string cell(double v) { return std::isfinite(v) ? num_text(v) : std::string(); }
bool indoor(const nlohmann::json& s) { return s.is_object() && s.value("mode", std::string()) == "indoor"; }
/// Closest pair of the run: outdoors min_distance.overall (d_q), indoors min_pair_distance (d_c).
double closest_pair(const nlohmann::json& s) {
  return indoor(s) ? jnum(s, {"min_pair_distance"}) : jnum(s, {"min_distance", "overall"});
}
/// Outdoors the waypoints visited; indoors the 1-based index of the furthest way-point a leader
/// headed for (waypoint_furthest + 1; the path is done when it equals waypoints_total).
double waypoints_of(const nlohmann::json& s) {
  return indoor(s) ? jnum(s, {"waypoint_furthest"}) + 1.0 : jnum(s, {"waypoints_visited"});
}
/// Outdoors all agents home; indoors the last live agent through the end of the path (success only).
double mission_time(const nlohmann::json& s) {
  if (indoor(s)) return s.value("success", false) ? jnum(s, {"time"}) : NAN;
  return jnum(s, {"times", "all_home"});
}
}  // namespace

std::vector<std::string> fault_csv_header() {
  return {"tau_com",       "loss",
          "seed",          "fault",
          "agent",         "t",
          "duration",      "success",
          "failure_cause", "failover_s",
          "leaders",       "two_leaders_s",
          "min_distance",  "waypoints_visited",
          "mission_time"};
}

FaultTrial fault_trial(const SweepRow& r) {
  const nlohmann::json& s = r.summary;
  const bool has = s.is_object();
  FaultTrial t;
  t.fault = r.fault;
  t.duration = r.fault_duration;
  t.tau_com = r.tau_com;
  t.loss = r.loss;
  t.seed = r.seed;
  // agent: the agent hit, or a partition's group as ids separated by spaces.
  t.agent = std::to_string(r.fault_agent);
  if (!r.fault_group.empty()) {
    t.agent.clear();
    for (core::AgentId a : r.fault_group) t.agent += (t.agent.empty() ? "" : " ") + std::to_string(a);
  }
  t.t = r.fault_t;
  t.success = r.success;
  t.failure_cause = r.success ? "none" : r.failure_cause;
  t.failover_s = has ? first_failover(s) : NAN;
  t.leaders = has ? leaders_count(s) : NAN;
  t.two_leaders_s = has ? jnum(s, {"two_leaders_s"}) : NAN;
  t.min_distance = has ? closest_pair(s) : NAN;
  t.waypoints_visited = has ? waypoints_of(s) : NAN;
  t.mission_time = has ? mission_time(s) : NAN;
  t.run = r.run_dir;
  t.error = r.error;
  return t;
}

std::string fault_csv_line(const SweepRow& r) {
  const FaultTrial t = fault_trial(r);
  std::string line = num_text(t.tau_com) + "," + num_text(t.loss) + "," + std::to_string(t.seed) + "," + t.fault + "," +
                     t.agent + "," + num_text(t.t) + "," + num_text(t.duration) + "," + (t.success ? "1" : "0") + "," +
                     t.failure_cause;
  for (double v : {t.failover_s, t.leaders, t.two_leaders_s, t.min_distance, t.waypoints_visited, t.mission_time})
    line += "," + cell(v);
  return line;
}

void write_fault_csv(const std::filesystem::path& file, const std::vector<SweepRow>& rows) {
  write_rows_csv(file, fault_csv_header(), rows, fault_csv_line);
}

nlohmann::json fault_table(const std::vector<FaultTrial>& trials) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  struct Cell {
    int trials = 0, ok = 0;
    std::map<std::string, int> causes;
    std::vector<double> failover;
    double two_max = NAN, dmin = NAN;
    nlohmann::json failed = nlohmann::json::array();
  };
  using Key = std::tuple<std::string, double, double, double>;  // fault, duration, tau_com, loss
  std::map<Key, Cell> cells;
  for (const FaultTrial& r : trials) {
    Cell& c = cells[{r.fault, r.duration, r.tau_com, r.loss}];
    ++c.trials;
    if (r.success) {
      ++c.ok;
    } else {
      ++c.causes[r.failure_cause];
      nlohmann::json f{
          {"seed", r.seed}, {"agent", r.agent}, {"t", r.t}, {"cause", r.failure_cause}, {"min_distance", num(r.min_distance)}};
      if (!r.run.empty()) f["run"] = r.run;
      if (!r.error.empty()) f["error"] = r.error;
      c.failed.push_back(std::move(f));
    }
    if (std::isfinite(r.failover_s)) c.failover.push_back(r.failover_s);
    if (std::isfinite(r.two_leaders_s))
      c.two_max = std::isfinite(c.two_max) ? std::max(c.two_max, r.two_leaders_s) : r.two_leaders_s;
    if (std::isfinite(r.min_distance))
      c.dmin = std::isfinite(c.dmin) ? std::min(c.dmin, r.min_distance) : r.min_distance;
  }
  nlohmann::json table = nlohmann::json::array();
  for (auto& [key, c] : cells) {
    const auto& [fault, duration, tau, loss] = key;
    std::sort(c.failover.begin(), c.failover.end());
    const std::size_t n = c.failover.size();
    const double median =
        n == 0 ? NAN : (n % 2 ? c.failover[n / 2] : 0.5 * (c.failover[n / 2 - 1] + c.failover[n / 2]));
    table.push_back({{"fault", fault},
                     {"duration", duration > 0.0 ? nlohmann::json(duration) : nlohmann::json(nullptr)},
                     {"tau_com", tau},
                     {"loss", loss},
                     {"trials", c.trials},
                     {"successes", c.ok},
                     {"success_rate", static_cast<double>(c.ok) / c.trials},
                     {"failure_causes", c.causes},
                     {"failovers", n},
                     {"failover_s_median", num(median)},
                     {"failover_s_max", num(n ? c.failover.back() : NAN)},
                     {"two_leaders_s_max", num(c.two_max)},
                     {"min_distance_min", num(c.dmin)},
                     {"failed", c.failed}});
  }
  return table;
}

nlohmann::json fault_json(const scenario::Scenario& base, const SweepOptions& o_in, const std::vector<SweepRow>& rows,
                          double wall_seconds) {
  const SweepOptions o = validated(o_in, base);
  if (!o.fault) throw std::invalid_argument("fault_json: not a fault campaign");
  const FaultCampaign& fc = *o.fault;
  nlohmann::json j;
  j["scenario"] = base.name;
  j["source"] = base.source;
  j["agents"] = base.agents_count();
  j["fault"] = to_string(fc.kind);
  j["window"] = {fc.t0, fc.t1};
  if (fc.kind == FaultKind::Pause) j["pause_duration"] = fc.duration;
  if (fc.kind == FaultKind::Partition) {
    j["partition_duration"] = fc.duration;
    j["partition_group"] = fc.group > 0 ? fc.group : base.agents_count() / 2;
  }
  if (base.mode == scenario::Mode::Indoor) {
    j["mode"] = "indoor";
    j["on_failure"] = "removed";  // the indoor world (5.1) drops a dead agent: it neither senses nor is sensed
  } else {
    j["on_failure"] = base.on_failure == scenario::FailurePolicy::Land ? "land" : "hover";
  }
  j["trials_per_cell"] = fc.trials;
  j["seeds"] = {o.seed, o.seed + static_cast<std::uint64_t>(fc.trials) - 1};
  j["seed_changes"] = "the channel's loss and jitter draws and the fault's time and agent (trial r: seed + r)";
  j["tau"] = o.tau;
  j["loss"] = o.loss;
  j["burst_length"] = o.burst.value_or(base.channel.burst_length);
  j["threads"] = o.threads;
  if (o.dds) j["dds"] = dds_json(base, *o.dds);
  j["wall_seconds"] = wall_seconds;
  j["total_runs"] = rows.size();
  std::vector<FaultTrial> trials;
  for (const auto& r : rows) trials.push_back(fault_trial(r));
  j["table"] = fault_table(trials);
  return j;
}

std::string format_fault_table(const nlohmann::json& j) {
  std::ostringstream os;
  char b[160];
  os << j["fault"].get<std::string>() << " faults at t uniform in [" << num_text(j["window"][0].get<double>()) << ", "
     << num_text(j["window"][1].get<double>()) << "] s";
  if (j.contains("pause_duration")) os << ", pauses of " << num_text(j["pause_duration"].get<double>()) << " s";
  if (j.contains("partition_duration"))
    os << ", partitions of " << j["partition_group"].get<int>() << " agents for "
       << num_text(j["partition_duration"].get<double>()) << " s";
  os << ", " << j["agents"].get<int>() << " agents, failed vehicles " << j["on_failure"].get<std::string>();
  if (j.contains("mode"))
    os << " (" << j["mode"].get<std::string>() << "; closest pair vs d_c, no channel model in process)";
  os << "\n";
  std::snprintf(b, sizeof b, "%-8s %-6s %-20s %13s %13s %14s %12s\n", "tau_com", "loss", "success", "failover med",
                "failover max", "two-leader max", "closest pair");
  os << b;
  auto f = [](const nlohmann::json& v, const char* unit) {
    return v.is_null() ? std::string("-") : (fmt_g(std::round(v.get<double>() * 100.0) / 100.0) + unit);
  };
  for (const auto& c : j["table"]) {
    std::snprintf(b, sizeof b, "%-8s %-6s %6d/%-4d %7.1f%%  %13s %13s %14s %12s\n",
                  (num_text(c["tau_com"].get<double>()) + " s").c_str(), num_text(c["loss"].get<double>()).c_str(),
                  c["successes"].get<int>(), c["trials"].get<int>(), 100.0 * c["success_rate"].get<double>(),
                  f(c["failover_s_median"], " s").c_str(), f(c["failover_s_max"], " s").c_str(),
                  f(c["two_leaders_s_max"], " s").c_str(), f(c["min_distance_min"], " m").c_str());
    os << b;
  }
  print_failure_causes(os, j["table"]);
  return os.str();
}

}  // namespace swarmnav::tools
