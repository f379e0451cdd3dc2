// DdsBus over Fast DDS 2.9 (see dds_bus.hpp and docs/TRANSPORT.md).
#include "swarmnav/transport/dds_bus.hpp"

#include "idl_convert.hpp"
#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"
#include "swarmnav/transport/identity_book.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using namespace dds_detail;
using Clock = std::chrono::steady_clock;

std::string profiles_dir() {
  // An installed executable (<prefix>/bin) finds <prefix>/share/swarmnav/profiles; anything else
  // (the build tree, tests, benchmarks) the source tree's transport/profiles.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "swarmnav" / "profiles";
    if (std::filesystem::exists(installed / "loopback.xml", ec)) return installed.string();
  }
  return SWARMNAV_PROFILES_DIR;
}

std::string default_profiles_file() { return profiles_dir() + "/loopback.xml"; }
std::string lan_profiles_file() { return profiles_dir() + "/lan.xml"; }

namespace {
// One line per rejected sample in the log (the fields the checks look at).
std::string describe(const core::SwarmEntry& e) {
  return fmt::format("entry agent {} swarm {} seq {} stamp {} r ({}, {}, {}) v ({}, {}, {}) u ({}, {}, {})", e.agent_id,
                     e.swarm_id, e.seq, e.stamp, e.r_o.x(), e.r_o.y(), e.r_o.z(), e.v_o.x(), e.v_o.y(), e.v_o.z(),
                     e.u_o.x(), e.u_o.y(), e.u_o.z());
}
std::string describe(const core::AgentState& s) {
  return fmt::format("state agent {} tick {} t {} r ({}, {}, {}) v ({}, {}, {})", s.id, s.tick, s.t, s.r_o.x(),
                     s.r_o.y(), s.r_o.z(), s.v_o.x(), s.v_o.y(), s.v_o.z());
}
std::string describe(const core::Perception& p) {
  return fmt::format("perception agent {} tick {} ({} agents sensed)", p.id, p.tick, p.agents.size());
}
std::string describe(const core::Tick& t) {
  return fmt::format("tick {} t {} alive [{}]", t.k, t.t, fmt::join(t.alive, ","));
}
std::string describe(const core::Command& c) {
  return fmt::format("command agent {} tick {} u ({}, {}, {}) state {} finished {}", c.id, c.tick, c.u_o.x(), c.u_o.y(),
                     c.u_o.z(), static_cast<int>(c.state), c.finished);
}
std::string describe(const core::RunEvent& e) {
  return fmt::format("event agent {} t {} kind \"{}\" ({} bytes of detail)", e.id, e.t, e.kind.substr(0, 40),
                     e.detail.size());
}
std::string from_whom(const dds::SampleInfo& info) {
  std::ostringstream os;
  os << eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle);
  return " from writer " + os.str();
}

// Tracks the liveliness of the agents' command writers (sim side): since when each one has been
// not alive (lease expired without an assertion). A writer that asserts again is alive again; one
// that unmatched cleanly is forgotten. Data is polled, never here.
class LivelinessListener : public dds::DataReaderListener {
 public:
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& st) override {
    std::lock_guard<std::mutex> lock(mu);
    if (st.not_alive_count_change > 0) {
      not_alive_since.emplace(st.last_publication_handle, Clock::now());
    } else if (st.alive_count_change != 0) {
      not_alive_since.erase(st.last_publication_handle);  // asserted again, newly matched, or gone cleanly
    }
  }
  std::mutex mu;
  std::map<dds::InstanceHandle_t, Clock::time_point> not_alive_since;
};

// Counts the other participants discovered (and not gone since). Installed with the status mask
// none: a participant listener with data-available in its mask would steal the readers' samples.
// Also tells the identity book who was discovered and what it claims (identity_book.hpp): Fast DDS
// calls this before it matches any endpoint of the new participant (PDPListener, 2.9.1), so no
// sample of it can arrive before its claim is in the book.
class ParticipantCounter : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    using S = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name = info.info.m_participantName.to_string();
    IdentityBook::Key key{};
    std::copy(std::begin(info.info.m_guid.guidPrefix.value), std::end(info.info.m_guid.guidPrefix.value), key.begin());
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      std::string claim;
      for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it)
        if (it->first() == kIdentityProperty) claim = it->second();
      book.discovered(key, claim);
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      book.removed(key);
    }
    std::lock_guard<std::mutex> lock(mu);
    const int server = server_id(info.info.m_guid.guidPrefix);
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      ++count;
      ++names[name];
      if (server >= 0) servers.insert(server);
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      --count;
      if (--names[name] <= 0) names.erase(name);
      if (server >= 0) servers.erase(server);
    }
  }
  // With DDS-Security: the identity each remote writer's partition names (dds_security.hpp). Fast
  // DDS reports a writer here before it matches it, and matches it only if its participant's
  // signed permissions grant that partition, so a sample never arrives from a writer not listed.
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    // A writer that left stays listed: its last samples may still wait in a reader (a process
    // that ends, the sim after the last tick), and they are still its own.
    if (swarm.empty()) return;
    using S = rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard<std::mutex> lock(mu);
    if (info.status == S::REMOVED_WRITER) return;
    const auto parts = info.info.m_qos.m_partition.getNames();
    std::optional<Sender> who;
    if (parts.size() == 1) who = identity_of_partition(swarm, parts.front());
    writers[info.info.guid()] = who.value_or(Sender::unbound());
  }
  // The identity of a writer by its partition (security on), Sender::unbound() if unknown.
  Sender writer_identity(const rtps::GUID_t& g) const {
    std::lock_guard<std::mutex> lock(mu);
    auto it = writers.find(g);
    return it == writers.end() ? Sender::unbound() : it->second;
  }
  static constexpr const char* kIdentityProperty = "swarmnav.identity";
  // The id of a discovery server's GUID prefix (Fast DDS's default server prefix
  // 44.53.<id>.5f.45.50.52.4f.53.49.4d.41, the one DdsConfig::discovery_server lists), else -1.
  static int server_id(const rtps::GuidPrefix_t& p) {
    rtps::GuidPrefix_t base;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, base);
    for (std::size_t i = 0; i < rtps::GuidPrefix_t::size; ++i)
      if (i != 2 && p.value[i] != base.value[i]) return -1;
    return p.value[2] < kMaxDiscoveryServers ? p.value[2] : -1;
  }
  mutable std::mutex mu;
  std::atomic<int> count{0};
  std::map<std::string, int> names;  // participant name -> how many of that name are known
  std::set<int> servers;             // ids of the discovery servers known now
  IdentityBook book;
  std::string swarm;                       // DdsConfig::security.swarm ("" without security)
  std::map<rtps::GUID_t, Sender> writers;  // security: remote writer -> identity of its partition
};

