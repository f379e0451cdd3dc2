// IndoorDdsBus over Fast DDS 2.9 (see indoor_dds_bus.hpp and docs/TRANSPORT.md "Indoor fan-out").
#include "swarmnav/transport/indoor_dds_bus.hpp"

#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"
#include "idl_convert.hpp"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

namespace swarmnav::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using namespace dds_detail;
using Clock = std::chrono::steady_clock;

namespace {


constexpr int kEntryReplayDepth = 4;
// Liveliness lease of the agents' writers: longer than the profile's 0.5 s, because 31 processes
// on 2 shared cores starve a process for more than 0.5 s now and then (measured: agents declared
// failed at load average ~30); a kill -9 is then noticed after ~2 s.
const eprosima::fastrtps::Duration_t kLease(2, 0);

long cell_index(double x, double cell) { return static_cast<long>(std::floor(x / cell)); }

// Everyone's partition when the fan-out is all-to-all.
constexpr const char* kAllPartition = "all";
// Before the first position: writer and reader in partitions nobody else reads / writes.
constexpr const char* kNoWriterPartition = "none_w";
constexpr const char* kNoReaderPartition = "none_r";

class LivelinessListener : public dds::DataReaderListener {
 public:
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& st) override {
    if (st.not_alive_count_change > 0) {
      std::lock_guard<std::mutex> lock(mu);
      lost.push_back(st.last_publication_handle);
    }
  }
  std::mutex mu;
  std::vector<dds::InstanceHandle_t> lost;
};

}  // namespace

std::string IndoorDdsBus::cell_name(double x, double y, double cell) {
  return "c" + std::to_string(cell_index(x, cell)) + "_" + std::to_string(cell_index(y, cell));
}

struct IndoorDdsBus::Impl {
  BusRole role;
  IndoorDdsConfig cfg;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;      // everything but entries
  dds::Subscriber* subscriber = nullptr;
  dds::Publisher* entry_pub = nullptr;      // partitioned
  dds::Subscriber* entry_sub = nullptr;
  std::map<std::string, dds::Topic*> topics;

  dds::DataWriter *w_entry = nullptr, *w_command = nullptr, *w_state = nullptr, *w_perception = nullptr,
                  *w_tick = nullptr, *w_event = nullptr;
  dds::DataReader *r_entry = nullptr, *r_command = nullptr, *r_state = nullptr, *r_perception = nullptr,
                  *r_tick = nullptr, *r_event = nullptr;
  LivelinessListener live_listener;
  std::map<dds::InstanceHandle_t, AgentId> writer_ids;
  dds::WaitSet waitset;

  std::vector<SwarmEntry> entries;
  std::vector<AgentState> states;
  std::vector<Perception> perceptions;
  std::map<std::uint64_t, Tick> held;
  Clock::time_point hold_since{};
  bool holding = false;
  std::map<AgentId, std::set<std::uint64_t>> entry_seqs;
  std::set<std::uint64_t> state_ticks;
  std::map<std::uint64_t, std::vector<AgentId>> perception_ids;  // sensed ids per tick
  std::uint64_t hold_timeouts = 0;
  std::uint64_t entries_taken = 0;
  std::uint64_t partition_changes = 0;
  std::string last_missing;

