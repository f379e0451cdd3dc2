#pragma once
// `swarmnav pki init DIR --swarm NAME --agents 1-8`: the key material of one swarm for DDS-Security
// (docs/SECURITY.md), created with the openssl command line. The folder's layout is the one
// transport::resolve_pki reads (transport/dds_security.hpp):
//   DIR/swarm, DIR/ca.pem, DIR/ca.key (the CA's private key: keep it off the vehicles),
//   DIR/governance.xml + governance.p7s, and per identity (sim, agent-<id>) DIR/<identity>/
//   key.pem, cert.pem, permissions.xml + permissions.p7s.
// Keys are ECDSA P-256; certificates carry the subject "O=swarm <NAME>, CN=<identity>"; the
// documents are S/MIME-signed by the CA (openssl smime -sign -text).
#include "swarmnav/core/messages.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <string>
#include <vector>

namespace swarmnav::tools {

struct PkiOptions {
  std::string dir;                    ///< folder to create (refused if it exists and is not empty, unless force)
  std::string swarm;                  ///< swarm name, transport::check_swarm_name
  std::vector<core::AgentId> agents;  ///< agent ids that get an identity, non-empty, distinct
  /// "" : a new CA for this swarm. Else an existing PKI folder whose CA (ca.pem, ca.key) signs this
  /// one too (several swarms under one CA: the permissions, not the CA, keep them apart).
  std::string ca_from;
  int days = 3650;                  ///< validity of the certificates and permissions, days, [1, 36500]
  bool force = false;               ///< empty a non-empty DIR first
  std::string openssl = "openssl";  ///< the openssl executable (looked up in PATH without a '/')
};

/// Agent ids from "1-8", "3", "1,3,5-7": sorted, distinct, each in [1, 2^32 - 1]. Throws
/// std::invalid_argument naming the value (an empty part, a reversed or malformed range, 0, a
/// duplicate, more than kMaxPkiAgents ids).
std::vector<core::AgentId> parse_agent_ranges(const std::string& text);
constexpr std::size_t kMaxPkiAgents = 10000;

/// The governance document (the same for every identity of a swarm; docs/SECURITY.md "Governance").
std::string governance_xml();
/// The permissions document of `who` with certificate subject `subject` (RFC 2253, as openssl
/// prints it), valid [not_before, not_after] (xs:dateTime, UTC).
std::string permissions_xml(const std::string& swarm, const transport::Sender& who, const std::string& subject,
                            const std::string& not_before, const std::string& not_after);

/// Creates the folder. Throws std::runtime_error naming the file (and the openssl output) when a
/// step fails, std::invalid_argument for bad options.
void pki_init(const PkiOptions& o);

}  // namespace swarmnav::tools