// The sim's entries in relay mode Sensed: the last kKeep entries of every sender, which
// publish_perception attaches to the perceptions of the agents that sense it.
class EntryStore {
 public:
  static constexpr std::size_t kKeep = 8;

  void add(const idl::SwarmEntry& d) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto& seqs = by_sender_[d.agent_id()];
      seqs[d.seq()] = d;
      while (seqs.size() > kKeep) seqs.erase(seqs.begin());
    }
    cv_.notify_all();
  }

  // Lockstep: copies the entry (j, seq) into out. An entry that is due (seq 0, or j sent seq - 1)
  // and not there yet is waited for until `deadline`; false if it is not due or did not come.
  bool get(core::AgentId j, std::uint64_t seq, Clock::time_point deadline, idl::SwarmEntry& out, bool& timed_out) {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      auto it = by_sender_.find(j);
      if (it != by_sender_.end()) {
        auto e = it->second.find(seq);
        if (e != it->second.end()) {
          out = e->second;
          return true;
        }
      }
      const bool due = seq == 0 || (it != by_sender_.end() && it->second.count(seq - 1) > 0);
      if (!due) return false;
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) {
        timed_out = true;
        return false;
      }
    }
  }

  // Real time: the newest entry of j, if any.
  bool newest(core::AgentId j, idl::SwarmEntry& out) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = by_sender_.find(j);
    if (it == by_sender_.end() || it->second.empty()) return false;
    out = it->second.rbegin()->second;
    return true;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<core::AgentId, std::map<std::uint64_t, idl::SwarmEntry>> by_sender_;
};

// The sim's relay (docs/TRANSPORT.md "Relay"). Entries arrive on Fast DDS's receive thread, which
// calls on_data_available. Two paths, chosen per arrival:
// - idle (nothing forwarded for kIdle): the receive thread forwards at once (take, write one batch),
//   so an isolated entry costs two DDS hops and no extra thread wake-up (the latency path);
// - busy: it only wakes the relay thread, which takes every entry available and writes them as one
//   EntryBatch. While a batch is written new entries queue in the reader, so the next batch holds
//   all of them: a burst of N entries (a tick) leaves in a few batches, not N (the throughput path).
// Relay mode Sensed keeps entries in the EntryStore instead (no batches). Fast DDS calls
// on_data_available for every sample it adds, so every arrival is either forwarded or wakes the
// thread; the thread does not also wait on the data-available status (that woke it once per entry
// the receive thread had already forwarded).
class Relay : public dds::DataReaderListener {
 public:
  // Below this gap since the last forward an arrival counts as part of a burst.
  static constexpr std::int64_t kIdleNs = 2'000'000;

  // Whether to forward a received entry (identity and content checks, DdsConfig::validate); may be
  // called on Fast DDS's receive thread and the relay thread at once.
  using Admit = std::function<bool(const idl::SwarmEntry&, const dds::SampleInfo&)>;

  // batches == nullptr: relay mode Sensed, entries go to `store`.
  Relay(dds::DataReader* entries, dds::DataWriter* batches, EntryStore* store, Admit admit)
      : r_(entries), w_(batches), store_(store), admit_(std::move(admit)) {
    ws_.attach_condition(work_);
    ws_.attach_condition(stop_);
    thread_ = std::thread([this] { loop(); });
    r_->set_listener(this, dds::StatusMask::data_available());
  }
  ~Relay() {
    r_->set_listener(nullptr, dds::StatusMask::none());
    stop_.set_trigger_value(true);
    thread_.join();
    ws_.detach_condition(work_);
    ws_.detach_condition(stop_);
  }
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  DdsBus::RelayStats stats() const { return {entries_.load(), batches_.load(), max_batch_.load(), failed_.load()}; }

  void on_data_available(dds::DataReader*) override {
    const std::int64_t now = now_ns();
    if (store_ || now - last_forward_ns_.load() >= kIdleNs) {
      // Forward here only if nobody else is forwarding; otherwise the relay thread takes it.
      std::unique_lock<std::mutex> lock(forwarding_, std::try_to_lock);
      if (lock.owns_lock()) {
        forward(listener_batch_);
        return;
      }
    }
    work_.set_trigger_value(true);
  }

