// Several hosts emulated with Linux network namespaces (docs/DEPLOY.md, "Worked example"): three
// host namespaces whose eth0 is one end of a veth pair, the other ends on a bridge in a fourth
// (switch) namespace, addresses 10.231.S.1-3/24 only inside them; nothing is configured in the
// machine's own namespace. The processes are started by hand with `ip netns exec`, as on separate
// hosts (not through the launcher): a discovery server on each of hosts 0 and 1, the sim on host 1,
// the 8 agents spread over the three; every process lists both servers, uses the LAN profile with
// its interface allow-list (--interface) and no shared memory (--no-shm: the namespaces share
// /dev/shm, SHM would bypass the emulated network). Needs root and iproute2; skipped otherwise.
//
// Cleanup: the namespaces (and with them the veths and the bridge) are deleted by the fixture's
// destructor on every exit path of a test, after every child was stopped and reaped; namespaces a
// killed test process left behind (their name holds its pid) are deleted by the next run.
#include "../support/run_files.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/inproc_runner.hpp"
#include "swarmnav/tools/pki.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarmnav::process {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using swarmnav::testing::lines;
using swarmnav::testing::summary_of;

constexpr int kHosts = 3;
constexpr int kAgents = 8;                // the thesis outdoor test (4.5.2)
constexpr int kDiscoveryPort = 11811;     // on each server host
constexpr double kCommandTimeout = 20.0;  // s for one `ip` / `ss` command
constexpr double kReadyTimeout = 120.0;   // s for discovery (a loaded 2-core machine)
constexpr double kRunTimeout = 600.0;     // s of wall time for one mission
constexpr double kRealtimeSpeed = 4.0;    // real time: wall-clock period Ts / 4 (the ~130 s mission in ~35 s)
constexpr double kShortDuration = 5.0;    // s of sim time for the socket check

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Runs a short command (ip, ss) to completion within kCommandTimeout; its output and exit status.
struct CommandResult {
  int status = -1;
  std::string output;
};
CommandResult run_command(const std::vector<std::string>& argv) {
  static int counter = 0;
  const fs::path out = fs::temp_directory_path() /
                       ("swarmnav-netns-cmd-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".out");
  CommandResult r;
  SpawnOptions o;
  o.argv = argv;
  o.log_file = out.string();
  pid_t pid = -1;
  try {
    pid = spawn(o);
  } catch (const std::exception& e) {
    r.output = e.what();
    return r;
  }
  const auto t0 = Clock::now();
  while (!reap(pid, r.status)) {
    if (since(t0) > kCommandTimeout) {
      r.status = terminate(pid, 1.0);
      r.output = "(timed out)\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.output += slurp(out);
  fs::remove(out);
  return r;
}

std::string joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Why network namespaces cannot be made here ("" if they can).
std::string namespaces_unavailable() {
  if (geteuid() != 0) return "not root";
  const std::string probe = "swn" + std::to_string(getpid()) + "-probe";
  const CommandResult r = run_command({"ip", "netns", "add", probe});
  if (r.status != 0) return "`ip netns add` failed (status " + std::to_string(r.status) + "): " + r.output;
  run_command({"ip", "netns", "del", probe});
  return "";
}

// Deletes the namespaces of earlier test processes that no longer exist (a test killed by a
// timeout cannot clean up after itself).
void delete_stale_namespaces() {
  const std::regex ours("^swn(\\d+)-(sw|h\\d|probe)\\b.*");
  std::istringstream list(run_command({"ip", "netns", "list"}).output);
  for (std::string line; std::getline(list, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, ours)) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(m[1].str()));
    if (pid == getpid() || (::kill(pid, 0) != 0 && errno == ESRCH))
      run_command({"ip", "netns", "del", line.substr(0, line.find(' '))});
  }
}

// The emulated LAN: hosts h0..h2 (each "eth0", 10.231.S.(i+1)/24, lo up) on a bridge in the switch
// namespace. Unique per test process (pid in every name, S from the pid).
class Lan {
 public:
  Lan() : tag_("swn" + std::to_string(getpid())), subnet_(1 + static_cast<int>(getpid() % 250)) {
    delete_stale_namespaces();
    ip({"netns", "add", sw()});
    ip({"-n", sw(), "link", "add", "br0", "type", "bridge"});
    ip({"-n", sw(), "link", "set", "br0", "up"});
    for (int i = 0; i < kHosts; ++i) {
      ip({"netns", "add", host(i)});
      ip({"link", "add", "eth0", "netns", host(i), "type", "veth", "peer", "name", port(i), "netns", sw()});
      ip({"-n", sw(), "link", "set", port(i), "master", "br0", "up"});
      ip({"-n", host(i), "addr", "add", address(i) + "/24", "dev", "eth0"});
      ip({"-n", host(i), "link", "set", "eth0", "up"});
      ip({"-n", host(i), "link", "set", "lo", "up"});
    }
  }
  ~Lan() {
    for (int i = 0; i < kHosts; ++i) run_command({"ip", "netns", "del", host(i)});
    run_command({"ip", "netns", "del", sw()});
  }
  Lan(const Lan&) = delete;
  Lan& operator=(const Lan&) = delete;

  std::string host(int i) const { return tag_ + "-h" + std::to_string(i); }
  std::string address(int i) const { return "10.231." + std::to_string(subnet_) + "." + std::to_string(i + 1); }
  std::string discovery() const {  // both servers, every participant lists them in this order
    return address(0) + ":" + std::to_string(kDiscoveryPort) + "," + address(1) + ":" + std::to_string(kDiscoveryPort);
  }
  /// Host i's link to the switch up or down (the host is cut off; its processes keep running).
  void set_link(int i, bool up) { ip({"-n", sw(), "link", "set", port(i), up ? "up" : "down"}); }

 private:
  std::string sw() const { return tag_ + "-sw"; }
  static std::string port(int i) { return "p" + std::to_string(i); }
  static void ip(std::vector<std::string> args) {
    args.insert(args.begin(), "ip");
    const CommandResult r = run_command(args);
    if (r.status != 0)
      throw std::runtime_error("`" + joined(args) + "` failed (status " + std::to_string(r.status) + "): " + r.output);
  }
  std::string tag_;
  int subnet_;
};

// Where each process runs (host index).
struct Layout {
  std::vector<int> server_hosts;  // discovery server id i on host server_hosts[i]; -1: not started
  int sim_host = 1;
  std::map<core::AgentId, int> agent_host;
};

// The deployment of the worked example in docs/DEPLOY.md.
Layout default_layout() {
  Layout l;
  l.server_hosts = {0, 1};
  for (core::AgentId id = 1; id <= kAgents; ++id) l.agent_host[id] = id <= 3 ? 0 : id <= 6 ? 1 : 2;
  return l;
}

struct Proc {
  std::string name;
  pid_t pid = -1;
  fs::path log;  // spdlog file (agents, sim) or stdout/stderr
  fs::path out;  // stdout/stderr
  bool running = true;
  int status = 0;
};

// One deployment: its processes, always stopped and reaped.
class Deployment {
 public:
  Deployment(const Lan& lan, Layout layout, const fs::path& dir, const scenario::Scenario& s, double speed)
      : lan_(lan), layout_(std::move(layout)), dir_(dir) {
    fs::create_directories(dir_ / "logs");
    scenario_file_ = (dir_ / "scenario.input.yaml").string();
    std::ofstream(scenario_file_) << scenario::to_yaml(s);
    const std::string bin = SWARMNAV_BIN_DIR;
    for (std::size_t id = 0; id < layout_.server_hosts.size(); ++id) {
      const int h = layout_.server_hosts[id];
      if (h < 0) continue;
      start(
          "discovery-" + std::to_string(id), h,
          {bin + "/swarmnav-discovery", "--address", lan_.address(h), "--port", std::to_string(kDiscoveryPort), "--id",
           std::to_string(id), "--xml", (dir_ / "logs" / ("discovery-" + std::to_string(id) + ".xml")).string()},
          false);
    }
    const std::string spd = std::to_string(speed);
    start("sim", layout_.sim_host,
          {bin + "/swarmnav-sim", "--out", (dir_ / "run").string(), "--status", status_file(), "--participant-id", "0",
           "--speed", spd},
          true);
    for (const auto& [id, h] : layout_.agent_host)
      start(
          "agent-" + std::to_string(id), h,
          {bin + "/swarmnav-agent", "--id", std::to_string(id), "--participant-id", std::to_string(id), "--speed", spd},
          true);
  }
  ~Deployment() { stop_all(); }
  Deployment(const Deployment&) = delete;
  Deployment& operator=(const Deployment&) = delete;

  std::string status_file() const { return (dir_ / "logs" / "sim.status").string(); }
  fs::path run_dir() const { return dir_ / "run"; }
  const std::string& state() { return field("state"); }
  /// A key of the sim's status line (state, k, t, phase, ...), "" if absent.
  const std::string& field(const std::string& key) {
    state_.clear();
    std::istringstream in(slurp(status_file()));
    for (std::string tok; in >> tok;)
      if (tok.rfind(key + "=", 0) == 0) state_ = tok.substr(key.size() + 1);
    return state_;
  }

  void reap_all() {
    for (auto& p : procs_)
      if (p.running && reap(p.pid, p.status)) p.running = false;
  }
  Proc& proc(const std::string& name) {
    for (auto& p : procs_)
      if (p.name == name) return p;
    throw std::out_of_range(name);
  }
  std::vector<Proc>& procs() { return procs_; }

  /// Waits until `pred` holds, the sim exits or timeout_s elapse; true if pred held. A process
  /// that exits before (but the sim, which the caller checks) is a failure reported with its log.
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    const auto t0 = Clock::now();
    while (since(t0) < timeout_s) {
      reap_all();
      if (pred()) return true;
      if (!proc("sim").running) return false;
      for (auto& p : procs_)
        if (!p.running && p.name != "sim" && !reported_[p.name]) {
          reported_[p.name] = true;
          ADD_FAILURE() << p.name << " exited with status " << p.status << " during the run\n" << tail(p);
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  /// Waits for the sim to exit by itself (timeout_s); true if it exited with 0 and wrote done.
  bool wait_sim(double timeout_s) {
    Proc& sim = proc("sim");
    wait_for([&] { return !sim.running; }, timeout_s);
    if (sim.running) {
      ADD_FAILURE() << "the sim did not end within " << timeout_s << " s (status file: " << slurp(status_file())
                    << ")\n"
                    << tails();
      return false;
    }
    if (sim.status != 0 || state() != "done") {
      ADD_FAILURE() << "the sim exited with status " << sim.status << " (state " << state_ << ")\n" << tails();
      return false;
    }
    return true;
  }

  /// SIGTERM to every process still running, SIGKILL after 3 s, every one reaped.
  void stop_all() {
    for (auto& p : procs_)
      if (p.running) ::kill(p.pid, SIGTERM);
    const auto t0 = Clock::now();
    while (since(t0) < 3.0 && std::any_of(procs_.begin(), procs_.end(), [](const Proc& p) { return p.running; })) {
      reap_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (auto& p : procs_)
      if (p.running) {
        p.status = terminate(p.pid, 0.0);
        p.running = false;
      }
  }

  std::string tail(const Proc& p) const {
    return "--- log tail of " + p.name + " (" + p.log.string() + ") ---\n" + tail_file(p.log.string(), 12) +
           (p.out != p.log ? tail_file(p.out.string(), 5) : std::string());
  }
  std::string tails() const {
    std::string t;
    for (const auto& p : procs_) t += tail(p);
    return t;
  }

  /// s from the start of the processes to "all N agents ready" in the sim's log (-1: not found).
  double ready_seconds() const {
    const std::regex re("all \\d+ agents ready in ([0-9.]+) s");
    std::smatch m;
    const std::string log = slurp(dir_ / "logs" / "sim.log");
    return std::regex_search(log, m, re) ? std::stod(m[1].str()) : -1.0;
  }

 private:
  void start(const std::string& name, int h, std::vector<std::string> argv, bool dds_process) {
    if (dds_process)
      argv.insert(argv.end(), {"--scenario", scenario_file_, "--discovery", lan_.discovery(), "--interface",
                               lan_.address(h), "--no-shm", "--profiles", transport::lan_profiles_file(), "--log-dir",
                               (dir_ / "logs").string(), "--ready-timeout", std::to_string(kReadyTimeout)});
    argv.insert(argv.begin(),
                {"ip", "netns", "exec", lan_.host(h)});  // `ip netns exec` execs: the pid is the process's
    Proc p;
    p.name = name;
    p.out = dir_ / "logs" / (name + ".out");
    p.log = dds_process ? dir_ / "logs" / (name + ".log") : p.out;
    SpawnOptions o;
    o.argv = argv;
    o.log_file = p.out.string();
    p.pid = spawn(o);
    procs_.push_back(std::move(p));
  }

  const Lan& lan_;
  Layout layout_;
  fs::path dir_;
  std::string scenario_file_;
  std::vector<Proc> procs_;
  std::map<std::string, bool> reported_;
  std::string state_;
};

void expect_same_file(const fs::path& a, const fs::path& b) {
  const auto x = lines(a), y = lines(b);
  ASSERT_GT(x.size(), 1u) << a;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (x[i] != y[i]) {
      ADD_FAILURE() << b.filename() << " differs at line " << i + 1 << "\n in-process: " << x[i]
                    << "\n namespaces: " << y[i];
      return;
    }
  EXPECT_EQ(x.size(), y.size()) << b.filename();
}

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = namespaces_unavailable();
    if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be created here (" << why << "): test skipped";
    dir_ = fs::temp_directory_path() / ("swarmnav-netns-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    lan_ = std::make_unique<Lan>();
  }
  void TearDown() override {
    lan_.reset();  // every Deployment of the test is gone by now
    if (!HasFailure()) fs::remove_all(dir_);
    else std::cerr << "run folders and logs kept in " << dir_ << "\n";
  }

  // Runs the scenario to its end in `layout`; the deployment is returned stopped and reaped.
  std::unique_ptr<Deployment> run(const scenario::Scenario& s, Layout layout, const std::string& name,
                                  double speed = 1.0) {
    auto d = std::make_unique<Deployment>(*lan_, std::move(layout), dir_ / name, s, speed);
    d->wait_sim(kReadyTimeout + kRunTimeout);
    d->stop_all();
    std::cout << name << ": all agents ready " << d->ready_seconds() << " s after the start\n";
    return d;
  }

  fs::path dir_;
  std::unique_ptr<Lan> lan_;
};

// (a) The default mission in lockstep p2p across the three hosts equals the in-process run bit for bit.
TEST_F(Netns, LockstepP2pMissionEqualsInprocessBitForBit) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  sim::run_inproc(scenario::mission_config(s), (dir_ / "inproc").string());
  const auto d = run(s, default_layout(), "lockstep");
  ASSERT_FALSE(HasFailure());
  EXPECT_TRUE(summary_of(d->run_dir()).value("success", false));
  std::cout << "lockstep: mission wall time " << summary_of(d->run_dir()).value("wall_time", 0.0) << " s\n";
  expect_same_file(dir_ / "inproc" / "ticks.csv", d->run_dir() / "ticks.csv");
  EXPECT_EQ(slurp(dir_ / "inproc" / "events.csv"), slurp(d->run_dir() / "events.csv")) << "events.csv differs";
}

// (a) with DDS-Security (docs/SECURITY.md): every process with its own identity, discovering the
// others by SIMPLE unicast to the three hosts' addresses (security.peers; the discovery servers of
// the layout run but are not used), equals the in-process run bit for bit.
TEST_F(Netns, SecureLockstepP2pMissionEqualsInprocessBitForBit) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  sim::run_inproc(scenario::mission_config(s), (dir_ / "inproc").string());
  tools::PkiOptions pki;
  pki.dir = (dir_ / "pki").string();
  pki.swarm = "netns";
  pki.agents = s.ids();
  tools::pki_init(pki);
  s.security.pki = pki.dir;
  for (int h = 0; h < kHosts; ++h) s.security.peers.push_back(lan_->address(h));
  const auto d = run(s, default_layout(), "secure");
  ASSERT_FALSE(HasFailure());
  EXPECT_TRUE(summary_of(d->run_dir()).value("success", false));
  EXPECT_FALSE(summary_of(d->run_dir()).contains("rejected")) << summary_of(d->run_dir()).dump(2);
  std::cout << "secure: mission wall time " << summary_of(d->run_dir()).value("wall_time", 0.0) << " s\n";
  expect_same_file(dir_ / "inproc" / "ticks.csv", d->run_dir() / "ticks.csv");
  EXPECT_EQ(slurp(dir_ / "inproc" / "events.csv"), slurp(d->run_dir() / "events.csv")) << "events.csv differs";
}

// (a) The default mission in real time (wall clock 4x) across the three hosts completes.
TEST_F(Netns, RealtimeP2pMissionCompletes) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.clock = scenario::ClockMode::Realtime;
  const auto d = run(s, default_layout(), "realtime", kRealtimeSpeed);
  ASSERT_FALSE(HasFailure());
  const auto summary = summary_of(d->run_dir());
  EXPECT_TRUE(summary.value("success", false)) << summary.dump(2) << "\n" << d->tails();
  std::cout << "realtime: missed periods " << summary["missed_periods"].dump() << ", wall "
            << summary.value("wall_time", 0.0) << " s\n";
}

