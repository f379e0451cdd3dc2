#pragma once
// Subcommands of `swarmnav` register themselves here, one file each (tools/src/cmd_*.cpp):
//
//   namespace { swarmnav::tools::CommandRegistrar reg{"gains", "Synthesize controller gains",
//     [](CLI::App& app) { ... app.callback([opts] { ...; return; }); }}; }
//
// The setup function adds the options and a callback to its own CLI11 subcommand. A callback
// reports failure by throwing (std::exception): main prints "swarmnav <cmd>: error: <what>" and
// exits 1. A command that wants another exit code sets `exit_code()`.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace swarmnav::tools {

struct Command {
  std::string name;
  std::string description;
  std::function<void(CLI::App&)> setup;
};

std::vector<Command>& command_registry();
int& exit_code();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, std::function<void(CLI::App&)> setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace swarmnav::tools