 private:
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  }

  // Takes every entry available and forwards it (one batch) or stores it (Sensed). Called with
  // forwarding_ held: take and write are one step, so batches leave in the order their entries
  // arrived. (Two forwards at once could take entry s and then s + 1 of one agent and write the
  // second batch first; the agents would reject entry s as `backwards` and hold the next tick for
  // it until the hold timeout.)
  void forward(idl::EntryBatch& batch) {
    idl::SwarmEntry d;
    dds::SampleInfo info;
    batch.entries().clear();
    while (r_->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (admit_ && !admit_(d, info)) continue;
      if (store_) {
        store_->add(d);
        ++entries_;
      } else {
        batch.entries().push_back(d);
      }
    }
    if (batch.entries().empty()) return;
    const auto size = static_cast<std::uint64_t>(batch.entries().size());
    if (w_->write(&batch)) {
      entries_ += size;
      ++batches_;
      if (size > max_batch_) max_batch_ = size;
    } else {
      ++failed_;
    }
    last_forward_ns_ = now_ns();
  }

  void loop() {
    idl::EntryBatch batch;
    dds::ConditionSeq active;
    for (;;) {
      ws_.wait(active, eprosima::fastrtps::c_TimeInfinite);
      if (stop_.get_trigger_value()) return;
      work_.set_trigger_value(false);
      std::lock_guard<std::mutex> lock(forwarding_);
      forward(batch);
    }
  }

  dds::DataReader* r_;
  dds::DataWriter* w_;
  EntryStore* store_;
  Admit admit_;
  dds::WaitSet ws_;
  dds::GuardCondition work_;
  dds::GuardCondition stop_;
  std::thread thread_;
  idl::EntryBatch listener_batch_;  // used by the receive threads only (under forwarding_)
  std::mutex forwarding_;           // held by whoever forwards (a receive thread or the relay thread)
  std::atomic<std::int64_t> last_forward_ns_{0};
  std::atomic<std::uint64_t> entries_{0}, batches_{0}, max_batch_{0}, failed_{0};
};
// The deployment settings of DdsConfig applied to the participant QoS loaded from the profile:
// the discovery servers (the i-th of the list is server id i), the interface allow-list and
// locators, and shared memory on or off. Throws std::invalid_argument naming the field.
void configure_network(const DdsConfig& cfg, dds::DomainParticipantQos& pqos) {
  if (!cfg.discovery_server.empty()) {
    auto& servers = pqos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    servers.clear();
    std::size_t b = 0;
    for (int id = 0;; ++id) {
      const std::size_t e = std::min(cfg.discovery_server.find(',', b), cfg.discovery_server.size());
      if (id >= kMaxDiscoveryServers) {
        throw std::invalid_argument("DdsConfig.discovery_server = \"" + cfg.discovery_server + "\": more than " +
                                    std::to_string(kMaxDiscoveryServers) + " servers");
      }
      std::string ip;
      std::uint16_t port = 0;
      parse_locator(cfg.discovery_server.substr(b, e - b), ip, port);
      if (!rtps::IPLocator::isIPv4(ip)) {
        throw std::invalid_argument("DdsConfig.discovery_server = \"" + cfg.discovery_server + "\": \"" + ip +
                                    "\" is not an IPv4 address");
      }
      eprosima::fastdds::rtps::RemoteServerAttributes server;
      eprosima::fastdds::rtps::get_server_client_default_guidPrefix(id, server.guidPrefix);
      rtps::Locator_t loc;
      rtps::IPLocator::setIPv4(loc, ip);
      loc.port = port;
      server.metatrafficUnicastLocatorList.push_back(loc);
      servers.push_back(server);
      if (e == cfg.discovery_server.size()) break;
      b = e + 1;
    }
  }
  auto& transports = pqos.transport().user_transports;
  if (!cfg.shared_memory) {
    transports.erase(
        std::remove_if(transports.begin(), transports.end(),
                       [](const auto& t) {
                         return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) !=
                                nullptr;
                       }),
        transports.end());
  }
  if (cfg.interface_address.empty()) return;
  const std::string& addr = cfg.interface_address;
  if (!rtps::IPLocator::isIPv4(addr) || addr == "0.0.0.0") {
    throw std::invalid_argument("DdsConfig.interface_address = \"" + addr + "\": must be this host's IPv4 address");
  }
  // The UDP transports of the profile, limited to that interface (a copy: the profile's descriptor
  // may be shared with other participants of the process).
  bool udp = false;
  for (auto& t : transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      auto limited = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*u);
      limited->interfaceWhiteList = {addr};
      t = limited;
      udp = true;
    }
  }
  if (!udp)
    throw std::invalid_argument("DdsConfig.interface_address = \"" + addr + "\": the profile has no UDPv4 transport");
  // Unicast locators on that address (port 0: the well-known port of the participant id). Without
  // the explicit metatraffic list a discovery client would also open a multicast listener.
  rtps::Locator_t loc;
  rtps::IPLocator::setIPv4(loc, addr);
  loc.port = 0;
  pqos.wire_protocol().default_unicast_locator_list.clear();
  pqos.wire_protocol().default_unicast_locator_list.push_back(loc);
  pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loc);
}

