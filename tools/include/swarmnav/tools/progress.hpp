#pragma once
// A progress bar with ETA for long work, written to stderr. On a terminal it redraws one line in
// place (at most ~10 times a second); otherwise (a log, a pipe) it prints a line at every ~10 %
// so logs stay short. Thread-safe: workers may call advance() concurrently.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace swarmnav::tools {

class Progress {
 public:
  /// total units of work (> 0; 0 disables output), label printed before the bar.
  /// enabled = false: counts but prints nothing.
  Progress(std::string label, std::size_t total, bool enabled = true, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// n more units done; `note` (optional) is shown after the ETA on a terminal.
  void advance(std::size_t n = 1, const std::string& note = {});
  /// Prints the final line (done, elapsed). Called by the destructor if not called before.
  void finish();

  std::size_t done() const;
  /// "1m05s", "12.3s" etc.
  static std::string format_duration(double seconds);
  /// Remaining time estimate from elapsed time and fraction done (negative when unknown).
  static double eta_seconds(double elapsed_s, std::size_t done, std::size_t total);

 private:
  void draw_locked(bool final_line);

  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::FILE* out_;
  bool tty_;
  std::size_t done_ = 0;
  int last_decile_ = -1;
  bool finished_ = false;
  std::string note_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  mutable std::mutex mu_;
};

}  // namespace swarmnav::tools
