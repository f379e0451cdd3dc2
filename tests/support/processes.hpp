#pragma once
// Processes in the multi-process tests: who a process's children are (from /proc).
#include "run_files.hpp"

#include <sys/types.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace swarmnav::testing {

// Pids whose parent is `parent` (from /proc/<pid>/stat).
inline std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = slurp(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream f(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    f >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

}  // namespace swarmnav::testing
