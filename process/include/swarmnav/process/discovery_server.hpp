#pragma once
// A Fast DDS discovery server (`fast-discovery-server`) on 127.0.0.1 for one run: started with a
// generated XML profile that binds UDP to 127.0.0.1 only (the `-l` option alone still binds
// 0.0.0.0), prefix of server id 0 (the one loopback.xml and DdsBus use), reaped on destruction.
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace swarmnav::process {

/// The server's XML profile: UDPv4 with interfaceWhiteList `address`, no built-in transports,
/// SERVER on address:port, participant lease 2 s / announcements 0.5 s.
std::string discovery_server_xml(const std::string& address, std::uint16_t port);

class DiscoveryServer {
 public:
  /// Writes <dir>/discovery_server.xml, starts the server (log <dir>/discovery_server.log) in
  /// process group pgid (0: its own), waits until its port is bound (throws std::runtime_error with
  /// the log tail after timeout_s). port 0: a free port.
  explicit DiscoveryServer(const std::string& dir, std::uint16_t port = 0, pid_t pgid = 0, double timeout_s = 10.0);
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
