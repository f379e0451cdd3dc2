#pragma once
// Running tests/integration/rogue/swarmnav_rogue.cpp against a mission that runs on another
// thread (dds_rogue_test.cpp, dds_security_test.cpp): wait until the sim's status says it runs,
// then start the rogue once with the arguments given, reaped within a timeout.
#include "run_files.hpp"
#include "swarmnav/process/spawn.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarmnav::testing {

// The default outdoor mission of `agents`, named `name`, in `topology`, with its waypoint path
// flown `laps` times: a run long enough for a rogue to join and act while it flies.
inline scenario::Scenario lapped_mission(int agents, int laps, const std::string& name, scenario::Topology topology) {
  scenario::Scenario s = scenario::default_outdoor_scenario(agents);
  s.name = name;
  s.transport.topology = topology;
  const auto path = s.waypoints;
  for (int lap = 1; lap < laps; ++lap) s.waypoints.insert(s.waypoints.end(), path.begin(), path.end());
  return s;
}

// The sim's status line (process/sim_process.hpp): state running at tick >= k.
inline bool running_past(const std::filesystem::path& status, int k) {
  const std::string s = slurp(status);
  std::smatch m;
  static const std::regex re("state=running k=([0-9]+)");
  return std::regex_search(s, m, re) && std::stoi(m[1]) >= k;
}

struct RogueRun {
  std::string error;  // what went wrong starting the rogue, "" if it ran
  int status = -1;    // its exit status
};

// Waits (start_timeout s) until the mission in `out` runs past tick `min_tick`, then runs the rogue
// with the arguments args(out) (which may read the run's logs) and waits for it (timeout s); its
// output goes to `log`.
inline RogueRun run_rogue_once(const std::filesystem::path& out, int min_tick, double start_timeout, double timeout,
                               const std::function<std::vector<std::string>(const std::filesystem::path&)>& args,
                               const std::filesystem::path& log) {
  using Clock = std::chrono::steady_clock;
  RogueRun r;
  const auto t0 = Clock::now();
  while (!running_past(out / "logs" / "sim.status", min_tick)) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > start_timeout) {
      r.error = "the mission did not start within " + std::to_string(start_timeout) + " s";
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  process::SpawnOptions o;
  o.argv = args(out);
  if (o.argv.empty()) {
    r.error = "no rogue command (see the run's logs)";
    return r;
  }
  o.log_file = log.string();
  const pid_t pid = process::spawn(o);
  const auto t1 = Clock::now();
  while (!process::reap(pid, r.status)) {
    if (std::chrono::duration<double>(Clock::now() - t1).count() > timeout) {
      r.status = process::terminate(pid, 1.0);
      r.error = "the rogue did not finish within " + std::to_string(timeout) + " s";
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return r;
}

}  // namespace swarmnav::testing
