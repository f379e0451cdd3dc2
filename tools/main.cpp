// swarmnav: the user's command. Subcommands live in tools/src/cmd_*.cpp.
#include "swarmnav/tools/command.hpp"

#include <algorithm>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"swarmnav - autonomous navigation of quadrotor swarms"};
  app.require_subcommand(1);
  auto& registry = swarmnav::tools::command_registry();
  std::sort(registry.begin(), registry.end(), [](auto& a, auto& b) { return a.name < b.name; });
  for (auto& cmd : registry) cmd.setup(*app.add_subcommand(cmd.name, cmd.description));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    const auto subs = app.get_subcommands();
    std::cerr << "swarmnav" << (subs.empty() ? "" : " " + subs.front()->get_name()) << ": error: " << e.what()
              << "\n";
    return 1;
  }
  return swarmnav::tools::exit_code();
}