  // Partition state (agent role).
  bool have_writer_cell = false;
  long wcx = 0, wcy = 0;
  std::vector<std::string> reader_parts;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("IndoorDdsBus: cannot create " + what + " (profiles " + cfg.dds.profiles_file + ")");
  }

  dds::Topic* topic(const std::string& name, dds::TypeSupport type) {
    auto it = topics.find(name);
    if (it != topics.end()) return it->second;
    if (participant->register_type(type) != ReturnCode_t::RETCODE_OK) fail("type " + type.get_type_name());
    dds::Topic* t = participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!t) fail("topic " + name);
    topics[name] = t;
    return t;
  }

  dds::DataWriter* writer(dds::Publisher* pub, const std::string& topic_name, dds::TypeSupport type,
                          const std::string& profile, bool transient = false) {
    dds::Topic* t = topic(topic_name, type);
    dds::DataWriterQos q;
    if (pub->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) fail("profile " + profile);
    if (q.liveliness().kind == dds::MANUAL_BY_TOPIC_LIVELINESS_QOS) q.liveliness().lease_duration = kLease;
    if (transient) {
      // Replayed to a reader that starts matching; lockstep keeps at most 2 entries outstanding.
      q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().depth = kEntryReplayDepth;
      q.resource_limits().max_samples_per_instance = kEntryReplayDepth;
    }
    dds::DataWriter* w = pub->create_datawriter(t, q);
    if (!w) fail("writer " + profile + " on " + topic_name);
    return w;
  }

  dds::DataReader* reader(dds::Subscriber* sub, const std::string& topic_name, dds::TypeSupport type,
                          const std::string& profile, bool transient = false, int depth = 0,
                          dds::DataReaderListener* listener = nullptr, dds::StatusMask mask = dds::StatusMask::none()) {
    dds::Topic* t = topic(topic_name, type);
    dds::DataReaderQos q;
    if (sub->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) fail("profile " + profile);
    if (transient) q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    if (q.liveliness().kind == dds::MANUAL_BY_TOPIC_LIVELINESS_QOS) q.liveliness().lease_duration = kLease;
    if (depth > 0) {
      q.history().depth = depth;
      q.resource_limits().max_samples_per_instance = depth;
    }
    dds::DataReader* r = sub->create_datareader(t, q, listener, mask);
    if (!r) fail("reader " + profile + " on " + topic_name);
    dds::StatusCondition& cond = r->get_statuscondition();
    cond.set_enabled_statuses(dds::StatusMask::data_available());
    waitset.attach_condition(cond);
    return r;
  }

  template <class Idl>
  static void write(dds::DataWriter* w, const Idl& d) {
    if (w) w->write(const_cast<Idl*>(&d));
  }

  template <class Idl, class F>
  static void drain(dds::DataReader* r, F&& f) {
    if (!r) return;
    Idl d;
    dds::SampleInfo info;
    while (r->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) f(d, info);
    }
  }

  void set_publisher_partition(const std::string& name) {
    dds::PublisherQos q = entry_pub->get_qos();
    q.partition().clear();
    q.partition().push_back(name.c_str());
    entry_pub->set_qos(q);
    ++partition_changes;
  }

  void set_subscriber_partitions(const std::vector<std::string>& names) {
    dds::SubscriberQos q = entry_sub->get_qos();
    q.partition().clear();
    for (const auto& n : names) q.partition().push_back(n.c_str());
    entry_sub->set_qos(q);
    reader_parts = names;
    ++partition_changes;
  }

  // Follows the agent's own position (its state from the sim) with the cells of its partitions.
  // Writer: its own cell, kept while the agent stays within `hysteresis` of it. Reader: every cell
  // meeting the writer cell's box grown by `radius`, so the reader changes only with the writer.
  void follow(double x, double y) {
    if (!cfg.neighbourhood || !std::isfinite(x) || !std::isfinite(y)) return;
    const double c = cfg.cell, h = cfg.hysteresis;
    const bool in_cell = have_writer_cell && x >= wcx * c - h && x < (wcx + 1) * c + h && y >= wcy * c - h &&
                         y < (wcy + 1) * c + h;
    if (in_cell) return;
    wcx = cell_index(x, c);
    wcy = cell_index(y, c);
    have_writer_cell = true;
    set_publisher_partition(cell_name(x, y, c));
    std::vector<std::string> names;
    const double x0 = wcx * c, y0 = wcy * c;
    for (long i = cell_index(x0 - cfg.radius, c); i <= cell_index(x0 + c + cfg.radius, c); ++i)
      for (long j = cell_index(y0 - cfg.radius, c); j <= cell_index(y0 + c + cfg.radius, c); ++j)
        names.push_back("c" + std::to_string(i) + "_" + std::to_string(j));
    if (names != reader_parts) set_subscriber_partitions(names);
  }

  void pull_agent_inputs() {
    drain<idl::SwarmEntry>(r_entry, [&](const idl::SwarmEntry& d, const dds::SampleInfo&) {
      ++entries_taken;
      if (d.agent_id() == role.id) return;
      entries.push_back(from_idl(d));
      auto& seqs = entry_seqs[d.agent_id()];
      seqs.insert(d.seq());
      while (seqs.size() > 80) seqs.erase(seqs.begin());
    });
    drain<idl::AgentState>(r_state, [&](const idl::AgentState& d, const dds::SampleInfo&) {
      if (d.id() != role.id) return;
      states.push_back(from_idl(d));
      state_ticks.insert(d.tick());
      follow(d.r_o()[0], d.r_o()[1]);
    });
    drain<idl::Perception>(r_perception, [&](const idl::Perception& d, const dds::SampleInfo&) {
      if (d.id() != role.id) return;
      perceptions.push_back(from_idl(d));
      auto& ids = perception_ids[d.tick()];
      ids.clear();
      for (const auto& a : d.agents()) ids.push_back(a.id());
    });
  }

  bool has_entry(AgentId j, std::uint64_t s) const {
    auto it = entry_seqs.find(j);
    return it != entry_seqs.end() && it->second.count(s) > 0;
  }

  // Tick k may go when its state and perception arrived and every agent sensed at k sent its
  // entry of k-1 (the entries the indoor node uses at tick k).
  bool complete(const Tick& t) const {
    // Removed by the sim: nothing more will come; the node learns it from this tick.
    if (!std::binary_search(t.alive.begin(), t.alive.end(), role.id)) return true;
    if (!state_ticks.count(t.k)) return false;
    auto p = perception_ids.find(t.k);
    if (p == perception_ids.end()) return false;
    if (t.k == 0) return true;
    for (AgentId j : p->second)
      if (j != role.id && !has_entry(j, t.k - 1)) return false;
    return true;
  }
};

