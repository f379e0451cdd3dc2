// `swarmnav pki init DIR --swarm NAME --agents 1-8 [--ca OTHER_DIR] [--days N] [--force]`: the
// DDS-Security key material of one swarm (tools/pki.hpp, docs/SECURITY.md).
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/pki.hpp"

#include <iostream>
#include <memory>

namespace {

struct PkiCli {
  std::string dir, swarm, agents, ca_from;
  int days = 3650;
  bool force = false;
};

}  // namespace

namespace swarmnav::tools {

void setup_pki(CLI::App& app, int& /*code*/) {
  app.require_subcommand(1);
  CLI::App* init = app.add_subcommand("init",
                                      "Create a CA, a key, certificate and signed permissions per identity, and "
                                      "the signed governance of one swarm");
  auto o = std::make_shared<PkiCli>();
  init->add_option("DIR", o->dir, "folder to create (the layout: docs/SECURITY.md)")->required();
  init->add_option("--swarm", o->swarm, "swarm name (A-Z a-z 0-9 _ -): certificate subjects and partitions")
      ->required();
  init->add_option("--agents", o->agents, "agent ids that get an identity: 1-8, or 1,3,5-7")->required();
  init->add_option("--ca", o->ca_from,
                   "sign with the CA of this existing PKI folder instead of a new one (several swarms, one CA)");
  init->add_option("--days", o->days, "validity of certificates and permissions, days")->capture_default_str();
  init->add_flag("--force", o->force, "empty DIR first if it is not empty");
  init->callback([o] {
    PkiOptions p;
    p.dir = o->dir;
    p.swarm = o->swarm;
    p.agents = parse_agent_ranges(o->agents);
    p.ca_from = o->ca_from;
    p.days = o->days;
    p.force = o->force;
    pki_init(p);
    std::cout << "PKI of swarm " << p.swarm << " in " << p.dir << ": CA, sim and " << p.agents.size()
              << " agents (agent-" << p.agents.front() << " .. agent-" << p.agents.back()
              << "); keep ca.key off the vehicles (docs/SECURITY.md)\n";
  });
}

}  // namespace swarmnav::tools