// DdsConfig::security on the participant QoS: the builtin plugins with the identity's files, and
// SIMPLE discovery over unicast to the initial peers instead of the discovery servers (Fast DDS
// 2.9.1 does not authenticate participants it learns of through a server: docs/SECURITY.md).
void configure_security(const DdsConfig& cfg, dds::DomainParticipantQos& pqos) {
  const DdsSecurity& sec = cfg.security;
  if (!sec.enabled()) return;
  check_swarm_name(sec.swarm, "DdsConfig.security.swarm");
  if (cfg.peer_range < 0)
    throw std::invalid_argument("DdsConfig.peer_range = " + std::to_string(cfg.peer_range) + ": must be >= 0");
  auto& props = pqos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  auto file = [](const std::string& path) { return "file://" + path; };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file(sec.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(sec.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(sec.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(sec.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file(sec.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(sec.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");

  auto& disc = pqos.wire_protocol().builtin.discovery_config;
  disc.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
  disc.m_DiscoveryServers.clear();
  disc.use_SIMPLE_EndpointDiscoveryProtocol = true;
  const std::string peers = !cfg.initial_peers.empty()
                                ? cfg.initial_peers
                                : (!cfg.interface_address.empty() ? cfg.interface_address : std::string("127.0.0.1"));
  auto& list = pqos.wire_protocol().builtin.initialPeersList;
  list.clear();
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = std::min(peers.find(',', b), peers.size());
    const std::string ip = peers.substr(b, e - b);
    if (!rtps::IPLocator::isIPv4(ip) || ip == "0.0.0.0")
      throw std::invalid_argument("DdsConfig.initial_peers = \"" + peers + "\": \"" + ip + "\" is not an IPv4 address");
    rtps::Locator_t loc;
    rtps::IPLocator::setIPv4(loc, ip);
    loc.port = 0;  // every participant id's well-known metatraffic port, up to peer_range
    list.push_back(loc);
    if (e == peers.size()) break;
    b = e + 1;
  }
  if (cfg.peer_range == 0) return;
  // The range is the UDP transport's (a copy: the profile's descriptor may be shared).
  for (auto& t : pqos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      auto ranged = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*u);
      ranged->maxInitialPeersRange = static_cast<std::uint32_t>(cfg.peer_range);
      t = ranged;
    }
  }
}

}  // namespace

struct DdsBus::Impl {
  BusRole role;
  DdsConfig cfg;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Topic*> topics;
  std::vector<dds::TypeSupport> types;

  dds::DataWriter* w_entry = nullptr;
  dds::DataWriter* w_relay = nullptr;  // sim: the batches
  dds::DataWriter* w_command = nullptr;
  std::map<core::AgentId, dds::DataWriter*> w_states;       // sim: one per agent topic
  std::map<core::AgentId, dds::DataWriter*> w_perceptions;  // sim: one per agent topic
  dds::DataWriter* w_tick = nullptr;
  dds::DataWriter* w_event = nullptr;
  dds::DataReader* r_entry = nullptr;  // sim (relay): the relay's input; agent (p2p): the peers' entries
  dds::DataReader* r_relay = nullptr;  // agent: the batches
  dds::DataReader* r_command = nullptr;
  dds::DataReader* r_state = nullptr;
  dds::DataReader* r_perception = nullptr;
  dds::DataReader* r_tick = nullptr;
  dds::DataReader* r_event = nullptr;

  LivelinessListener live_listener;
  ParticipantCounter participant_counter;
  EntryStore store;              // sim role, relay mode Sensed
  std::unique_ptr<Relay> relay;  // sim role
  // Sim, relay mode Sensed: the tick whose perceptions are being published and how long they may
  // wait for the entries they carry.
  std::uint64_t heard_tick = ~std::uint64_t{0};
  Clock::time_point heard_deadline{};
  std::map<dds::InstanceHandle_t, core::AgentId> writer_ids;  // publication handle -> agent id
  // Wake-ups: `waitset` has every reader; `clock_waitset` every reader but the entries. An agent
  // between ticks waits on the clock set only (its entries pile up in the reader until the tick),
  // so it wakes ~2 times per tick instead of once per peer entry; a held tick waits on all.
  dds::WaitSet waitset;
  dds::WaitSet clock_waitset;

  // Lockstep hold (agent role).
  std::vector<core::SwarmEntry> entries;
  std::vector<core::AgentState> states;
  std::vector<core::Perception> perceptions;
  std::map<std::uint64_t, core::Tick> held;  // by k
  Clock::time_point hold_since{};
  bool holding = false;
  std::map<core::AgentId, std::set<std::uint64_t>> entry_seqs;  // seqs received per sender (recent)
  // Entries ahead of this agent's clock (seq or stamp beyond its window) kept, not rejected, until
  // the clock reaches them: an agent thawed after a SIGSTOP gets its backlog in any order across
  // topics (reliable repairs), so a peer's entry of the current tick can come before the tick.
  struct Early {
    idl::SwarmEntry d;
    Sender from;
    bool relayed;
    const char* topic;
    dds::SampleInfo info;
  };
  std::deque<Early> early;
  static constexpr std::size_t kEarlyPerAgent = 64;  // bound of `early` per agent of the run
  std::set<std::uint64_t> state_ticks, perception_ticks;
  std::uint64_t hold_timeouts = 0;
  std::set<core::AgentId> heard;  // agent: peers whose hello or entry arrived

  // What is accepted (DdsConfig::validate, bind_identities; docs/TRANSPORT.md section 10).
  SampleValidator validator;    // the main thread's (agents: every input; sim: commands and events)
  RejectCounter rejected;       // every rejection, the relay's included
  IdentityBook::Key own_key{};  // this participant
  std::shared_ptr<spdlog::logger> log;
  bool sealed = false;  // the identity book was sealed (the run started)

  bool guarded() const { return cfg.validate || cfg.bind_identities; }

  static IdentityBook::Key key_of(const dds::SampleInfo& info) {
    const rtps::GUID_t g = rtps::iHandle2GUID(info.publication_handle);
    IdentityBook::Key k{};
    std::copy(std::begin(g.guidPrefix.value), std::end(g.guidPrefix.value), k.begin());
    return k;
  }
  bool own(const dds::SampleInfo& info) const { return key_of(info) == own_key; }
  // Who wrote the sample (Sender::any() when identities are not bound).
  // With security the identity is the one of the writer's partition, which the writer's signed
  // permissions grant (dds_security.hpp); without, the one its participant claimed (IdentityBook).
  Sender sender(const dds::SampleInfo& info) const {
    if (!cfg.bind_identities) return Sender::any();
    if (cfg.security.enabled()) return participant_counter.writer_identity(rtps::iHandle2GUID(info.publication_handle));
    return participant_counter.book.who(key_of(info));
  }

  // Counts a rejection and logs it at a bounded rate. what(): the sample, for the log line only.
  template <class What>
  void reject(RejectCause c, const char* topic, What&& what) {
    const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    std::uint64_t unlogged = 0;
    if (!rejected.add(c, now, &unlogged)) return;
    spdlog::logger& l = log ? *log : *spdlog::default_logger();
    l.warn("rejected a sample on {} ({}): {}{}", topic, to_string(c), what(),
           unlogged ? " (" + std::to_string(unlogged) + " more of this cause not logged)" : std::string());
  }
  // Runs a check when guarded: true = accepted.
  template <class What>
  bool admit(std::optional<RejectCause> r, const char* topic, What&& what) {
    if (!r) return true;
    reject(*r, topic, what);
    return false;
  }
  // The check of a guarded bus: the full validator, or the identity rule alone.
  template <class Sample, class Full>
  std::optional<RejectCause> verdict(const Sample&, Sender from, Sender as, Full&& full) {
    if (cfg.validate) return full();
    return identity_check(from, as);
  }
  void seal() {
    if (sealed || !cfg.bind_identities) return;
    sealed = true;
    participant_counter.book.seal();
  }

  bool p2p() const { return cfg.topology == DdsConfig::Topology::P2p; }

  std::string suffix() const { return cfg.lockstep ? "" : "_rt"; }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("DdsBus: cannot create " + what + " (profiles " + cfg.profiles_file + ")");
  }

  dds::Topic* topic(const std::string& name, dds::TypeSupport type) {
    auto it = topics.find(name);
    if (it != topics.end()) return it->second;
    if (participant->register_type(type) != ReturnCode_t::RETCODE_OK) fail("type " + type.get_type_name());
    types.push_back(type);
    dds::Topic* t = participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!t) fail("topic " + name);
    topics[name] = t;
    return t;
  }

  dds::DataWriter* writer(const std::string& topic_name, dds::TypeSupport type, const std::string& profile) {
    dds::Topic* t = topic(topic_name, type);
    dds::DataWriter* w = publisher->create_datawriter_with_profile(t, profile + suffix());
    if (!w && cfg.security.enabled())
      fail("writer " + profile + suffix() + " on " + topic_name + " (is it granted to this identity in " +
           cfg.security.permissions + "?)");
    if (!w) fail("writer " + profile + suffix() + " on " + topic_name);
    return w;
  }

  // Wake-up sets a reader joins: Tick = `waitset` and `clock_waitset` (the clock topics), All =
  // `waitset` only (the entry batches), None = neither (the relay's input: its thread waits on it).
  enum class Wake { Tick, All, None };
  dds::DataReader* reader(const std::string& topic_name, dds::TypeSupport type, const std::string& profile, Wake wake,
                          dds::DataReaderListener* listener = nullptr, dds::StatusMask mask = dds::StatusMask::none()) {
    dds::Topic* t = topic(topic_name, type);
    dds::DataReader* r = subscriber->create_datareader_with_profile(t, profile + suffix(), listener, mask);
    if (!r && cfg.security.enabled())
      fail("reader " + profile + suffix() + " on " + topic_name + " (is it granted to this identity in " +
           cfg.security.permissions + "?)");
    if (!r) fail("reader " + profile + suffix() + " on " + topic_name);
    if (wake == Wake::None) return r;
    dds::StatusCondition& cond = r->get_statuscondition();
    cond.set_enabled_statuses(dds::StatusMask::data_available());
    waitset.attach_condition(cond);
    if (wake == Wake::Tick) clock_waitset.attach_condition(cond);
    return r;
  }

  template <class Idl>
  static void write(dds::DataWriter* w, const Idl& d) {
    if (w) w->write(const_cast<Idl*>(&d));
  }

  // Takes every valid sample; f(sample, info).
  template <class Idl, class F>
  static void drain(dds::DataReader* r, F&& f) {
    if (!r) return;
    Idl d;
    dds::SampleInfo info;
    while (r->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) f(d, info);
    }
  }

  // Takes what arrived for this agent. Guarded (DdsConfig::validate / bind_identities): every
  // sample is checked first and a rejected one is dropped and counted; unguarded, as it arrives.
  void pull_agent_inputs() {
    // from: who wrote the entry; relayed: it came inside a batch or perception of the sim, which
    // vouches for its sender (the relay checked the writer); own_writer: this participant wrote it.
    auto accept = [&](const idl::SwarmEntry& d, Sender from, bool own_writer, bool relayed, const char* topic,
                      const dds::SampleInfo& info) {
      if (d.agent_id() == role.id) {  // the relay sends everyone's entries to everyone; p2p: own reader
        if (cfg.bind_identities && !own_writer && !relayed)  // someone else speaking as this agent
          reject(identity_check(from, Sender::agent(role.id)).value_or(RejectCause::UnboundWriter), topic,
                 [&] { return describe(from_idl(d)) + from_whom(info); });
        return;
      }
      if (d.seq() == DdsBus::kHelloSeq) {  // p2p handshake only
        if (guarded() && !admit(identity_check(from, Sender::agent(d.agent_id())), topic,
                                [&] { return "hello of agent " + std::to_string(d.agent_id()) + from_whom(info); }))
          return;
        heard.insert(d.agent_id());
        return;
      }
      // Sent in one of this agent's pause ticks: its node drops it anyway (AgentNodeConfig::pauses);
      // not checked, not kept, so that a thawed agent's backlog does not crowd `early`.
      if (cfg.lockstep && paused(role.id, d.seq())) return;
      core::SwarmEntry e = from_idl(d);
      if (guarded()) {
        const auto r = cfg.validate && d.state() > static_cast<std::uint8_t>(core::TaskState::Stop)
                           ? std::optional<RejectCause>(RejectCause::Malformed)
                           : verdict(e, from, Sender::agent(e.agent_id), [&] { return validator.entry(e, from); });
        const auto ref = validator.reference();
        if (r && (*r == RejectCause::TickWindow || *r == RejectCause::FutureStamp) && ref && e.seq > *ref &&
            e.seq <= cfg.limits.last_tick &&
            early.size() < kEarlyPerAgent * std::max<std::size_t>(1, cfg.agents.size())) {
          early.push_back({d, from, relayed, topic, info});  // checked again once the clock is there
          return;
        }
        if (!admit(r, topic, [&] { return describe(e) + from_whom(info); })) return;
      }
      heard.insert(d.agent_id());
      entries.push_back(std::move(e));
      if (cfg.lockstep) {
        auto& seqs = entry_seqs[d.agent_id()];
        seqs.insert(d.seq());
        while (seqs.size() > 8) seqs.erase(seqs.begin());
      }
    };
    // Relayed entries are vouched for by the sim: attributed to the agent they name.
    auto vouched = [&](const idl::SwarmEntry& d) {
      return cfg.bind_identities ? Sender::agent(d.agent_id()) : Sender::any();
    };
    drain<idl::SwarmEntry>(r_entry, [&](const idl::SwarmEntry& d, const dds::SampleInfo& info) {  // p2p
      accept(d, sender(info), guarded() && own(info), false, "swarmnav/entry", info);
    });
    drain<idl::EntryBatch>(r_relay, [&](const idl::EntryBatch& b, const dds::SampleInfo& info) {
      if (cfg.bind_identities && !admit(identity_check(sender(info), Sender::sim()), "swarmnav/relay", [&] {
            return "batch of " + std::to_string(b.entries().size()) + " entries" + from_whom(info);
          }))
        return;
      for (const idl::SwarmEntry& d : b.entries()) accept(d, vouched(d), false, true, "swarmnav/relay", info);
    });
    drain<idl::AgentState>(r_state, [&](const idl::AgentState& d, const dds::SampleInfo& info) {
      if (guarded()) {
        const core::AgentState st = from_idl(d);
        const Sender from = sender(info);
        if (!admit(verdict(st, from, Sender::sim(), [&] { return validator.state(st, from); }), "swarmnav/state",
                   [&] { return describe(st) + from_whom(info); }))
          return;
      }
      if (d.id() != role.id) return;
      states.push_back(from_idl(d));
      if (cfg.lockstep) state_ticks.insert(d.tick());
    });
    drain<idl::Perception>(r_perception, [&](const idl::Perception& d, const dds::SampleInfo& info) {
      if (guarded()) {
        const core::Perception p = from_idl(d);
        const Sender from = sender(info);
        if (!admit(verdict(p, from, Sender::sim(), [&] { return validator.perception(p, from); }),
                   "swarmnav/perception", [&] { return describe(p) + from_whom(info); }))
          return;
      }
      if (d.id() != role.id) return;
      for (const idl::SwarmEntry& e : d.heard())
        accept(e, vouched(e), false, true, "swarmnav/perception", info);  // relay mode Sensed
      perceptions.push_back(from_idl(d));
      if (cfg.lockstep) perception_ticks.insert(d.tick());
    });
    // The early entries, again: the ticks and states taken may have moved the clock to them.
    if (!early.empty()) {
      std::deque<Early> again;
      again.swap(early);
      for (const Early& x : again) accept(x.d, x.from, false, x.relayed, x.topic, x.info);
    }
  }

  bool has_entry(core::AgentId j, std::uint64_t s) const {
    auto it = entry_seqs.find(j);
    return it != entry_seqs.end() && it->second.count(s) > 0;
  }

  // Tick k may go when its own state (and perception) arrived and every agent expected to have
  // sent an entry for k-1 did (see dds_bus.hpp).
  bool complete(const core::Tick& t) const {
    if (paused(role.id, t.k)) return true;  // frozen in this tick: it needs nothing (AgentNodeConfig::pauses)
    if (!state_ticks.count(t.k)) return false;
    if (cfg.expect_perception && !perception_ticks.count(t.k)) return false;
    if (t.k == 0) return true;
    if (!p2p() && cfg.relay == DdsConfig::Relay::Sensed) return true;  // Sensed: the perception carried them
    for (core::AgentId j : t.alive)
      if (j != role.id && due(j, t.k) && !has_entry(j, t.k - 1)) return false;
    return true;
  }
  // Whether tick k (>= 1) waits for agent j's entry of k-1: j sent one for k-2 (or k-2 was a pause
  // tick of j or of this agent, whose backlog after a thaw says nothing of k-2, or k = 1), and k-1
  // is a pause tick of neither (j sent nothing; this agent drops what was sent then).
  bool due(core::AgentId j, std::uint64_t k) const {
    if (paused(j, k - 1) || paused(role.id, k - 1)) return false;
    return k == 1 || has_entry(j, k - 2) || paused(j, k - 2) || paused(role.id, k - 2);
  }
  bool paused(core::AgentId j, std::uint64_t k) const {
    return std::any_of(cfg.pauses.begin(), cfg.pauses.end(),
                       [&](const Pause& p) { return p.agent == j && p.covers(k); });
  }
  // What complete(t) still waits for, for the log line of a hold timeout.
  std::string missing(const core::Tick& t) const {
    std::string out;
    auto add = [&](const std::string& what) { out += (out.empty() ? "" : ", ") + what; };
    if (!state_ticks.count(t.k)) add("own state");
    if (cfg.expect_perception && !perception_ticks.count(t.k)) add("own perception");
    if (t.k > 0 && (p2p() || cfg.relay != DdsConfig::Relay::Sensed)) {
      for (core::AgentId j : t.alive)
        if (j != role.id && due(j, t.k) && !has_entry(j, t.k - 1))
          add("entry of agent " + std::to_string(j) + " for tick " + std::to_string(t.k - 1));
    }
    return out;
  }
};

