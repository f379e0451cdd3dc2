#include "swarmnav/process/launcher.hpp"

#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/rejections.hpp"
#include "swarmnav/process/run_text.hpp"
#include "swarmnav/process/security.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/process/world_watch.hpp"
#include "swarmnav/scenario/configs.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::process {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using core::AgentId;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string find_bin_dir(const std::string& given) {
  auto has = [](const fs::path& d) { return fs::exists(d / "swarmnav-sim") && fs::exists(d / "swarmnav-agent"); };
  if (!given.empty()) {
    if (!has(given)) throw std::runtime_error("run_dds: no swarmnav-sim/swarmnav-agent in " + given);
    return given;
  }
  if (const char* env = std::getenv("SWARMNAV_BIN_DIR"); env && *env) {
    if (!has(env))
      throw std::runtime_error(std::string("run_dds: no swarmnav-sim/swarmnav-agent in $SWARMNAV_BIN_DIR = ") + env);
    return env;
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& d : {self, self / ".." / "bin"})
    if (!ec && has(d)) return fs::canonical(d).string();
  throw std::runtime_error("run_dds: swarmnav-sim/swarmnav-agent not found next to " + self.string() +
                           " (set SWARMNAV_BIN_DIR)");
}

struct SimStatus {
  std::string state;  // waiting, running, done, failed ("" = no file yet)
  std::uint64_t k = 0;
  double t = 0.0;
  std::size_t alive = 0, agents = 0, ready = 0;
  std::string phase;
  std::string not_ready;     // ids without "ready" (while waiting)
  std::string matched;       // sim side: entry writers/relay readers/command writers/state readers/tick readers
  std::string undiscovered;  // agents whose participant the sim never discovered (when it gave up)
};

SimStatus read_status(const std::string& path) {
  SimStatus s;
  std::ifstream in(path);
  std::string tok;
  while (in >> tok) {
    const auto eq = tok.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = tok.substr(0, eq), v = tok.substr(eq + 1);
    try {
      if (key == "state") s.state = v;
      else if (key == "k") s.k = std::stoull(v);
      else if (key == "t") s.t = std::stod(v);
      else if (key == "alive") s.alive = std::stoul(v);
      else if (key == "agents") s.agents = std::stoul(v);
      else if (key == "ready") s.ready = std::stoul(v);
      else if (key == "phase") s.phase = v;
      else if (key == "not_ready") s.not_ready = v;
      else if (key == "matched") s.matched = v;
      else if (key == "undiscovered") s.undiscovered = v;
    } catch (const std::exception&) {
    }
  }
  return s;
}

struct Child {
  std::string name;
  pid_t pid = -1;
  std::string out_file;  // stdout/stderr
  std::string log_file;  // spdlog
  bool running = true;
  bool killed_by_fault = false;
  bool reported = false;  // its unexpected exit was reported
  bool stopped = false;   // seen stopped by a signal (SIGSTOP: a frozen process, not a gone one)
  int status = 0;
};

