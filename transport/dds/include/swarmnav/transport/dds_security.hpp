#pragma once
// DDS-Security for DdsBus (Fast DDS builtin plugins PKI-DH, Access-Permissions, AES-GCM-GMAC;
// docs/SECURITY.md). A participant with a DdsSecurity set authenticates with a certificate of the
// swarm's CA, is allowed to publish and subscribe only what its signed permissions grant, and
// encrypts what the signed governance says.
//
// Partitions carry the identity: with security, every writer of a participant is in the partition
// of its identity (writer_partition: "swarmnav/<swarm>/sim", "swarmnav/<swarm>/agent/<id>") and
// every reader in the swarm's wildcard partition "swarmnav/<swarm>/*". The permissions of an
// identity grant publishing only in its own partition, so Access-Permissions (locally and at every
// remote participant) refuses a writer of agent 3 in agent 5's partition, and a receiver attributes
// each sample to the identity of its writer's partition (identity_of_partition). Without security
// nothing here is used and no partition is set.
//
// The PKI folder (`swarmnav pki init DIR`, tools/pki.hpp) holds:
//   DIR/swarm                     the swarm name (one line)
//   DIR/ca.pem                    the swarm CA's certificate (identity CA and permissions CA)
//   DIR/governance.p7s            the governance document, S/MIME-signed by the CA
//   DIR/<identity>/cert.pem       the identity's certificate (<identity>: "sim", "agent-<id>")
//   DIR/<identity>/key.pem        its private key
//   DIR/<identity>/permissions.p7s  its permissions, S/MIME-signed by the CA
// (ca.key, the CA's private key, is also written there by `pki init`; no participant needs it.)
#include "swarmnav/core/messages.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <optional>
#include <string>

namespace swarmnav::transport {

/// The files of one identity (absolute paths) and the swarm it belongs to. Empty = no security.
struct DdsSecurity {
  std::string identity_ca;     ///< PEM certificate of the CA that signed every identity certificate
  std::string certificate;     ///< PEM certificate of this participant (ECDSA P-256)
  std::string private_key;     ///< PEM private key of this participant
  std::string permissions_ca;  ///< PEM certificate of the CA that signed governance and permissions
  std::string governance;      ///< S/MIME-signed governance document
  std::string permissions;     ///< S/MIME-signed permissions document of this identity
  /// Swarm name ([A-Za-z0-9_-], 1..64 characters): the partitions "swarmnav/<swarm>/...".
  std::string swarm;
  bool enabled() const { return !certificate.empty(); }
};

/// Longest swarm name.
constexpr std::size_t kMaxSwarmName = 64;
/// Throws std::invalid_argument naming `what` and the value if `name` is not a valid swarm name.
void check_swarm_name(const std::string& name, const std::string& what);

/// The identity folder name of a sender in a PKI folder: "sim", "agent-<id>".
std::string pki_identity_name(const Sender& who);

/// The files of identity `who` in PKI folder `dir` (see the header). Throws std::runtime_error
/// naming the first missing or unreadable file, or a bad DIR/swarm.
DdsSecurity resolve_pki(const std::string& dir, const Sender& who);

/// The partition of the writers of `who` in `swarm`.
std::string writer_partition(const std::string& swarm, const Sender& who);
/// The partition of every reader in `swarm` (matches every writer partition of the swarm).
std::string reader_partition(const std::string& swarm);
/// The identity a writer partition names in `swarm`; nullopt for anything else (another swarm, a
/// wildcard, an agent id that is not a number).
std::optional<Sender> identity_of_partition(const std::string& swarm, const std::string& partition);

}  // namespace swarmnav::transport
