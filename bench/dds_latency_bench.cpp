// Transport latency over DDS (issue 4, "Scale"): in one run, on one discovery server and the same
// XML profile (transport/profiles/loopback.xml: UDP 127.0.0.1 + SHM) and the real-time QoS
// (entry_writer_rt / entry_reader_rt: best effort, KEEP_LAST 1):
//  (a) bare Fast DDS round trip: two processes ping-pong an idl::SwarmEntry (the swarm-map entry's
//      own type, so the payload is that of an entry) on two topics of their own, each side waking
//      on a WaitSet; the round trip is measured by the pinger on CLOCK_MONOTONIC (and the one-way
//      ping -> pong time by the ponger, from the send time in the sample's stamp);
//  (b) the transport's one hop: agent A DdsBus::publish_entry -> agent B DdsBus::take_entries,
//      through DdsBus exactly as the agents use it in real time (DdsConfig::lockstep = false), with
//      a sim-role DdsBus running, in both topologies (docs/TRANSPORT.md section 7): p2p, A's entry
//      writer to B's reader (one DDS hop), and relay, through the sim (two DDS hops); B wakes on
//      DdsBus::wait and takes at once. One-way latency = B's CLOCK_MONOTONIC at take minus the send
//      time A put in entry.stamp (one host: one CLOCK_MONOTONIC for every process).
//  (c) a bare two-hop chain: source -> forwarder -> sink, bare participants as in (a), one way at
//      the sink: the relay's path without DdsBus, so hop / chain is DdsBus's own cost.
// ratio = one-hop median (and p99) / bare round-trip median (p99), per topology (issue 12's target
// for p2p: <= 1.1x); the p2p hop is also set against the bare one-way time, one DDS hop each.
// Every role is this executable started again in a child process (--role=...), in the process
// group of the run's discovery server, killed with the parent, always reaped.
// Background load (the benchmark argument): 0 = an idle machine (only these processes); N > 0 = a
// real-time default mission of N agent processes (swarmnav run, its own discovery server) runs
// meanwhile, i.e. N + 2 processes of CPU and memory-bus load; the measured path does not share
// that swarm's sim.
//
// One command: BUILD/bin/dds_latency_bench   (idle and 50 background agents; a table at the end)
//   own flags: --samples=K (default 2000), --period-ms=P (default 5: one message every P ms),
//   --rounds=R (default 4: (a), (c) and (b) alternated R times with K/R samples each, pooled),
//   --pki=DIR (the DdsBus hop (b) with DDS-Security, PKI folder of `swarmnav pki init DIR --swarm
//   bench --agents 1-2`; the bare paths and the background mission stay without)
// Numbers: docs/PERFORMANCE.md "Real-time scale and latency over DDS".
#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/process/launcher.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <benchmark/benchmark.h>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace dds = eprosima::fastdds::dds;
namespace tr = swarmnav::transport;
namespace core = swarmnav::core;
namespace proc = swarmnav::process;
using Clock = std::chrono::steady_clock;  // CLOCK_MONOTONIC on Linux: one clock for every process of the host

int g_samples = 2000;
int g_period_ms = 5;
int g_rounds = 4;                         // parent only: (a), (c), (b) alternated this many times
std::string g_pki;                        // parent only: --pki, the PKI folder of the secure hop ("" = none)
constexpr int kSecurePeerRange = 200;     // participant ids a secure role announces to: the background run holds 0..N
constexpr int kWarmup = 100;              // exchanges discarded after the path is up (caches, first SHM segments)
constexpr double kSwarmDuration = 300.0;  // s of sim time of the background swarm (stopped after the measurement)
constexpr std::uint64_t kMeasured = 1000000;  // entry.seq offset of the measured entries (warm-up ones are below)

// s, longest life of a role process (discovery + the samples, thrice their nominal time)
double role_timeout() { return 30.0 + 3e-3 * g_samples * g_period_ms; }

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

double mono_now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// --------------------------------------------------------------------------------------------
// Roles (child processes).

std::map<std::string, std::string> parse_kv(int argc, char** argv) {
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) continue;
    const auto eq = a.find('=');
    if (eq == std::string::npos) kv[a.substr(2)] = "1";
    else kv[a.substr(2, eq - 2)] = a.substr(eq + 1);
  }
  return kv;
}

