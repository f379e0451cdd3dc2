// swarmnav: the user's command. Subcommands: tools/src/cmd_*.cpp, listed in tools/src/command.cpp.
#include "swarmnav/tools/command.hpp"

int main(int argc, char** argv) { return swarmnav::tools::run_cli(argc, argv); }
