#pragma once
// DDS-Security of the run's processes (docs/SECURITY.md): which PKI folder a process uses (its
// --secure option, else the scenario's security.pki) and the DdsConfig fields it sets.
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <string>

namespace swarmnav::process {

/// The PKI folder of a process: `secure_option` (its --secure DIR) if not empty, else the
/// scenario's security.pki; "" = no security.
std::string pki_dir(const scenario::Scenario& s, const std::string& secure_option);

/// The DDS-Security settings of identity `who` for a run of `s`, or an empty DdsSecurity when
/// pki_dir() is "". Throws std::runtime_error naming the missing file.
transport::DdsSecurity security_of(const scenario::Scenario& s, const std::string& secure_option,
                                   const transport::Sender& who);

/// Sets cfg.security (security_of) and, when secure, the discovery fields it needs: SIMPLE
/// discovery to the scenario's security.peers (empty: cfg.interface_address, else 127.0.0.1) over
/// the participant ids of a run (the sim, the agents and two more: peer_range = N + 3). No-op
/// without security.
void apply_security(transport::DdsConfig& cfg, const scenario::Scenario& s, const std::string& secure_option,
                    const transport::Sender& who);

/// Checks, before any process starts, that the PKI folder holds the identity of the sim and of
/// every agent of `s` (throws naming the first missing file). No-op without security.
void check_pki(const scenario::Scenario& s, const std::string& secure_option);

}  // namespace swarmnav::process