const std::string& DdsBus::profiles_file() const { return impl_->cfg.profiles_file; }

DdsBus::DdsBus(BusRole role, DdsConfig cfg) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.role = role;
  if (cfg.profiles_file.empty()) cfg.profiles_file = env_or("SWARMNAV_DDS_PROFILES", default_profiles_file());
  if (cfg.discovery_server.empty()) cfg.discovery_server = env_or("SWARMNAV_DISCOVERY", "");
  if (!(cfg.hold_timeout > 0.0) || !std::isfinite(cfg.hold_timeout)) {
    throw std::invalid_argument("DdsConfig.hold_timeout = " + std::to_string(cfg.hold_timeout) + ": must be > 0 s");
  }
  if (cfg.domain_id > 232)
    throw std::invalid_argument("DdsConfig.domain_id = " + std::to_string(cfg.domain_id) + ": must be <= 232");
  if (cfg.participant_id < -1 || cfg.participant_id > max_participant_id(cfg.domain_id)) {
    throw std::invalid_argument("DdsConfig.participant_id = " + std::to_string(cfg.participant_id) +
                                ": must be -1 or in [0, " + std::to_string(max_participant_id(cfg.domain_id)) + "]");
  }
  if (cfg.topology == DdsConfig::Topology::Relay && cfg.relay == DdsConfig::Relay::Sensed && cfg.lockstep &&
      !cfg.expect_perception) {
    throw std::invalid_argument(
        "DdsConfig.relay = Sensed in lockstep needs expect_perception = true (the entries ride on the perception)");
  }
  if (cfg.name.empty())
    cfg.name = role.kind == BusRole::Kind::Sim ? "swarmnav-sim" : "swarmnav-agent-" + std::to_string(role.id);
  m.cfg = cfg;

  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Profiles first: get_default_participant_qos() ignores the XML until they are loaded.
  if (factory->load_XML_profiles_file(cfg.profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DdsBus: cannot load XML profiles " + cfg.profiles_file);
  }
  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("swarmnav_participant", pqos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DdsBus: no participant profile \"swarmnav_participant\" in " + cfg.profiles_file);
  }
  pqos.name(cfg.name);
  // The identity this participant speaks for, announced with its participant data (identity_book.hpp).
  const Sender self = role.kind == BusRole::Kind::Sim ? Sender::sim() : Sender::agent(role.id);
  pqos.properties().properties().emplace_back(ParticipantCounter::kIdentityProperty, identity_claim(self), true);
  m.participant_counter.book.reserve(self);
  m.validator = SampleValidator(cfg.limits, role.kind == BusRole::Kind::Agent ? role.id : 0);
  m.log = cfg.log;
  if (cfg.participant_id >= 0) pqos.wire_protocol().participant_id = cfg.participant_id;
  configure_network(cfg, pqos);
  configure_security(cfg, pqos);
  m.participant_counter.swarm = cfg.security.enabled() ? cfg.security.swarm : std::string();
  m.participant = factory->create_participant(cfg.domain_id, pqos, &m.participant_counter, dds::StatusMask::none());
  if (!m.participant && cfg.security.enabled()) {
    // Fast DDS says only "initialization error": name the files (a subject_name that differs from
    // the certificate's, a document not signed by permissions_ca, a key that is not the
    // certificate's all end here).
    const DdsSecurity& sec = cfg.security;
    m.fail("secure participant " + cfg.name + " (see the Fast DDS log above; check that certificate " +
           sec.certificate + " and key " + sec.private_key + " belong together and were signed by " + sec.identity_ca +
           ", and that governance " + sec.governance + " and permissions " + sec.permissions + " were signed by " +
           sec.permissions_ca + " and name the certificate's subject)");
  }
  if (!m.participant) m.fail("participant " + cfg.name + " (see the Fast DDS log above)");
  {
    const auto& prefix = m.participant->guid().guidPrefix.value;
    std::copy(std::begin(prefix), std::end(prefix), m.own_key.begin());
  }
  if (cfg.security.enabled()) {
    // Writers in this identity's partition, readers in the swarm's (dds_security.hpp).
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(writer_partition(cfg.security.swarm, self).c_str());
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(reader_partition(cfg.security.swarm).c_str());
    m.publisher = m.participant->create_publisher(pub_qos);
    m.subscriber = m.participant->create_subscriber(sub_qos);
  } else {
    m.publisher = m.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    m.subscriber = m.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }
  if (!m.publisher || !m.subscriber) m.fail("publisher/subscriber");

  const dds::TypeSupport t_entry(new idl::SwarmEntryPubSubType());
  const dds::TypeSupport t_batch(new idl::EntryBatchPubSubType());
  const dds::TypeSupport t_state(new idl::AgentStatePubSubType());
  const dds::TypeSupport t_perc(new idl::PerceptionPubSubType());
  const dds::TypeSupport t_cmd(new idl::CommandPubSubType());
  const dds::TypeSupport t_tick(new idl::TickPubSubType());
  const dds::TypeSupport t_event(new idl::RunEventPubSubType());

  m.w_event = m.writer("swarmnav/event", t_event, "event_writer");
  if (role.kind == BusRole::Kind::Agent) {
    const std::string own = std::to_string(role.id);
    using W = Impl::Wake;
    m.w_entry = m.writer("swarmnav/entry", t_entry, "entry_writer");
    m.w_command = m.writer("swarmnav/command", t_cmd, "command_writer");
    if (m.p2p()) {
      // The peers' entries pile up between ticks and are taken with the tick (not a clock topic).
      m.r_entry = m.reader("swarmnav/entry", t_entry, "entry_reader", W::All);
    } else if (cfg.relay == DdsConfig::Relay::All) {
      m.r_relay = m.reader("swarmnav/relay", t_batch, "relay_reader", W::All);
    }
    m.r_state = m.reader("swarmnav/state/" + own, t_state, "state_reader", W::Tick);
    m.r_perception = m.reader("swarmnav/perception/" + own, t_perc, "perception_reader", W::Tick);
    m.r_tick = m.reader("swarmnav/tick", t_tick, "tick_reader", W::Tick);
  } else {
    for (core::AgentId id : cfg.agents) {
      if (m.w_states.count(id)) continue;
      m.w_states[id] = m.writer("swarmnav/state/" + std::to_string(id), t_state, "state_writer");
      m.w_perceptions[id] = m.writer("swarmnav/perception/" + std::to_string(id), t_perc, "perception_writer");
    }
    using W = Impl::Wake;
    m.w_tick = m.writer("swarmnav/tick", t_tick, "tick_writer");
    m.r_command = m.reader("swarmnav/command", t_cmd, "command_reader", W::Tick, &m.live_listener,
                           dds::StatusMask::liveliness_changed());
    m.r_event = m.reader("swarmnav/event", t_event, "event_reader", W::Tick);
    if (!m.p2p()) {  // p2p: the sim never reads or writes an entry
      if (cfg.relay == DdsConfig::Relay::All) m.w_relay = m.writer("swarmnav/relay", t_batch, "relay_writer");
      m.r_entry = m.reader("swarmnav/entry", t_entry, "entry_reader", W::None);  // the relay thread's only
      Relay::Admit admit;
      if (m.guarded()) {
        // The relay forwards an entry only from the participant bound to its agent, and (validate)
        // only if its content is sound; windows and history are the receiving agents' (they check again).
        admit = [&m](const idl::SwarmEntry& d, const dds::SampleInfo& info) {
          const Sender from = m.sender(info);
          std::optional<RejectCause> r;
          if (m.cfg.validate && d.seq() != kHelloSeq)
            r = d.state() > static_cast<std::uint8_t>(core::TaskState::Stop)
                    ? std::optional<RejectCause>(RejectCause::Malformed)
                    : m.validator.entry_content(from_idl(d));
          if (!r) r = identity_check(from, Sender::agent(d.agent_id()));
          return m.admit(r, "swarmnav/entry (relay)", [&] { return describe(from_idl(d)) + from_whom(info); });
        };
      }
      m.relay = std::make_unique<Relay>(m.r_entry, m.w_relay,
                                        cfg.relay == DdsConfig::Relay::Sensed ? &m.store : nullptr, std::move(admit));
    }
  }
}

