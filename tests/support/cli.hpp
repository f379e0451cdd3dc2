#pragma once
// Runs the built `swarmnav` command (SWARMNAV_BIN_DIR) with a shell argument string and returns its
// exit code and combined stdout + stderr, for the tests that exercise the user's command line.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace swarmnav::testing {

struct CliResult {
  int exit_code = -1;  ///< the command's exit status; -1 if it did not exit normally or did not start
  std::string output;  ///< stdout and stderr, interleaved as written
};

inline CliResult run_swarmnav(const std::string& args) {
  CliResult r;
  const std::string command = std::string(SWARMNAV_BIN_DIR) + "/swarmnav " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) r.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace swarmnav::testing
