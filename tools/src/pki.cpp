// swarmnav pki init (tools/pki.hpp, docs/SECURITY.md).
#include "swarmnav/tools/pki.hpp"

#include "swarmnav/process/spawn.hpp"
#include "swarmnav/transport/dds_security.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::tools {

namespace fs = std::filesystem;
using transport::Sender;

std::vector<core::AgentId> parse_agent_ranges(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("--agents \"" + text + "\": " + why +
                                 " (expected ids or ranges such as 1-8 or 1,3,5-7)");
  };
  auto number = [&](const std::string& part) -> core::AgentId {
    if (part.empty() || part.size() > 10 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw bad("\"" + part + "\" is not an agent id");
    const unsigned long long v = std::stoull(part);
    if (v == 0 || v > 0xffffffffULL) throw bad("agent id " + part + " is outside [1, 4294967295]");
    return static_cast<core::AgentId>(v);
  };
  std::set<core::AgentId> ids;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = std::min(text.find(',', b), text.size());
    const std::string part = text.substr(b, e - b);
    if (part.empty()) throw bad("an empty part");
    const std::size_t dash = part.find('-');
    core::AgentId lo = 0, hi = 0;
    if (dash == std::string::npos) {
      lo = hi = number(part);
    } else {
      lo = number(part.substr(0, dash));
      hi = number(part.substr(dash + 1));
      if (hi < lo) throw bad("range " + part + " is reversed");
    }
    if (static_cast<std::size_t>(hi - lo) + 1 + ids.size() > kMaxPkiAgents)
      throw bad("more than " + std::to_string(kMaxPkiAgents) + " agents");
    for (std::uint64_t id = lo; id <= hi; ++id)
      if (!ids.insert(static_cast<core::AgentId>(id)).second) throw bad("agent " + std::to_string(id) + " twice");
    if (e == text.size()) break;
    b = e + 1;
  }
  return {ids.begin(), ids.end()};
}

std::string governance_xml() {
  // Choices (docs/SECURITY.md "Governance"): no unauthenticated participant, joining needs a valid
  // permissions document, discovery and liveliness messages encrypted, and on every swarmnav topic
  // read and write access control, submessages encrypted with a MAC per receiver (so that one
  // reader of a writer cannot forge that writer's messages to the others) and payloads encrypted.
  // No RTPS-message protection on top: submessage protection already covers every user message.
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>swarmnav/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string topics(const std::vector<std::string>& names) {
  std::string out = "<topics>";
  for (const auto& n : names) out += "<topic>" + n + "</topic>";
  return out + "</topics>";
}

}  // namespace

std::string permissions_xml(const std::string& swarm, const Sender& who, const std::string& subject,
                            const std::string& not_before, const std::string& not_after) {
  transport::check_swarm_name(swarm, "swarm");
  // What the role publishes (dds_bus.hpp "Topics"), in its own partition only; what it reads, in
  // its swarm's partitions. Everything else is denied.
  std::vector<std::string> pub, sub;
  if (who.kind == Sender::Kind::Sim) {
    pub = {"swarmnav/state/*", "swarmnav/perception/*", "swarmnav/tick", "swarmnav/relay", "swarmnav/event"};
    sub = {"swarmnav/command", "swarmnav/event", "swarmnav/entry"};
  } else if (who.kind == Sender::Kind::Agent) {
    const std::string id = std::to_string(who.id);
    pub = {"swarmnav/entry", "swarmnav/command", "swarmnav/event"};
    sub = {"swarmnav/entry", "swarmnav/relay", "swarmnav/tick", "swarmnav/state/" + id, "swarmnav/perception/" + id};
  } else {
    throw std::invalid_argument("permissions_xml: only the sim and agents have permissions");
  }
  const std::string name = transport::pki_identity_name(who);
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="{name}">
      <subject_name>{subject}</subject_name>
      <validity><not_before>{not_before}</not_before><not_after>{not_after}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>{pub}<partitions><partition>{pub_partition}</partition></partitions></publish>
        <subscribe>{sub}<partitions><partition>{sub_partition}</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                     fmt::arg("name", name), fmt::arg("subject", xml_escape(subject)),
                     fmt::arg("not_before", not_before), fmt::arg("not_after", not_after), fmt::arg("pub", topics(pub)),
                     fmt::arg("pub_partition", transport::writer_partition(swarm, who)), fmt::arg("sub", topics(sub)),
                     fmt::arg("sub_partition", transport::reader_partition(swarm)));
}

namespace {

constexpr double kOpensslTimeout = 60.0;  // s for one openssl command

class Openssl {
 public:
  Openssl(std::string exe, fs::path log) : exe_(std::move(exe)), log_(std::move(log)) {}

