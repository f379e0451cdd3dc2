#include "swarmnav/tools/command.hpp"

#include "swarmnav/core/version.hpp"

#include <exception>
#include <iostream>
#include <string>

namespace swarmnav::tools {

const std::vector<Command>& commands() {
  static const std::vector<Command> list{
      {"assign", "Solve an assignment problem or assign followers to formation slots (thesis 4.3.2)", setup_assign},
      {"formation", "Print the hexagonal formation offsets for a swarm size (thesis 4.3.2)", setup_formation},
      {"gains", "Synthesize controller gains by pole placement (thesis 3.2)", setup_gains},
      {"pki", "Create the DDS-Security keys, certificates and signed documents of a swarm (docs/SECURITY.md)",
       setup_pki},
      {"report", "Write a self-contained HTML replay and plots of a run or study folder", setup_report},
      {"run", "Run a mission (agent processes over Fast DDS, or in one process with --inproc) and write its run folder",
       setup_run},
      {"study", "Monte-Carlo indoor studies of thesis 5.4 (corridor: Fig. 5.13; building: 100 agents)", setup_study},
      {"sweep", "Sweep communication delay (tau_com) and packet loss on the outdoor mission", setup_sweep},
  };
  return list;
}

std::string version_text() { return std::string("swarmnav ") + core::version() + " (" + core::git_commit() + ")"; }

int run_cli(int argc, char** argv) {
  CLI::App app{"swarmnav - autonomous navigation of quadrotor swarms"};
  app.footer(
      "Exit codes: 0 success, 1 error, 2 mission failed (it ran and did not succeed), 64 usage error.\n"
      "Every subcommand has --help.");
  app.set_version_flag("--version", version_text());
  app.require_subcommand(1);
  int code = kExitSuccess;
  for (const Command& c : commands()) c.setup(*app.add_subcommand(c.name, c.description), code);
  if (argc > 1 && argv[1][0] != '-') {
    const std::string first = argv[1];
    bool known = false;
    std::string names;
    for (const Command& c : commands()) {
      known = known || first == c.name;
      names += (names.empty() ? "" : ", ") + std::string(c.name);
    }
    if (!known) {
      std::cerr << "swarmnav: unknown subcommand '" << first << "' (subcommands: " << names
                << "; see swarmnav --help)\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are ParseErrors with exit code 0; every other one is a usage error.
    const int cli_code = app.exit(e);
    return cli_code == 0 ? kExitSuccess : kExitUsage;
  } catch (const std::exception& e) {
    const auto subs = app.get_subcommands();
    std::cerr << "swarmnav" << (subs.empty() ? "" : " " + subs.front()->get_name()) << ": error: " << e.what() << "\n";
    return kExitError;
  }
  return code;
}

}  // namespace swarmnav::tools
