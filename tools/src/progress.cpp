#include "swarmnav/tools/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace swarmnav::tools {

Progress::Progress(std::string label, std::size_t total, bool enabled, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && total > 0 && out != nullptr),
      out_(out),
      tty_(out != nullptr && ::isatty(::fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

std::size_t Progress::done() const {
  std::lock_guard<std::mutex> lock(mu_);
  return done_;
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60.0) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else if (s < 3600.0) {
    const int m = static_cast<int>(s / 60.0);
    std::snprintf(buf, sizeof buf, "%dm%02ds", m, static_cast<int>(s - 60.0 * m));
  } else {
    const int h = static_cast<int>(s / 3600.0);
    std::snprintf(buf, sizeof buf, "%dh%02dm", h, static_cast<int>((s - 3600.0 * h) / 60.0));
  }
  return buf;
}

double Progress::eta_seconds(double elapsed_s, std::size_t done, std::size_t total) {
  if (done == 0 || total == 0) return -1.0;
  if (done >= total) return 0.0;
  return elapsed_s * static_cast<double>(total - done) / static_cast<double>(done);
}

void Progress::advance(std::size_t n, const std::string& note) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ = std::min(total_, done_ + n);
  if (!note.empty()) note_ = note;
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (done_ < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw_locked(false);
  } else {
    const int decile = static_cast<int>(10 * done_ / total_);
    if (decile == last_decile_ || done_ >= total_) return;  // the final line comes from finish()
    last_decile_ = decile;
    draw_locked(false);
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw_locked(true);
}

void Progress::draw_locked(bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = static_cast<double>(done_) / static_cast<double>(total_);
  if (tty_) {
    constexpr int kWidth = 30;
    const int fill = static_cast<int>(std::lround(frac * kWidth));
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(kWidth, '.');
    if (final_line) {
      std::fprintf(out_, "\r\033[K%s [%s] %zu/%zu done in %s\n", label_.c_str(), bar.c_str(), done_, total_,
                   format_duration(elapsed).c_str());
    } else {
      std::fprintf(out_, "\r\033[K%s [%s] %zu/%zu %3.0f%% ETA %s %s", label_.c_str(), bar.c_str(), done_, total_,
                   100.0 * frac, format_duration(eta_seconds(elapsed, done_, total_)).c_str(), note_.c_str());
    }
  } else {
    if (final_line) {
      std::fprintf(out_, "%s: %zu/%zu done in %s\n", label_.c_str(), done_, total_, format_duration(elapsed).c_str());
    } else {
      std::fprintf(out_, "%s: %zu/%zu (%.0f%%), elapsed %s, ETA %s\n", label_.c_str(), done_, total_, 100.0 * frac,
                   format_duration(elapsed).c_str(), format_duration(eta_seconds(elapsed, done_, total_)).c_str());
    }
  }
  std::fflush(out_);
}

}  // namespace swarmnav::tools