  // Runs `openssl args...` to create `target`; throws naming it with openssl's output.
  void run(const std::vector<std::string>& args, const fs::path& target) {
    fs::remove(log_);
    process::SpawnOptions o;
    o.argv = {exe_};
    o.argv.insert(o.argv.end(), args.begin(), args.end());
    o.log_file = log_.string();
    const pid_t pid = process::spawn(o);
    int status = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (!process::reap(pid, status)) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > kOpensslTimeout) {
        process::terminate(pid, 1.0);
        throw std::runtime_error("creating " + target.string() + ": openssl did not finish in " +
                                 fmt::format("{}", kOpensslTimeout) + " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::error_code ec;
    if (status != 0 || !fs::is_regular_file(target, ec)) {
      std::string cmd = exe_;
      for (const auto& a : args) cmd += " " + a;
      throw std::runtime_error("creating " + target.string() + ": `" + cmd + "` failed (status " +
                               std::to_string(status) + (status == 127 ? ", is openssl installed?" : "") + "):\n" +
                               process::tail_file(log_.string(), 10));
    }
  }

 private:
  std::string exe_;
  fs::path log_;
};

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void private_file(const fs::path& p) {
  if (::chmod(p.c_str(), S_IRUSR | S_IWUSR) != 0) throw std::runtime_error("cannot make " + p.string() + " private");
}

}  // namespace

void pki_init(const PkiOptions& o) {
  transport::check_swarm_name(o.swarm, "--swarm");
  if (o.dir.empty()) throw std::invalid_argument("pki init: DIR is empty");
  if (o.agents.empty()) throw std::invalid_argument("--agents: no agent");
  if (o.days < 1 || o.days > 36500)
    throw std::invalid_argument("--days " + std::to_string(o.days) + ": must be in [1, 36500]");
  const fs::path dir = fs::absolute(o.dir);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir.string() + " exists and is not a folder");
    if (!fs::is_empty(dir, ec)) {
      if (!o.force) throw std::runtime_error(dir.string() + " is not empty (--force empties it first)");
      for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path());
    }
  }
  fs::create_directories(dir);
  Openssl ssl(o.openssl, dir / "openssl.log");
  const std::string days = std::to_string(o.days);
  const fs::path ca_pem = dir / "ca.pem", ca_key = dir / "ca.key";
  if (o.ca_from.empty()) {
    ssl.run({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", ca_key.string()}, ca_key);
    private_file(ca_key);
    ssl.run({"req", "-x509", "-new", "-key", ca_key.string(), "-sha256", "-days", days, "-subj",
             "/O=swarm " + o.swarm + "/CN=swarmnav CA " + o.swarm, "-out", ca_pem.string()},
            ca_pem);
  } else {
    const fs::path from = fs::absolute(o.ca_from);
    for (const char* f : {"ca.pem", "ca.key"})
      if (!fs::is_regular_file(from / f, ec))
        throw std::runtime_error("--ca " + o.ca_from + ": missing " + (from / f).string());
    fs::copy_file(from / "ca.pem", ca_pem, fs::copy_options::overwrite_existing);
    fs::copy_file(from / "ca.key", ca_key, fs::copy_options::overwrite_existing);
    private_file(ca_key);
  }
  write_file(dir / "swarm", o.swarm + "\n");

  auto sign = [&](const fs::path& xml, const fs::path& p7s) {
    ssl.run({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer", ca_pem.string(), "-inkey",
             ca_key.string()},
            p7s);
  };
  write_file(dir / "governance.xml", governance_xml());
  sign(dir / "governance.xml", dir / "governance.p7s");

  const std::time_t now = std::time(nullptr);
  const std::string not_before = utc(now - 3600), not_after = utc(now + static_cast<std::time_t>(o.days) * 86400);
  std::vector<Sender> who{Sender::sim()};
  for (core::AgentId id : o.agents) who.push_back(Sender::agent(id));
  const fs::path serial = dir / "ca.srl";
  for (const Sender& w : who) {
    const std::string name = transport::pki_identity_name(w);
    const fs::path d = dir / name;
    fs::create_directories(d);
    const fs::path key = d / "key.pem", csr = d / "cert.csr", cert = d / "cert.pem", subj = d / "subject.txt";
    ssl.run({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key.string()}, key);
    private_file(key);
    ssl.run({"req", "-new", "-key", key.string(), "-sha256", "-subj", "/O=swarm " + o.swarm + "/CN=" + name, "-out",
             csr.string()},
            csr);
    ssl.run({"x509", "-req", "-in", csr.string(), "-CA", ca_pem.string(), "-CAkey", ca_key.string(), "-CAserial",
             serial.string(), "-CAcreateserial", "-days", days, "-sha256", "-out", cert.string()},
            cert);
    fs::remove(csr);
    // The subject exactly as the permissions must name it (openssl's RFC 2253 form).
    ssl.run({"x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in", cert.string(), "-out", subj.string()}, subj);
    std::string subject = read_file(subj);
    fs::remove(subj);
    while (!subject.empty() && (subject.back() == '\n' || subject.back() == '\r')) subject.pop_back();
    const std::string prefix = "subject=";
    if (subject.compare(0, prefix.size(), prefix) == 0) subject = subject.substr(prefix.size());
    while (!subject.empty() && subject.front() == ' ') subject.erase(subject.begin());
    if (subject.empty()) throw std::runtime_error("no subject read from " + cert.string());
    write_file(d / "permissions.xml", permissions_xml(o.swarm, w, subject, not_before, not_after));
    sign(d / "permissions.xml", d / "permissions.p7s");
  }
  fs::remove(serial);
  fs::remove(dir / "openssl.log");
}

}  // namespace swarmnav::tools