DdsBus::~DdsBus() {
  Impl& m = *impl_;
  if (!m.participant) return;
  m.relay.reset();  // joins the relay thread before its reader and writer go
  dds::DataReader* agent_entries = m.role.kind == BusRole::Kind::Agent ? m.r_entry : nullptr;  // p2p
  for (dds::DataReader* r : {agent_entries, m.r_relay, m.r_command, m.r_state, m.r_perception, m.r_tick, m.r_event}) {
    if (!r) continue;
    m.waitset.detach_condition(r->get_statuscondition());
    m.clock_waitset.detach_condition(r->get_statuscondition());
  }
  m.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(m.participant);
}

const BusRole& DdsBus::role() const { return impl_->role; }

void DdsBus::publish_entry(const core::SwarmEntry& e) {
  if (impl_->cfg.validate) impl_->validator.own_tick(e.seq);  // the agent's own clock (its seq)
  Impl::write(impl_->w_entry, to_idl(e));
}
void DdsBus::publish_command(const core::Command& c) { Impl::write(impl_->w_command, to_idl(c)); }
void DdsBus::publish_state(const core::AgentState& s) {
  auto it = impl_->w_states.find(s.id);
  if (it != impl_->w_states.end()) Impl::write(it->second, to_idl(s));
}
void DdsBus::publish_perception(const core::Perception& p) {
  Impl& m = *impl_;
  auto it = m.w_perceptions.find(p.id);
  if (it == m.w_perceptions.end()) return;
  idl::Perception d = to_idl(p);
  if (!m.p2p() && m.cfg.relay == DdsConfig::Relay::Sensed && p.tick > 0) {
    // Communication follows sensing (5.2.1): agent p.id hears, at tick k, the tick-(k-1) entries
    // of the agents it senses at k, which is exactly what its node uses (the SensedChannel and
    // (5.26) take the previous tick's broadcast of the sensed agents only).
    if (p.tick != m.heard_tick) {
      m.heard_tick = p.tick;
      m.heard_deadline =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m.cfg.hold_timeout));
    }
    idl::SwarmEntry e;
    for (const core::SensedAgent& a : p.agents) {
      bool timed_out = false;
      const bool got =
          m.cfg.lockstep ? m.store.get(a.id, p.tick - 1, m.heard_deadline, e, timed_out) : m.store.newest(a.id, e);
      if (got) d.heard().push_back(e);
      if (timed_out) ++m.hold_timeouts;
    }
  }
  Impl::write(it->second, d);
}
void DdsBus::publish_tick(const core::Tick& t) {
  Impl& m = *impl_;
  if (m.cfg.validate) m.validator.own_tick(t.k);  // the sim's clock
  m.seal();                                       // the run has started: no identity is bound anew
  Impl::write(m.w_tick, to_idl(t));
}
void DdsBus::publish_event(const core::RunEvent& e) { Impl::write(impl_->w_event, to_idl(e)); }