// Every child this launcher started; stops them all on scope exit, whatever happened.
class Children {
 public:
  ~Children() { stop_all(); }
  Child& add(Child c) {
    children_.push_back(std::move(c));
    return children_.back();
  }
  std::vector<Child>& all() { return children_; }
  void reap_all() {
    for (auto& c : children_)
      if (c.running && reap(c.pid, c.status)) c.running = false;
  }
  void stop_all() {
    for (auto& c : children_)
      if (c.running) {
        ::kill(c.pid, SIGTERM);
        ::kill(c.pid, SIGCONT);  // a paused process (fault pause) handles SIGTERM only once continued
      }
    const auto t0 = Clock::now();
    while (since(t0) < 3.0) {
      reap_all();
      if (std::none_of(children_.begin(), children_.end(), [](const Child& c) { return c.running; })) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (auto& c : children_)
      if (c.running) {
        c.status = terminate(c.pid, 0.0);  // SIGKILL + blocking reap
        c.running = false;
      }
  }

 private:
  std::vector<Child> children_;
};

std::string tail_of(const Child& c) {
  std::string t = tail_file(c.log_file, 15);
  const std::string o = tail_file(c.out_file, 10);
  if (!o.empty()) t += (t.empty() ? "" : "--- stdout/stderr ---\n") + o;
  return t.empty() ? "(no log)\n" : t;
}

void shm_clean(const std::string& log) {
  try {
    SpawnOptions o;
    o.argv = {"fastdds", "shm", "clean"};
    o.log_file = log;
    const pid_t pid = spawn(o);
    const auto t0 = Clock::now();
    int st = 0;
    while (!reap(pid, st)) {
      if (since(t0) > 10.0) {
        terminate(pid, 1.0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (const std::exception&) {
    // best effort: leftover segments are only disk in /dev/shm
  }
}

// logs/launcher.log: what the launcher did, time-stamped like the spdlog files of the children.
class LaunchLog {
 public:
  explicit LaunchLog(const std::string& path) : f_(std::fopen(path.c_str(), "a")) {}
  ~LaunchLog() {
    if (f_) std::fclose(f_);
  }
  void line(const std::string& msg) {
    if (!f_) return;
    const auto now = std::chrono::system_clock::now();
    const std::time_t tt = std::chrono::system_clock::to_time_t(now);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    std::tm tm{};
    localtime_r(&tt, &tm);  // spdlog stamps local time too
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
    std::fprintf(f_, "%s.%03d [launcher] %s\n", buf, static_cast<int>(ms), msg.c_str());
    std::fflush(f_);
  }

 private:
  std::FILE* f_;
};

// After the sim died: cuts a CSV of the run folder back to its last complete line (stdio may have
// written part of a buffer), and ticks.csv also to its last complete tick (a tick has as many rows
// as the one before it), so that the folder reads up to the sim's last flush (once per simulated
// second outdoors and indoors). Missing files are left alone.
void trim_partial(const fs::path& file, bool whole_ticks) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::size_t keep = text.rfind('\n');
  keep = keep == std::string::npos ? 0 : keep + 1;
  if (whole_ticks && keep > 0 && text.find('\n') + 1 < keep) {
    // Rows "tick,..." after the header: count the rows of the last two ticks.
    std::vector<std::pair<std::string, std::size_t>> rows;  // tick, end offset
    for (std::size_t b = text.find('\n') + 1; b < keep;) {
      const std::size_t e = text.find('\n', b) + 1;
      rows.emplace_back(text.substr(b, text.find(',', b) - b), e);
      b = e;
    }
    std::size_t last = rows.size(), prev_count = 0, last_count = 0;
    while (last > 0 && rows[last - 1].first == rows.back().first) --last, ++last_count;
    for (std::size_t i = last; i > 0 && rows[i - 1].first == rows[last - 1].first; --i) ++prev_count;
    if (last > 0 && last_count < prev_count) keep = rows[last - 1].second;
  }
  if (keep == text.size()) return;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(keep));
}

}  // namespace

int run_dds(const scenario::Scenario& s, const std::string& out_dir, bool json) {
  return run_dds(s, out_dir, json, LaunchOptions{});
}

int run_dds(const scenario::Scenario& s, const std::string& out_dir, bool json, const LaunchOptions& opt) {
  if (out_dir.empty()) throw std::invalid_argument("run_dds: out_dir is empty");
  scenario::check_run_folder_size(s);
  const std::string bin = find_bin_dir(opt.bin_dir);
  const fs::path out = fs::absolute(out_dir);
  const fs::path logs = out / "logs";
  fs::create_directories(logs);
  const std::string scenario_file = (logs / "scenario.input.yaml").string();
  {
    std::ofstream f(scenario_file);
    if (!f) throw std::runtime_error("run_dds: cannot write " + scenario_file);
    f << scenario::to_yaml(s);
  }
  const std::string status_file = (logs / "sim.status").string();
  fs::remove(status_file);
  const std::size_t n = s.agents.size();
  const double ready_timeout = opt.ready_timeout > 0.0 ? opt.ready_timeout : 30.0 + 0.5 * static_cast<double>(n);
  const double hang_timeout = opt.hang_timeout > 0.0 ? opt.hang_timeout : std::max(10.0, 5.0 * s.lockstep_timeout);

  g_interrupted = 0;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  struct Restore {
    struct sigaction a, b;
    ~Restore() {
      sigaction(SIGINT, &a, nullptr);
      sigaction(SIGTERM, &b, nullptr);
    }
  } restore{old_int, old_term};

  LaunchLog llog((logs / "launcher.log").string());
  // DDS-Security (docs/SECURITY.md): every process gets its identity from the PKI folder, checked
  // here first. No discovery server then: Fast DDS 2.9 cannot authenticate participants it learns
  // of through one, and the processes discover each other over unicast (process/security.hpp).
  const std::string pki = s.security.pki;
  check_pki(s, "");
  const bool secure = !pki.empty();
  if (secure) llog.line("secure run: PKI " + pki + ", SIMPLE unicast discovery, no discovery server");
  if (opt.discovery_servers < 1 || opt.discovery_servers > 2)
    throw std::invalid_argument("LaunchOptions.discovery_servers = " + std::to_string(opt.discovery_servers) +
                                ": must be 1 or 2");
  // Server 0 leads the process group; every process lists every server (the i-th is server id i).
  std::vector<std::unique_ptr<DiscoveryServer>> servers;
  std::vector<bool> server_up;
  std::string locators;
  for (int id = 0; id < (secure ? 0 : opt.discovery_servers); ++id) {
    const pid_t group = servers.empty() ? 0 : servers.front()->pid();
    servers.push_back(std::make_unique<DiscoveryServer>(logs.string(), 0, group, 10.0, id));
    server_up.push_back(true);
    locators += (locators.empty() ? "" : ",") + servers.back()->locator();
    llog.line("discovery server " + std::to_string(id) + " pid " + std::to_string(servers.back()->pid()) + " on " +
              servers.back()->locator());
  }
  // The process group's leader: server 0, else (secure) the sim, the first child started.
  pid_t pgid = servers.empty() ? 0 : servers.front()->pid();
  auto stop_servers = [&] {
    for (auto& sv : servers) sv->stop();
  };
  Children children;
  // A pause fault SIGSTOPs an agent's process. Fast DDS's shared-memory transport then declares the
  // frozen listener's port dead (its health check gets no answer while the queue is full), makes a new
  // one, and never delivers to the old one again: after SIGCONT the agent would hear nothing. Over UDP
  // loopback the kernel only drops what overflows, and the reliable readers repair it.
  const bool pauses = std::any_of(s.faults.begin(), s.faults.end(), [](const auto& f) { return f.kind == "pause"; });
  const bool shared_memory = opt.shared_memory && !pauses;
  if (opt.shared_memory && pauses) llog.line("pause faults: every process on UDP loopback (no shared memory)");
  auto common = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--scenario", scenario_file, "--log-dir", logs.string(), "--log-level", opt.log_level,
                             "--ready-timeout", std::to_string(ready_timeout)});
    if (!locators.empty()) argv.insert(argv.end(), {"--discovery", locators});
    if (secure) argv.insert(argv.end(), {"--secure", pki});
    if (!opt.profiles_file.empty()) argv.insert(argv.end(), {"--profiles", opt.profiles_file});
    if (!shared_memory) argv.push_back("--no-shm");
    if (opt.speed != 1.0) argv.insert(argv.end(), {"--speed", fmt::format("{}", opt.speed)});
    return argv;
  };
  auto start = [&](const std::string& name, std::vector<std::string> argv) -> Child& {
    Child c;
    c.name = name;
    c.out_file = (logs / (name + ".out")).string();
    c.log_file = (logs / (name + ".log")).string();
    SpawnOptions so;
    so.argv = common(std::move(argv));
    so.log_file = c.out_file;
    so.pgid = pgid;
    // If the launcher dies (kill -9), SIGTERM: the sim closes the run folder, every process
    // deletes its participant (no shared-memory segment left behind).
    so.death_signal = SIGTERM;
    c.pid = spawn(so);
    if (pgid == 0) pgid = c.pid;
    llog.line("started " + name + " pid " + std::to_string(c.pid));
    return children.add(std::move(c));
  };
  // RTPS participant ids (ports) chosen here: sim 0, the i-th agent 1 + i. Each process then binds
  // its own ports at the first try instead of 150 processes probing from id 0 (a port taken by
  // another run is still probed onwards, mutation_tries in the XML). docs/TRANSPORT.md "Relay".
  // The indoor processes (process/sim_process.hpp) accept the option and keep Fast DDS's own ids.
  start("sim", {bin + "/swarmnav-sim", "--out", out.string(), "--status", status_file, "--participant-id", "0"});
  std::map<AgentId, std::size_t> agent_index;  // id -> index in children
  for (const auto& a : s.agents) {
    agent_index[a.id] = children.all().size();
    start("agent-" + std::to_string(a.id), {bin + "/swarmnav-agent", "--id", std::to_string(a.id), "--participant-id",
                                            std::to_string(agent_index.size())});
  }
  // What the sim's status says about the handshake: who has not sent "ready", what the sim matched.
  auto readiness = [&](const SimStatus& st) {
    std::string why = std::to_string(st.ready) + "/" + std::to_string(n) + " agents ready";
    if (!st.not_ready.empty()) why += "; not ready: agents " + st.not_ready + (n - st.ready > 20 ? ",..." : "");
    if (!st.matched.empty())
      why += "; the sim matched (of " + std::to_string(n) +
             ") entry writers/relay readers/command writers/state "
             "readers/tick readers " +
             st.matched;
    if (!st.undiscovered.empty()) why += "; participants the sim never discovered: agents " + st.undiscovered;
    return why;
  };
  auto fail = [&](const std::string& what, const Child* c) -> std::runtime_error {
    children.stop_all();
    llog.line("failure: " + what);
    std::string msg = "run_dds: " + what;
    if (c) msg += "\n--- log tail of " + c->name + " (" + c->log_file + ") ---\n" + tail_of(*c);
    return std::runtime_error(msg);
  };

  std::vector<scenario::FaultSpec> faults = s.faults;                   // the sim knows these (it applies them first)
  faults.insert(faults.end(), opt.crashes.begin(), opt.crashes.end());  // these it must detect
  std::stable_sort(faults.begin(), faults.end(), [](auto& a, auto& b) { return a.t < b.t; });
  std::size_t next_fault = 0;
  // Pauses under way: (sim time of the end, child index). The sim applies the pause itself (it stops
  // waiting for the agent and drops its commands, as in one process); the SIGSTOP freezes the process.
  std::vector<std::pair<double, std::size_t>> resumes;
  bool any_kill9 = false;
  const bool tty = opt.progress && ::isatty(STDERR_FILENO);
  const auto t_launch = Clock::now();
  auto last_progress = Clock::now() - std::chrono::seconds(10);
  auto last_state_check = Clock::now();
  std::uint64_t last_k = 0;
  auto last_k_change = Clock::now();
  bool started = false;
  bool server_killed = false;  // LaunchOptions::server_crash_t applied
  bool done_seen = false;      // the sim wrote "done": its run folder and summary.json are complete
  auto t_done = Clock::now();
  Child& sim = children.all()[0];

  for (;;) {
    if (g_interrupted) {
      if (tty) std::fprintf(stderr, "\n");
      throw Interrupted(
          fail("interrupted (Ctrl-C / SIGTERM): every process stopped; partial run folder in " + out.string(), nullptr)
              .what());
    }
    children.reap_all();
    const SimStatus st = read_status(status_file);
    for (std::size_t id = 0; id < servers.size(); ++id) {
      int server_status = 0;
      if (!server_up[id] || servers[id]->pid() <= 0 || !reap(servers[id]->pid(), server_status)) continue;
      server_up[id] = false;
      const std::string what = "discovery server " + std::to_string(id) + " (pid " +
                               std::to_string(servers[id]->pid()) + ") exited (status " +
                               std::to_string(server_status) + ")";
      if (std::none_of(server_up.begin(), server_up.end(), [](bool up) { return up; }) && !started)
        throw fail(what + " before the run started:\n" + tail_file(servers[id]->log_file(), 10), nullptr);
      // The matched participants keep talking directly; what the swarm does then is the sim's to
      // record (summary.json "discovery_lost", docs/TRANSPORT.md section 11).
      const std::string msg = what + " at tick " + std::to_string(st.k) + ", t = " + std::to_string(st.t) +
                              " s: the run goes on; no participant can join through it";
      llog.line(msg);
      std::cerr << (tty ? "\n" : "") << "swarmnav run: " << msg << "\n";
    }
    if (!sim.running) {
      if (sim.status == 0 && st.state == "done") break;
      if (!started)
        throw fail("swarmnav-sim exited with status " + std::to_string(sim.status) + " before the run started (" +
                       readiness(st) + ")",
                   &sim);
      // The sim died during the run: every agent should notice (no state for world_timeout, or the
      // sim's writers gone), hold and exit by itself; give them the time, then stop the rest.
      const std::string how = sim.status > 128 ? "killed by signal " + std::to_string(sim.status - 128)
                                               : "exit status " + std::to_string(sim.status);
      const std::string died = "swarmnav-sim (pid " + std::to_string(sim.pid) + ") died (" + how + ") at tick " +
                               std::to_string(st.k) + ", t = " + std::to_string(st.t) + " s";
      llog.line(died + ": waiting for the agents to stop by themselves");
      std::cerr << (tty ? "\n" : "") << "swarmnav run: " << died << "\n";
      const double grace = world_timeout(s.lockstep_timeout) + 5.0;
      const auto t_died = Clock::now();
      auto agents_running = [&] {
        return std::count_if(children.all().begin(), children.all().end(),
                             [&](const Child& c) { return &c != &sim && c.running; });
      };
      while (agents_running() > 0 && since(t_died) < grace) {
        children.reap_all();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::size_t by_themselves = 0, stopped = 0;
      for (const auto& c : children.all()) {
        if (&c == &sim || c.killed_by_fault) continue;
        if (!c.running) {
          ++by_themselves;
          llog.line(c.name + " exited by itself with status " + std::to_string(c.status));
        } else {
          ++stopped;
        }
      }
      children.stop_all();
      stop_servers();
      shm_clean((logs / "shm_clean.out").string());
      for (const char* f : {"ticks.csv", "events.csv", "edges.csv"})
        trim_partial(out / f, f == std::string("ticks.csv"));
      throw fail(died + "; " + std::to_string(by_themselves) + " agent processes stopped by themselves, " +
                     std::to_string(stopped) +
                     " had to be stopped; run folder readable up to the sim's last flush: " + out.string(),
                 &sim);
    }
    if (st.state == "done") {
      // The run is over and written; the sim is deleting its DDS entities. No tick will come, so the
      // hang check does not apply; a teardown that outlasts hang_timeout (seen once on a loaded
      // 2-core machine) is logged, and the sim is stopped with the agents below. The run counts.
      if (!done_seen) {
        done_seen = true;
        t_done = Clock::now();
      } else if (since(t_done) > hang_timeout) {
        const std::string msg = "swarmnav-sim wrote done but had not exited " + std::to_string(hang_timeout) +
                                " s later (DDS teardown): stopping it; the run folder is complete";
        llog.line(msg);
        std::cerr << (tty ? "\n" : "") << "swarmnav run: warning: " << msg << "\n";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    for (auto& c : children.all()) {
      if (c.running || c.killed_by_fault || &c == &sim || c.reported) continue;
      if (!started)
        throw fail(c.name + " exited with status " + std::to_string(c.status) + " before the run started", &c);
      std::cerr << (tty ? "\n" : "") << "swarmnav run: " << c.name << " exited with status " << c.status
                << " at t = " << st.t << " s (the sim declares it failed)\n";
      c.reported = true;
    }
    if (!started) {
      if (st.state == "running") {
        started = true;
        last_k_change = Clock::now();
      } else if (since(t_launch) > ready_timeout + 10.0) {
        throw fail("the swarm was not ready after " + std::to_string(ready_timeout) + " s (" + readiness(st) + ")",
                   &sim);
      }
    } else {
      if (st.k != last_k) {
        last_k = st.k;
        last_k_change = Clock::now();
      } else if (since(last_k_change) > hang_timeout) {
        throw fail("no progress for " + std::to_string(hang_timeout) + " s at tick " + std::to_string(st.k), &sim);
      }
      if (opt.server_crash_t >= 0.0 && st.t + 1e-9 >= opt.server_crash_t && !server_up.empty() && server_up[0] &&
          !server_killed) {
        ::kill(servers[0]->pid(), SIGKILL);
        server_killed = true;
        llog.line("kill -9 discovery server 0 pid " + std::to_string(servers[0]->pid()) +
                  " at t = " + std::to_string(st.t) + " s");
      }
      if (opt.sim_crash_t >= 0.0 && st.t + 1e-9 >= opt.sim_crash_t && sim.running && !sim.killed_by_fault) {
        ::kill(sim.pid, SIGKILL);
        sim.killed_by_fault = true;
        any_kill9 = true;
        llog.line("kill -9 swarmnav-sim pid " + std::to_string(sim.pid) + " at t = " + std::to_string(st.t) + " s");
      }
      // Faults: the sim removed the agent from the alive list at t >= fault.t; now end its process.
      while (next_fault < faults.size() && st.t + 1e-9 >= faults[next_fault].t) {
        const auto& f = faults[next_fault++];
        if (f.kind == "partition") continue;  // the agents' receiver channels apply it (sim::agent_node_config)
        auto it = agent_index.find(f.agent);
        if (it == agent_index.end()) continue;
        Child& c = children.all()[it->second];
        if (c.running && f.kind == "pause") {
          ::kill(c.pid, SIGSTOP);
          resumes.emplace_back(f.t + f.duration, it->second);
          const std::string line = "fault at t = " + fmt::format("{}", f.t) + " s (sim at " +
                                   fmt::format("{:.1f}", st.t) + " s): SIGSTOP " + c.name + " pid " +
                                   std::to_string(c.pid) + " for " + fmt::format("{}", f.duration) + " s of sim time";
          llog.line(line);
          if (opt.narrate) std::cerr << (tty ? "\n" : "") << "swarmnav run: " << line << "\n";
        } else if (c.running) {
          ::kill(c.pid, SIGKILL);
          llog.line("fault at t = " + std::to_string(f.t) + " s (sim at " + std::to_string(st.t) + " s): kill -9 " +
                    c.name + " pid " + std::to_string(c.pid));
          c.killed_by_fault = true;
          any_kill9 = true;
          if (opt.narrate)
            std::cerr << (tty ? "\n" : "") << "swarmnav run: fault at t = " << f.t << " s: kill -9 " << c.name << " (pid "
                    << c.pid << ")\n";
        }
      }
    }
    // Pauses that end: SIGCONT once the sim has passed the end (it waits for the agent again from then).
    for (auto r = resumes.begin(); r != resumes.end();) {
      Child& c = children.all()[r->second];
      if (st.t + 1e-9 < r->first && c.running) {
        ++r;
        continue;
      }
      if (c.running) {
        ::kill(c.pid, SIGCONT);
        llog.line("end of pause at t = " + fmt::format("{}", r->first) + " s (sim at " + fmt::format("{:.1f}", st.t) +
                  " s): SIGCONT " + c.name + " pid " + std::to_string(c.pid));
      }
      r = resumes.erase(r);
    }
    // A process stopped by a signal (SIGSTOP, a debugger) is frozen, not gone: the sim cannot tell
    // the two apart (its writers fall silent alike), the launcher can, and says so.
    if (since(last_state_check) > 0.5) {
      last_state_check = Clock::now();
      for (auto& c : children.all()) {
        if (!c.running) continue;
        const char state = process_state(c.pid);
        const bool stopped = state == 'T' || state == 't';
        if (stopped == c.stopped) continue;
        c.stopped = stopped;
        const std::string line = c.name + " (pid " + std::to_string(c.pid) + ") " +
                                 (stopped ? "is stopped by a signal (frozen, not gone)" : "runs again") +
                                 " at t = " + fmt::format("{:.1f}", st.t) + " s";
        llog.line(line);
        if (opt.narrate) std::cerr << (tty ? "\n" : "") << "swarmnav run: " << line << "\n";
      }
    }
    if (opt.progress && since(last_progress) > (tty ? 0.2 : 10.0)) {
      std::fprintf(stderr,
                   tty ? "\r  %-8s t = %7.1f s  tick %6llu  phase %-5s  alive %zu/%zu  wall %6.1f s "
                       : "  %-8s t = %7.1f s  tick %6llu  phase %-5s  alive %zu/%zu  wall %6.1f s\n",
                   st.state.empty() ? "starting" : st.state.c_str(), st.t, static_cast<unsigned long long>(st.k),
                   st.phase.c_str(), st.alive, n, since(t_launch));
      std::fflush(stderr);
      last_progress = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (opt.progress && tty) std::fprintf(stderr, "\n");
  llog.line("sim done after " + std::to_string(since(t_launch)) + " s" +
            (done_seen ? " (exited " + std::to_string(since(t_done)) + " s after writing done)" : std::string()) +
            ": stopping the agents");
  children.stop_all();
  stop_servers();
  if (any_kill9) shm_clean((logs / "shm_clean.out").string());

  const fs::path summary_file = out / "summary.json";
  // Every process has stopped: the samples they rejected (process/rejections.hpp).
  const nlohmann::json rejected = merge_rejections(summary_file.string(), logs.string());
  if (!rejected.empty()) llog.line("rejected samples: " + rejected.dump());
  std::ifstream in(summary_file);
  if (!in) throw std::runtime_error("run_dds: the sim ended but wrote no " + summary_file.string());
  const nlohmann::json summary = nlohmann::json::parse(in);
  if (!opt.narrate) {
  } else if (json) {
    std::cout << summary.dump(2) << "\n";
  } else if (s.mode == scenario::Mode::Indoor) {  // indoor summary (process/sim_process.hpp)
    std::cout << "scenario " << s.name << " over DDS (" << n << " indoor agent processes, leader " << s.leader << "): "
              << (summary.value("success", false) ? "SUCCESS"
                                                  : "FAILURE " + summary.value("failure_cause", std::string()))
              << "\n"
              << summary.dump(2) << "\nrun folder: " << out.string() << "\n";
  } else {
    std::cout << "scenario " << s.name << " over DDS (" << n << " agent processes, leader " << s.leader << ")\n"
              << format_timeline(summary) << "run folder: " << out.string() << "\n";
  }
  return summary.value("success", false) ? 0 : 2;
}

}  // namespace swarmnav::process