IndoorDdsBus::IndoorDdsBus(BusRole role, IndoorDdsConfig cfg) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.role = role;
  DdsConfig& d = cfg.dds;
  if (d.profiles_file.empty()) d.profiles_file = env_or("SWARMNAV_DDS_PROFILES", default_profiles_file());
  if (d.discovery_server.empty()) d.discovery_server = env_or("SWARMNAV_DISCOVERY", "");
  if (!(d.hold_timeout > 0.0) || !std::isfinite(d.hold_timeout))
    throw std::invalid_argument("IndoorDdsConfig.dds.hold_timeout = " + std::to_string(d.hold_timeout) + ": must be > 0 s");
  if (d.domain_id > 232) throw std::invalid_argument("IndoorDdsConfig.dds.domain_id = " + std::to_string(d.domain_id) + ": must be <= 232");
  if (!(cfg.cell > 0.0) || !std::isfinite(cfg.cell))
    throw std::invalid_argument("IndoorDdsConfig.cell = " + std::to_string(cfg.cell) + ": must be > 0 m");
  if (!(cfg.radius > 0.0) || !std::isfinite(cfg.radius))
    throw std::invalid_argument("IndoorDdsConfig.radius = " + std::to_string(cfg.radius) + ": must be > 0 m");
  if (!(cfg.hysteresis >= 0.0) || !std::isfinite(cfg.hysteresis))
    throw std::invalid_argument("IndoorDdsConfig.hysteresis = " + std::to_string(cfg.hysteresis) + ": must be >= 0 m");
  if (!d.lockstep) throw std::invalid_argument("IndoorDdsConfig.dds.lockstep = false: only lockstep indoor runs exist");
  if (d.name.empty()) d.name = role.kind == BusRole::Kind::Sim ? "swarmnav-sim" : "swarmnav-agent-" + std::to_string(role.id);
  m.cfg = cfg;

  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(d.profiles_file) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("IndoorDdsBus: cannot load XML profiles " + d.profiles_file);
  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("swarmnav_participant", pqos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("IndoorDdsBus: no participant profile \"swarmnav_participant\" in " + d.profiles_file);
  pqos.name(d.name);
  if (!d.discovery_server.empty()) {
    std::string ip;
    std::uint16_t port = 0;
    parse_locator(d.discovery_server, ip, port, "IndoorDdsConfig.dds.discovery_server");
    auto& servers = pqos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    servers.clear();
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    rtps::Locator_t loc;
    rtps::IPLocator::setIPv4(loc, ip);
    loc.port = port;
    server.metatrafficUnicastLocatorList.push_back(loc);
    servers.push_back(server);
  }
  m.participant = factory->create_participant(d.domain_id, pqos);
  if (!m.participant) m.fail("participant " + d.name + " (see the Fast DDS log above)");
  m.publisher = m.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  m.subscriber = m.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!m.publisher || !m.subscriber) m.fail("publisher/subscriber");

  const dds::TypeSupport t_entry(new idl::SwarmEntryPubSubType());
  const dds::TypeSupport t_state(new idl::AgentStatePubSubType());
  const dds::TypeSupport t_perc(new idl::PerceptionPubSubType());
  const dds::TypeSupport t_cmd(new idl::CommandPubSubType());
  const dds::TypeSupport t_tick(new idl::TickPubSubType());
  const dds::TypeSupport t_event(new idl::RunEventPubSubType());

  m.w_event = m.writer(m.publisher, "swarmnav/event", t_event, "event_writer");
  if (role.kind == BusRole::Kind::Agent) {
    dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    pq.partition().push_back(cfg.neighbourhood ? kNoWriterPartition : kAllPartition);
    sq.partition().push_back(cfg.neighbourhood ? kNoReaderPartition : kAllPartition);
    m.entry_pub = m.participant->create_publisher(pq);
    m.entry_sub = m.participant->create_subscriber(sq);
    if (!m.entry_pub || !m.entry_sub) m.fail("entry publisher/subscriber");
    m.w_entry = m.writer(m.entry_pub, "swarmnav/entry", t_entry, "entry_writer", true);
    m.w_command = m.writer(m.publisher, "swarmnav/command", t_cmd, "command_writer");
    m.r_entry = m.reader(m.entry_sub, "swarmnav/entry", t_entry, "entry_reader", true);
    m.r_state = m.reader(m.subscriber, "swarmnav/state", t_state, "state_reader");
    m.r_perception = m.reader(m.subscriber, "swarmnav/perception", t_perc, "perception_reader");
    m.r_tick = m.reader(m.subscriber, "swarmnav/tick", t_tick, "tick_reader");
  } else {
    m.w_state = m.writer(m.publisher, "swarmnav/state", t_state, "state_writer");
    m.w_perception = m.writer(m.publisher, "swarmnav/perception", t_perc, "perception_writer");
    m.w_tick = m.writer(m.publisher, "swarmnav/tick", t_tick, "tick_writer");
    m.r_command = m.reader(m.subscriber, "swarmnav/command", t_cmd, "command_reader", false, 0, &m.live_listener,
                           dds::StatusMask::liveliness_changed());
    m.r_event = m.reader(m.subscriber, "swarmnav/event", t_event, "event_reader", false, 4096);
  }
}

