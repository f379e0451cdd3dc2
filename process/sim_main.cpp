// swarmnav-sim --scenario FILE: the world of a mission (dynamics, sensing, the run folder) in its
// own process over Fast DDS, outdoors or indoors as the scenario says (process/sim_process.hpp).
#include "swarmnav/process/sim_process.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"swarmnav-sim - the world of a swarm mission over Fast DDS"};
  swarmnav::process::ProcessOptions o;
  swarmnav::process::add_process_options(app, o, swarmnav::process::ProcessRole::Sim);
  CLI11_PARSE(app, argc, argv);
  return swarmnav::process::run_sim_process(o);
}
