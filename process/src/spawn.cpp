#include "swarmnav/process/spawn.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmnav::process {

pid_t spawn(const SpawnOptions& opt) {
  if (opt.argv.empty()) throw std::invalid_argument("spawn: empty argv");
  // Everything the child needs is prepared before fork (no allocation after it).
  std::vector<std::vector<char>> storage;
  std::vector<char*> argv;
  for (const auto& a : opt.argv) {
    storage.emplace_back(a.begin(), a.end());
    storage.back().push_back('\0');
  }
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  int log_fd = -1;
  if (!opt.log_file.empty()) {
    log_fd = ::open(opt.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error("spawn: cannot open log " + opt.log_file + ": " + std::strerror(errno));
  }
  const pid_t pid = fork();
  if (pid < 0) {
    if (log_fd >= 0) ::close(log_fd);
    throw std::runtime_error(std::string("spawn: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, opt.pgid);
    if (opt.die_with_parent) {
      prctl(PR_SET_PDEATHSIG, opt.death_signal);
      if (getppid() != parent) _exit(127);
    }
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    for (const auto& [k, v] : opt.env) setenv(k.c_str(), v.c_str(), 1);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "spawn: exec %s failed: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, opt.pgid == 0 ? pid : opt.pgid);  // both sides: no race with a later killpg
  if (log_fd >= 0) ::close(log_fd);
  return pid;
}

namespace {
int decode(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}
}  // namespace

bool reap(pid_t pid, int& status) {
  int st = 0;
  const pid_t r = waitpid(pid, &st, WNOHANG);
  if (r == pid) {
    status = decode(st);
    return true;
  }
  if (r < 0 && errno == ECHILD) {
    status = -1;
    return true;  // not our child any more (already reaped)
  }
  return false;
}

int terminate(pid_t pid, double grace_s) {
  int status = 0;
  if (reap(pid, status)) return status;
  kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (reap(pid, status)) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return decode(st);
}

std::uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error("free_udp_port: socket failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("free_udp_port: bind failed");
  }
  const std::uint16_t port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

bool udp_port_bound(std::uint16_t port) {
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  char want_lo[32], want_any[32];
  std::snprintf(want_lo, sizeof(want_lo), "0100007F:%04X", port);
  std::snprintf(want_any, sizeof(want_any), "00000000:%04X", port);
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string slot, local;
    ss >> slot >> local;
    if (local == want_lo || local == want_any) return true;
  }
  return false;
}

std::string tail_file(const std::string& path, int lines) {
  std::ifstream in(path);
  if (!in) return "";
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += l + "\n";
  return out;
}

char process_state(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return 0;
  const auto close = text.rfind(')');  // the command name may hold spaces and parentheses
  return close != std::string::npos && close + 2 < text.size() ? text[close + 2] : 0;
}

}  // namespace swarmnav::process