// (b) Host 2's link goes down during FLOW (agents 7 and 8 there): the sim declares them failed
// (liveliness lost), every other agent drops them from its swarm map T_msg after their last entry,
// the two cut off from the world log it, hold (zero command) and exit by themselves, and the six
// others finish the mission (on_failure: land, so that the failed vehicles are no obstacle).
TEST_F(Netns, LinkDownDuringFlowCutAgentsFailHoldAndTheRestFinish) {
  constexpr int kCutHost = 2;
  const std::vector<core::AgentId> cut = {7, 8};  // default_layout(): host 2
  constexpr int kExitWorldStopped = 4;            // process/world_watch.hpp
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  // The failed bodies land in the sim's world: a hovering one is an obstacle nobody keeps once its
  // entry expired (docs/RELIABILITY.md), which here gave a collision in 2 of 3 runs.
  s.on_failure = scenario::FailurePolicy::Land;
  const double T_msg = s.outdoor.T_msg;
  Deployment d(*lan_, default_layout(), dir_ / "link_down", s, 1.0);
  ASSERT_TRUE(d.wait_for([&] { return d.field("phase") == "flow"; }, kReadyTimeout + kRunTimeout)) << d.tails();
  lan_->set_link(kCutHost, false);
  const double t_down = std::stod(d.field("t"));
  ASSERT_TRUE(d.wait_sim(kRunTimeout));
  // The cut-off agents noticed by themselves (world stopped) and exited with kExitWorldStopped.
  const auto t0 = Clock::now();
  for (core::AgentId id : cut) {
    Proc& p = d.proc("agent-" + std::to_string(id));
    while (p.running && since(t0) < kRunTimeout) {
      d.reap_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(p.running) << p.name << " still running\n" << d.tail(p);
    EXPECT_EQ(p.status, kExitWorldStopped) << d.tail(p);
    const std::string log = slurp(p.log);
    const auto at = log.find("world stopped");
    ASSERT_NE(at, std::string::npos) << d.tail(p);
    std::cout << p.name << ": " << log.substr(at, log.find('\n', at) - at) << "\n";
  }
  d.stop_all();
  const auto summary = summary_of(d.run_dir());
  EXPECT_TRUE(summary.value("success", false)) << summary.dump(2);
  EXPECT_EQ(summary.value("alive_at_end", -1), kAgents - static_cast<int>(cut.size())) << summary.dump(2);
  // The sim's failure events, after the link went down.
  std::map<core::AgentId, double> failed_at;
  for (const auto& row : lines(d.run_dir() / "events.csv")) {
    std::istringstream f(row);
    std::string t, id, kind;
    std::getline(f, t, ',');
    std::getline(f, id, ',');
    std::getline(f, kind, ',');
    if (kind == "failed") failed_at[static_cast<core::AgentId>(std::stoul(id))] = std::stod(t);
  }
  for (core::AgentId id : cut) {
    ASSERT_TRUE(failed_at.count(id)) << "agent " << id << " not declared failed\n" << d.tails();
    EXPECT_GE(failed_at[id], t_down - 1.0) << id;
  }
  EXPECT_EQ(failed_at.size(), cut.size());
  // Every other agent dropped each cut agent from its swarm map T_msg after it failed (no entry of
  // it since the link went down: the sim holds the tick until it declares the failure).
  const std::regex left("peer (\\d+) left the swarm map at t = ([0-9.]+) s");
  for (core::AgentId id = 1; id <= kAgents; ++id) {
    if (std::find(cut.begin(), cut.end(), id) != cut.end()) continue;
    const Proc& p = d.proc("agent-" + std::to_string(id));
    const std::string log = slurp(p.log);
    std::map<core::AgentId, double> dropped;
    for (std::sregex_iterator it(log.begin(), log.end(), left), end; it != end; ++it)
      dropped[static_cast<core::AgentId>(std::stoul((*it)[1].str()))] = std::stod((*it)[2].str());
    for (core::AgentId c : cut) {
      ASSERT_TRUE(dropped.count(c)) << "agent " << id << " never dropped " << c << "\n" << d.tail(p);
      EXPECT_GE(dropped[c], failed_at[c] + T_msg - 2 * s.outdoor.Ts) << "agent " << id << " peer " << c;
      EXPECT_LE(dropped[c], failed_at[c] + T_msg + 1.0) << "agent " << id << " peer " << c;
      std::cout << "agent " << id << " dropped " << c << " at t = " << dropped[c] << " s\n";
    }
  }
  std::cout << "link down at t = " << t_down << " s; failed at";
  for (const auto& [id, t] : failed_at) std::cout << " " << id << ": " << t << " s";
  std::cout << "\n";
}

// (c) The first discovery server's host is down (link cut) before anything starts, its server
// never runs: every participant still lists it first, and discovery completes through the second.
TEST_F(Netns, DiscoveryCompletesThroughTheSecondServerWhenTheFirstIsDown) {
  Layout l;
  l.server_hosts = {-1, 1};  // server 0's host is down: nothing runs there
  for (core::AgentId id = 1; id <= kAgents; ++id) l.agent_host[id] = id <= 4 ? 1 : 2;
  lan_->set_link(0, false);
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.duration = kShortDuration;
  const auto d = run(s, l, "first_server_down");
  ASSERT_FALSE(HasFailure());
  EXPECT_GT(d->ready_seconds(), 0.0);
  EXPECT_GT(lines(d->run_dir() / "ticks.csv").size(), 1u);
}

// (d) While the mission runs, every UDP or TCP socket in every host namespace is bound to that
// host's address: nothing on 0.0.0.0, 127.0.0.1, another address or IPv6.
TEST_F(Netns, NoSocketOutsideTheHostAddresses) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.duration = kShortDuration;
  Deployment d(*lan_, default_layout(), dir_ / "sockets", s, 1.0);
  ASSERT_TRUE(d.wait_for([&] { return d.state() == "running"; }, kReadyTimeout)) << d.tails();
  int sockets = 0;
  for (int h = 0; h < kHosts; ++h) {
    const CommandResult r = run_command({"ip", "netns", "exec", lan_->host(h), "ss", "-tuanpH"});
    ASSERT_EQ(r.status, 0) << r.output;
    std::istringstream in(r.output);
    int here = 0;
    for (std::string line; std::getline(in, line);) {
      std::istringstream f(line);
      std::string proto, state, recv_q, send_q, local;
      f >> proto >> state >> recv_q >> send_q >> local;
      if (local.empty()) continue;
      ++here;
      const std::string ip = local.substr(0, local.rfind(':'));
      EXPECT_EQ(ip, lan_->address(h)) << "host " << h << ": " << line;
    }
    EXPECT_GT(here, 0) << "host " << h << " has no socket";
    sockets += here;
  }
  std::cout << "sockets checked: " << sockets << "\n";
  d.wait_sim(kRunTimeout);
}

// Shared memory is off (--no-shm): no DDS process maps a segment of /dev/shm, which every
// namespace shares (a sample through it would bypass the emulated network).
TEST_F(Netns, NoProcessMapsSharedMemory) {
  scenario::Scenario s = scenario::default_outdoor_scenario(kAgents);
  s.duration = kShortDuration;
  Deployment d(*lan_, default_layout(), dir_ / "shm", s, 1.0);
  ASSERT_TRUE(d.wait_for([&] { return d.state() == "running"; }, kReadyTimeout)) << d.tails();
  int checked = 0;
  for (const Proc& p : d.procs()) {
    if (!p.running || p.name.rfind("discovery", 0) == 0) continue;
    const std::string maps = slurp("/proc/" + std::to_string(p.pid) + "/maps");
    ASSERT_FALSE(maps.empty()) << p.name;
    EXPECT_EQ(maps.find("/dev/shm/"), std::string::npos) << p.name << " maps a shared-memory segment";
    ++checked;
  }
  EXPECT_EQ(checked, kAgents + 1);  // the agents and the sim
  d.wait_sim(kRunTimeout);
}

}  // namespace
}  // namespace swarmnav::process
