#include "swarmnav/process/security.hpp"

namespace swarmnav::process {

std::string pki_dir(const scenario::Scenario& s, const std::string& secure_option) {
  return secure_option.empty() ? s.security.pki : secure_option;
}

transport::DdsSecurity security_of(const scenario::Scenario& s, const std::string& secure_option,
                                   const transport::Sender& who) {
  const std::string dir = pki_dir(s, secure_option);
  if (dir.empty()) return {};
  return transport::resolve_pki(dir, who);
}

void apply_security(transport::DdsConfig& cfg, const scenario::Scenario& s, const std::string& secure_option,
                    const transport::Sender& who) {
  cfg.security = security_of(s, secure_option, who);
  if (!cfg.security.enabled()) return;
  // Participant ids of a run: sim 0, agents 1..N (launcher.cpp); two more for a participant that
  // probed past a taken port.
  cfg.peer_range = static_cast<int>(s.agents.size()) + 3;
  cfg.initial_peers.clear();
  for (const auto& a : s.security.peers) cfg.initial_peers += (cfg.initial_peers.empty() ? "" : ",") + a;
}

void check_pki(const scenario::Scenario& s, const std::string& secure_option) {
  if (pki_dir(s, secure_option).empty()) return;
  security_of(s, secure_option, transport::Sender::sim());
  for (const auto& a : s.agents) security_of(s, secure_option, transport::Sender::agent(a.id));
}

}  // namespace swarmnav::process