IndoorDdsBus::~IndoorDdsBus() {
  Impl& m = *impl_;
  if (!m.participant) return;
  for (dds::DataReader* r : {m.r_entry, m.r_command, m.r_state, m.r_perception, m.r_tick, m.r_event})
    if (r) m.waitset.detach_condition(r->get_statuscondition());
  m.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(m.participant);
}

void IndoorDdsBus::publish_entry(const SwarmEntry& e) { Impl::write(impl_->w_entry, to_idl(e)); }
void IndoorDdsBus::publish_command(const Command& c) { Impl::write(impl_->w_command, to_idl(c)); }
void IndoorDdsBus::publish_state(const AgentState& s) { Impl::write(impl_->w_state, to_idl(s)); }
void IndoorDdsBus::publish_perception(const Perception& p) { Impl::write(impl_->w_perception, to_idl(p)); }
void IndoorDdsBus::publish_tick(const Tick& t) { Impl::write(impl_->w_tick, to_idl(t)); }
void IndoorDdsBus::publish_event(const RunEvent& e) { Impl::write(impl_->w_event, to_idl(e)); }

void IndoorDdsBus::take_entries(std::vector<SwarmEntry>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.entries.begin(), m.entries.end());
  m.entries.clear();
}
void IndoorDdsBus::take_states(std::vector<AgentState>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.states.begin(), m.states.end());
  m.states.clear();
}
void IndoorDdsBus::take_perceptions(std::vector<Perception>& out) {
  Impl& m = *impl_;
  m.pull_agent_inputs();
  out.insert(out.end(), m.perceptions.begin(), m.perceptions.end());
  m.perceptions.clear();
}
void IndoorDdsBus::take_commands(std::vector<Command>& out) {
  Impl& m = *impl_;
  Impl::drain<idl::Command>(m.r_command, [&](const idl::Command& d, const dds::SampleInfo& info) {
    m.writer_ids[info.publication_handle] = d.id();
    out.push_back(from_idl(d));
  });
}
void IndoorDdsBus::take_events(std::vector<RunEvent>& out) {
  Impl::drain<idl::RunEvent>(impl_->r_event, [&](const idl::RunEvent& d, const dds::SampleInfo&) { out.push_back(from_idl(d)); });
}

