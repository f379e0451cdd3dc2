// swarmnav-agent --id ID --scenario FILE: one agent (one vehicle's companion computer) in its own
// process over Fast DDS, outdoors or indoors as the scenario says (process/agent_process.hpp).
#include "swarmnav/process/agent_process.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"swarmnav-agent - one agent of a swarm over Fast DDS"};
  swarmnav::process::ProcessOptions o;
  swarmnav::process::add_process_options(app, o, swarmnav::process::ProcessRole::Agent);
  CLI11_PARSE(app, argc, argv);
  return swarmnav::process::run_agent_process(o);
}