void DdsBus::take_entries(std::vector<core::SwarmEntry>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.entries.begin(), m.entries.end());
  m.entries.clear();
}

void DdsBus::take_states(std::vector<core::AgentState>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.states.begin(), m.states.end());
  m.states.clear();
}

void DdsBus::take_perceptions(std::vector<core::Perception>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.perceptions.begin(), m.perceptions.end());
  m.perceptions.clear();
}

void DdsBus::take_commands(std::vector<core::Command>& out) {
  Impl& m = *impl_;
  Impl::drain<idl::Command>(m.r_command, [&](const idl::Command& d, const dds::SampleInfo& info) {
    core::Command c = from_idl(d);
    if (m.guarded()) {
      const Sender from = m.sender(info);
      const auto r = m.cfg.validate && d.state() > static_cast<std::uint8_t>(core::TaskState::Stop)
                         ? std::optional<RejectCause>(RejectCause::Malformed)
                         : m.verdict(c, from, Sender::agent(c.id), [&] { return m.validator.command(c, from); });
      if (!m.admit(r, "swarmnav/command", [&] { return describe(c) + from_whom(info); })) return;
    }
    m.writer_ids[info.publication_handle] = d.id();
    out.push_back(std::move(c));
  });
}

void DdsBus::take_events(std::vector<core::RunEvent>& out) {
  Impl& m = *impl_;
  Impl::drain<idl::RunEvent>(m.r_event, [&](const idl::RunEvent& d, const dds::SampleInfo& info) {
    core::RunEvent e = from_idl(d);
    if (m.guarded()) {
      const Sender from = m.sender(info);
      if (!m.admit(m.verdict(e, from, Sender::agent(e.id), [&] { return m.validator.event(e, from); }),
                   "swarmnav/event", [&] { return describe(e) + from_whom(info); }))
        return;
    }
    out.push_back(std::move(e));
  });
}

