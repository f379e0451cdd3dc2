#include "swarmnav/process/discovery_server.hpp"

#include "swarmnav/process/spawn.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::process {

std::string discovery_server_xml(const std::string& address, std::uint16_t port, int server_id) {
  if (server_id < 0 || server_id >= transport::kMaxDiscoveryServers)
    throw std::invalid_argument("discovery server id " + std::to_string(server_id) + ": must be in [0, " +
                                std::to_string(transport::kMaxDiscoveryServers) + ")");
  const std::string p = std::to_string(port);
  char prefix[64];  // Fast DDS's default server prefix with the id in the third byte
  std::snprintf(prefix, sizeof prefix, "44.53.%02x.5f.45.50.52.4f.53.49.4d.41", server_id);
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmnav_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>)" +
         address + R"(</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarmnav_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>)" +
         prefix + R"(</prefix>
        <userTransports><transport_id>swarmnav_udp_lo</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>)" +
         address + R"(</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>)" +
         address + R"(</address><port>)" + p + R"(</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
}

DiscoveryServer::DiscoveryServer(const std::string& dir, std::uint16_t port, pid_t pgid, double timeout_s,
                                 int server_id) {
  port_ = port != 0 ? port : free_udp_port();
  const std::string base = dir + "/discovery_server" + (server_id == 0 ? "" : "_" + std::to_string(server_id));
  const std::string xml = base + ".xml";
  log_ = base + ".log";
  {
    std::ofstream out(xml);
    if (!out) throw std::runtime_error("DiscoveryServer: cannot write " + xml);
    out << discovery_server_xml("127.0.0.1", port_, server_id);
  }
  SpawnOptions opt;
  opt.argv = {"fast-discovery-server", "-x", xml};
  opt.log_file = log_;
  opt.pgid = pgid;
  pid_ = spawn(opt);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!udp_port_bound(port_)) {
    int status = 0;
    if (reap(pid_, status)) {
      pid_ = -1;
      throw std::runtime_error("DiscoveryServer: fast-discovery-server exited (status " + std::to_string(status) +
                               "):\n" + tail_file(log_, 20));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      stop();
      throw std::runtime_error("DiscoveryServer: port " + std::to_string(port_) + " not bound after " +
                               std::to_string(timeout_s) + " s:\n" + tail_file(log_, 20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

DiscoveryServer::~DiscoveryServer() { stop(); }

std::string DiscoveryServer::locator() const { return "127.0.0.1:" + std::to_string(port_); }

void DiscoveryServer::stop() {
  if (pid_ > 0) {
    terminate(pid_, 2.0);
    pid_ = -1;
  }
}

}  // namespace swarmnav::process
