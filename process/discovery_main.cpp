// swarmnav-discovery --address ADDR [--port P] [--id I] [--xml FILE]: a Fast DDS discovery server
// for one host of a deployment (docs/DEPLOY.md). Writes the server's XML profile
// (discovery_server_xml: UDP on ADDR only, SERVER on ADDR:P, GUID prefix of server id I) and
// replaces itself with `fast-discovery-server -x FILE`, so its pid is the server's and a signal
// reaches the server itself. The launcher starts its servers through the same XML
// (process::DiscoveryServer).
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"swarmnav-discovery - a Fast DDS discovery server bound to one address"};
  std::string address, xml;
  unsigned port = 11811;
  int id = 0;
  app.add_option("--address", address, "IPv4 address of this host's interface the server binds (UDP allow-list)")
      ->required();
  app.add_option("--port", port, "UDP port of the server (clients list ADDR:PORT)")->check(CLI::Range(1, 65535));
  app.add_option("--id", id, "server id: the position of ADDR:PORT in the clients' --discovery list, from 0")
      ->check(CLI::Range(0, swarmnav::transport::kMaxDiscoveryServers - 1));
  app.add_option("--xml", xml, "where to write the server's XML profile (default /tmp/swarmnav-discovery-ID-PORT.xml)");
  CLI11_PARSE(app, argc, argv);
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1 || a.s_addr == 0) {
    std::fprintf(stderr, "swarmnav-discovery: --address %s: must be an IPv4 address of this host\n", address.c_str());
    return 64;
  }
  if (xml.empty()) xml = "/tmp/swarmnav-discovery-" + std::to_string(id) + "-" + std::to_string(port) + ".xml";
  {
    std::ofstream out(xml);
    out << swarmnav::process::discovery_server_xml(address, static_cast<std::uint16_t>(port), id);
    if (!out) {
      std::fprintf(stderr, "swarmnav-discovery: cannot write %s\n", xml.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "swarmnav-discovery: server id %d on %s:%u (profile %s)\n", id, address.c_str(), port,
               xml.c_str());
  std::fflush(stderr);
  execlp("fast-discovery-server", "fast-discovery-server", "-x", xml.c_str(), static_cast<char*>(nullptr));
  std::fprintf(stderr, "swarmnav-discovery: exec fast-discovery-server failed: %s\n", std::strerror(errno));
  return 1;
}
