// Real-time scale over DDS processes (issue 4, "Scale"): for N agent processes in clock realtime at
// Ts = 0.1 s and speed 1 (true wall clock), one run of the default outdoor mission with N agents
// (thesis 4.5.2 line start, formation then flow; at large N the first kSimTime seconds are the
// formation phase) cut at --sim-time seconds of sim time, through the launcher of `swarmnav run`
// (tools/launcher.hpp), i.e. whatever DdsBus / the launcher are at the time it runs.
//
// Per N it reports:
//  - ready_s: launch -> the sim starts tick 0 (discovery server, N + 1 participants, discovery and
//    the ready handshake), wall time seen by polling the sim's status file;
//  - sim missed periods: summary.json missed_periods.sim / sim_ticks (a tick that started more
//    than Ts_wall/2 after its due time, sim/sim_main.cpp);
//  - agents' missed periods: missed_periods.agents / (N x P), P = max(sim_ticks, sim loop wall /
//    Ts_wall): each agent steps once per Ts_wall on its own timer, so it runs P periods to within
//    one even when an overloaded sim falls behind the wall clock (then sim_ticks < wall / Ts_wall);
//  - sim loop wall s: tick 0 -> end; more than the sim time = the sim could not keep up. A run
//    whose sim loop exceeds 2 x sim time + 5 s is stopped (SIGINT to the launcher, as Ctrl-C) and
//    reported as failed, so that no run lasts much longer than planned;
//  - machine CPU %: busy / total jiffies of /proc/stat between tick 0 and the end of the run (the
//    whole machine: other users' load is included, so it is an upper bound on ours);
//  - children CPU s: user + sys of every process the run started (getrusage RUSAGE_CHILDREN,
//    discovery included), and that per agent and period; the sim process's own CPU over the sim
//    loop in % of one core (/proc/PID/stat, pid from the launcher's log), and the relay's mean and
//    largest batch from the sim's log when it has a relay;
//  - no_failure: no live agent was declared failed; collision / formation: the mission's own
//    metrics at the cut (min distance < d_q; formation reached), which the in-process lockstep run
//    of the same cut mission shows too (docs/PERFORMANCE.md): they are the algorithm's, not DDS's.
// A failing N (discovery incomplete, hang, crash) is reported in the table, not aborted.
//
// One command (build dir of your choice):
//   BUILD/bin/dds_realtime_bench          # N = 50, 75, 100, 125, 150, relay then p2p, 30 s each
//   BUILD/bin/dds_realtime_bench --sim-time=60 --ready-timeout=60 --benchmark_filter='/100/p2p:1'
// Own flags (before the Google Benchmark ones): --sim-time=S (default 30), --ready-timeout=S
// (default 40: discovery + ready handshake budget), --stop-after=S (sim loop wall after which a
// run is stopped, default 2 x sim time + 5 s), --keep (keep the run folders in /tmp; a failed
// run's folder is always kept).
// Needs swarmnav-sim and swarmnav-agent next to this executable. Heavy: N + 2 processes, one N at
// a time. Numbers: docs/PERFORMANCE.md "Real-time scale and latency over DDS".
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double g_sim_time = 30.0;       // s of sim time per run (300 periods at Ts = 0.1 s)
double g_ready_timeout = 40.0;  // s for discovery + ready handshake (launcher adds 10 s of grace)
bool g_keep = false;
double g_stop_after = -1.0;  // s of sim loop wall before a run is stopped; < 0: 2 x sim time + 5 s

struct CpuTimes {
  unsigned long long busy = 0, total = 0;
};

// Aggregate "cpu" line of /proc/stat: user nice system idle iowait irq softirq steal (guest is
// already counted in user). Busy = total - idle - iowait.
CpuTimes read_proc_stat() {
  CpuTimes c;
  std::ifstream in("/proc/stat");
  std::string label;
  in >> label;
  if (label != "cpu") return c;
  unsigned long long v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (auto& x : v) in >> x;
  for (auto x : v) c.total += x;
  c.busy = c.total - v[3] - v[4];
  return c;
}

std::string read_loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double children_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(ru.ru_utime) + s(ru.ru_stime);
}

// The sim's pid from the launcher's log ("started sim pid P"), -1 if not there yet.
long sim_pid(const fs::path& launcher_log) {
  std::ifstream in(launcher_log);
  const std::regex re("started sim pid ([0-9]+)");
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_search(l, m, re)) return std::stol(m[1]);
  return -1;
}

