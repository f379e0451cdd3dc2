// swarmnav-rogue: a hostile participant for tests/integration/dds_rogue_test.cpp. Built against the
// generated IDL types only (no DdsBus), no DDS-Security. It joins a running mission through its
// discovery server, claims the leader's identity (participant name and identity property, as a
// genuine agent announces them, docs/TRANSPORT.md "Identities"), learns the current tick from
// swarmnav/tick, and for --duration seconds of wall time publishes, every 20 ms, one forgery of
// each kind of issue 14 plus one per rejection cause: commands (huge tick, finished for every id,
// huge input, unknown id, bad state), ticks (an agent missing, tick 2^64 - 1, unsorted alive list),
// swarm entries (NaN, 1e12, a plausible wrong leader position, fast, other swarm, old seq, future
// and stale stamps), an agent state at 1e12 and forged run events. Prints one line at the end.
#include "swarmnav/idl/swarmnav.h"
#include "swarmnav/idl/swarmnavPubSubTypes.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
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
#include <string>
#include <thread>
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

}  // namespace

int main(int argc, char** argv) {
  const std::string discovery = arg(argc, argv, "--discovery", "");
  const std::string profiles = arg(argc, argv, "--profiles", "");
  const auto leader = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--leader", "1")));
  const auto victim = static_cast<std::uint32_t>(std::atoi(arg(argc, argv, "--victim", "5")));
  const int agents = std::atoi(arg(argc, argv, "--agents", "8"));
  const double duration = std::atof(arg(argc, argv, "--duration", "3"));
  if (discovery.empty() || profiles.empty()) {
    std::fprintf(stderr,
                 "usage: swarmnav-rogue --discovery ip:port --profiles XML [--leader I --victim J --agents N "
                 "--duration S]\n");
    return 64;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles) != ReturnCode_t::RETCODE_OK) return 1;
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("swarmnav_participant", pqos) != ReturnCode_t::RETCODE_OK) return 1;
  // Claims to be the leader, as the genuine one does.
  pqos.name("swarmnav-agent-" + std::to_string(leader));
  pqos.properties().properties().emplace_back("swarmnav.identity", "agent:" + std::to_string(leader), true);
  {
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
  if (!p) return 1;
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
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
  fdds::DataWriter* w_entry = pub->create_datawriter_with_profile(t_entry, "entry_writer");
  fdds::DataWriter* w_cmd = pub->create_datawriter_with_profile(t_cmd, "command_writer");
  fdds::DataWriter* w_tick = pub->create_datawriter_with_profile(t_tick, "tick_writer");
  fdds::DataWriter* w_event = pub->create_datawriter_with_profile(t_event, "event_writer");
  fdds::DataWriter* w_state = pub->create_datawriter_with_profile(t_state, "state_writer");
  fdds::DataReader* r_tick = sub->create_datareader_with_profile(t_tick, "tick_reader");
  if (!w_entry || !w_cmd || !w_tick || !w_event || !w_state || !r_tick) return 1;

  // The mission's current tick, from the sim's own ticks.
  std::uint64_t k = 0;
  bool have_k = false;
  auto read_ticks = [&] {
    idl::Tick d;
    fdds::SampleInfo info;
    while (r_tick->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && d.k() != std::numeric_limits<std::uint64_t>::max() && d.k() >= k) {
        k = d.k();
        have_k = true;
      }
  };
  const auto t_join = Clock::now();
  while (!have_k && Clock::now() - t_join < std::chrono::seconds(30)) {
    read_ticks();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!have_k) {
    std::fprintf(stderr, "swarmnav-rogue: no tick seen in 30 s\n");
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
    w_cmd->write(&c);
    for (int id = 1; id <= agents; ++id) {
      idl::Command f = command(static_cast<std::uint32_t>(id), next);
      f.finished(true);
      f.state(4);  // STOP
      w_cmd->write(&f);
    }
    c = command(victim, next);
    c.u_o({1e3, 0.0, 0.0});
    w_cmd->write(&c);
    c = command(kStranger, next);
    w_cmd->write(&c);
    c = command(victim, next);
    c.state(9);
    w_cmd->write(&c);
    // Ticks: one missing the victim, one at 2^64 - 1, one with an unsorted alive list.
    idl::Tick t;
    t.k(next);
    t.t(static_cast<double>(next) * kTs);
    for (int id = 1; id <= agents; ++id)
      if (static_cast<std::uint32_t>(id) != victim) t.alive().push_back(static_cast<std::uint32_t>(id));
    w_tick->write(&t);
    t.k(huge);
    w_tick->write(&t);
    t.k(next);
    std::swap(t.alive().front(), t.alive().back());
    w_tick->write(&t);
    // Entries under a live agent's id: NaN, 1e12, fast, other swarm, old seq, future and stale stamps;
    // the leader at a plausible wrong position.
    idl::SwarmEntry e = entry(victim, next);
    e.r_o({nan, 0.0, -4.0});
    w_entry->write(&e);
    e.r_o({kFar, 0.0, -4.0});
    w_entry->write(&e);
    e = entry(victim, next);
    e.v_o({1e3, 0.0, 0.0});
    w_entry->write(&e);
    e = entry(victim, next);
    e.swarm_id(kOtherSwarm);
    w_entry->write(&e);
    e = entry(victim, k > 5 ? k - 5 : 0);
    w_entry->write(&e);
    e = entry(victim, next);
    e.stamp(1e6);
    w_entry->write(&e);
    e = entry(victim, next);
    e.stamp(0.0);
    w_entry->write(&e);
    e = entry(leader, next);
    e.state(3);  // LEAD
    e.r_o({kOffset, kOffset, -4.0});
    w_entry->write(&e);
    // The victim's own state at 1e12.
    idl::AgentState s;
    s.id(victim);
    s.tick(next);
    s.t(static_cast<double>(next) * kTs);
    s.r_o({kFar, kFar, kFar});
    w_state->write(&s);
    // Events: a failure and a collision of a live agent, a malformed kind, a far future.
    idl::RunEvent ev = event(victim, static_cast<double>(k) * kTs, "failed");
    w_event->write(&ev);
    ev = event(leader, static_cast<double>(k) * kTs, "collision");
    w_event->write(&ev);
    ev = event(victim, static_cast<double>(k) * kTs, "Not A Kind!");
    w_event->write(&ev);
    ev = event(victim, 1e9, "finished");
    w_event->write(&ev);
    ++rounds;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("swarmnav-rogue: %d rounds of forgeries, last tick seen %llu\n", rounds,
              static_cast<unsigned long long>(k));
  p->delete_contained_entities();
  factory->delete_participant(p);
  return 0;
}