void IndoorDdsBus::take_ticks(std::vector<Tick>& out) {
  Impl& m = *impl_;
  std::vector<Tick> fresh;
  Impl::drain<idl::Tick>(m.r_tick, [&](const idl::Tick& d, const dds::SampleInfo&) { fresh.push_back(from_idl(d)); });
  for (auto& t : fresh) m.held.emplace(t.k, std::move(t));
  m.pull_agent_inputs();
  while (!m.held.empty()) {
    const Tick& t = m.held.begin()->second;
    if (!m.complete(t)) {
      const auto now = Clock::now();
      if (!m.holding) {
        m.holding = true;
        m.hold_since = now;
        break;
      }
      if (std::chrono::duration<double>(now - m.hold_since).count() < m.cfg.dds.hold_timeout) break;
      ++m.hold_timeouts;
      m.last_missing = "tick " + std::to_string(t.k) + " missing entries of";
      if (auto p = m.perception_ids.find(t.k); p != m.perception_ids.end())
        for (AgentId j : p->second)
          if (j != m.role.id && !m.has_entry(j, t.k - 1)) m.last_missing += " " + std::to_string(j);
    }
    m.holding = false;
    const std::uint64_t k = t.k;
    m.state_ticks.erase(m.state_ticks.begin(), m.state_ticks.lower_bound(k));
    m.perception_ids.erase(m.perception_ids.begin(), m.perception_ids.lower_bound(k));
    out.push_back(t);
    m.held.erase(m.held.begin());
  }
}

bool IndoorDdsBus::wait(double timeout_s) {
  Impl& m = *impl_;
  if (!m.entries.empty() || !m.states.empty() || !m.perceptions.empty()) return true;
  if (!m.held.empty()) {
    if (m.complete(m.held.begin()->second)) return true;
    timeout_s = std::min(timeout_s, 0.001);
  }
  dds::ConditionSeq active;
  const double secs = std::max(0.0, timeout_s);
  const auto sec = static_cast<std::int32_t>(std::floor(secs));
  const auto nsec = static_cast<std::uint32_t>((secs - sec) * 1e9);
  return m.waitset.wait(active, eprosima::fastrtps::Duration_t(sec, nsec)) == ReturnCode_t::RETCODE_OK;
}

void IndoorDdsBus::assert_liveliness() {
  Impl& m = *impl_;
  if (m.w_entry) m.w_entry->assert_liveliness();
  if (m.w_command) m.w_command->assert_liveliness();
}

DdsBus::Matched IndoorDdsBus::matched() const {
  const Impl& m = *impl_;
  DdsBus::Matched out;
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
  out.command_writers = writers(m.r_command);
  out.command_readers = readers(m.w_command);
  out.state_readers = readers(m.w_state);
  out.state_writers = writers(m.r_state);
  out.tick_readers = readers(m.w_tick);
  out.tick_writers = writers(m.r_tick);
  out.event_readers = readers(m.w_event);
  return out;
}

std::vector<AgentId> IndoorDdsBus::take_lost() {
  Impl& m = *impl_;
  std::vector<dds::InstanceHandle_t> lost;
  {
    std::lock_guard<std::mutex> lock(m.live_listener.mu);
    lost.swap(m.live_listener.lost);
  }
  std::vector<AgentId> ids;
  for (const auto& h : lost) {
    auto it = m.writer_ids.find(h);
    if (it != m.writer_ids.end()) ids.push_back(it->second);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::uint64_t IndoorDdsBus::hold_timeouts() const { return impl_->hold_timeouts; }
std::uint64_t IndoorDdsBus::entries_taken() const { return impl_->entries_taken; }
std::uint64_t IndoorDdsBus::partition_changes() const { return impl_->partition_changes; }
std::vector<std::string> IndoorDdsBus::reader_partitions() const { return impl_->reader_parts; }
std::string IndoorDdsBus::take_hold_report() {
  std::string s;
  s.swap(impl_->last_missing);
  return s;
}

}  // namespace swarmnav::transport
