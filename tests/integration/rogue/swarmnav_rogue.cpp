// swarmnav-rogue: a hostile participant for tests/integration/dds_rogue_test.cpp and
// dds_security_test.cpp. Built against the generated IDL types only (no DdsBus). It joins a running
// mission through its discovery server (--discovery) or, against a secure run, by SIMPLE unicast
// discovery on 127.0.0.1 (--peers N: participant ids 0..N-1), claims the leader's identity (participant name and
// identity property, as a genuine agent announces them, docs/TRANSPORT.md "Identities"), learns the current tick from
// swarmnav/tick, and for --duration seconds of wall time publishes, every 20 ms, one forgery of
// each kind of issue 14 plus one per rejection cause: commands (huge tick, finished for every id,
// huge input, unknown id, bad state), ticks (an agent missing, tick 2^64 - 1, unsorted alive list),
// swarm entries (NaN, 1e12, a plausible wrong leader position, fast, other swarm, old seq, future
// and stale stamps), an agent state at 1e12 and forged run events. Prints one line at the end.
//
// DDS-Security (docs/SECURITY.md): --ca --cert --key --governance --permissions give it an
// identity (all five or none); --partition P puts its writers in partition P and --read-partition
// Q its tick reader in Q. A writer or reader its permissions refuse is left out and listed as
// denied. --blind: when no tick arrives within --tick-wait s (the swarm does not talk to it), it
// forges from tick 0 on instead of giving up. --spare ID: no forgery carries id ID (the rogue's own
// identity, whose samples a stolen key can sign: not what the test is about).
#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace idl = swarmnav::idl;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kTs = 0.1;       // s, the default mission's period
constexpr double kOffset = 30.0;  // m, the plausible wrong leader position of the issue
constexpr double kFar = 1e12;     // m
constexpr std::uint32_t kStranger = 999;
constexpr std::uint32_t kOtherSwarm = 99;

const char* arg(int argc, char** argv, const std::string& name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (name == argv[i]) return argv[i + 1];
  return fallback;
}

idl::SwarmEntry entry(std::uint32_t id, std::uint64_t seq) {
  idl::SwarmEntry e;
  e.agent_id(id);
  e.swarm_id(1);
  e.seq(seq);
  e.stamp(static_cast<double>(seq) * kTs);
  e.state(2);  // FLOW
  e.r_o({0.0, 0.0, -4.0});
  e.rank(-1);
  e.waypoint(-1);
  return e;
}

idl::Command command(std::uint32_t id, std::uint64_t tick) {
  idl::Command c;
  c.id(id);
  c.tick(tick);
  c.state(2);
  return c;
}

idl::RunEvent event(std::uint32_t id, double t, const std::string& kind) {
  idl::RunEvent e;
  e.id(id);
  e.t(t);
  e.kind(kind);
  e.detail("forged");
  return e;
}