void write_samples(const std::string& file, const std::vector<double>& v_us, int lost) {
  const std::string tmp = file + ".tmp";
  std::ofstream f(tmp);
  f << "lost " << lost << "\n";
  for (double x : v_us) f << x << "\n";
  f.close();
  fs::rename(tmp, file);
}

// A bare participant with the same profile and discovery-server setup as DdsBus.
struct BareParticipant {
  dds::DomainParticipant* p = nullptr;
  dds::Publisher* pub = nullptr;
  dds::Subscriber* sub = nullptr;
  dds::DataWriter* w = nullptr;
  dds::DataReader* r = nullptr;
  dds::WaitSet ws;

  BareParticipant(const std::string& discovery, const std::string& name, const std::string& out_topic,
                  const std::string& in_topic) {
    auto* f = dds::DomainParticipantFactory::get_instance();
    if (f->load_XML_profiles_file(tr::default_profiles_file()) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot load " + tr::default_profiles_file());
    dds::DomainParticipantQos q;
    if (f->get_participant_qos_from_profile("swarmnav_participant", q) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no profile swarmnav_participant");
    q.name(name);
    const auto colon = discovery.rfind(':');
    auto& servers = q.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    servers.clear();
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    eprosima::fastrtps::rtps::Locator_t loc;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, discovery.substr(0, colon));
    loc.port = static_cast<std::uint32_t>(std::stoul(discovery.substr(colon + 1)));
    server.metatrafficUnicastLocatorList.push_back(loc);
    servers.push_back(server);
    p = f->create_participant(0, q);
    if (!p) throw std::runtime_error("cannot create participant");
    dds::TypeSupport t(new swarmnav::idl::SwarmEntryPubSubType());
    t.register_type(p);
    dds::Topic* to = p->create_topic(out_topic, t.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::Topic* ti = p->create_topic(in_topic, t.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!to || !ti || !pub || !sub) throw std::runtime_error("cannot create topics");
    w = pub->create_datawriter_with_profile(to, "entry_writer_rt");
    r = sub->create_datareader_with_profile(ti, "entry_reader_rt");
    if (!w || !r) throw std::runtime_error("cannot create entry_writer_rt / entry_reader_rt endpoints");
    r->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    ws.attach_condition(r->get_statuscondition());
  }
  ~BareParticipant() {
    if (!p) return;
    ws.detach_condition(r->get_statuscondition());
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
  bool wait(double s) {
    dds::ConditionSeq active;
    const auto sec = static_cast<std::int32_t>(s);
    return ws.wait(active, eprosima::fastrtps::Duration_t(sec, static_cast<std::uint32_t>((s - sec) * 1e9))) ==
           ReturnCode_t::RETCODE_OK;
  }
};

// Pong: echoes every sample of swarmnav_bench/ping on swarmnav_bench/pong at once; also records the
// one-way latency of the measured pings (seq >= kMeasured), written at exit (SIGTERM).
int role_bare_pong(const std::map<std::string, std::string>& kv) {
  // --in/--out: the same forwarder is the middle of the bare two-hop chain (c).
  const std::string in = kv.count("in") ? kv.at("in") : "swarmnav_bench/ping";
  const std::string out = kv.count("out-topic") ? kv.at("out-topic") : "swarmnav_bench/pong";
  BareParticipant bp(kv.at("discovery"), "bench-pong", out, in);
  swarmnav::idl::SwarmEntry e;
  dds::SampleInfo info;
  std::vector<double> oneway_us;
  const auto t0 = Clock::now();
  while (!g_stop && since(t0) < role_timeout()) {
    bp.wait(0.1);
    while (bp.r->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double now = mono_now();
      bp.w->write(&e);
      if (e.seq() >= kMeasured) oneway_us.push_back(1e6 * (now - e.stamp()));
    }
  }
  write_samples(kv.at("out"), oneway_us, 0);
  return 0;
}

// Ping: one sample every period; waits (WaitSet) for its echo; round trip on CLOCK_MONOTONIC.
// Before the path is up (discovery) it keeps pinging; then kWarmup exchanges, then the samples.
int role_bare_ping(const std::map<std::string, std::string>& kv) {
  const int samples = std::stoi(kv.at("samples"));
  const auto period = std::chrono::milliseconds(std::stoi(kv.at("period-ms")));
  BareParticipant bp(kv.at("discovery"), "bench-ping", "swarmnav_bench/ping", "swarmnav_bench/pong");
  swarmnav::idl::SwarmEntry e, echo;
  e.agent_id(1);
  e.swarm_id(1);
  dds::SampleInfo info;
  std::vector<double> rtt_us;
  int ok = 0, lost = 0;
  std::uint64_t seq = 0;
  const auto t0 = Clock::now();
  auto due = Clock::now();
  while (!g_stop && static_cast<int>(rtt_us.size()) < samples && since(t0) < role_timeout()) {
    std::this_thread::sleep_until(due);
    due += period;
    ++seq;
    e.seq(ok >= kWarmup ? kMeasured + seq : seq);  // measured pings: the pong records their one-way time
    const auto t_send = Clock::now();
    e.stamp(mono_now());
    bp.w->write(&e);
    bool got = false;
    while (!got && since(t_send) < 0.1) {
      bp.wait(std::max(0.0, 0.1 - since(t_send)));
      while (bp.r->take_next_sample(&echo, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && echo.seq() == e.seq()) got = true;
    }
    const double rtt = since(t_send);
    if (!got) {
      if (ok > 0) ++lost;  // before the first echo: still discovering
      continue;
    }
    if (++ok > kWarmup) rtt_us.push_back(1e6 * rtt);
  }
  write_samples(kv.at("out"), rtt_us, lost);
  return static_cast<int>(rtt_us.size()) == samples ? 0 : 4;
}

// --pki=DIR (the parent's --pki): the DdsBus roles run with DDS-Security, identity `who` of the
// PKI folder (swarmnav pki init), discovering each other by SIMPLE unicast on 127.0.0.1 as a secure
// run does (docs/SECURITY.md); the bare participants stay without security.
tr::DdsConfig bus_config(const std::map<std::string, std::string>& kv, const std::string& name, const tr::Sender& who) {
  tr::DdsConfig c;
  c.discovery_server = kv.at("discovery");
  c.lockstep = false;  // real time: the *_rt profiles, as the agents of a real-time run
  c.name = name;
  c.topology = kv.at("topology") == "relay" ? tr::DdsConfig::Topology::Relay : tr::DdsConfig::Topology::P2p;
  if (kv.count("pki")) {
    c.security = tr::resolve_pki(kv.at("pki"), who);
    c.peer_range = kSecurePeerRange;
  }
  return c;
}

// The sim's participant: a sim-role DdsBus for agents 1 and 2 (with the relay it forwards their
// entries on its own thread); drains its inputs like the sim does.
int role_bus_sim(const std::map<std::string, std::string>& kv) {
  tr::DdsConfig c = bus_config(kv, "bench-sim", tr::Sender::sim());
  c.agents = {1, 2};
  tr::DdsBus bus(tr::BusRole::sim(), c);
  std::vector<core::Command> cmds;
  std::vector<core::RunEvent> events;
  const auto t0 = Clock::now();
  while (!g_stop && since(t0) < role_timeout()) {
    bus.wait(0.05);
    cmds.clear();
    events.clear();
    bus.take_commands(cmds);
    bus.take_events(events);
  }
  return 0;
}

// Agent A (id 1): an entry every period, send time in entry.stamp. Warm-up entries (seq below
// kMeasured) until B says it receives them (file <dir>/recv.ready), then kWarmup more, then the
// measured ones (seq kMeasured + i); <dir>/send.done when finished.
int role_bus_send(const std::map<std::string, std::string>& kv) {
  const int samples = std::stoi(kv.at("samples"));
  const auto period = std::chrono::milliseconds(std::stoi(kv.at("period-ms")));
  const fs::path dir = kv.at("dir");
  tr::DdsBus bus(tr::BusRole::agent(1), bus_config(kv, "bench-agent-1", tr::Sender::agent(1)));
  core::SwarmEntry e;
  e.agent_id = 1;
  e.swarm_id = 1;
  e.state = core::TaskState::Flow;
  std::uint64_t warm = 0;
  int after_ready = 0, sent = 0;
  const auto t0 = Clock::now();
  auto due = Clock::now();
  std::vector<core::SwarmEntry> ignored;
  while (!g_stop && sent < samples && since(t0) < role_timeout()) {
    std::this_thread::sleep_until(due);
    due += period;
    if (after_ready < kWarmup) {
      e.seq = ++warm;
      if (fs::exists(dir / "recv.ready")) ++after_ready;
    } else {
      e.seq = kMeasured + static_cast<std::uint64_t>(sent++);
    }
    e.stamp = mono_now();
    bus.publish_entry(e);
    ignored.clear();
    bus.take_entries(ignored);  // as an agent does every period (keeps its reader drained)
  }
  std::ofstream(dir / "send.done") << sent << "\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last samples leave
  return sent == samples ? 0 : 4;
}

// Agent B (id 2): wakes on DdsBus::wait, takes the entries at once; latency = now - stamp of
// agent 1's measured entries. Writes <dir>/recv.ready at the first entry of agent 1.
int role_bus_recv(const std::map<std::string, std::string>& kv) {
  const int samples = std::stoi(kv.at("samples"));
  const fs::path dir = kv.at("dir");
  tr::DdsBus bus(tr::BusRole::agent(2), bus_config(kv, "bench-agent-2", tr::Sender::agent(2)));
  std::vector<core::SwarmEntry> got;
  std::vector<double> lat_us;
  std::uint64_t last_seq = 0;
  int received = 0;
  bool ready = false;
  const auto t0 = Clock::now();
  Clock::time_point done_seen{};
  bool done = false;
  while (!g_stop && since(t0) < role_timeout()) {
    bus.wait(0.05);
    got.clear();
    bus.take_entries(got);
    const double now = mono_now();
    for (const auto& e : got) {
      if (e.agent_id != 1) continue;
      if (!ready) {
        std::ofstream(dir / "recv.ready") << "1\n";
        ready = true;
      }
      if (e.seq >= kMeasured && e.seq > last_seq) {
        lat_us.push_back(1e6 * (now - e.stamp));
        last_seq = e.seq;
        ++received;
      }
    }
    if (received >= samples) break;
    if (!done && fs::exists(dir / "send.done")) {
      done = true;
      done_seen = Clock::now();
    }
    if (done && since(done_seen) > 1.0) break;  // the rest was lost
  }
  write_samples(kv.at("out"), lat_us, samples - received);
  return 0;
}

// (c) bare two-hop chain, the relay's path without DdsBus: source -> forwarder -> sink, each a
// bare participant waking on a WaitSet. Source: like bus-send (warm-up until <dir>/recv.ready,
// kWarmup more, then the measured samples with the send time in the stamp, <dir>/send.done).
int role_bare_src(const std::map<std::string, std::string>& kv) {
  const int samples = std::stoi(kv.at("samples"));
  const auto period = std::chrono::milliseconds(std::stoi(kv.at("period-ms")));
  const fs::path dir = kv.at("dir");
  BareParticipant bp(kv.at("discovery"), "bench-src", "swarmnav_bench/chain_in", "swarmnav_bench/unused_src");
  swarmnav::idl::SwarmEntry e;
  e.agent_id(1);
  e.swarm_id(1);
  std::uint64_t warm = 0;
  int after_ready = 0, sent = 0;
  const auto t0 = Clock::now();
  auto due = Clock::now();
  while (!g_stop && sent < samples && since(t0) < role_timeout()) {
    std::this_thread::sleep_until(due);
    due += period;
    if (after_ready < kWarmup) {
      e.seq(++warm);
      if (fs::exists(dir / "recv.ready")) ++after_ready;
    } else {
      e.seq(kMeasured + static_cast<std::uint64_t>(sent++));
    }
    e.stamp(mono_now());
    bp.w->write(&e);
  }
  std::ofstream(dir / "send.done") << sent << "\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return sent == samples ? 0 : 4;
}

// Sink: like bus-recv, on the forwarder's output.
int role_bare_sink(const std::map<std::string, std::string>& kv) {
  const int samples = std::stoi(kv.at("samples"));
  const fs::path dir = kv.at("dir");
  BareParticipant bp(kv.at("discovery"), "bench-sink", "swarmnav_bench/unused_sink", "swarmnav_bench/chain_out");
  swarmnav::idl::SwarmEntry e;
  dds::SampleInfo info;
  std::vector<double> lat_us;
  std::uint64_t last_seq = 0;
  int received = 0;
  bool ready = false, done = false;
  const auto t0 = Clock::now();
  Clock::time_point done_seen{};
  while (!g_stop && since(t0) < role_timeout()) {
    bp.wait(0.05);
    while (bp.r->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double now = mono_now();
      if (!ready) {
        std::ofstream(dir / "recv.ready") << "1\n";
        ready = true;
      }
      if (e.seq() >= kMeasured && e.seq() > last_seq) {
        lat_us.push_back(1e6 * (now - e.stamp()));
        last_seq = e.seq();
        ++received;
      }
    }
    if (received >= samples) break;
    if (!done && fs::exists(dir / "send.done")) {
      done = true;
      done_seen = Clock::now();
    }
    if (done && since(done_seen) > 1.0) break;
  }
  write_samples(kv.at("out"), lat_us, samples - received);
  return 0;
}

int run_role(const std::string& role, int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const auto kv = parse_kv(argc, argv);
  try {
    g_samples = std::stoi(kv.at("samples"));
    g_period_ms = std::stoi(kv.at("period-ms"));
    if (role == "bare-ping") return role_bare_ping(kv);
    if (role == "bare-pong") return role_bare_pong(kv);
    if (role == "bare-src") return role_bare_src(kv);
    if (role == "bare-sink") return role_bare_sink(kv);
    if (role == "bus-sim") return role_bus_sim(kv);
    if (role == "bus-send") return role_bus_send(kv);
    if (role == "bus-recv") return role_bus_recv(kv);
    std::fprintf(stderr, "unknown role %s\n", role.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "role %s: %s\n", role.c_str(), e.what());
    return 1;
  }
}

// --------------------------------------------------------------------------------------------
// Parent (the benchmark).

struct Stats {
  int n = 0, lost = 0;
  double median = 0, p90 = 0, p99 = 0, min = 0, max = 0;
};

double quantile(std::vector<double> v, double q) {  // nearest rank on a sorted copy
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i =
      static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())));
  return v[i];
}

// Pools the samples of several result files (one per round).
Stats read_stats(const std::vector<fs::path>& files) {
  Stats s;
  std::vector<double> v;
  for (const auto& file : files) {
    std::ifstream in(file);
    std::string w;
    int lost = 0;
    if (!(in >> w >> lost) || w != "lost") throw std::runtime_error("no results in " + file.string());
    s.lost += lost;
    for (double x; in >> x;) v.push_back(x);
  }
  s.n = static_cast<int>(v.size());
  if (v.empty()) throw std::runtime_error("no sample received (" + files.front().string() + ")");
  s.median = quantile(v, 0.5);
  s.p90 = quantile(v, 0.9);
  s.p99 = quantile(v, 0.99);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string self_exe() { return fs::read_symlink("/proc/self/exe").string(); }

// The role processes of one measurement; every one is terminated and reaped on scope exit.
class Roles {
 public:
  Roles(std::string dir, pid_t pgid) : dir_(std::move(dir)), pgid_(pgid) {}
  ~Roles() { stop_all(); }
  pid_t start(const std::string& role, std::vector<std::string> args) {
    proc::SpawnOptions o;
    o.argv = {self_exe(), "--role=" + role};
    o.argv.insert(o.argv.end(), args.begin(), args.end());
    o.log_file = dir_ + "/" + role + ".out";
    o.pgid = pgid_;
    const pid_t pid = proc::spawn(o);
    pids_.push_back(pid);
    return pid;
  }
  // Waits for pid to exit (reaped); false on timeout.
  bool wait_exit(pid_t pid, double timeout_s, int& status) {
    const auto t0 = Clock::now();
    while (since(t0) < timeout_s) {
      if (proc::reap(pid, status)) {
        pids_.erase(std::remove(pids_.begin(), pids_.end(), pid), pids_.end());
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void stop_all() {
    for (pid_t p : pids_) proc::terminate(p, 2.0);
    pids_.clear();
  }

 private:
  std::string dir_;
  pid_t pgid_;
  std::vector<pid_t> pids_;
};

struct Row {
  int background = 0;
  std::string error;
  Stats bare, bare_oneway, chain, hop, hop_relay;  // hop: p2p
  double cpu_s = 0.0;
  bool ports_free = false;
  std::string load;
};
std::vector<Row> g_rows;

std::string read_loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// g_rounds rounds of (a), (c), (b) p2p, (b) relay, g_samples / g_rounds samples each, pooled: a change of the
// machine's load during the run hits both measurements alike.
void measure(Row& row, const fs::path& dir) {
  const int per_round = std::max(10, g_samples / g_rounds);
  const double timeout = 30.0 + 3e-3 * per_round * g_period_ms + 10.0;
  proc::DiscoveryServer server(dir.string());  // its own process group; the roles join it
  const std::string disc = "--discovery=" + server.locator();
  const std::string k = "--samples=" + std::to_string(per_round), p = "--period-ms=" + std::to_string(g_period_ms);
  std::vector<fs::path> bare, bare_oneway, chain, hop, hop_relay;
  int st = 0;
  for (int r = 0; r < g_rounds; ++r) {
    const std::string tag = std::to_string(r);
    {  // (a) bare Fast DDS round trip
      Roles roles(dir.string(), server.pid());
      bare_oneway.push_back(dir / ("bare_oneway" + tag + ".txt"));
      bare.push_back(dir / ("bare" + tag + ".txt"));
      const pid_t pong = roles.start("bare-pong", {disc, k, p, "--out=" + bare_oneway.back().string()});
      const pid_t ping = roles.start("bare-ping", {disc, k, p, "--out=" + bare.back().string()});
      if (!roles.wait_exit(ping, timeout, st)) throw std::runtime_error("bare ping did not finish in time");
      ::kill(pong, SIGTERM);  // it writes its one-way samples and exits
      roles.wait_exit(pong, 5.0, st);
      roles.stop_all();
    }
    {  // (c) bare two-hop chain: source -> forwarder -> sink
      const fs::path cdir = dir / ("chain" + tag);
      fs::create_directories(cdir);
      chain.push_back(dir / ("chain" + tag + ".txt"));
      Roles roles(dir.string(), server.pid());
      roles.start("bare-pong", {disc, k, p, "--in=swarmnav_bench/chain_in", "--out-topic=swarmnav_bench/chain_out",
                                "--out=" + (cdir / "first_leg.txt").string()});
      const pid_t sink =
          roles.start("bare-sink", {disc, k, p, "--dir=" + cdir.string(), "--out=" + chain.back().string()});
      roles.start("bare-src", {disc, k, p, "--dir=" + cdir.string()});
      if (!roles.wait_exit(sink, timeout, st)) throw std::runtime_error("bare chain sink did not finish in time");
      roles.stop_all();
    }
    // (b) DdsBus one hop, sim-role bus running: p2p, then relay.
    for (const char* topology : {"p2p", "relay"}) {
      const bool relay = std::string(topology) == "relay";
      const fs::path rdir = dir / (std::string(relay ? "relay" : "hop") + tag);
      fs::create_directories(rdir);
      std::vector<fs::path>& out = relay ? hop_relay : hop;
      out.push_back(dir / (std::string(relay ? "relay" : "hop") + tag + ".txt"));
      Roles roles(dir.string(), server.pid());
      const std::string pki = g_pki.empty() ? "--no-pki" : "--pki=" + g_pki;
      const std::string topo = std::string("--topology=") + topology;
      roles.start("bus-sim", {disc, k, p, pki, topo});
      const pid_t recv =
          roles.start("bus-recv", {disc, k, p, pki, topo, "--dir=" + rdir.string(), "--out=" + out.back().string()});
      roles.start("bus-send", {disc, k, p, pki, topo, "--dir=" + rdir.string()});
      if (!roles.wait_exit(recv, timeout, st))
        throw std::runtime_error(std::string("bus receiver (") + topology + ") did not finish in time");
      roles.stop_all();
    }
  }
  row.bare = read_stats(bare);
  row.bare_oneway = read_stats(bare_oneway);
  row.chain = read_stats(chain);
  row.hop = read_stats(hop);
  row.hop_relay = read_stats(hop_relay);
  const std::uint16_t port = server.port();
  server.stop();
  row.ports_free = !proc::udp_port_bound(port);
}

double children_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(ru.ru_utime) + s(ru.ru_stime);
}

std::string status_state(const fs::path& status_file) {
  std::ifstream in(status_file);
  std::string tok;
  while (in >> tok)
    if (tok.rfind("state=", 0) == 0) return tok.substr(6);
  return "";
}

void BM_DdsLatency(benchmark::State& state) {
  const int background = static_cast<int>(state.range(0));
  const fs::path dir =
      fs::temp_directory_path() / ("swarmnav-bench-lat-" + std::to_string(getpid()) + "-" + std::to_string(background));
  Row row;
  row.background = background;
  for (auto _ : state) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    row.load = read_loadavg();
    const auto t_start = Clock::now();
    const double cpu0 = children_cpu_s();
    // Background swarm: a real-time default mission of `background` agents (the launcher of
    // `swarmnav run`); the measurement starts once it runs, and then it is stopped the way Ctrl-C
    // stops `swarmnav run` (SIGINT: the launcher stops and reaps every child it started).
    std::thread swarm;
    std::atomic<bool> swarm_failed{false}, swarm_returned{false};
    std::ostringstream timeline;  // run_dds prints the mission timeline on stdout: kept out of the table
    std::streambuf* cout_buf = std::cout.rdbuf();
    std::string swarm_error;
    const fs::path swarm_dir = dir / "swarm";
    if (background > 0) {
      swarmnav::scenario::Scenario s = swarmnav::scenario::default_outdoor_scenario(background);
      s.clock = swarmnav::scenario::ClockMode::Realtime;
      s.duration = kSwarmDuration;
      std::cout.rdbuf(timeline.rdbuf());
      swarm = std::thread([s, swarm_dir, &swarm_failed, &swarm_returned, &swarm_error] {
        swarmnav::process::LaunchOptions o;
        o.progress = false;
        o.ready_timeout = 40.0;
        try {
          swarmnav::process::run_dds(s, swarm_dir.string(), false, o);
        } catch (const std::exception& e) {
          swarm_error = e.what();
          swarm_failed = true;
        }
        swarm_returned = true;
      });
      const auto t0 = Clock::now();
      while (!swarm_failed && status_state(swarm_dir / "logs" / "sim.status") != "running" && since(t0) < 60.0)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (status_state(swarm_dir / "logs" / "sim.status") != "running") {
        swarm.join();
        std::cout.rdbuf(cout_buf);
        row.error = "background swarm of " + std::to_string(background) +
                    " did not start: " + swarm_error.substr(0, swarm_error.find('\n'));
        break;
      }
    }
    try {
      measure(row, dir);
    } catch (const std::exception& e) {
      row.error = e.what();
    }
    if (swarm.joinable()) {
      // Still running (its duration is far longer than the measurement): stop it.
      const bool ended_early = swarm_returned.load();
      if (!ended_early) ::kill(getpid(), SIGINT);
      swarm.join();
      std::cout.rdbuf(cout_buf);
      if (ended_early && row.error.empty())
        row.error =
            "background swarm ended before the measurement did: " + swarm_error.substr(0, swarm_error.find('\n'));
    }
    row.cpu_s = children_cpu_s() - cpu0;
    state.SetIterationTime(since(t_start));  // the whole measurement, background swarm included
  }
  g_rows.push_back(row);
  if (!row.error.empty()) {
    state.SkipWithError(row.error.c_str());
    return;  // run folder kept for its logs
  }
  fs::remove_all(dir);
  state.counters["bare_rtt_med_us"] = row.bare.median;
  state.counters["bare_rtt_p99_us"] = row.bare.p99;
  state.counters["bare_oneway_med_us"] = row.bare_oneway.median;
  state.counters["hop_med_us"] = row.hop.median;
  state.counters["hop_p99_us"] = row.hop.p99;
  state.counters["ratio_med"] = row.hop.median / row.bare.median;  // p2p
  state.counters["ratio_p99"] = row.hop.p99 / row.bare.p99;
  state.counters["ratio_oneway"] = row.hop.median / row.bare_oneway.median;  // one DDS hop each
  state.counters["relay_med_us"] = row.hop_relay.median;
  state.counters["relay_p99_us"] = row.hop_relay.p99;
  state.counters["relay_ratio_med"] = row.hop_relay.median / row.bare.median;
  state.counters["relay_ratio_p99"] = row.hop_relay.p99 / row.bare.p99;
  state.counters["chain_med_us"] = row.chain.median;
  state.counters["relay_ratio_chain"] = row.hop_relay.median / row.chain.median;  // DdsBus over a bare 2-hop path
  state.counters["children_cpu_s"] = row.cpu_s;  // every process started, background swarm included
}

void print_table() {
  std::printf(
      "\nLatency over DDS (loopback.xml, *_rt QoS, payload idl::SwarmEntry), %d samples every %d ms in %d rounds, µs\n",
      g_samples, g_period_ms, g_rounds);
  if (!g_pki.empty()) std::printf("DdsBus hops with DDS-Security (PKI %s, SIMPLE unicast discovery)\n", g_pki.c_str());
  std::printf(
      "| background agents | bare RTT median / p90 / p99 (lost) | bare one way median / p99 | p2p hop median / p90 / "
      "p99 (lost) | p2p ratio median (p99) | p2p hop / bare one way | relay hop median / p90 / p99 (lost) | relay "
      "ratio median (p99) | bare 2-hop chain median / p99 | relay hop / chain | ports free | load before |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : g_rows) {
    if (!r.error.empty()) {
      std::printf("| %d | failed: %s | | | | | | | | | | %s |\n", r.background, r.error.c_str(), r.load.c_str());
      continue;
    }
    std::printf(
        "| %d | %.0f / %.0f / %.0f (%d) | %.0f / %.0f | %.0f / %.0f / %.0f (%d) | %.2f (%.2f) | %.2f | %.0f / %.0f / "
        "%.0f (%d) | %.2f (%.2f) | %.0f / %.0f | %.2f | %s | %s |\n",
        r.background, r.bare.median, r.bare.p90, r.bare.p99, r.bare.lost, r.bare_oneway.median, r.bare_oneway.p99,
        r.hop.median, r.hop.p90, r.hop.p99, r.hop.lost, r.hop.median / r.bare.median, r.hop.p99 / r.bare.p99,
        r.hop.median / r.bare_oneway.median, r.hop_relay.median, r.hop_relay.p90, r.hop_relay.p99, r.hop_relay.lost,
        r.hop_relay.median / r.bare.median, r.hop_relay.p99 / r.bare.p99, r.chain.median, r.chain.p99,
        r.hop_relay.median / r.chain.median, r.ports_free ? "yes" : "NO", r.load.c_str());
  }
  std::printf(
      "ratio = one hop / bare round trip (p2p target <= 1.1). lost = measured samples never taken (best effort,\n"
      "KEEP_LAST 1 entry reader: a newer entry of the sender replaces one not yet taken). Under load: upper bounds.\n");
  std::fflush(stdout);
}

}  // namespace

BENCHMARK(BM_DdsLatency)->Arg(0)->Arg(50)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--role=", 0) == 0) return run_role(a.substr(7), argc, argv);
  }
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--samples=", 0) == 0) g_samples = std::atoi(a.c_str() + 10);
    else if (a.rfind("--period-ms=", 0) == 0) g_period_ms = std::atoi(a.c_str() + 12);
    else if (a.rfind("--rounds=", 0) == 0) g_rounds = std::atoi(a.c_str() + 9);
    else if (a.rfind("--pki=", 0) == 0) g_pki = fs::absolute(a.substr(6)).string();
    else rest.push_back(argv[i]);
  }
  if (g_samples < 10 || g_period_ms < 1 || g_rounds < 1) {
    std::fprintf(stderr, "dds_latency_bench: --samples >= 10, --period-ms >= 1, --rounds >= 1\n");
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