// utime + stime of a process from /proc/PID/stat, s; -1 if it is gone.
double process_cpu_s(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (pid <= 0 || !std::getline(in, line)) return -1.0;
  const auto rp = line.rfind(')');  // the command name may hold spaces
  if (rp == std::string::npos) return -1.0;
  std::istringstream f(line.substr(rp + 2));
  std::string tok;
  unsigned long long ut = 0, st = 0;
  for (int field = 3; f >> tok; ++field) {  // field 3 = state
    if (field == 14) ut = std::stoull(tok);
    if (field == 15) {
      st = std::stoull(tok);
      break;
    }
  }
  return static_cast<double>(ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// "relay: E entries in B batches (x per batch, largest M)" from the sim's log, if it has one.
std::string relay_line(const fs::path& sim_log) {
  std::ifstream in(sim_log);
  const std::regex re("relay: ([0-9]+) entries in ([0-9]+) batches \\(([0-9.]+) per batch, largest ([0-9]+)\\)");
  std::smatch m;
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (std::regex_search(l, m, re)) out = std::string(m[3]) + " (max " + std::string(m[4]) + ")";
  return out;
}

std::string status_state(const fs::path& status_file) {
  std::ifstream in(status_file);
  std::string tok;
  while (in >> tok)
    if (tok.rfind("state=", 0) == 0) return tok.substr(6);
  return "";
}

struct Row {
  int n = 0;
  bool completed = false;
  std::string error;
  double ready_s = -1.0;
  std::uint64_t sim_ticks = 0, sim_missed = 0, agents_missed = 0, agents_missed_max = 0;
  double agent_periods = 0.0;  // per agent
  double sim_cpu = -1.0;       // s, the sim process from tick 0 to its last sample
  std::string relay;           // entries per relay batch (mean, max), "" without a relay
  bool stopped = false;        // stopped by the bench: the sim fell too far behind
  double machine_cpu_pct = -1.0;
  double children_cpu = 0.0;
  double wall = 0.0;
  bool no_failure = false, no_collision = false, formation = false;
  std::string load_before;
  bool p2p = true;
};
std::vector<Row> g_rows;

void BM_DdsRealtime(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool p2p = state.range(1) != 0;
  swarmnav::scenario::Scenario s = swarmnav::scenario::default_outdoor_scenario(n);
  s.transport.topology = p2p ? swarmnav::scenario::Topology::P2p : swarmnav::scenario::Topology::Relay;
  s.clock = swarmnav::scenario::ClockMode::Realtime;
  s.duration = g_sim_time;
  s.name = "rt_bench_n" + std::to_string(n);
  swarmnav::process::LaunchOptions o;
  o.progress = false;
  o.log_level = "info";
  o.ready_timeout = g_ready_timeout;
  const fs::path out = fs::temp_directory_path() / ("swarmnav-bench-rt-" + std::to_string(getpid()) + "-" +
                                                    std::to_string(n) + (p2p ? "-p2p" : "-relay"));
  const fs::path status_file = out / "logs" / "sim.status";
  Row row;
  row.n = n;
  row.p2p = p2p;
  for (auto _ : state) {
    fs::remove_all(out);
    row.load_before = read_loadavg();
    // Watcher: the wall time at which the sim starts tick 0 and the /proc/stat snapshots of the
    // running phase (tick 0 -> done).
    std::atomic<bool> stop{false}, stop_requested{false};
    const double stop_after = g_stop_after > 0.0 ? g_stop_after : 2.0 * g_sim_time + 5.0;
    const auto t_launch = Clock::now();
    double t_running = -1.0;
    CpuTimes cpu_start, cpu_end;
    bool have_start = false, have_end = false;
    long spid = -1;
    double sim_cpu0 = -1.0, sim_cpu_last = -1.0;
    std::thread watcher([&] {
      while (!stop.load()) {
        const std::string st = status_state(status_file);
        if (spid < 0) spid = sim_pid(out / "logs" / "launcher.log");
        if (!have_start && (st == "running" || st == "done")) {
          cpu_start = read_proc_stat();
          sim_cpu0 = process_cpu_s(spid);
          t_running = std::chrono::duration<double>(Clock::now() - t_launch).count();
          have_start = true;
        }
        if (have_start && !have_end) {
          const double c = process_cpu_s(spid);  // sampled every 20 ms: the last one before it exits
          if (c >= 0.0) sim_cpu_last = c;
        }
        if (have_start && !have_end && (st == "done" || st == "failed")) {
          cpu_end = read_proc_stat();
          have_end = true;
        }
        if (have_start && !have_end && !stop.load() &&
            std::chrono::duration<double>(Clock::now() - t_launch).count() - t_running > stop_after) {
          cpu_end = read_proc_stat();
          have_end = true;
          stop_requested = true;
          ::kill(getpid(), SIGINT);  // the launcher's Ctrl-C: stops and reaps every child
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    const double cpu0 = children_cpu_s();
    std::ostringstream timeline;  // run_dds prints the mission timeline on stdout: kept out of the table
    std::streambuf* cout_buf = std::cout.rdbuf(timeline.rdbuf());
    try {
      swarmnav::process::run_dds(s, out.string(), false, o);
      row.completed = true;
    } catch (const std::exception& e) {
      row.stopped = stop_requested.load();
      row.error = row.stopped ? "stopped: sim loop longer than " + std::to_string(static_cast<int>(stop_after)) +
                                    " s (the sim could not keep up with the wall clock)\n" + e.what()
                              : e.what();
    }
    std::cout.rdbuf(cout_buf);
    stop = true;
    watcher.join();
    if (have_start && !have_end) {
      cpu_end = read_proc_stat();
      have_end = true;
    }
    row.children_cpu = children_cpu_s() - cpu0;
    if (sim_cpu0 >= 0.0 && sim_cpu_last >= sim_cpu0) row.sim_cpu = sim_cpu_last - sim_cpu0;
    row.relay = relay_line(out / "logs" / "sim.log");
    row.ready_s = t_running;
    if (have_start && cpu_end.total > cpu_start.total)
      row.machine_cpu_pct = 100.0 * static_cast<double>(cpu_end.busy - cpu_start.busy) /
                            static_cast<double>(cpu_end.total - cpu_start.total);
    if (row.completed) {
      std::ifstream in(out / "summary.json");
      const auto summary = nlohmann::json::parse(in);
      const auto& mp = summary.at("missed_periods");
      row.sim_ticks = mp.at("sim_ticks").get<std::uint64_t>();
      row.sim_missed = mp.at("sim").get<std::uint64_t>();
      row.agents_missed = mp.at("agents").get<std::uint64_t>();
      for (const auto& [id, c] : mp.at("per_agent").items())
        row.agents_missed_max = std::max(row.agents_missed_max, c.get<std::uint64_t>());
      row.wall = summary.value("wall_time", 0.0);
      row.agent_periods = std::max(static_cast<double>(row.sim_ticks), std::round(row.wall / s.outdoor.Ts));
      row.no_collision = summary.value("no_collision", false);
      row.formation = summary.value("formation_reached", false);
      row.no_failure = true;  // a live agent declared failed shows as a "failed" incident
      for (const auto& inc : summary.value("incidents", nlohmann::json::array()))
        if (inc.get<std::string>().find(" failed:") != std::string::npos) row.no_failure = false;
    }
    state.SetIterationTime(std::max(row.wall, 1e-3));
  }
  if (row.completed && !g_keep) fs::remove_all(out);  // a failed run's folder stays for its logs
  else row.error += "\n(run folder " + out.string() + ")";
  g_rows.push_back(row);
  if (!row.completed) {
    // The run itself failed (e.g. discovery incomplete): reported, the sweep goes on.
    const std::string first_line = row.error.substr(0, row.error.find('\n'));
    state.SkipWithError(first_line.c_str());
    return;
  }
  const double ticks = static_cast<double>(row.sim_ticks), periods = row.agent_periods;
  state.counters["ready_s"] = row.ready_s;
  state.counters["sim_missed_pct"] = ticks > 0 ? 100.0 * static_cast<double>(row.sim_missed) / ticks : -1.0;
  state.counters["agents_missed_pct"] =
      periods > 0 ? 100.0 * static_cast<double>(row.agents_missed) / (periods * n) : -1.0;
  state.counters["sim_loop_s"] = row.wall;
  state.counters["sim_cpu_pct"] = row.sim_cpu >= 0 && row.wall > 0 ? 100.0 * row.sim_cpu / row.wall : -1.0;
  state.counters["machine_cpu_pct"] = row.machine_cpu_pct;
  state.counters["children_cpu_s"] = row.children_cpu;
  state.counters["no_failure"] = row.no_failure ? 1.0 : 0.0;      // no live agent declared failed
  state.counters["no_collision"] = row.no_collision ? 1.0 : 0.0;  // the mission's own metric (in-process too)
}

void print_table() {
  std::printf("\nReal-time over DDS, Ts = 0.1 s, speed 1, default outdoor mission cut at %.0f s of sim time\n",
              g_sim_time);
  std::printf(
      "| N | topology | ready s | sim loop wall s | sim missed | agents missed (max/agent) | machine CPU %% | children "
      "CPU s "
      "(ms/agent/period) | "
      "sim process CPU %% of a core | entries per relay batch (max) | live agents failed | collision | formation | "
      "load before |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : g_rows) {
    if (!r.completed) {
      std::string e = r.error.substr(0, r.error.find('\n'));
      char ready[32] = "-", cpu[32] = "-";
      if (r.ready_s >= 0) std::snprintf(ready, sizeof ready, "%.2f", r.ready_s);
      if (r.machine_cpu_pct >= 0) std::snprintf(cpu, sizeof cpu, "%.0f", r.machine_cpu_pct);
      std::printf("| %d | %s | %s | | run failed: %s | | %s | %.1f | | | | | | %s |\n", r.n, r.p2p ? "p2p" : "relay",
                  ready, e.c_str(), cpu, r.children_cpu, r.load_before.c_str());
      continue;
    }
    const double t = static_cast<double>(r.sim_ticks), p = r.agent_periods;
    const double per = p > 0 ? 1e3 * r.children_cpu / (p * r.n) : 0.0;
    char sim_cpu[32] = "-";
    if (r.sim_cpu >= 0 && r.wall > 0) std::snprintf(sim_cpu, sizeof sim_cpu, "%.0f", 100.0 * r.sim_cpu / r.wall);
    std::printf(
        "| %d | %s | %.2f | %.1f | %llu / %llu (%.2f %%) | %llu / %.0f (%.2f %%, max %llu) | %.0f | %.1f (%.2f) | %s | "
        "%s | "
        "%s | %s | %s | %s |\n",
        r.n, r.p2p ? "p2p" : "relay", r.ready_s, r.wall, static_cast<unsigned long long>(r.sim_missed),
        static_cast<unsigned long long>(r.sim_ticks), t > 0 ? 100.0 * static_cast<double>(r.sim_missed) / t : 0.0,
        static_cast<unsigned long long>(r.agents_missed), p * r.n,
        p > 0 ? 100.0 * static_cast<double>(r.agents_missed) / (p * r.n) : 0.0,
        static_cast<unsigned long long>(r.agents_missed_max), r.machine_cpu_pct, r.children_cpu, per, sim_cpu,
        r.relay.empty() ? "-" : r.relay.c_str(), r.no_failure ? "none" : "YES", r.no_collision ? "no" : "YES",
        r.formation ? "reached" : "not yet", r.load_before.c_str());
  }
  std::printf(
      "missed = periods that started > Ts_wall/2 late; agents: sum over agents / (N x max(sim ticks, sim loop wall / "
      "Ts)).\n"
      "children CPU: every process of the run, discovery included, per agent period. Machine CPU\n"
      "from /proc/stat over tick 0 -> end (includes anything else running: an upper bound on this run's).\n");
  std::fflush(stdout);
}

}  // namespace

BENCHMARK(BM_DdsRealtime)
    ->ArgsProduct({{50, 75, 100, 125, 150}, {0, 1}})
    ->ArgNames({"", "p2p"})  // p2p:0 = relay, p2p:1 = p2p (docs/TRANSPORT.md section 7)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
  // Own flags first; the rest goes to Google Benchmark.
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--sim-time=", 0) == 0) {
      g_sim_time = std::atof(a.c_str() + 11);
    } else if (a.rfind("--ready-timeout=", 0) == 0) {
      g_ready_timeout = std::atof(a.c_str() + 16);
    } else if (a.rfind("--stop-after=", 0) == 0) {
      g_stop_after = std::atof(a.c_str() + 13);
    } else if (a == "--keep") {
      g_keep = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!(g_sim_time > 0.0) || !(g_ready_timeout > 0.0)) {
    std::fprintf(stderr, "dds_realtime_bench: --sim-time and --ready-timeout must be > 0 s\n");
    return 1;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_table();
  return 0;
}