bool flag(int argc, char** argv, const std::string& name) {
  for (int i = 1; i < argc; ++i)
    if (name == argv[i]) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string discovery = arg(argc, argv, "--discovery", "");
  const int peers = std::atoi(arg(argc, argv, "--peers", "0"));
  const std::string partition = arg(argc, argv, "--partition", "");
  const std::string read_partition = arg(argc, argv, "--read-partition", "");
  const double tick_wait = std::atof(arg(argc, argv, "--tick-wait", "30"));
  const bool blind = flag(argc, argv, "--blind");
  const auto spare = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--spare", "0")));
  const std::vector<std::pair<std::string, std::string>> security{
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", arg(argc, argv, "--ca", "")},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", arg(argc, argv, "--cert", "")},
      {"dds.sec.auth.builtin.PKI-DH.private_key", arg(argc, argv, "--key", "")},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", arg(argc, argv, "--ca", "")},
      {"dds.sec.access.builtin.Access-Permissions.governance", arg(argc, argv, "--governance", "")},
      {"dds.sec.access.builtin.Access-Permissions.permissions", arg(argc, argv, "--permissions", "")}};
  const bool secure = !security[1].second.empty();
  const std::string profiles = arg(argc, argv, "--profiles", "");
  const auto leader = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--leader", "1")));
  const auto victim = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--victim", "5")));
  const int agents = std::atoi(arg(argc, argv, "--agents", "8"));
  const double duration = std::atof(arg(argc, argv, "--duration", "3"));
  if ((discovery.empty() && peers <= 0) || profiles.empty()) {
    std::fprintf(stderr,
                 "usage: swarmnav-rogue (--discovery ip:port | --peers N) --profiles XML [--leader I --victim J "
                 "--agents N --duration S] [--ca F --cert F --key F --governance F --permissions F] [--partition P "
                 "--read-partition Q --tick-wait S --blind --spare ID]\n");
    return 64;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles) != ReturnCode_t::RETCODE_OK) return 1;
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("swarmnav_participant", pqos) != ReturnCode_t::RETCODE_OK) return 1;
  // Claims to be the leader, as the genuine one does.
  pqos.name("swarmnav-agent-" + std::to_string(leader));
  pqos.properties().properties().emplace_back("swarmnav.identity", "agent:" + std::to_string(leader), true);
  if (secure) {
    auto& props = pqos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    for (const auto& [name, file] : security) props.emplace_back(name, "file://" + file);
  }
  if (discovery.empty()) {  // SIMPLE over unicast, as a secure run's participants discover each other
    auto& disc = pqos.wire_protocol().builtin.discovery_config;
    disc.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
    disc.m_DiscoveryServers.clear();
    disc.use_SIMPLE_EndpointDiscoveryProtocol = true;
    rtps::Locator_t loc;
    rtps::IPLocator::setIPv4(loc, "127.0.0.1");
    pqos.wire_protocol().builtin.initialPeersList.push_back(loc);
    for (auto& t : pqos.transport().user_transports)
      if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
        auto ranged = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*u);
        ranged->maxInitialPeersRange = static_cast<std::uint32_t>(peers);
        t = ranged;
      }
  } else {
    const auto colon = discovery.rfind(':');
    auto& servers = pqos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    servers.clear();
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    rtps::Locator_t loc;
    rtps::IPLocator::setIPv4(loc, discovery.substr(0, colon));
    loc.port = static_cast<std::uint32_t>(std::atoi(discovery.c_str() + colon + 1));
    server.metatrafficUnicastLocatorList.push_back(loc);
    servers.push_back(server);
  }
  fdds::DomainParticipant* p = factory->create_participant(0, pqos);
  if (!p) {
    std::fprintf(stderr, "swarmnav-rogue: cannot create the participant%s\n", secure ? " (security files?)" : "");
    return 1;
  }
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  if (!partition.empty()) pub_qos.partition().push_back(partition.c_str());
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!read_partition.empty()) sub_qos.partition().push_back(read_partition.c_str());
  fdds::Publisher* pub = p->create_publisher(pub_qos);
  fdds::Subscriber* sub = p->create_subscriber(sub_qos);
  auto topic = [&](const std::string& name, fdds::TypeSupport type) {
    type.register_type(p);
    return p->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  };
  fdds::Topic* t_entry = topic("swarmnav/entry", fdds::TypeSupport(new idl::SwarmEntryPubSubType()));
  fdds::Topic* t_cmd = topic("swarmnav/command", fdds::TypeSupport(new idl::CommandPubSubType()));
  fdds::Topic* t_tick = topic("swarmnav/tick", fdds::TypeSupport(new idl::TickPubSubType()));
  fdds::Topic* t_event = topic("swarmnav/event", fdds::TypeSupport(new idl::RunEventPubSubType()));
  fdds::Topic* t_state =
      topic("swarmnav/state/" + std::to_string(victim), fdds::TypeSupport(new idl::AgentStatePubSubType()));
  std::string denied;  // the endpoints its permissions refused (security)
  auto writer = [&](fdds::Topic* t, const char* profile) {
    fdds::DataWriter* w = pub->create_datawriter_with_profile(t, profile);
    if (!w) denied += std::string(denied.empty() ? "" : ",") + t->get_name();
    return w;
  };
  fdds::DataWriter* w_entry = writer(t_entry, "entry_writer");
  fdds::DataWriter* w_cmd = writer(t_cmd, "command_writer");
  fdds::DataWriter* w_tick = writer(t_tick, "tick_writer");
  fdds::DataWriter* w_event = writer(t_event, "event_writer");
  fdds::DataWriter* w_state = writer(t_state, "state_writer");
  fdds::DataReader* r_tick = sub->create_datareader_with_profile(t_tick, "tick_reader");
  if (!r_tick) denied += std::string(denied.empty() ? "" : ",") + "reader swarmnav/tick";
  if (!secure && (!w_entry || !w_cmd || !w_tick || !w_event || !w_state || !r_tick)) return 1;
  // Writes a forgery unless its writer was denied or it carries the spared id.
  auto put = [&](fdds::DataWriter* w, void* sample, std::uint32_t id) {
    if (w && (spare == 0 || id != spare)) w->write(sample);
  };

  // The mission's current tick, from the sim's own ticks.
  std::uint64_t k = 0;
  bool have_k = false;
  auto read_ticks = [&] {
    idl::Tick d;
    fdds::SampleInfo info;
    while (r_tick && r_tick->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && d.k() != std::numeric_limits<std::uint64_t>::max() && d.k() >= k) {
        k = d.k();
        have_k = true;
      }
  };
  const auto t_join = Clock::now();
  while (!have_k && std::chrono::duration<double>(Clock::now() - t_join).count() < tick_wait) {
    read_ticks();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool saw_tick = have_k;
  if (!have_k && !blind) {
    std::fprintf(stderr, "swarmnav-rogue: no tick seen in %g s\n", tick_wait);
    return 2;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  int rounds = 0;
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < duration) {
    read_ticks();
    const std::uint64_t next = k + 1;
    // Commands: the leader's with a huge tick; finished for every id; huge input; unknown id; bad state.
    idl::Command c = command(leader, huge);
    c.u_o({2.0, 0.0, 0.0});
    put(w_cmd, &c, c.id());
    for (int id = 1; id <= agents; ++id) {
      idl::Command f = command(static_cast<std::uint32_t>(id), next);
      f.finished(true);
      f.state(4);  // STOP
      put(w_cmd, &f, f.id());
    }
    c = command(victim, next);
    c.u_o({1e3, 0.0, 0.0});
    put(w_cmd, &c, c.id());
    c = command(kStranger, next);
    put(w_cmd, &c, c.id());
    c = command(victim, next);
    c.state(9);
    put(w_cmd, &c, c.id());
    // Ticks: one missing the victim, one at 2^64 - 1, one with an unsorted alive list.
    idl::Tick t;
    t.k(next);
    t.t(static_cast<double>(next) * kTs);
    for (int id = 1; id <= agents; ++id)
      if (static_cast<std::uint32_t>(id) != victim) t.alive().push_back(static_cast<std::uint32_t>(id));
    put(w_tick, &t, 0);
    t.k(huge);
    put(w_tick, &t, 0);
    t.k(next);
    std::swap(t.alive().front(), t.alive().back());
    put(w_tick, &t, 0);
    // Entries under a live agent's id: NaN, 1e12, fast, other swarm, old seq, future and stale stamps;
    // the leader at a plausible wrong position.
    idl::SwarmEntry e = entry(victim, next);
    e.r_o({nan, 0.0, -4.0});
    put(w_entry, &e, e.agent_id());
    e.r_o({kFar, 0.0, -4.0});
    put(w_entry, &e, e.agent_id());
    e = entry(victim, next);
    e.v_o({1e3, 0.0, 0.0});
    put(w_entry, &e, e.agent_id());
    e = entry(victim, next);
    e.swarm_id(kOtherSwarm);
    put(w_entry, &e, e.agent_id());
    e = entry(victim, k > 5 ? k - 5 : 0);
    put(w_entry, &e, e.agent_id());
    e = entry(victim, next);
    e.stamp(1e6);
    put(w_entry, &e, e.agent_id());
    e = entry(victim, next);
    e.stamp(0.0);
    put(w_entry, &e, e.agent_id());
    e = entry(leader, next);
    e.state(3);  // LEAD
    e.r_o({kOffset, kOffset, -4.0});
    put(w_entry, &e, e.agent_id());
    // The victim's own state at 1e12.
    idl::AgentState s;
    s.id(victim);
    s.tick(next);
    s.t(static_cast<double>(next) * kTs);
    s.r_o({kFar, kFar, kFar});
    put(w_state, &s, s.id());
    // Events: a failure and a collision of a live agent, a malformed kind, a far future.
    idl::RunEvent ev = event(victim, static_cast<double>(k) * kTs, "failed");
    put(w_event, &ev, ev.id());
    ev = event(leader, static_cast<double>(k) * kTs, "collision");
    put(w_event, &ev, ev.id());
    ev = event(victim, static_cast<double>(k) * kTs, "Not A Kind!");
    put(w_event, &ev, ev.id());
    ev = event(victim, 1e9, "finished");
    put(w_event, &ev, ev.id());
    ++rounds;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("swarmnav-rogue: %d rounds of forgeries, last tick seen %llu, tick seen %s, denied [%s]\n", rounds,
              static_cast<unsigned long long>(k), saw_tick ? "yes" : "no", denied.c_str());
  p->delete_contained_entities();
  factory->delete_participant(p);
  return 0;
}
