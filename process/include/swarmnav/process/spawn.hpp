#pragma once
// Child processes for the DDS runs (discovery server, sim, agents): started in a given process
// group, output to a log file, signalled if the parent dies (PR_SET_PDEATHSIG), always reaped.
// Linux only. Only PIDs started here are ever signalled.
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace swarmnav::process {

struct SpawnOptions {
  std::vector<std::string> argv;                         ///< argv[0] is looked up in PATH when it has no '/'
  std::string log_file;                                  ///< stdout and stderr go here (appended); empty: inherit
  pid_t pgid = 0;                                        ///< process group to join; 0: a new group led by the child
  std::vector<std::pair<std::string, std::string>> env;  ///< added to the environment
  bool die_with_parent = true;                           ///< signal the child (death_signal) if the parent dies
  /// The signal a child with die_with_parent gets when its parent dies (PR_SET_PDEATHSIG): 9
  /// (SIGKILL) by default; 15 (SIGTERM) lets the sim close its run folder and every DDS process
  /// delete its participant (and its shared-memory segments) when the launcher is kill -9ed.
  int death_signal = 9;
};

/// Starts the child; throws std::runtime_error if fork fails. An exec failure shows as the
/// child exiting with status 127 (and a line in its log).
pid_t spawn(const SpawnOptions& opt);

/// Non-blocking reap: true if `pid` has exited (status filled: exit code, or 128 + signal).
bool reap(pid_t pid, int& status);
/// Sends SIGTERM, waits up to grace_s, then SIGKILL; always reaps. Returns the exit status.
int terminate(pid_t pid, double grace_s);

/// A UDP port on 127.0.0.1 that was free a moment ago (bound to port 0, read, closed).
std::uint16_t free_udp_port();
/// True if some socket is bound to UDP 127.0.0.1:port or 0.0.0.0:port (reads /proc/net/udp).
bool udp_port_bound(std::uint16_t port);

/// Last `lines` lines of a text file ("" if it cannot be read): for error messages.
std::string tail_file(const std::string& path, int lines);
/// The scheduler state of process `pid` from /proc/<pid>/stat ('R' running, 'S' sleeping, 'T'
/// stopped by a signal, 't' stopped by a tracer, 'Z' zombie, ...); 0 when it cannot be read.
char process_state(pid_t pid);

}  // namespace swarmnav::process
