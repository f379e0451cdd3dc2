#include "swarmnav/tools/command.hpp"

namespace swarmnav::tools {

std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

int& exit_code() {
  static int code = 0;
  return code;
}

}  // namespace swarmnav::tools