void DdsBus::take_ticks(std::vector<core::Tick>& out) {
  Impl& m = *impl_;
  std::vector<core::Tick> fresh;
  Impl::drain<idl::Tick>(m.r_tick, [&](const idl::Tick& d, const dds::SampleInfo& info) {
    core::Tick t = from_idl(d);
    if (m.guarded()) {
      const Sender from = m.sender(info);
      if (!m.admit(m.verdict(t, from, Sender::sim(), [&] { return m.validator.tick(t, from); }), "swarmnav/tick",
                   [&] { return describe(t) + from_whom(info); }))
        return;
      m.seal();  // the run has started: no identity is bound anew
    }
    fresh.push_back(std::move(t));
  });
  if (!m.cfg.lockstep) {
    out.insert(out.end(), fresh.begin(), fresh.end());
    return;
  }
  for (auto& t : fresh) m.held.emplace(t.k, std::move(t));
  m.pull_agent_inputs();
  while (!m.held.empty()) {
    const core::Tick& t = m.held.begin()->second;
    if (!m.complete(t)) {
      const auto now = Clock::now();
      if (!m.holding) {
        m.holding = true;
        m.hold_since = now;
        break;
      }
      if (std::chrono::duration<double>(now - m.hold_since).count() < m.cfg.hold_timeout) break;
      ++m.hold_timeouts;
      (m.log ? *m.log : *spdlog::default_logger())
          .warn("tick {} released after the {} s hold without: {}", t.k, m.cfg.hold_timeout, m.missing(t));
    }
    m.holding = false;
    // Forget bookkeeping older than what the next ticks can ask for.
    const std::uint64_t k = t.k;
    m.state_ticks.erase(m.state_ticks.begin(), m.state_ticks.lower_bound(k));
    m.perception_ticks.erase(m.perception_ticks.begin(), m.perception_ticks.lower_bound(k));
    out.push_back(t);
    m.held.erase(m.held.begin());
  }
}

bool DdsBus::wait(double timeout_s) {
  Impl& m = *impl_;
  if (!m.entries.empty() || !m.states.empty() || !m.perceptions.empty()) return true;
  bool all = !m.cfg.lockstep || m.role.kind == BusRole::Kind::Sim;
  if (m.cfg.lockstep && !m.held.empty()) {
    all = true;
    if (m.complete(m.held.begin()->second)) return true;
    // A held tick waits for new samples (they wake the waitset) or for its hold timeout.
    if (m.holding) {
      const double left = m.cfg.hold_timeout - std::chrono::duration<double>(Clock::now() - m.hold_since).count();
      timeout_s = std::min(timeout_s, std::max(0.0, left) + 1e-3);
    }
  }
  dds::ConditionSeq active;
  const double secs = std::max(0.0, timeout_s);
  const auto sec = static_cast<std::int32_t>(std::floor(secs));
  const auto nsec = static_cast<std::uint32_t>((secs - sec) * 1e9);
  dds::WaitSet& ws = all ? m.waitset : m.clock_waitset;
  return ws.wait(active, eprosima::fastrtps::Duration_t(sec, nsec)) == ReturnCode_t::RETCODE_OK;
}

bool DdsBus::events_acknowledged(double timeout_s) {
  Impl& m = *impl_;
  if (!m.w_event) return false;
  const double secs = std::max(0.0, timeout_s);
  const auto sec = static_cast<std::int32_t>(std::floor(secs));
  const auto nsec = static_cast<std::uint32_t>((secs - sec) * 1e9);
  return m.w_event->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(sec, nsec)) == ReturnCode_t::RETCODE_OK;
}

void DdsBus::assert_liveliness() {
  Impl& m = *impl_;
  if (m.w_command) m.w_command->assert_liveliness();  // entries: AUTOMATIC liveliness (the header)
}

void DdsBus::publish_hello() {
  core::SwarmEntry e;
  e.agent_id = impl_->role.id;
  e.seq = kHelloSeq;
  Impl::write(impl_->w_entry, to_idl(e));
}

std::vector<core::AgentId> DdsBus::peers_heard() const {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  return {m.heard.begin(), m.heard.end()};
}

DdsBus::Matched DdsBus::matched() const {
  const Impl& m = *impl_;
  Matched out;
  auto readers = [](dds::DataWriter* w) {
    if (!w) return 0;
    dds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count;
  };
  auto writers = [](dds::DataReader* r) {
    if (!r) return 0;
    dds::SubscriptionMatchedStatus st;
    r->get_subscription_matched_status(st);
    return st.current_count;
  };
  out.entry_writers = writers(m.r_entry);
  out.entry_readers = readers(m.w_entry);
  out.relay_writers = writers(m.r_relay);
  out.relay_readers = readers(m.w_relay);
  out.command_writers = writers(m.r_command);
  out.command_readers = readers(m.w_command);
  for (const auto& [id, w] : m.w_states) out.state_readers += readers(w);
  out.state_writers = writers(m.r_state);
  out.tick_readers = readers(m.w_tick);
  out.tick_writers = writers(m.r_tick);
  out.event_readers = readers(m.w_event);
  return out;
}

std::vector<core::AgentId> DdsBus::not_alive_agents(double for_s) {
  Impl& m = *impl_;
  std::vector<core::AgentId> ids;
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(m.live_listener.mu);
  for (const auto& [h, since] : m.live_listener.not_alive_since) {
    if (std::chrono::duration<double>(now - since).count() < for_s) continue;
    auto it = m.writer_ids.find(h);
    if (it != m.writer_ids.end()) ids.push_back(it->second);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::uint64_t DdsBus::hold_timeouts() const { return impl_->hold_timeouts; }

RejectCounter::Counts DdsBus::rejections() const { return impl_->rejected.counts(); }

int DdsBus::discovered_participants() const { return impl_->participant_counter.count.load(); }

std::vector<std::string> DdsBus::discovered_names() const {
  auto& c = impl_->participant_counter;
  std::lock_guard<std::mutex> lock(c.mu);
  std::vector<std::string> out;
  for (const auto& [name, n] : c.names) out.push_back(name);
  return out;
}

std::vector<int> DdsBus::discovery_servers_known() const {
  auto& c = impl_->participant_counter;
  std::lock_guard<std::mutex> lock(c.mu);
  return {c.servers.begin(), c.servers.end()};
}

DdsBus::RelayStats DdsBus::relay_stats() const { return impl_->relay ? impl_->relay->stats() : RelayStats{}; }

}  // namespace swarmnav::transport
