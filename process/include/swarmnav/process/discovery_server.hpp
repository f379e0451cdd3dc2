#pragma once
// A Fast DDS discovery server (`fast-discovery-server`) on 127.0.0.1 for one run: started with a
// generated XML profile that binds UDP to 127.0.0.1 only (the `-l` option alone still binds
// 0.0.0.0), prefix of server id 0 (the one loopback.xml and DdsBus use) or of the given id (the
// i-th server of DdsConfig::discovery_server is id i), reaped on destruction. On other hosts the
// same XML comes from `swarmnav-discovery` (process/discovery_main.cpp, docs/DEPLOY.md).
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace swarmnav::process {

/// The server's XML profile: UDPv4 with interfaceWhiteList `address`, no built-in transports,
/// SERVER on address:port with the GUID prefix of server id `server_id` (44.53.<id>.5f.45.50.52.4f.53.49.4d.41,
/// Fast DDS's default server prefix), participant lease 2 s / announcements 0.5 s. Throws
/// std::invalid_argument for an id outside [0, transport::kMaxDiscoveryServers).
std::string discovery_server_xml(const std::string& address, std::uint16_t port, int server_id = 0);

class DiscoveryServer {
 public:
  /// Writes <dir>/discovery_server.xml, starts the server (log <dir>/discovery_server.log) in
  /// process group pgid (0: its own), waits until its port is bound (throws std::runtime_error with
  /// the log tail after timeout_s). port 0: a free port. server_id: its GUID prefix (see
  /// discovery_server_xml); ids other than 0 use <dir>/discovery_server_<id>.xml and .log.
  explicit DiscoveryServer(const std::string& dir, std::uint16_t port = 0, pid_t pgid = 0, double timeout_s = 10.0,
                           int server_id = 0);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

  std::uint16_t port() const { return port_; }
  pid_t pid() const { return pid_; }
  /// "127.0.0.1:<port>", the value for DdsConfig::discovery_server / SWARMNAV_DISCOVERY.
  std::string locator() const;
  std::string log_file() const { return log_; }
  /// SIGTERM, then SIGKILL after 2 s; reaps. Idempotent.
  void stop();

 private:
  std::uint16_t port_ = 0;
  pid_t pid_ = -1;
  std::string log_;
};

}  // namespace swarmnav::process
