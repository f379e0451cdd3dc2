#pragma once
// The `swarmnav` command line. Every subcommand has one setup function (tools/src/cmd_<name>.cpp)
// that adds its options and its callback to the CLI11 subcommand it is given; commands() lists them
// all, explicitly, in one place (tools/src/command.cpp). A callback reports an error by throwing
// (std::exception): run_cli prints "swarmnav <cmd>: error: <what>" and returns kExitError. A command
// whose result is not plain success writes its exit code into `code`.
#include <CLI/CLI.hpp>

#include <vector>

namespace swarmnav::tools {

/// Exit codes of `swarmnav` (README "Exit codes", `swarmnav --help`).
enum ExitCode : int {
  kExitSuccess = 0,        ///< the command did what it was asked; a mission run: it succeeded
  kExitError = 1,          ///< an error: bad input file, run could not be carried out (message on stderr)
  kExitMissionFailed = 2,  ///< the mission ran to its end and did not succeed (summary.json says why)
  kExitUsage = 64,         ///< usage error: unknown option or subcommand, bad option value (EX_USAGE)
};

struct Command {
  const char* name;
  const char* description;  ///< one line, shown by `swarmnav --help`
  void (*setup)(CLI::App& app, int& code);
};

void setup_assign(CLI::App& app, int& code);
void setup_formation(CLI::App& app, int& code);
void setup_gains(CLI::App& app, int& code);
void setup_pki(CLI::App& app, int& code);
void setup_report(CLI::App& app, int& code);
void setup_run(CLI::App& app, int& code);
void setup_study(CLI::App& app, int& code);
void setup_sweep(CLI::App& app, int& code);

/// Every subcommand, in the order `swarmnav --help` lists them.
const std::vector<Command>& commands();

/// "swarmnav <version> (<git commit>)".
std::string version_text();

/// The whole command line: parses argv, runs the chosen subcommand and returns the process's exit
/// code (ExitCode).
int run_cli(int argc, char** argv);

}  // namespace swarmnav::tools
