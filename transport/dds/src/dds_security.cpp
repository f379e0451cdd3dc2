// DDS-Security file set and partitions (dds_security.hpp, docs/SECURITY.md).
#include "swarmnav/transport/dds_security.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace swarmnav::transport {

namespace fs = std::filesystem;

void check_swarm_name(const std::string& name, const std::string& what) {
  const bool ok = !name.empty() && name.size() <= kMaxSwarmName && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok)
    throw std::invalid_argument(what + " = \"" + name + "\": a swarm name is 1 to " + std::to_string(kMaxSwarmName) +
                                " characters of A-Z, a-z, 0-9, '_' and '-'");
}

std::string pki_identity_name(const Sender& who) {
  if (who.kind == Sender::Kind::Sim) return "sim";
  if (who.kind == Sender::Kind::Agent) return "agent-" + std::to_string(who.id);
  throw std::invalid_argument("pki_identity_name: only the sim and agents have identities");
}

namespace {

// The absolute path of dir/rel; throws naming it when it is not a readable regular file.
std::string existing_file(const fs::path& dir, const std::string& rel, const std::string& what) {
  const fs::path p = fs::absolute(dir / rel);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw std::runtime_error("PKI " + dir.string() + ": missing " + what + " " + p.string() +
                             " (create the folder with `swarmnav pki init`)");
  std::ifstream in(p);
  if (!in) throw std::runtime_error("PKI " + dir.string() + ": cannot read " + what + " " + p.string());
  return p.string();
}

}  // namespace

DdsSecurity resolve_pki(const std::string& dir, const Sender& who) {
  const fs::path d(dir);
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(d, ec)) throw std::runtime_error("PKI folder \"" + dir + "\" does not exist");
  const std::string id = pki_identity_name(who);
  DdsSecurity s;
  const std::string swarm_file = existing_file(d, "swarm", "swarm name file");
  {
    std::ifstream in(swarm_file);
    std::getline(in, s.swarm);
    if (!s.swarm.empty() && s.swarm.back() == '\r') s.swarm.pop_back();
  }
  try {
    check_swarm_name(s.swarm, swarm_file);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("PKI ") + dir + ": " + e.what());
  }
  s.identity_ca = existing_file(d, "ca.pem", "CA certificate");
  s.permissions_ca = s.identity_ca;
  s.governance = existing_file(d, "governance.p7s", "signed governance");
  s.certificate = existing_file(d, id + "/cert.pem", "certificate of " + id);
  s.private_key = existing_file(d, id + "/key.pem", "private key of " + id);
  s.permissions = existing_file(d, id + "/permissions.p7s", "signed permissions of " + id);
  return s;
}

std::string writer_partition(const std::string& swarm, const Sender& who) {
  if (who.kind == Sender::Kind::Sim) return "swarmnav/" + swarm + "/sim";
  if (who.kind == Sender::Kind::Agent) return "swarmnav/" + swarm + "/agent/" + std::to_string(who.id);
  throw std::invalid_argument("writer_partition: only the sim and agents write");
}

std::string reader_partition(const std::string& swarm) { return "swarmnav/" + swarm + "/*"; }

std::optional<Sender> identity_of_partition(const std::string& swarm, const std::string& partition) {
  const std::string base = "swarmnav/" + swarm + "/";
  if (partition.compare(0, base.size(), base) != 0) return std::nullopt;
  const std::string rest = partition.substr(base.size());
  if (rest == "sim") return Sender::sim();
  const std::string agent = "agent/";
  if (rest.compare(0, agent.size(), agent) != 0) return std::nullopt;
  const std::string digits = rest.substr(agent.size());
  if (digits.empty() || digits.size() > 10 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const unsigned long long v = std::stoull(digits);
  if (v > 0xffffffffULL) return std::nullopt;
  return Sender::agent(static_cast<core::AgentId>(v));
}

}  // namespace swarmnav::transport
